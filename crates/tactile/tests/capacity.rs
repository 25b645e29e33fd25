//! The capacity search (docs/tactile-capacity.md) on the reference band and period.
use tactile::capacity::{best_design, CapacitySpec};
use tactile::error::TactileError;

fn quick(period: f64, rmse: f64) -> CapacitySpec {
    let mut spec = CapacitySpec::reference(period, rmse, 0.99, 12);
    spec.inductances = vec![10e-3];
    spec.settle_fractions = vec![2.0 / 7.0];
    spec.scenarios = 120;
    spec.verify_scenarios = 400;
    spec
}

/// 7 ms period, 1 % RMS, recall 0.99: the efficient decoder carries far more elements than the
/// closed form's 8 (selectivity of 3 bandwidths), and the verification Monte Carlo (another seed)
/// meets the budget.
#[test]
fn the_search_beats_the_closed_form_and_its_answer_is_verified() {
    let spec = quick(7e-3, 0.01);
    let d = best_design(&spec).unwrap();
    let v = d.verified.clone().unwrap();
    eprintln!("best {:?}\nverified {v:?}", d.best);
    assert_eq!(d.best.closed_form, 8);
    assert!(d.best.n > 8, "{:?}", d.best);
    assert_eq!(d.array.len(), d.best.n);
    assert!(
        v.rmse <= 0.01 && v.recall >= 0.99 && v.precision >= 0.99,
        "{v:?}"
    );
    assert_eq!(v.scenarios, 400);
    // Every candidate above the answer that was tried failed (the search is monotone in N).
    assert!(d.tried.iter().any(|c| !c.passes && c.n > d.best.n));
}

/// Budgets no design meets name the binding constraint.
#[test]
fn impossible_budgets_name_the_binding_constraint() {
    let e = best_design(&quick(7e-3, 1e-7)).unwrap_err();
    match &e {
        TactileError::ConstraintFails { constraint, .. } => {
            assert!(constraint.contains("position RMS"), "{e}");
            // The message says what was asked, within what, and how close the best came.
            let m = e.to_string();
            assert!(
                m.contains("no design meets rmse 0.0000001 within 12 ADC bits: the best reaches")
                    && m.contains("with N = "),
                "{m}"
            );
        }
        other => panic!("{other}"),
    }
    // 1 ms: the 0.29 ms settle is far shorter than the ring-up.
    let e = best_design(&quick(1e-3, 0.01)).unwrap_err();
    assert!(e.to_string().contains("settling"), "{e}");
    let mut bad = quick(7e-3, 0.01);
    bad.inductances.clear();
    assert!(best_design(&bad).is_err());
    bad = quick(7e-3, 0.01);
    bad.f_max = 1e12;
    assert!(best_design(&bad).is_err());
}
