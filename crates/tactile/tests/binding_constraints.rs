//! Bad parameters are errors that name the constraint that binds (non-physical components,
//! tones above Nyquist or too close for the window, plans and budgets no design meets).
use std::sync::Arc;
use tactile::array::{ArraySpec, ReadOptions, SensorArray};
use tactile::circuit::Touch;
use tactile::plan::{DesignSpec, FrequencyPlan};
use tactile::stub::TopologyC;
use tactile::tanks::TopologyB;

fn message<T: std::fmt::Debug>(r: tactile::error::Result<T>) -> String {
    r.unwrap_err().to_string()
}

#[test]
fn non_physical_components_name_the_component() {
    let m = message(FrequencyPlan::from_components(
        &[1e-2, 1e-2],
        &[1e-9, -1e-9],
    ));
    assert!(
        m.contains("capacitance of element 1 = -0.000000001 must be > 0"),
        "{m}"
    );
    let m = message(FrequencyPlan::geometric(8, 10e3, 1.3, 0.0));
    assert!(m.contains("inductance = 0 must be > 0"), "{m}");
    let plan = FrequencyPlan::geometric(4, 10e3, 1.3, 1e-2).unwrap();
    let bad = |spec: ArraySpec| message(SensorArray::new(&plan, spec));
    let m = bad(ArraySpec {
        r0: -1.0,
        ..ArraySpec::default()
    });
    assert!(m.contains("r0 = -1 must be >= 0"), "{m}");
    let m = bad(ArraySpec {
        rho: 0.0,
        ..ArraySpec::default()
    });
    assert!(m.contains("rho = 0 must be > 0"), "{m}");
    let line = tactile::circuit::Line {
        sense_resistance: 0.0,
        ..Default::default()
    };
    let m = bad(ArraySpec {
        line,
        ..ArraySpec::default()
    });
    assert!(m.contains("sense_resistance = 0 must be > 0"), "{m}");
    let m = message(TopologyB::new(0.5));
    assert!(
        m.contains("coil quality factor of topology B = 0.5 is outside"),
        "{m}"
    );
    let m = message(TopologyC::new(1.5));
    assert!(
        m.contains("stub fraction of topology C = 1.5 is outside"),
        "{m}"
    );
    // Topology B refuses what it does not model instead of ignoring it.
    let line = tactile::circuit::Line {
        coupling: 0.02,
        ..Default::default()
    };
    let m = bad(ArraySpec {
        line,
        topology: Arc::new(TopologyB::default()),
        ..ArraySpec::default()
    });
    assert!(
        m.contains("topology B does not model mutual inductance"),
        "{m}"
    );
}

#[test]
fn acquisition_errors_name_nyquist_and_the_window() {
    let arr = SensorArray::reference(ArraySpec::default()).unwrap();
    let mut opts = ReadOptions::new(2e-3, 5e-3);
    opts.sample_rate = Some(100e3);
    let m = message(arr.read(&[Touch::new(0, 0.5)], &opts, 0));
    assert!(
        m.contains("is not below the Nyquist frequency 50000 Hz (sample_rate / 2)")
            && m.contains("raise the sample rate above"),
        "{m}"
    );
    // Ratio 1.01 from 10 kHz: neighbours 100 Hz apart, below the 1/T = 500 Hz of a 2 ms window.
    let close = SensorArray::new(
        &FrequencyPlan::geometric(4, 10e3, 1.01, 1e-2).unwrap(),
        ArraySpec::default(),
    )
    .unwrap();
    let m = message(close.read(&[Touch::new(0, 0.5)], &ReadOptions::new(2e-3, 2e-3), 0));
    assert!(
        m.contains("both fall on DFT bin")
            && m.contains("0.002 s window")
            && m.contains("lengthen the window to at least"),
        "{m}"
    );
}

#[test]
fn the_designer_names_the_binding_constraint() {
    let m = message(FrequencyPlan::design(&DesignSpec {
        n: Some(12),
        ..DesignSpec::illustrative()
    }));
    assert!(
        m.contains("the selectivity constraint needs a frequency ratio >= ")
            && m.contains("at most 8 fit"),
        "{m}"
    );
    let m = message(FrequencyPlan::design(&DesignSpec {
        settle: 0.5e-3,
        ..DesignSpec::illustrative()
    }));
    assert!(
        m.contains("design constraint 'settling' fails") && m.contains("lengthen the settle"),
        "{m}"
    );
    let m = message(FrequencyPlan::design(&DesignSpec {
        n: Some(12),
        window: 0.2e-3,
        settle: 20e-3,
        ..DesignSpec::illustrative()
    }));
    // 1/T = 5 kHz of spacing at 10 kHz: ratio 1.5, above the selectivity's 1.26.
    assert!(
        m.contains("the orthogonality constraint needs a frequency ratio >= 1.5"),
        "{m}"
    );
    let m = message(FrequencyPlan::geometric(64, 10e3, 1.3, 1e-2));
    assert!(
        m.contains("f_min * ratio^(n - 1) (element 63) = ")
            && m.contains("exceeds the budget of 100000000"),
        "{m}"
    );
}
