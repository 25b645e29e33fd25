//! Two contacts on one strip (docs/tactile-model.md §4). A strip read from one end carries one
//! resistance, so two contacts on it read as one (with zero contact resistance: the contact
//! nearest the feed; the decoder flags what it can prove, docs/tactile-model.md §4). A
//! *double-ended* strip is wired to two resonators, one at each end (`near` at x = 0, `far` at
//! x = 1), sharing the contact conductor: with contacts at x_1 <= ... <= x_m and zero contact
//! resistance the near branch sees rho x_1 and the far branch rho (1 - x_m), so
//!
//! ```text
//! x_near = R_near / rho,   x_far = 1 - R_far / rho,   x_far - x_near = the contacts' span,
//! ```
//!
//! and one contact gives x_near = x_far while two give x_far > x_near: the outermost two are
//! resolved, and contacts between them are hidden (the strip between two grounded taps carries
//! no current). With a contact resistance Rc > 0 each end also sees its Rc; the simulator gives
//! each branch its own ladder (exact for Rc = 0, the shared Rc of the real two-loop network is
//! not modelled), and the decoder's x_near, x_far then include Rc / rho.
use crate::decoding::Decoded;
use crate::error::{Result, TactileError};

/// A strip wired to two elements, `near` at its x = 0 end and `far` at its x = 1 end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DoubleEnded {
    /// Element read from the x = 0 end (touches are given on this label).
    pub near: usize,
    /// Element read from the x = 1 end.
    pub far: usize,
}

/// What a double-ended strip shows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StripContacts {
    /// Neither end is touched.
    None,
    /// One contact (or several within `margin` of each other) at `position`.
    One {
        /// Position in [0, 1].
        position: f64,
    },
    /// Two or more contacts: the outermost at `first` < `second`; any others between them are
    /// hidden.
    Two {
        /// Contact nearest x = 0.
        first: f64,
        /// Contact nearest x = 1.
        second: f64,
    },
    /// Only one end decoded a contact (a detection failure or a broken wire): flagged, not
    /// guessed.
    OneEndOnly {
        /// The element that saw a contact.
        label: usize,
        /// Its position in the strip's coordinate.
        position: f64,
    },
}

/// The decoded contacts of one double-ended strip.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripReading {
    /// The strip.
    pub strip: DoubleEnded,
    /// What it shows.
    pub contacts: StripContacts,
}

/// Checks a list of double-ended strips against `n` elements: labels exist, no element is used
/// twice, near != far.
pub fn validate(strips: &[DoubleEnded], n: usize) -> Result<()> {
    let mut used = vec![false; n];
    for s in strips {
        for l in [s.near, s.far] {
            if l >= n {
                return Err(TactileError::UnknownLabel { label: l, n });
            }
            if used[l] {
                return Err(TactileError::Unsupported {
                    reason: format!(
                        "element {l} is wired to two double-ended strips (or to both ends of one); each element reads one strip end"
                    ),
                });
            }
            used[l] = true;
        }
    }
    Ok(())
}

/// Resolves the double-ended strips of a decoded reading: x_near from the near element's
/// position, x_far = 1 - (far element's position); two contacts when x_far - x_near > `margin`,
/// one at their mean otherwise (also when noise puts x_far a little below x_near).
pub fn resolve(
    decoded: &Decoded,
    strips: &[DoubleEnded],
    margin: f64,
) -> Result<Vec<StripReading>> {
    crate::error::in_range("strip resolution margin", margin, 0.0, 1.0)?;
    let n = decoded.admittances.len();
    validate(strips, n)?;
    let pos = |l: usize| {
        decoded
            .contacts
            .iter()
            .find(|c| c.label == l)
            .map(|c| c.position)
    };
    Ok(strips
        .iter()
        .map(|&s| {
            let contacts = match (pos(s.near), pos(s.far)) {
                (None, None) => StripContacts::None,
                (Some(a), None) => StripContacts::OneEndOnly {
                    label: s.near,
                    position: a,
                },
                (None, Some(b)) => StripContacts::OneEndOnly {
                    label: s.far,
                    position: 1.0 - b,
                },
                (Some(a), Some(b)) => {
                    let far = 1.0 - b;
                    if far - a > margin {
                        StripContacts::Two {
                            first: a,
                            second: far,
                        }
                    } else {
                        StripContacts::One {
                            position: 0.5 * (a + far),
                        }
                    }
                }
            };
            StripReading { strip: s, contacts }
        })
        .collect())
}
