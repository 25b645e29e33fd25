//! The one error type of the crate. Every message says what to change.
use thiserror::Error;

/// Everything that can go wrong when building, simulating, designing or decoding a tactile line.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TactileError {
    /// A parameter is NaN or infinite.
    #[error("{name} = {value} is not a finite number; pass a finite value")]
    NotFinite { name: String, value: f64 },

    /// A parameter that must be strictly positive is zero or negative.
    #[error("{name} = {value} must be > 0; pass a positive value")]
    NotPositive { name: String, value: f64 },

    /// A parameter that must be zero or positive is negative.
    #[error("{name} = {value} must be >= 0; pass a non-negative value")]
    Negative { name: String, value: f64 },

    /// A parameter lies outside its allowed range.
    #[error("{name} = {value} is outside [{min}, {max}]; pass a value in that range")]
    OutOfRange {
        name: String,
        value: f64,
        min: f64,
        max: f64,
    },

    /// A label does not name an element of the array.
    #[error("label {label} does not exist: the array has {n} elements, labels 0..={max}", max = .n.saturating_sub(1))]
    UnknownLabel { label: usize, n: usize },

    /// Two lists that must have the same length do not.
    #[error("{what}: expected {expected} entries, got {got}")]
    LengthMismatch {
        what: String,
        expected: usize,
        got: usize,
    },

    /// A list that must not be empty is empty.
    #[error("{what} is empty; give at least one entry")]
    Empty { what: String },

    /// Frequencies that must increase strictly do not.
    #[error("frequencies must increase strictly: f[{index}] = {value} Hz is not above f[{prev}] = {prev_value} Hz; sort them and remove duplicates", prev = .index - 1)]
    NotIncreasing {
        index: usize,
        value: f64,
        prev_value: f64,
    },

    /// A tone is not on the DFT grid of the window (f = n / T).
    #[error("tone {index} at {frequency} Hz is off the DFT grid of the {window} s window (f*T = {cycles}, not an integer); use f = n/T for an integer n, e.g. {nearest} Hz")]
    OffGridTone {
        index: usize,
        frequency: f64,
        window: f64,
        cycles: f64,
        nearest: f64,
    },

    /// Two tones fall on the same DFT bin.
    #[error("elements {first} and {second} both fall on DFT bin {bin} ({frequency} Hz) of the {window} s window; lengthen the window to at least {needed_window} s or space their frequencies by at least 1/T")]
    OverlappingTones {
        first: usize,
        second: usize,
        bin: usize,
        frequency: f64,
        window: f64,
        needed_window: f64,
    },

    /// A tone is at or above the Nyquist frequency of the ADC.
    #[error("tone at {frequency} Hz is not below the Nyquist frequency {nyquist} Hz (sample_rate / 2); raise the sample rate above {needed} Hz")]
    AboveNyquist {
        frequency: f64,
        nyquist: f64,
        needed: f64,
    },

    /// The settling time before the window is too short for the slowest element to ring up.
    #[error("settle = {settle} s is shorter than the {required} s the slowest element needs ({multiple} ring-up time constants of {tau} s); lengthen the settle or lower the inductance")]
    SettleTooShort {
        settle: f64,
        required: f64,
        multiple: f64,
        tau: f64,
    },

    /// The window is too short for the requested measurement.
    #[error("window = {window} s is too short: {reason}; lengthen it to at least {needed} s")]
    WindowTooShort {
        window: f64,
        needed: f64,
        reason: String,
    },

    /// The design asks for more elements than fit on one line.
    #[error("{requested} elements do not fit between {f_min} Hz and {f_max} Hz: the {constraint} constraint needs a frequency ratio >= {required_ratio:.6} between neighbours but {requested} elements give {available_ratio:.6} ({shortfall:.2} % short); at most {fits} fit, so ask for <= {fits} elements or raise f_max to >= {f_max_needed:.1} Hz")]
    TooManyElements {
        requested: usize,
        fits: usize,
        f_min: f64,
        f_max: f64,
        constraint: String,
        required_ratio: f64,
        available_ratio: f64,
        shortfall: f64,
        f_max_needed: f64,
    },

    /// A design constraint that does not depend on the number of elements fails.
    #[error("design constraint '{constraint}' fails: needs {needed} but the design gives {available} ({excess:.2} % off); {advice}")]
    ConstraintFails {
        constraint: String,
        needed: f64,
        available: f64,
        excess: f64,
        advice: String,
    },

    /// A matrix that the model needs to invert is singular.
    #[error("the circuit equations are singular ({context}); check for floating nodes or zero components")]
    Singular { context: String },

    /// The reading does not match the calibration it is decoded with.
    #[error("reading does not match the calibration: {reason}")]
    ReadingMismatch { reason: String },

    /// A size, count or rate exceeds the work budget of the crate (`limits`).
    #[error("{name} = {value} exceeds the budget of {max}; {advice}")]
    OverBudget {
        name: String,
        value: f64,
        max: f64,
        advice: String,
    },

    /// An option combination that is not supported.
    #[error("unsupported: {reason}")]
    Unsupported { reason: String },

    /// A long run was stopped by its [`crate::montecarlo::Monitor`] before it finished.
    #[error("the run was cancelled before it finished")]
    Cancelled,
}

/// Result type of the crate.
pub type Result<T> = std::result::Result<T, TactileError>;

/// Fails unless `value` is finite.
pub(crate) fn finite(name: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(TactileError::NotFinite {
            name: name.to_string(),
            value,
        })
    }
}

/// Fails unless `value` is finite and > 0.
pub(crate) fn positive(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(TactileError::NotPositive {
            name: name.to_string(),
            value,
        })
    }
}

/// Fails unless `value` is finite and >= 0.
pub(crate) fn non_negative(name: &str, value: f64) -> Result<f64> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(TactileError::Negative {
            name: name.to_string(),
            value,
        })
    }
}

/// Fails unless `value` is finite and in `[min, max]`.
pub(crate) fn in_range(name: &str, value: f64, min: f64, max: f64) -> Result<f64> {
    finite(name, value)?;
    if (min..=max).contains(&value) {
        Ok(value)
    } else {
        Err(TactileError::OutOfRange {
            name: name.to_string(),
            value,
            min,
            max,
        })
    }
}
