//! Errors shared across capdem. Input errors always name the field, the value and
//! the valid range, so a user can fix the input without reading the code.

use thiserror::Error;

/// A refused input value.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InputError {
    /// A numeric value outside its valid range.
    #[error("invalid {field}: {} is outside the valid range {range}", readable(*.value))]
    OutOfRange {
        /// The field, by its scene or command-line name.
        field: String,
        /// The value given.
        value: f64,
        /// The valid range, with its unit (e.g. `(0, inf) Pa`).
        range: String,
    },
    /// A value that cannot be parsed or is otherwise malformed.
    #[error("invalid {field}: {message}")]
    Malformed {
        /// The field, by its scene or command-line name.
        field: String,
        /// What is wrong with it.
        message: String,
    },
}

/// A value as a user would type it: plain for ordinary magnitudes, exponent form for very
/// small or large ones (a time step of -1e-10 s, not -0.0000000001).
fn readable(value: f64) -> String {
    let magnitude = value.abs();
    if value == 0.0 || !value.is_finite() || (1e-3..1e7).contains(&magnitude) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

impl InputError {
    /// An [`InputError::OutOfRange`].
    pub fn out_of_range(field: impl Into<String>, value: f64, range: impl Into<String>) -> Self {
        InputError::OutOfRange {
            field: field.into(),
            value,
            range: range.into(),
        }
    }
}

/// Checks `value` satisfies `ok`, else returns an [`InputError::OutOfRange`].
/// NaN never passes, because every `ok` predicate below is a comparison.
pub fn check(
    field: &str,
    value: f64,
    range: &str,
    ok: impl Fn(f64) -> bool,
) -> Result<f64, InputError> {
    if value.is_finite() && ok(value) {
        Ok(value)
    } else {
        Err(InputError::out_of_range(field, value, range))
    }
}
