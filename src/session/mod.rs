//! Optimization sessions: the two-level algorithm of §3.3 (Table 1, Fig. 3) as a pure,
//! deterministic state machine, one measured cycle at a time.
//!
//! A task is a cycle of N point-to-point motions along straight joint-space paths. A session
//! minimizes the measured cycle time t_c(p) [s] over parameters p subject to the thermal
//! constraint of eq. (7), evaluated from what the cell measured, never from the model:
//!
//!   c_j(p) = ∫(AΓ² + Bq̇²)dt − (T_max,j − γ_j − T_amb)·t_c ≤ 0,   one row per point j.
//!
//! The optimizer sees `t_c / t_c^nominal` and the scaled rows
//! `c̃_j = (T_pred,j − T_max,j)/(T_max,j − γ_j − T_amb)` = eq. (7)/(headroom_j·t_c), with the
//! same sign as eq. (7): −1 for a robot at rest, 0 at the limit, so that one σ fits every cell
//! (Table 5's σ = 100 then prices a 1 % overshoot of the headroom at 0.5 % of the cycle time).
//!
//! Parameters (`SessionKind`):
//! - `bang_zero_bang`: p ∈ ℝ^{3N}, the acceleration, velocity and deceleration of each motion
//!   as multiples of their nominal settings (§6.3), in [min_scale, min(max_scale, 100/nominal %)]:
//!   by default (no `max_scale`) up to 100 % of the joint limits. Settings whose motion would
//!   exceed a torque limit run stretched in time (a, d × s², v × s) down to it, so that no
//!   point of the box is lost to the limit; the history holds the scales that ran.
//! - `spline`: p ∈ ℝ^N, the thermal budget p_i [K·s] of problem (6) for each motion, scaled by
//!   H_min·d_i^nominal (least headroom times the nominal motion's duration); each motion is the
//!   optimal spline for its p_i (§4.2), the complete algorithm of Fig. 3. The start is the
//!   budget that reproduces the nominal motion's heating.
//!
//! The first cycle runs the nominal settings. If a start point is measured over the limit, the
//! session retreats toward slower settings until one is feasible (§6.2: the method converges
//! reliably only from a feasible start), and the optimizer starts there, re-using the cycles
//! already measured at that point. The optimizer is NEWUOA inside the augmented Lagrangian
//! (eq. 45, Table 4), the exponential (eq. 43) or Courant (eq. 42) penalty; it keeps t_c and
//! every c_j of every evaluation, so multiplier and penalty updates cost no cycle.
//!
//! The result is the fastest evaluation measured within the limits (every c̃_j ≤ 0), not the
//! optimizer's merit minimum, which may overshoot within its tolerance.
//!
//! Status and result say, per motion, which constraint binds at the last and the best point
//! (a thermal point, a joint limit, a scale bound of the user, or none; see [`Binding`]).
//!
//! For plots, [`trace_motions`] samples the joint velocities and the torques of eq. (37) of a
//! cycle's motions through the cell's dynamics.

mod adaptation;
mod binding;
mod confidence;
mod engine;
mod error;
pub(crate) mod measurement;
mod plan;
mod spec;
mod trace;

pub use binding::{
    Binding, JointQuantity, LIMIT_BINDING_TOLERANCE, MotionBinding, SCALE_BINDING_TOLERANCE,
    ScaleBound, SettingBindings, THERMAL_BINDING_TOLERANCE,
};
pub use confidence::{
    CONFIDENCE_RANGE, CONFIRMATIONS_RANGE, DEFAULT_CONFIDENCE, DEFAULT_CONFIRMATIONS,
    MAX_TOLD_NOISE_K, MOTOR_TEMPERATURE_RANGE_C, NoiseSource, SafetySpec, ThermalNoise,
};
pub use engine::{
    ADAPTATION_IMPROVEMENT_FLOOR, CONSTRAINT_MARGIN, Engine, FEASIBILITY_TOLERANCE, GuardStatus,
    HistoryRow, IMPROVEMENT_FLOOR, MAX_ABORTED_IN_A_ROW, MAX_CONFIRMATION_ATTEMPTS, MAX_RETREATS,
    MIN_PATIENCE, RETREAT_FRACTION, RecordOutcome, SessionPhase, SessionResult, SessionState,
    SessionStatus, StopReason, TIGHT_CONSTRAINT_MARGIN,
};
pub use error::SessionError;
pub use measurement::{
    CycleEvaluation, MAX_REASON_CHARS, MeasuredDuty, Measurement, TRACE_COVERAGE_TOLERANCE,
    WireError,
};
pub use plan::{
    CellModel, CyclePurpose, CycleRequest, JointCaps, MotionRequest, MotionSamples, MotionSettings,
    PathLimits, Percentages,
};
pub use spec::{
    AUGMENTED_LAGRANGIAN_INITIAL_PENALTY, BudgetSolver, COURANT_INITIAL_PENALTY,
    EXPONENTIAL_INITIAL_PENALTY, MAX_CONVEX_WORK, MAX_CYCLE_MOTIONS, MAX_CYCLES_LIMIT,
    MAX_CYCLES_PER_EVALUATION, MAX_SESSION_GRID_POINTS, MAX_SESSION_KNOTS, MAX_SPLINE_WORK,
    MIN_SAMPLE_PERIOD_S, MIN_SESSION_GRID_POINTS, PenaltyKind, PenaltySpec, SessionKind,
    SessionSpec, StopRule, Strategy, max_session_grid_points, max_session_knots,
};
pub use trace::{
    CycleTrace, DEFAULT_TRACE_SAMPLES, MAX_CYCLE_TRACE_SAMPLES, MAX_TRACE_SAMPLES,
    MIN_TRACE_SAMPLES, MotionTrace, trace_motions,
};
