//! Drive signals. The reference drive is a multisine with one tone per element on the DFT grid
//! of the window (f_k = n_k / T), with low-crest-factor phases; impulse and chirp drives are the
//! broadband alternatives (held by the DAC for one sample period, i.e. zero-order hold).
use crate::circuit::C64;
use crate::error::{finite, positive, Result, TactileError};
use crate::limits;
use crate::rng::Rng;
use std::f64::consts::PI;

/// How the multisine phases are chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PhaseRule {
    /// Schroeder: phi_k = -pi k (k - 1) / K, k = 1..K.
    Schroeder,
    /// Newman: phi_k = pi (k - 1)^2 / K.
    Newman,
    /// All phases zero (worst crest factor, for comparison).
    Zero,
    /// Uniform random phases from a seed.
    Random(u64),
}

impl PhaseRule {
    /// The K phases of the rule.
    pub fn phases(&self, k: usize) -> Vec<f64> {
        let kf = k as f64;
        match *self {
            PhaseRule::Schroeder => (1..=k)
                .map(|i| -PI * (i as f64) * (i as f64 - 1.0) / kf)
                .collect(),
            PhaseRule::Newman => (1..=k)
                .map(|i| PI * (i as f64 - 1.0).powi(2) / kf)
                .collect(),
            PhaseRule::Zero => vec![0.0; k],
            PhaseRule::Random(seed) => {
                let mut r = Rng::new(seed);
                (0..k).map(|_| r.range(-PI, PI)).collect()
            }
        }
    }
}

/// Sum of K tones u(t) = sum_k a_k cos(2 pi f_k t + phi_k), every f_k = n_k / T on the grid of
/// the window T, with equal amplitudes scaled so that the peak of u is the requested peak.
#[derive(Debug, Clone, PartialEq)]
pub struct Multisine {
    window: f64,
    bins: Vec<usize>,
    amplitudes: Vec<f64>,
    phases: Vec<f64>,
}

/// Relative distance from an integer that still counts as on the grid.
const GRID_TOL: f64 = 1e-6;

/// The DFT bin n = f T of tone `index` at `f` Hz in a window of `window` s, or the error that
/// it is off the grid (f T not within 1e-6 of a positive integer).
pub(crate) fn grid_bin(index: usize, f: f64, window: f64) -> Result<usize> {
    let cycles = f * window;
    let n = cycles.round();
    if (cycles - n).abs() > GRID_TOL * cycles.max(1.0) || n < 1.0 {
        return Err(TactileError::OffGridTone {
            index,
            frequency: f,
            window,
            cycles,
            nearest: n.max(1.0) / window,
        });
    }
    Ok(n as usize)
}

impl Multisine {
    /// A multisine on the given frequencies, which must each be n/T for a positive integer n and
    /// distinct. `peak` is the peak drive voltage.
    pub fn new(frequencies: &[f64], window: f64, peak: f64, rule: PhaseRule) -> Result<Self> {
        positive("window", window)?;
        positive("drive peak", peak)?;
        if frequencies.is_empty() {
            return Err(TactileError::Empty {
                what: "tone list".into(),
            });
        }
        let mut bins = Vec::with_capacity(frequencies.len());
        for (i, &f) in frequencies.iter().enumerate() {
            positive(&format!("tone {i} frequency"), f)?;
            bins.push(grid_bin(i, f, window)?);
        }
        Self::from_bins(bins, window, peak, rule)
    }

    /// A multisine whose tone k is the grid frequency nearest `resonances[k]` (element k's
    /// resonance). Fails if two elements share a bin.
    pub fn nearest_grid(
        resonances: &[f64],
        window: f64,
        peak: f64,
        rule: PhaseRule,
    ) -> Result<Self> {
        positive("window", window)?;
        let mut bins = Vec::with_capacity(resonances.len());
        for (i, &f) in resonances.iter().enumerate() {
            positive(&format!("resonance of element {i}"), f)?;
            limits::frequency(&format!("resonance of element {i}"), f)?;
            limits::at_most(
                "cycles of a tone per window",
                f * window,
                limits::MAX_SAMPLES as f64,
                &format!("the {window} s window is too long for tones near {f} Hz; shorten it"),
            )?;
            bins.push(((f * window).round() as usize).max(1));
        }
        Self::from_bins(bins, window, peak, rule).map_err(|e| match e {
            TactileError::OverlappingTones {
                first,
                second,
                bin,
                frequency,
                window,
                ..
            } => TactileError::OverlappingTones {
                first,
                second,
                bin,
                frequency,
                window,
                needed_window: 1.0 / (resonances[second] - resonances[first]).abs().max(1e-300),
            },
            other => other,
        })
    }

    /// A multisine on DFT bins n_k (cycles per window).
    pub fn from_bins(bins: Vec<usize>, window: f64, peak: f64, rule: PhaseRule) -> Result<Self> {
        positive("window", window)?;
        positive("drive peak", peak)?;
        if bins.is_empty() {
            return Err(TactileError::Empty {
                what: "tone list".into(),
            });
        }
        limits::element_count("number of tones", bins.len())?;
        let top = bins.iter().copied().max().unwrap_or(1) as f64;
        limits::frequency("highest tone (Hz)", top / window)?;
        limits::at_most(
            "cycles of the highest tone per window",
            top,
            (limits::MAX_DRIVE_WORK / 64 / bins.len()) as f64,
            &format!(
                "the {window} s window holds {top} cycles of the highest tone and the drive's peak is searched at 64 points per cycle for each of the {} tones; shorten the window",
                bins.len()
            ),
        )?;
        let mut seen = std::collections::HashMap::with_capacity(bins.len());
        for (i, &bin) in bins.iter().enumerate() {
            if bin == 0 {
                return Err(TactileError::NotPositive {
                    name: format!("bin of tone {i}"),
                    value: 0.0,
                });
            }
            if let Some(&j) = seen.get(&bin) {
                return Err(TactileError::OverlappingTones {
                    first: j,
                    second: i,
                    bin,
                    frequency: bin as f64 / window,
                    window,
                    needed_window: 2.0 * window,
                });
            }
            seen.insert(bin, i);
        }
        let phases = rule.phases(bins.len());
        let mut m = Multisine {
            window,
            amplitudes: vec![1.0; bins.len()],
            bins,
            phases,
        };
        let unit_peak = m.peak();
        let a = peak / unit_peak;
        m.amplitudes.iter_mut().for_each(|v| *v = a);
        Ok(m)
    }

    /// The window T (s).
    pub fn window(&self) -> f64 {
        self.window
    }

    /// The bins n_k.
    pub fn bins(&self) -> &[usize] {
        &self.bins
    }

    /// Tone frequencies n_k / T (Hz).
    pub fn frequencies(&self) -> Vec<f64> {
        self.bins.iter().map(|&n| n as f64 / self.window).collect()
    }

    /// Tone amplitudes a_k (V).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// Tone phases phi_k (rad).
    pub fn phases(&self) -> &[f64] {
        &self.phases
    }

    /// Complex amplitudes U_k = a_k e^{j phi_k}, so u(t) = Re sum U_k e^{j w_k t}.
    pub fn phasors(&self) -> Vec<C64> {
        self.amplitudes
            .iter()
            .zip(&self.phases)
            .map(|(&a, &p)| C64::from_polar(a, p))
            .collect()
    }

    /// u(t).
    pub fn value(&self, t: f64) -> f64 {
        self.bins
            .iter()
            .zip(self.amplitudes.iter().zip(&self.phases))
            .map(|(&n, (&a, &p))| a * (2.0 * PI * n as f64 / self.window * t + p).cos())
            .sum()
    }

    /// Peak |u(t)| over one period, sampled at 64 points per cycle of the highest tone
    /// (tones advanced by complex rotation, z_k <- z_k e^{j w_k dt}).
    pub fn peak(&self) -> f64 {
        let nmax = *self.bins.iter().max().unwrap_or(&1);
        let p = 64 * nmax.max(4);
        let steps: Vec<C64> = self
            .bins
            .iter()
            .map(|&n| C64::from_polar(1.0, 2.0 * PI * n as f64 / p as f64))
            .collect();
        let mut z: Vec<C64> = self.phasors();
        let mut peak: f64 = 0.0;
        for i in 0..p {
            if i % 1024 == 0 {
                // Re-anchor the rotations to keep rounding from accumulating.
                for (k, zk) in z.iter_mut().enumerate() {
                    *zk = C64::from_polar(
                        self.amplitudes[k],
                        self.phases[k] + 2.0 * PI * (self.bins[k] * i) as f64 / p as f64,
                    );
                }
            }
            let v: f64 = z.iter().map(|c| c.re).sum();
            peak = peak.max(v.abs());
            for (zk, s) in z.iter_mut().zip(&steps) {
                *zk *= s;
            }
        }
        peak
    }

    /// Crest factor peak / rms, with rms = sqrt(sum a_k^2 / 2).
    pub fn crest_factor(&self) -> f64 {
        let rms = (self.amplitudes.iter().map(|a| a * a).sum::<f64>() / 2.0).sqrt();
        self.peak() / rms
    }
}

/// A drive signal for one sampling period. Times are measured from the start of the window for
/// the broadband drives; the multisine runs forever (its steady state is the reference).
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// The periodic multisine.
    Multisine(Multisine),
    /// A rectangular pulse of `amplitude` volts lasting `width` seconds from the window start.
    Impulse { amplitude: f64, width: f64 },
    /// A linear chirp from `f_start` to `f_end` over `duration` seconds from the window start,
    /// amplitude `amplitude`, zero afterwards.
    Chirp {
        f_start: f64,
        f_end: f64,
        duration: f64,
        amplitude: f64,
    },
}

impl Excitation {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<()> {
        match *self {
            Excitation::Multisine(_) => Ok(()),
            Excitation::Impulse { amplitude, width } => {
                finite("impulse amplitude", amplitude)?;
                positive("impulse width", width)?;
                Ok(())
            }
            Excitation::Chirp {
                f_start,
                f_end,
                duration,
                amplitude,
            } => {
                positive("chirp f_start", f_start)?;
                positive("chirp f_end", f_end)?;
                positive("chirp duration", duration)?;
                finite("chirp amplitude", amplitude)?;
                Ok(())
            }
        }
    }

    /// Value of a broadband drive at time `t` after the window start (0 for a multisine).
    pub fn broadband_value(&self, t: f64) -> f64 {
        match *self {
            Excitation::Multisine(_) => 0.0,
            Excitation::Impulse { amplitude, width } => {
                if (0.0..width).contains(&t) {
                    amplitude
                } else {
                    0.0
                }
            }
            Excitation::Chirp {
                f_start,
                f_end,
                duration,
                amplitude,
            } => {
                if (0.0..duration).contains(&t) {
                    let k = (f_end - f_start) / duration;
                    amplitude * (2.0 * PI * (f_start * t + 0.5 * k * t * t)).sin()
                } else {
                    0.0
                }
            }
        }
    }

    /// An upper bound of |u(t)|.
    pub fn peak_bound(&self) -> f64 {
        match self {
            Excitation::Multisine(m) => m.amplitudes.iter().sum(),
            Excitation::Impulse { amplitude, .. } => amplitude.abs(),
            Excitation::Chirp { amplitude, .. } => amplitude.abs(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tones_must_be_on_the_grid_and_distinct() {
        let m = Multisine::new(&[10e3, 13e3, 16.8e3], 5e-3, 1.0, PhaseRule::Schroeder).unwrap();
        assert_eq!(m.bins(), &[50, 65, 84]);
        assert!((m.peak() - 1.0).abs() < 1e-9);
        let e = Multisine::new(&[10e3, 13.1e3], 5e-3, 1.0, PhaseRule::Schroeder).unwrap_err();
        assert!(matches!(e, TactileError::OffGridTone { index: 1, .. }));
        assert!(e.to_string().contains("13200") || e.to_string().contains("13000"));
        let e = Multisine::new(&[10e3, 10e3], 5e-3, 1.0, PhaseRule::Newman).unwrap_err();
        assert!(matches!(e, TactileError::OverlappingTones { .. }));
        let e =
            Multisine::nearest_grid(&[10e3, 10.05e3], 5e-3, 1.0, PhaseRule::Newman).unwrap_err();
        match e {
            TactileError::OverlappingTones { needed_window, .. } => {
                assert!((needed_window - 0.02).abs() < 1e-9)
            }
            other => panic!("{other}"),
        }
        assert!(Multisine::new(&[], 5e-3, 1.0, PhaseRule::Zero).is_err());
        assert!(Multisine::new(&[-1.0], 5e-3, 1.0, PhaseRule::Zero).is_err());
        assert!(Multisine::new(&[1e3], 0.0, 1.0, PhaseRule::Zero).is_err());
        assert!(Multisine::new(&[1e3], 5e-3, f64::NAN, PhaseRule::Zero).is_err());
        assert!(Multisine::from_bins(vec![0, 3], 1.0, 1.0, PhaseRule::Zero).is_err());
    }

    #[test]
    fn low_crest_factor_phases_beat_zero_phases() {
        let f: Vec<f64> = (0..8)
            .map(|k| ((10e3 * 1.3f64.powi(k)) * 5e-3).round() / 5e-3)
            .collect();
        let cf = |r| Multisine::new(&f, 5e-3, 1.0, r).unwrap().crest_factor();
        let zero = cf(PhaseRule::Zero);
        assert!(
            (zero - 4.0).abs() < 1e-6,
            "zero-phase CF = sqrt(2K) = 4, got {zero}"
        );
        // Geometric tones: Schroeder/Newman phases help less than for equal spacing
        // (docs/tactile-model.md §3: CF about 3.1-3.6), but still beat zero phases.
        assert!(cf(PhaseRule::Schroeder) < zero);
        assert!(cf(PhaseRule::Newman) < zero);
        // Equally spaced tones: Schroeder phases give a crest factor near sqrt(2).
        let eq: Vec<f64> = (1..=16).map(|k| k as f64 * 200.0).collect();
        let s = Multisine::new(&eq, 5e-3, 1.0, PhaseRule::Schroeder).unwrap();
        assert!(s.crest_factor() < 1.9, "{}", s.crest_factor());
        let r1 = PhaseRule::Random(3).phases(4);
        assert_eq!(r1, PhaseRule::Random(3).phases(4));
    }

    #[test]
    fn broadband_drives() {
        let i = Excitation::Impulse {
            amplitude: 2.0,
            width: 1e-5,
        };
        i.validate().unwrap();
        assert_eq!(i.broadband_value(5e-6), 2.0);
        assert_eq!(i.broadband_value(2e-5), 0.0);
        let c = Excitation::Chirp {
            f_start: 1e3,
            f_end: 2e3,
            duration: 1e-3,
            amplitude: 1.0,
        };
        c.validate().unwrap();
        assert!(c.broadband_value(0.5e-3).abs() <= 1.0);
        assert_eq!(c.broadband_value(2e-3), 0.0);
        assert!(Excitation::Impulse {
            amplitude: 1.0,
            width: 0.0
        }
        .validate()
        .is_err());
        assert!(Excitation::Chirp {
            f_start: 1.0,
            f_end: f64::NAN,
            duration: 1.0,
            amplitude: 1.0
        }
        .validate()
        .is_err());
        assert_eq!(c.peak_bound(), 1.0);
    }
}
