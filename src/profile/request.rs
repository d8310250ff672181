//! One stateless profile request, as `POST /v1/profiles` takes it: the generator with its
//! settings, the thermal budget p of problem (6) [K·s], a sample period [s], and whether the
//! cell's joint limits are enforced (the default) or only reported against. The caller
//! resolves the cell (robot, path, thermal model, joint limits); [`generate`] is pure.

use serde::{Deserialize, Serialize};

use super::analytic::analytic_optimum;
use super::bang_zero_bang::{BangZeroBangLimits, bang_zero_bang_with};
use super::convex::{ConvexSettings, convex_optimum};
use super::error::{ProfileError, finite};
use super::law::{ActiveLimit, JointState, Profile, ProfileEvaluation, TimeLaw};
use super::optimal::{SplineSettings, optimal_spline};
use super::peaks::{JointLimitMode, LimitExcess};
use crate::model::{JointLimits, PathDynamics, ThermalModel};
use crate::optim::sqp::SqpStatus;

/// Which generator to run, with its settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum GeneratorSettings {
    /// BANG-zero-BANG from limits (§4.1, Fig. 4); the budget is only reported against.
    BangZeroBang {
        /// The limits, along the path, per joint, or as percentages of the nominal limits.
        limits: BangZeroBangLimits,
    },
    /// Analytic thermal optimum of a single axis (§4.1.2).
    Analytic,
    /// Optimal cubic-spline time law (§4.2).
    Spline {
        /// Knots, enforced joint limits, iteration limit.
        #[serde(default)]
        settings: SplineSettings,
    },
    /// Time-optimal piecewise-constant path acceleration on a grid, by convex programs.
    Convex {
        /// Grid points, enforced joint limits, iteration limit.
        #[serde(default)]
        settings: ConvexSettings,
    },
}

/// A profile request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileRequest {
    /// Generator and settings.
    pub generator: GeneratorSettings,
    /// Thermal budget p of problem (6); 0 keeps the motion alone, repeated, at the limit [K·s].
    #[serde(default)]
    pub budget: f64,
    /// Period of the returned samples; none returns no samples [s].
    #[serde(default)]
    pub sample_period: Option<f64>,
    /// Whether the cell's joint velocity, acceleration and torque limits are enforced (default).
    #[serde(default)]
    pub joint_limits: JointLimitMode,
}

/// The profile against the cell's joint limits.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointLimitReport {
    /// Whether the limits were enforced, as requested.
    pub mode: JointLimitMode,
    /// Every joint limit the profile exceeds, with its exact peak: empty when enforced, unless
    /// the spline settings opted out of some.
    pub exceeded: Vec<LimitExcess>,
}

/// What the optimizer of the spline generator (SQP) or of the convex generator (sequential
/// convex programs) did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SolverReport {
    /// Why the iterations stopped.
    pub status: SqpStatus,
    /// SQP iterations, or convex subproblems solved.
    pub iterations: usize,
    /// Duration of the feasible start [s].
    pub start_duration: f64,
    /// Factor ≥ 1 applied to pass the dense verification [-].
    pub safety_stretch: f64,
}

/// The generated profile with everything a client shows about it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileReport {
    /// Duration t_f [s].
    pub duration: f64,
    /// The limit that shapes the profile.
    pub active_limit: ActiveLimit,
    /// The time law: BANG-zero-BANG parameters, analytic rate, or spline knots and intervals.
    pub law: TimeLaw,
    /// Thermal integrals, constraint rows of problem (6) [K·s], stabilized temperatures [°C], peaks.
    pub evaluation: ProfileEvaluation,
    /// Budget minus the largest constraint row; ≥ 0 when the budget holds [K·s].
    pub budget_margin: f64,
    /// Samples at the requested period, empty without one.
    pub samples: Vec<JointState>,
    /// Optimizer report of the spline and convex generators.
    pub solver: Option<SolverReport>,
    /// The profile against the cell's joint limits.
    pub joint_limits: JointLimitReport,
}

/// Runs one request along `dynamics`' path; `limits` are the cell's joint limits, one per
/// joint (the nominal settings of percentage limits, the enforced limits of the spline).
pub fn generate(
    dynamics: &dyn PathDynamics,
    limits: &[JointLimits],
    thermal: &ThermalModel,
    request: &ProfileRequest,
) -> Result<ProfileReport, ProfileError> {
    finite("budget", request.budget)?;
    if let Some(period) = request.sample_period {
        super::error::positive("sample_period", period)?;
    }
    super::error::shape("thermal.axes", dynamics.axes(), thermal.axes())?;
    let (profile, evaluation, solver): (Profile, Option<ProfileEvaluation>, _) =
        match &request.generator {
            GeneratorSettings::BangZeroBang { limits: settings } => (
                bang_zero_bang_with(dynamics, limits, settings, request.joint_limits)?,
                None,
                None,
            ),
            GeneratorSettings::Analytic => {
                let enforced = match request.joint_limits {
                    JointLimitMode::Enforce => limits,
                    JointLimitMode::Ignore => &[],
                };
                (
                    analytic_optimum(dynamics, thermal, request.budget, enforced)?,
                    None,
                    None,
                )
            }
            GeneratorSettings::Spline { settings } => {
                let settings = match request.joint_limits {
                    JointLimitMode::Enforce => settings.clone(),
                    JointLimitMode::Ignore => SplineSettings {
                        enforce_velocity: false,
                        enforce_acceleration: false,
                        enforce_torque: false,
                        ..settings.clone()
                    },
                };
                let out = optimal_spline(dynamics, thermal, request.budget, limits, &settings)?;
                let report = SolverReport {
                    status: out.status,
                    iterations: out.iterations,
                    start_duration: out.start_duration,
                    safety_stretch: out.safety_stretch,
                };
                (out.profile, Some(out.evaluation), Some(report))
            }
            GeneratorSettings::Convex { settings } => {
                let settings = match request.joint_limits {
                    JointLimitMode::Enforce => settings.clone(),
                    JointLimitMode::Ignore => ConvexSettings {
                        enforce_velocity: false,
                        enforce_acceleration: false,
                        enforce_torque: false,
                        ..settings.clone()
                    },
                };
                let out = convex_optimum(dynamics, thermal, request.budget, limits, &settings)?;
                let report = SolverReport {
                    status: out.status,
                    iterations: out.iterations,
                    start_duration: out.start_duration,
                    safety_stretch: out.safety_stretch,
                };
                (out.profile, Some(out.evaluation), Some(report))
            }
        };
    let evaluation = evaluation.unwrap_or_else(|| profile.evaluate(dynamics, thermal));
    let joint_limits = JointLimitReport {
        mode: request.joint_limits,
        exceeded: if limits.len() == dynamics.axes() {
            profile.limit_excesses(dynamics, limits)
        } else {
            Vec::new()
        },
    };
    let samples = match request.sample_period {
        Some(period) => profile.sample(dynamics, period)?,
        None => Vec::new(),
    };
    let worst = evaluation
        .constraint
        .iter()
        .fold(f64::NEG_INFINITY, |a, &b| a.max(b));
    Ok(ProfileReport {
        duration: profile.duration(),
        active_limit: profile.active_limit,
        law: profile.law,
        budget_margin: request.budget - worst,
        evaluation,
        samples,
        solver,
        joint_limits,
    })
}
