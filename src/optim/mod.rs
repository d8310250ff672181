//! Optimizers of both levels: the derivative-free NEWUOA with penalty and augmented-Lagrangian
//! schemes for the upper level (§5), and the SQP of the spline time law for the lower level (§4.2.2).
//!
//! The upper level minimizes the measured cycle time `t_c(p)` over the parameters `p ∈ ℝⁿ`
//! (BANG-zero-BANG limits or thermal budgets, scaled, inside a box) subject to the measured
//! constraints `c_i(p) ≤ 0` of eq. (7). Every function value is one real robot cycle, so the
//! optimizers here never call a function: they are ask/tell state machines.
//!
//! - [`newuoa`]: Powell's NEWUOA (eq. 40–41, Table 2) for one unconstrained objective.
//! - [`bounds`]: the smooth box transformation that keeps every asked point in its bounds.
//! - [`kkt`]: first-order evidence at a result from the stored measurements, which the exact
//!   L1 and exponential methods need before they report convergence.
//! - [`penalty`]: Courant (eq. 42, Table 3), exponential (eq. 43), exact L1 (eq. 44) and the
//!   augmented Lagrangian (eq. 45, Table 4) on top of NEWUOA, with averaging of repeated
//!   cycles, failed cycles and re-use of every stored measurement.
//! - `sqp`: the lower-level SQP (§4.2.2).

pub mod bounds;
pub mod kkt;
pub mod newuoa;
pub mod penalty;
pub mod sqp;

pub use bounds::BoxTransform;
pub use newuoa::{Ask, Newuoa, NewuoaSettings, Outcome, Query, TerminationReason};
pub use penalty::{
    ConstrainedAsk, ConstrainedOptimizer, ConstrainedOutcome, ConstrainedQuery,
    ConstrainedSettings, ConstrainedStatus, Evaluation, EvaluationRecord, NotCertifiedReason,
    PenaltyMethod,
};

/// Errors of the derivative-free optimizers: invalid settings or an out-of-order tell.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OptimError {
    /// A setting is outside its valid range.
    #[error("{field} = {value} is invalid: {reason}")]
    InvalidSetting {
        /// Name of the setting.
        field: &'static str,
        /// Offending value, as text.
        value: String,
        /// What the value must satisfy.
        reason: &'static str,
    },
    /// A vector has the wrong length.
    #[error("{field} has length {actual}, expected {expected}")]
    DimensionMismatch {
        /// Name of the vector.
        field: &'static str,
        /// Length required.
        expected: usize,
        /// Length given.
        actual: usize,
    },
    /// A told sequence number is not the one of the pending point.
    #[error(
        "sequence number {told} is stale or repeated: the pending point has sequence number {pending}"
    )]
    UnexpectedSequence {
        /// Sequence number given to `tell`.
        told: u64,
        /// Sequence number of the point waiting for its value.
        pending: u64,
    },
    /// A value was told while no point is pending (the run has ended).
    #[error("sequence number {told} told but no point is pending: the run has ended")]
    NothingPending {
        /// Sequence number given to `tell`.
        told: u64,
    },
    /// A told value is NaN or infinite; report an aborted cycle with `tell_failed` instead.
    #[error(
        "{field} = {value} of sequence number {seq} is not finite (use tell_failed for an aborted cycle)"
    )]
    NonFiniteValue {
        /// Which value (objective or constraint i).
        field: String,
        /// The value.
        value: f64,
        /// Sequence number it was told for.
        seq: u64,
    },
}
