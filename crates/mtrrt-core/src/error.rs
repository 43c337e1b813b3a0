//! Typed errors: every message names the field and the value at fault.

use thiserror::Error;

/// Everything that can go wrong when setting up or running a plan.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum Error {
    /// A planner parameter (or the preset) is unknown to the planner, or out of range.
    #[error("{field} {expected}, got {value}")]
    Parameter {
        planner: String,
        field: String,
        value: String,
        expected: String,
    },
    /// A value of the map, robot or goal is out of range or non-finite.
    #[error("{field} {expected}, got {value}")]
    InvalidValue {
        field: String,
        value: String,
        expected: String,
    },
    /// A state the problem names (start, goal) is unusable.
    #[error("{field} {reason}: {value}")]
    InvalidState {
        field: String,
        value: String,
        reason: String,
    },
    /// A planner name that is not one of ours.
    #[error("planner must be one of {known}, got {name:?}")]
    UnknownPlanner { name: String, known: String },
    /// The caller's cancel hook stopped a long computation (world building).
    #[error("cancelled")]
    Cancelled,
}

/// Result alias for the crate.
pub type Result<T> = std::result::Result<T, Error>;

pub(crate) fn invalid(field: &str, value: impl std::fmt::Display, expected: &str) -> Error {
    Error::InvalidValue {
        field: field.to_string(),
        value: clipped(value.to_string()),
        expected: expected.to_string(),
    }
}

/// The longest value a message repeats in full: a polygon of 20 000 vertices or a
/// megabyte string is named by its start and its size.
const SHOWN_CHARS: usize = 200;

/// `value` as a message shows it: whole when short, else its first `SHOWN_CHARS`
/// characters and its length.
pub(crate) fn clipped(value: String) -> String {
    let len = value.chars().count();
    if len <= SHOWN_CHARS {
        return value;
    }
    let head: String = value.chars().take(SHOWN_CHARS).collect();
    format!("{head}... ({len} characters)")
}

/// A number as an error message shows it: Debug's form, so 1e155 reads "1e155", not
/// 156 digits.
pub(crate) fn shown(value: f64) -> String {
    format!("{value:?}")
}

/// Checks that `value` is finite and inside `[lo, hi]`.
pub(crate) fn check_range(field: &str, value: f64, lo: f64, hi: f64) -> Result<f64> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(invalid(
            field,
            shown(value),
            &format!("must be a finite number in [{lo}, {hi}]"),
        ))
    }
}

/// Checks that `value` is finite and >= 0.
pub(crate) fn check_non_negative(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(invalid(field, shown(value), "must be a finite number >= 0"))
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn check_positive(field: &str, value: f64) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(field, shown(value), "must be a finite number > 0"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_long_value_is_named_by_its_start_and_size() {
        let huge = format!("{:?}", vec![[1.5f64, 2.5]; 20_000]);
        let e = invalid("polygons[0]", &huge, "is not simple").to_string();
        assert!(e.len() < 400, "{} bytes", e.len());
        assert!(
            e.starts_with("polygons[0] is not simple, got [[1.5, 2.5], "),
            "{e}"
        );
        assert!(
            e.ends_with(&format!("... ({} characters)", huge.chars().count())),
            "{e}"
        );
        assert_eq!(clipped("[1, 2]".to_string()), "[1, 2]");
    }
}
