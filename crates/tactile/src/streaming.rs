//! Streaming decoding of a continuous signal: the samples arrive in blocks of any length, and a
//! frame of `window` seconds is decoded every `hop` seconds (sliding frames; `hop = window`
//! tiles the signal, a shorter hop overlaps frames and lowers the latency). Each frame is the
//! lock-in of its samples at the drive tones (whole cycles of every tone, so the tones stay
//! orthogonal) followed by the steady-state decode of [`crate::decoding`]; contacts that appear
//! or leave between consecutive frames are reported as events.
//!
//! Latency. A contact that closes at t_c is first decoded in a frame that starts after t_c (a
//! frame that straddles t_c holds part of the transient and may or may not see it), i.e. by
//! t_c + hop + window at the latest, plus the compute time of one frame (measured by the
//! `tactile` criterion benchmark: a small fraction of the frame). The ring-up of the closed
//! branch (time constant tau = 2 L / R) is not waited for: the frame's steady-state model
//! absorbs a ring-up that has mostly decayed, and [`StreamDecoder::latency_bound`] gives the
//! bound hop + window that the tests check.
use crate::calibration::Calibration;
use crate::capture::DriveTones;
use crate::decoding::{Contact, Decoder, DecoderOptions, Measurement, Reading};
use crate::error::{finite, positive, Result, TactileError};
use crate::geometry::JointAngles;
use crate::limits;
use crate::simulation::lock_in_many;

/// Frame timing of a stream.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamOptions {
    /// Frame length T (s): every tone must make a whole number of cycles in it.
    pub window: f64,
    /// Time between the starts of consecutive frames (s), 0 < hop <= window in whole samples.
    pub hop: f64,
}

/// One decoded frame of a stream.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Index of the frame (0, 1, ...).
    pub index: usize,
    /// Time of the frame's first sample on the drive's time base (s).
    pub start: f64,
    /// Time just after its last sample, start + window (s): when the frame is complete.
    pub end: f64,
    /// The contacts decoded in the frame.
    pub contacts: Vec<Contact>,
    /// RMS of the frame's complex fit residual (S).
    pub residual_rms: f64,
    /// Labels decoded in this frame but not in the previous one.
    pub appeared: Vec<usize>,
    /// Labels decoded in the previous frame but not in this one.
    pub left: Vec<usize>,
}

/// A decoder fed with blocks of samples of one continuous signal.
#[derive(Debug, Clone)]
pub struct StreamDecoder {
    decoder: Decoder,
    drive: DriveTones,
    sample_rate: f64,
    t0: f64,
    frame: usize,
    hop: usize,
    angles: JointAngles,
    buffer: Vec<f64>,
    /// Index in `buffer` of the next frame's first sample.
    offset: usize,
    /// Absolute index (since the stream's first sample) of `buffer[0]`.
    consumed: u64,
    next_frame: usize,
    active: Vec<usize>,
}

fn whole_samples(name: &str, seconds: f64, sample_rate: f64) -> Result<usize> {
    let m = seconds * sample_rate;
    let n = m.round();
    if (m - n).abs() > 1e-6 * m.max(1.0) || n < 1.0 {
        return Err(TactileError::WindowTooShort {
            window: seconds,
            needed: n.max(1.0) / sample_rate,
            reason: format!(
                "the {name} must hold a whole number (>= 1) of samples at {sample_rate} Hz, not {m}"
            ),
        });
    }
    Ok(n as usize)
}

impl StreamDecoder {
    /// A stream decoder for a signal sampled at `sample_rate` whose first sample is at `t0` on
    /// the drive's time base. The decoder runs the steady-state model (no ring-up term: a frame
    /// does not know when its contacts closed), with `options` otherwise.
    pub fn new(
        calibration: Calibration,
        options: DecoderOptions,
        drive: DriveTones,
        sample_rate: f64,
        t0: f64,
        stream: StreamOptions,
    ) -> Result<Self> {
        calibration.validate()?;
        if drive.tones.len() != calibration.elements.len() {
            return Err(TactileError::ReadingMismatch {
                reason: format!(
                    "the drive has {} tones but the calibration has {} elements",
                    drive.tones.len(),
                    calibration.elements.len()
                ),
            });
        }
        positive("stream sample rate (Hz)", sample_rate)?;
        finite("stream t0 (s)", t0)?;
        positive("frame window (s)", stream.window)?;
        positive("frame hop (s)", stream.hop)?;
        let frame = whole_samples("frame window", stream.window, sample_rate)?;
        let hop = whole_samples("frame hop", stream.hop, sample_rate)?;
        if frame < 4 {
            return Err(TactileError::WindowTooShort {
                window: stream.window,
                needed: 4.0 / sample_rate,
                reason: "a frame needs at least 4 samples".into(),
            });
        }
        limits::at_most(
            "samples in one frame",
            frame as f64,
            limits::MAX_SAMPLES as f64,
            "shorten the frame window",
        )?;
        if hop > frame {
            return Err(TactileError::OutOfRange {
                name: "frame hop (s)".into(),
                value: stream.hop,
                min: 1.0 / sample_rate,
                max: stream.window,
            });
        }
        drive.check_window(stream.window, sample_rate)?;
        let opts = DecoderOptions {
            ring_up: false,
            ..options
        };
        Ok(StreamDecoder {
            decoder: Decoder::with_options(calibration, opts),
            drive,
            sample_rate,
            t0,
            frame,
            hop,
            angles: JointAngles::default(),
            buffer: Vec::new(),
            offset: 0,
            consumed: 0,
            next_frame: 0,
            active: Vec::new(),
        })
    }

    /// The joint angles used for the arm-frame points of the following frames.
    pub fn set_angles(&mut self, angles: JointAngles) -> Result<()> {
        finite("joint angle theta1", angles.theta1)?;
        finite("joint angle theta2", angles.theta2)?;
        self.angles = angles;
        Ok(())
    }

    /// Samples per frame.
    pub fn frame_samples(&self) -> usize {
        self.frame
    }

    /// Samples between frame starts.
    pub fn hop_samples(&self) -> usize {
        self.hop
    }

    /// Worst-case time from a contact change to the end of the first frame that lies wholly
    /// after it, hop + window (s); the compute time of a frame comes on top.
    pub fn latency_bound(&self) -> f64 {
        (self.hop + self.frame) as f64 / self.sample_rate
    }

    /// Decodes one frame of samples starting at `start` (s) without touching the stream state:
    /// the cost of one frame that the benchmark measures.
    pub fn decode_frame(&self, samples: &[f64], start: f64) -> Result<crate::decoding::Decoded> {
        if samples.len() != self.frame {
            return Err(TactileError::LengthMismatch {
                what: "samples of one frame".into(),
                expected: self.frame,
                got: samples.len(),
            });
        }
        let phasors = lock_in_many(samples, start, self.sample_rate, &self.drive.tones);
        let reading = Reading {
            tones: self.drive.tones.clone(),
            drive: self.drive.phasors.clone(),
            measurement: Measurement::Phasors(phasors),
            angles: self.angles,
        };
        self.decoder.decode(&reading)
    }

    /// Appends samples and decodes every frame they complete.
    pub fn push(&mut self, samples: &[f64]) -> Result<Vec<Frame>> {
        if let Some(m) = samples.iter().position(|v| !v.is_finite()) {
            return Err(TactileError::NotFinite {
                name: format!(
                    "stream sample {}",
                    self.consumed + (self.buffer.len() + m) as u64
                ),
                value: samples[m],
            });
        }
        self.buffer.extend_from_slice(samples);
        let mut out = Vec::new();
        while self.buffer.len() - self.offset >= self.frame {
            let first = self.consumed + self.offset as u64;
            let start = self.t0 + first as f64 / self.sample_rate;
            let slice = &self.buffer[self.offset..self.offset + self.frame];
            let decoded = self.decode_frame(slice, start)?;
            let labels: Vec<usize> = decoded.contacts.iter().map(|c| c.label).collect();
            let appeared = labels
                .iter()
                .copied()
                .filter(|l| !self.active.contains(l))
                .collect();
            let left = self
                .active
                .iter()
                .copied()
                .filter(|l| !labels.contains(l))
                .collect();
            self.active = labels;
            out.push(Frame {
                index: self.next_frame,
                start,
                end: start + self.frame as f64 / self.sample_rate,
                contacts: decoded.contacts,
                residual_rms: decoded.residual_rms,
                appeared,
                left,
            });
            self.next_frame += 1;
            self.offset += self.hop;
        }
        // Drop the samples no later frame needs.
        if self.offset > 0 && self.offset >= self.buffer.len() / 2 {
            self.buffer.drain(..self.offset);
            self.consumed += self.offset as u64;
            self.offset = 0;
        }
        Ok(out)
    }
}

/// Decodes a whole recorded signal frame by frame.
pub fn decode_stream(
    calibration: Calibration,
    options: DecoderOptions,
    drive: DriveTones,
    samples: &[f64],
    sample_rate: f64,
    t0: f64,
    stream: StreamOptions,
) -> Result<Vec<Frame>> {
    limits::at_most(
        "samples in one stream",
        samples.len() as f64,
        limits::MAX_STREAM_SAMPLES as f64,
        "decode the stream in blocks with StreamDecoder::push",
    )?;
    let mut s = StreamDecoder::new(calibration, options, drive, sample_rate, t0, stream)?;
    s.push(samples)
}
