//! Readings from outside the simulator: a recorded window of ADC samples (a real capture, or one
//! the simulator wrote to a file) together with the drive that produced it.
//!
//! A capture is the sequence of ADC input voltages v_m sampled at f_s from time t0 on the drive's
//! time base, where the drive is u(t) = Re sum_k U_k e^{j w_k t} (docs/tactile-capture.md). With
//! the tones on the window's DFT grid the lock-in V_k = (2/M) sum_m v_m e^{-j w_k t_m} of
//! [`crate::simulation::lock_in`] gives the phasor of each tone, and the decoder inverts it
//! exactly as for a simulated reading, so that a simulated capture written to a file and read
//! back decodes to the same contacts as the in-memory reading.
use crate::circuit::C64;
use crate::decoding::{Measurement, Reading};
use crate::error::{finite, positive, Result, TactileError};
use crate::geometry::JointAngles;
use crate::limits;
use crate::simulation::Record;

/// The drive of a capture: each element's tone (Hz) and the complex drive amplitude U_k (V).
#[derive(Debug, Clone, PartialEq)]
pub struct DriveTones {
    /// Tone of each element, in label order (Hz).
    pub tones: Vec<f64>,
    /// Drive phasor of each tone (V).
    pub phasors: Vec<C64>,
}

impl DriveTones {
    /// A validated drive: as many phasors as tones, finite, tones positive and below the
    /// lumped-circuit limit.
    pub fn new(tones: Vec<f64>, phasors: Vec<C64>) -> Result<Self> {
        if tones.is_empty() {
            return Err(TactileError::Empty {
                what: "drive tone list".into(),
            });
        }
        limits::element_count("number of drive tones", tones.len())?;
        if phasors.len() != tones.len() {
            return Err(TactileError::LengthMismatch {
                what: "drive phasors (one per tone)".into(),
                expected: tones.len(),
                got: phasors.len(),
            });
        }
        for (k, &f) in tones.iter().enumerate() {
            positive(&format!("drive tone {k} (Hz)"), f)?;
            limits::frequency(&format!("drive tone {k} (Hz)"), f)?;
        }
        for (k, u) in phasors.iter().enumerate() {
            finite(&format!("real part of drive phasor {k}"), u.re)?;
            finite(&format!("imaginary part of drive phasor {k}"), u.im)?;
            if u.norm() == 0.0 {
                return Err(TactileError::NotPositive {
                    name: format!("amplitude of drive phasor {k}"),
                    value: 0.0,
                });
            }
        }
        Ok(DriveTones { tones, phasors })
    }

    /// The drive of a reading.
    pub fn of(reading: &Reading) -> Self {
        DriveTones {
            tones: reading.tones.clone(),
            phasors: reading.drive.clone(),
        }
    }

    /// Fails unless every tone is on the DFT grid of a `window` of `samples` samples (a whole
    /// number of cycles, within 1e-6 of a cycle) and below the Nyquist frequency, so that the
    /// lock-in over the window separates the tones.
    pub fn check_window(&self, window: f64, sample_rate: f64) -> Result<()> {
        let nyquist = sample_rate / 2.0;
        for (k, &f) in self.tones.iter().enumerate() {
            if f >= nyquist {
                return Err(TactileError::AboveNyquist {
                    frequency: f,
                    nyquist,
                    needed: 2.0 * f,
                });
            }
            crate::excitation::grid_bin(k, f, window)?;
        }
        Ok(())
    }
}

/// A recorded window of ADC input voltages.
#[derive(Debug, Clone, PartialEq)]
pub struct Capture {
    /// Samples (V).
    pub samples: Vec<f64>,
    /// Sample rate (Hz).
    pub sample_rate: f64,
    /// Time of the first sample on the drive's time base (s).
    pub t0: f64,
}

impl Capture {
    /// A validated capture: at least 4 finite samples, at most [`limits::MAX_STREAM_SAMPLES`],
    /// a positive sample rate and a finite t0.
    pub fn new(samples: Vec<f64>, sample_rate: f64, t0: f64) -> Result<Self> {
        positive("capture sample rate (Hz)", sample_rate)?;
        finite("capture t0 (s)", t0)?;
        if samples.len() < 4 {
            return Err(TactileError::WindowTooShort {
                window: samples.len() as f64 / sample_rate,
                needed: 4.0 / sample_rate,
                reason: format!("the capture holds {} samples, fewer than 4", samples.len()),
            });
        }
        limits::at_most(
            "samples in one capture",
            samples.len() as f64,
            limits::MAX_STREAM_SAMPLES as f64,
            "split the capture into shorter files",
        )?;
        if let Some(m) = samples.iter().position(|v| !v.is_finite()) {
            return Err(TactileError::NotFinite {
                name: format!("capture sample {m}"),
                value: samples[m],
            });
        }
        Ok(Capture {
            samples,
            sample_rate,
            t0,
        })
    }

    /// Duration of the capture M / f_s (s).
    pub fn duration(&self) -> f64 {
        self.samples.len() as f64 / self.sample_rate
    }

    /// The capture as one reading with `drive`: the whole capture is the window, so its tones
    /// must be on the capture's DFT grid. `quantisation` carries the ADC bits and range when
    /// they are known (for the record; the decoder does not use them).
    pub fn reading(
        self,
        drive: &DriveTones,
        angles: JointAngles,
        quantisation: Option<(u32, f64)>,
    ) -> Result<Reading> {
        crate::error::finite("joint angle theta1", angles.theta1)?;
        crate::error::finite("joint angle theta2", angles.theta2)?;
        drive.check_window(self.duration(), self.sample_rate)?;
        limits::at_most(
            "samples in one window",
            self.samples.len() as f64,
            limits::MAX_SAMPLES as f64,
            "decode a long capture frame by frame with the streaming decoder",
        )?;
        Ok(Reading {
            tones: drive.tones.clone(),
            drive: drive.phasors.clone(),
            measurement: Measurement::Samples(Record {
                t0: self.t0,
                sample_rate: self.sample_rate,
                samples: self.samples,
                drive: Vec::new(),
                full_scale: quantisation.map(|q| q.1),
                bits: quantisation.map(|q| q.0),
                clipped: 0,
            }),
            angles,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_drives_and_captures_are_errors() {
        let u = C64::new(0.1, 0.0);
        assert!(DriveTones::new(vec![], vec![]).is_err());
        assert!(matches!(
            DriveTones::new(vec![1e3, 2e3], vec![u]),
            Err(TactileError::LengthMismatch { .. })
        ));
        assert!(DriveTones::new(vec![-1e3], vec![u]).is_err());
        assert!(DriveTones::new(vec![1e3], vec![C64::new(f64::NAN, 0.0)]).is_err());
        assert!(DriveTones::new(vec![1e3], vec![C64::new(0.0, 0.0)]).is_err());
        let d = DriveTones::new(vec![1e3, 2e3], vec![u, u]).unwrap();
        assert!(d.check_window(5e-3, 100e3).is_ok());
        assert!(matches!(
            d.check_window(5.1e-4, 100e3),
            Err(TactileError::OffGridTone { .. })
        ));
        assert!(matches!(
            d.check_window(5e-3, 3e3),
            Err(TactileError::AboveNyquist { .. })
        ));
        assert!(Capture::new(vec![0.0; 3], 1e3, 0.0).is_err());
        assert!(Capture::new(vec![0.0; 8], 0.0, 0.0).is_err());
        assert!(Capture::new(vec![0.0; 8], 1e3, f64::INFINITY).is_err());
        let mut s = vec![0.0; 8];
        s[5] = f64::NAN;
        let e = Capture::new(s, 1e3, 0.0).unwrap_err().to_string();
        assert!(e.contains("capture sample 5"), "{e}");
    }

    /// A pure tone captured over whole cycles reads back as its phasor.
    #[test]
    fn a_captured_tone_reads_back_as_its_phasor() {
        let (fs, f, t0) = (40e3, 2e3, 1e-3);
        let v = C64::from_polar(0.3, 0.7);
        let samples: Vec<f64> = (0..200)
            .map(|m| {
                let t = t0 + m as f64 / fs;
                (v * C64::from_polar(1.0, 2.0 * std::f64::consts::PI * f * t)).re
            })
            .collect();
        let drive = DriveTones::new(vec![f], vec![C64::new(1.0, 0.0)]).unwrap();
        let r = Capture::new(samples, fs, t0)
            .unwrap()
            .reading(&drive, JointAngles::default(), None)
            .unwrap();
        let Measurement::Samples(rec) = &r.measurement else {
            panic!("a capture is sampled")
        };
        let p = crate::simulation::lock_in(&rec.samples, rec.t0, fs, f);
        assert!((p - v).norm() < 1e-12);
    }
}
