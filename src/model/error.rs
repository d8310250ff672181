use thiserror::Error;

/// Why a physical model was rejected; each message names the item and the value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A parameter is outside its physical range (non-finite, negative, zero where it must not be).
    #[error("{field} {value} {requirement}")]
    OutOfRange {
        /// Path of the offending field, as a user would write it (`axes[2].inertia`).
        field: String,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy (`must be > 0`).
        requirement: &'static str,
    },
    /// Two arrays that must agree in size do not.
    #[error("{field} has {actual} entries, expected {expected}")]
    Shape {
        /// Path of the offending field.
        field: String,
        /// The size that was expected.
        expected: usize,
        /// The size that was given.
        actual: usize,
    },
    /// A model that is well-formed but cannot describe a real cell.
    #[error("{field}: {reason}")]
    Invalid {
        /// Path of the offending field.
        field: String,
        /// What is wrong, in plain words.
        reason: String,
    },
}

impl ModelError {
    /// The path of the field the error is about.
    pub fn field(&self) -> &str {
        match self {
            Self::OutOfRange { field, .. }
            | Self::Shape { field, .. }
            | Self::Invalid { field, .. } => field,
        }
    }
}

/// The checks below, for the other core modules: they reach them through [`ModelError`] and
/// turn a rejection into their own error type, so that every module words them alike.
impl ModelError {
    /// Checks that `value` is finite and strictly positive.
    pub(crate) fn check_positive(field: impl Into<String>, value: f64) -> Result<(), Self> {
        positive(field, value)
    }

    /// Checks that `value` is finite.
    pub(crate) fn check_finite(field: impl Into<String>, value: f64) -> Result<(), Self> {
        finite(field, value)
    }

    /// Checks that an array has the expected number of entries.
    pub(crate) fn check_shape(
        field: impl Into<String>,
        expected: usize,
        actual: usize,
    ) -> Result<(), Self> {
        shape(field, expected, actual)
    }
}

/// Rejects `value` as out of range unless `holds`; finiteness is part of every requirement.
fn require(
    field: impl Into<String>,
    value: f64,
    holds: bool,
    requirement: &'static str,
) -> Result<(), ModelError> {
    if value.is_finite() && holds {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            field: field.into(),
            value,
            requirement,
        })
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: impl Into<String>, value: f64) -> Result<(), ModelError> {
    require(field, value, value > 0.0, "must be finite and > 0")
}

/// Checks that `value` is finite and not negative.
pub(crate) fn non_negative(field: impl Into<String>, value: f64) -> Result<(), ModelError> {
    require(field, value, value >= 0.0, "must be finite and >= 0")
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: impl Into<String>, value: f64) -> Result<(), ModelError> {
    require(field, value, true, "must be finite")
}

/// Checks that an array has the expected number of entries.
pub(crate) fn shape(
    field: impl Into<String>,
    expected: usize,
    actual: usize,
) -> Result<(), ModelError> {
    if expected == actual {
        Ok(())
    } else {
        Err(ModelError::Shape {
            field: field.into(),
            expected,
            actual,
        })
    }
}
