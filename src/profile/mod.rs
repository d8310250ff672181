//! Time laws λ(t) along a fixed path (§4): BANG-zero-BANG, the analytic single-axis optimum of
//! §4.1, the optimal cubic-spline time law of §4.2, and the convex time-optimal generator
//! (piecewise-constant path acceleration on a grid, sequential convex programming).
//!
//! A motion follows a geometric path q = Q(λ), λ ∈ [0, 1], from rest to rest; a generator
//! picks the time law λ(t) on [0, t_f]. The thermal budget of one motion is the row of
//! problem (6): ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p [K·s], one row per thermal point;
//! with p = 0 the motion alone, repeated, stays at the temperature limit.
//!
//! Every generator returns a [`Profile`] that has been verified densely (boundary conditions,
//! joint limits, thermal budget within [`THERMAL_TOLERANCE`]); a violation is an error.
//!
//! In reading order:
//! - [`Profile`] (`law.rs`): the plain-data result — duration, λ(t), joint states, samples,
//!   Gauss-quadrature thermal integrals, constraint rows, stabilized temperatures, peaks.
//! - [`joint_peaks`] (`peaks.rs`): exact maxima of |q̇|, |q̈|, |Γ| over a law, the limit checks.
//! - [`bang_zero_bang`]: accelerate, cruise, decelerate from path, joint or percentage limits.
//! - [`analytic_optimum`]: the closed-form thermal optimum of one axis (eq. 20–22), t_f by Brent.
//! - [`CubicSplineLaw`] (eq. 33–34) and [`optimal_spline`]: the SQP over interval lengths.
//! - [`PiecewiseAccelerationLaw`] and [`convex_optimum`]: the grid law and the sequential
//!   convex programs over its speeds (Verscheure et al. 2009, Debrouwere et al. 2013).
//! - [`generate`]: one request of any generator, the shape `POST /v1/profiles` serves.

// Checks are written `!(value <= limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod analytic;
mod bang_zero_bang;
mod convex;
mod error;
mod grid;
mod law;
mod optimal;
mod peaks;
mod request;
mod spline;

pub use analytic::{AnalyticLaw, ROOT_TOLERANCE, analytic_optimum};
pub(crate) use bang_zero_bang::bang_zero_bang_and_peaks;
pub use bang_zero_bang::{
    BangZeroBang, BangZeroBangLimits, PATH_SCAN_SAMPLES, bang_zero_bang, bang_zero_bang_with,
};
pub use convex::{
    CONVERGENCE_TOLERANCE, ConvexOutcome, ConvexSettings, MAX_GRID_POINTS, MIN_GRID_POINTS,
    chebyshev_grid, convex_optimum,
};
pub use error::ProfileError;
pub use grid::PiecewiseAccelerationLaw;
pub use law::{
    ActiveLimit, BOUNDARY_TOLERANCE, DENSE_SAMPLES, EVALUATION_PANELS, GAUSS_POINTS, JointState,
    LIMIT_TOLERANCE, MAX_EVALUATION_PANELS, MAX_SAMPLES, PathState, Profile, ProfileEvaluation,
    THERMAL_INTEGRAL_TOLERANCE, THERMAL_TOLERANCE, TimeLaw,
};
pub use optimal::{
    MAX_KNOTS, MIN_KNOTS, SplineOutcome, SplineSettings, default_knots, optimal_spline,
};
pub use peaks::{
    JointLimitMode, JointPeaks, LimitExcess, LimitKind, PEAK_CURVATURE_SAFETY, PEAK_TIME_TOLERANCE,
    Peak, joint_peaks,
};
pub use request::{
    GeneratorSettings, JointLimitReport, ProfileReport, ProfileRequest, SolverReport, generate,
};
pub use spline::CubicSplineLaw;
