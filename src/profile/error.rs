use thiserror::Error;

use super::peaks::LimitExcess;
use crate::model::ModelError;

/// Why a profile could not be generated; each message names the field and the value.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ProfileError {
    /// A setting is outside its range (non-finite, negative, zero where it must not be).
    #[error("{field} {value} {requirement}")]
    OutOfRange {
        /// Path of the offending field, as a user would write it (`limits.velocity_pct`).
        field: String,
        /// The rejected value.
        value: f64,
        /// What the value must satisfy (`must be > 0`).
        requirement: &'static str,
    },
    /// A well-formed request this generator cannot serve.
    #[error("{field}: {reason}")]
    Invalid {
        /// Path of the offending field.
        field: String,
        /// What is wrong, in plain words.
        reason: String,
    },
    /// The physical model given with the request was rejected.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// No motion along the path satisfies the thermal budget.
    #[error(
        "budget {budget} is infeasible: {constraint} cannot be met{}",
        smallest_budget.map(|b| format!("; the smallest feasible budget is {b:.6e} K·s")).unwrap_or_default()
    )]
    Infeasible {
        /// The limiting constraint (`thermal point 0`).
        constraint: String,
        /// The budget p that was asked for [K·s].
        budget: f64,
        /// The smallest budget that admits a motion, where one exists [K·s].
        smallest_budget: Option<f64>,
    },
    /// The generator's motion exceeds a joint limit it must respect (the limits are enforced
    /// unless the request opts out).
    #[error(
        "{} of joint {} reaches {:.6} {} at t = {:.6} s, over its limit {} {}: {advice}",
        excess.quantity.name(), excess.joint, excess.peak, excess.quantity.unit(), excess.time,
        excess.limit, excess.quantity.unit()
    )]
    LimitExceeded {
        /// The limit, the exact peak and when it is reached.
        excess: LimitExcess,
        /// What the client can do about it.
        advice: String,
    },
    /// A generated profile failed its dense verification; it is not returned.
    #[error("generated profile fails verification: {check} is {value:.9e}, limit {limit:.9e}")]
    Verification {
        /// What was checked (`velocity of joint 2 at t = 0.31 s`).
        check: String,
        /// The value found.
        value: f64,
        /// The limit it exceeds.
        limit: f64,
    },
}

impl ProfileError {
    /// The request field the error is about, where there is one.
    pub fn field(&self) -> Option<&str> {
        match self {
            Self::OutOfRange { field, .. } | Self::Invalid { field, .. } => Some(field),
            Self::Model(err) => Some(err.field()),
            // A thermal point is met through the budget; a joint limit no motion respects
            // (Coulomb friction or gravity alone over a torque limit) through the limits.
            Self::Infeasible { constraint, .. } if !constraint.starts_with("thermal") => {
                Some("joint_limits")
            }
            Self::Infeasible { .. } => Some("budget"),
            Self::LimitExceeded { .. } => Some("joint_limits"),
            Self::Verification { .. } => None,
        }
    }

    /// A rejection by the checks shared with the model, reported as a fault of the request
    /// itself, where `From<ModelError>` would wrap it as a rejected model: the same field, value
    /// and requirement; an array of the wrong size becomes `Invalid`.
    fn from_check(err: ModelError) -> Self {
        match err {
            ModelError::OutOfRange {
                field,
                value,
                requirement,
            } => Self::OutOfRange {
                field,
                value,
                requirement,
            },
            ModelError::Shape {
                field,
                expected,
                actual,
            } => Self::Invalid {
                field,
                reason: format!("has {actual} entries, expected {expected}"),
            },
            ModelError::Invalid { field, reason } => Self::Invalid { field, reason },
        }
    }
}

/// Checks that `value` is finite and strictly positive.
pub(crate) fn positive(field: impl Into<String>, value: f64) -> Result<(), ProfileError> {
    ModelError::check_positive(field, value).map_err(ProfileError::from_check)
}

/// Checks that `value` is finite.
pub(crate) fn finite(field: impl Into<String>, value: f64) -> Result<(), ProfileError> {
    ModelError::check_finite(field, value).map_err(ProfileError::from_check)
}

/// Checks that an array has the expected number of entries.
pub(crate) fn shape(
    field: impl Into<String>,
    expected: usize,
    actual: usize,
) -> Result<(), ProfileError> {
    ModelError::check_shape(field, expected, actual).map_err(ProfileError::from_check)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shared_checks_are_reported_as_request_faults() {
        let err = positive("limits.velocity[1]", 0.0).unwrap_err();
        assert!(matches!(err, ProfileError::OutOfRange { .. }), "{err:?}");
        assert_eq!(
            err.to_string(),
            "limits.velocity[1] 0 must be finite and > 0"
        );
        assert_eq!(err.field(), Some("limits.velocity[1]"));

        let err = finite("budget", f64::NAN).unwrap_err();
        assert_eq!(err.to_string(), "budget NaN must be finite");
        assert_eq!(err.field(), Some("budget"));

        let err = shape("thermal.axes", 2, 3).unwrap_err();
        assert!(matches!(err, ProfileError::Invalid { .. }), "{err:?}");
        assert_eq!(err.to_string(), "thermal.axes: has 3 entries, expected 2");
        assert_eq!(err.field(), Some("thermal.axes"));

        assert_eq!(positive("duration", 1.5), Ok(()));
        assert_eq!(finite("rate", -2.0), Ok(()));
        assert_eq!(shape("limits", 1, 1), Ok(()));
    }
}
