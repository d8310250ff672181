//! `POST /v1/profiles`: one profile along one path, stateless (§4).
//!
//! The robot and its thermal model come from a stored cell (`cell_id`) or inline (`robot` and
//! `thermal`, as in a cell). The motion is a straight line in joint space (`start`, `end`
//! [rad]) or a C² spline through `waypoints` [rad]. The generator is BANG-zero-BANG (limits
//! along the path abscissa, per joint, or as percentages of the joint limits), the analytic
//! single-axis optimum of §4.1.2, the optimal cubic-spline time law of §4.2, or the convex
//! time-optimal generator (grid of at most [`MAX_PROFILE_GRID_POINTS`]); the budget p
//! [K·s] is the right-hand side of problem (6): ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_f ≤ p.
//!
//! The numerical work runs on the blocking thread pool, with bounded knots
//! ([`MAX_PROFILE_KNOTS`]), SQP iterations and samples ([`MAX_PROFILE_SAMPLES`]), so that one
//! request cannot hold the server. A request no motion satisfies is a 422 naming the limiting
//! constraint and, where one exists, the smallest feasible budget.
//!
//! The cell's joint velocity, acceleration and torque limits are enforced unless the request
//! says `"joint_limits": "ignore"`: the spline and convex generators optimize under them (200, the limit reported
//! active), BANG-zero-BANG limits and an analytic optimum over one are a 422 on `joint_limits`
//! with the member `limit` (joint, quantity, exact peak, limit, time). The answer's
//! `joint_limits.exceeded` lists every limit the profile exceeds.

use axum::extract::State;
use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::{ApiError, AppState, Json};
use crate::cell::{RobotSpec, Strict, ThermalSpec};
use crate::model::{JointLimits, PathSpec, ReducedPath, Robot, RobotDynamics, ThermalModel};
use crate::profile::{
    ActiveLimit, GeneratorSettings, JointLimitMode, JointLimitReport, JointState, Profile,
    ProfileError, ProfileEvaluation, ProfileRequest, SolverReport, TimeLaw,
    generate as generate_profile,
};
use crate::store::cells;

/// Most knots of a spline request (the library accepts more; the service keeps requests short).
pub const MAX_PROFILE_KNOTS: usize = 64;

/// Most SQP iterations of a spline request.
pub const MAX_PROFILE_ITERATIONS: usize = 500;

/// Most grid points of a convex request (the library accepts more).
pub const MAX_PROFILE_GRID_POINTS: usize = 2000;

/// Most convex programs of a convex request.
pub const MAX_PROFILE_CONVEX_ITERATIONS: usize = 200;

/// Most samples one response may carry.
pub const MAX_PROFILE_SAMPLES: usize = 20_000;

/// A profile request as posted.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileInput {
    /// A stored cell whose robot and thermal model to use.
    #[serde(default)]
    pub cell_id: Option<i64>,
    /// The robot, inline, as in a cell (instead of `cell_id`).
    #[serde(default)]
    pub robot: Option<RobotSpec>,
    /// The thermal model, inline, as in a cell (with `robot`).
    #[serde(default)]
    pub thermal: Option<Strict<ThermalSpec>>,
    /// The motion: `start` and `end`, or `waypoints`.
    pub motion: MotionInput,
    /// The generator and its settings (`bang_zero_bang`, `analytic`, `spline`).
    pub generator: Value,
    /// Thermal budget p of problem (6); 0 keeps the motion alone, repeated, at the limit [K·s].
    #[serde(default)]
    pub budget: f64,
    /// Period of the returned samples; none returns no samples [s].
    #[serde(default)]
    pub sample_period: Option<f64>,
    /// `enforce` (default): the cell's joint velocity, acceleration and torque limits hold;
    /// `ignore`: they do not, and the answer lists those exceeded.
    #[serde(default)]
    pub joint_limits: JointLimitMode,
}

/// One motion: a straight line from `start` to `end`, or a spline through `waypoints` [rad].
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionInput {
    /// Start joint positions [rad].
    #[serde(default)]
    pub start: Option<Vec<f64>>,
    /// End joint positions [rad].
    #[serde(default)]
    pub end: Option<Vec<f64>>,
    /// Waypoints of a spline path, first = start, last = end [rad].
    #[serde(default)]
    pub waypoints: Option<Vec<Vec<f64>>>,
}

/// The generated profile.
#[derive(Debug, Clone, Serialize)]
pub struct ProfileBody {
    /// Duration t_f [s].
    pub duration: f64,
    /// The limit that shapes the profile.
    pub active_limit: ActiveLimit,
    /// The time law: BANG-zero-BANG parameters, analytic rate, or spline knots and intervals.
    pub law: TimeLaw,
    /// Thermal integrals, constraint rows of problem (6) [K·s], stabilized temperatures [°C]
    /// of the motion repeated alone, peaks.
    pub evaluation: ProfileEvaluation,
    /// Budget minus the largest constraint row; ≥ 0 when the budget holds [K·s].
    pub budget_margin: f64,
    /// Samples of λ, q, q̇, q̈ and Γ at the requested period, empty without one.
    pub samples: Vec<JointState>,
    /// What the optimizer of the spline or convex generator did.
    pub solver: Option<SolverReport>,
    /// Whether the joint limits were enforced, and every limit the profile exceeds.
    pub joint_limits: JointLimitReport,
}

fn invalid(field: impl Into<String>, detail: impl Into<String>) -> ApiError {
    let field = field.into();
    ApiError::Validation {
        detail: format!("{field}: {}", detail.into()),
        field,
    }
}

/// Reads `value` as `T`, naming the path of a type error and of any member `T` does not have
/// (found by comparing the input with `T` written back, which carries every member).
fn typed<T: serde::de::DeserializeOwned + Serialize>(
    field: &str,
    mut value: Value,
) -> Result<T, ApiError> {
    // As for every body: `"knots": 32.0` is the integer 32.
    super::json::integral_numbers_as_integers(&mut value);
    let typed: T = serde_path_to_error::deserialize(value.clone()).map_err(|err| {
        let path = err.path().to_string();
        let inner = if path == "." { String::new() } else { path };
        invalid(join(field, &inner), err.inner().to_string())
    })?;
    let back = serde_json::to_value(&typed)
        .map_err(|err| ApiError::internal(format!("writing back {field}: {err}")))?;
    if let Some(unknown) = unknown_member(&value, &back, field.to_owned()) {
        return Err(invalid(unknown, "unknown field"));
    }
    Ok(typed)
}

fn join(prefix: &str, field: &str) -> String {
    match (prefix.is_empty(), field.is_empty()) {
        (_, true) => prefix.to_owned(),
        (true, false) => field.to_owned(),
        (false, false) if field.starts_with('[') => format!("{prefix}{field}"),
        (false, false) => format!("{prefix}.{field}"),
    }
}

/// The path of the first member of `input` that `known` does not have.
fn unknown_member(input: &Value, known: &Value, path: String) -> Option<String> {
    match (input, known) {
        (Value::Object(given), Value::Object(has)) => given.iter().find_map(|(key, value)| {
            let inner = join(&path, key);
            match has.get(key) {
                None => Some(inner),
                Some(known) => unknown_member(value, known, inner),
            }
        }),
        (Value::Array(given), Value::Array(has)) => given
            .iter()
            .zip(has)
            .enumerate()
            .find_map(|(i, (value, known))| unknown_member(value, known, format!("{path}[{i}]"))),
        _ => None,
    }
}

/// The path to follow, checked against the robot: joint counts and position ranges.
fn path_spec(motion: MotionInput, limits: &[JointLimits]) -> Result<PathSpec, ApiError> {
    let check = |field: String, positions: &[f64]| -> Result<(), ApiError> {
        if positions.len() != limits.len() {
            return Err(invalid(
                field,
                format!(
                    "has {} joint positions, the robot has {} axes",
                    positions.len(),
                    limits.len()
                ),
            ));
        }
        for (axis, (&q, range)) in positions.iter().zip(limits).enumerate() {
            if !(q.is_finite() && q >= range.position_min && q <= range.position_max) {
                return Err(invalid(
                    format!("{field}[{axis}]"),
                    format!(
                        "{q} rad is outside the position range [{}, {}] of axis {axis}",
                        range.position_min, range.position_max
                    ),
                ));
            }
        }
        Ok(())
    };
    match motion {
        MotionInput {
            start: Some(start),
            end: Some(end),
            waypoints: None,
        } => {
            check("motion.start".into(), &start)?;
            check("motion.end".into(), &end)?;
            Ok(PathSpec::Linear { start, end })
        }
        MotionInput {
            start: None,
            end: None,
            waypoints: Some(waypoints),
        } => {
            if waypoints.len() < 2 {
                return Err(invalid(
                    "motion.waypoints",
                    format!("has {} waypoints, at least 2 are needed", waypoints.len()),
                ));
            }
            for (i, point) in waypoints.iter().enumerate() {
                check(format!("motion.waypoints[{i}]"), point)?;
            }
            Ok(PathSpec::Spline {
                waypoints,
                knots: Default::default(),
                ends: Default::default(),
            })
        }
        MotionInput {
            waypoints: Some(_), ..
        } => Err(invalid(
            "motion.waypoints",
            "give either start and end, or waypoints, not both",
        )),
        MotionInput { start: None, .. } => {
            Err(invalid("motion.start", "give start and end, or waypoints"))
        }
        MotionInput { end: None, .. } => {
            Err(invalid("motion.end", "give start and end, or waypoints"))
        }
    }
}

/// The request field a profile error names, as posted.
fn posted_field(field: &str) -> String {
    let generator_members = ["limits", "settings", "knots", "intervals", "rate"];
    let head = field.split(['.', '[']).next().unwrap_or_default();
    match head {
        "path" => join(
            "motion",
            field
                .strip_prefix("path")
                .unwrap_or_default()
                .trim_start_matches('.'),
        ),
        head if generator_members.contains(&head) => join("generator", field),
        _ => field.to_owned(),
    }
}

impl From<ProfileError> for ApiError {
    fn from(err: ProfileError) -> Self {
        match &err {
            ProfileError::Verification { .. } => {
                ApiError::internal(format!("profile generation: {err}"))
            }
            _ => {
                let field = err.field().map(posted_field).unwrap_or_default();
                let error = ApiError::Validation {
                    detail: if field.is_empty() {
                        err.to_string()
                    } else {
                        format!("{field}: {err}")
                    },
                    field,
                };
                match &err {
                    ProfileError::Infeasible {
                        smallest_budget: Some(smallest),
                        ..
                    } => error.with_member("smallest_budget", *smallest),
                    ProfileError::LimitExceeded { excess, .. } => error
                        .with_member("limit", serde_json::to_value(excess).unwrap_or(Value::Null)),
                    _ => error,
                }
            }
        }
    }
}

/// The robot and thermal model of the request: the stored cell's, or those given inline.
async fn robot_and_thermal(
    state: &AppState,
    input: &ProfileInput,
) -> Result<(Robot, ThermalModel), ApiError> {
    let (robot, thermal) = match (input.cell_id, &input.robot, &input.thermal) {
        (Some(cell_id), None, None) => {
            let mut conn = state.store.read().await?;
            let cell = cells::get(&mut conn, cell_id)
                .await?
                .ok_or_else(|| invalid("cell_id", format!("no cell {cell_id}")))?;
            (cell.spec.robot, cell.spec.thermal)
        }
        (None, Some(robot), Some(Strict(thermal))) => (robot.clone(), thermal.clone()),
        (Some(_), _, _) => {
            return Err(invalid(
                "cell_id",
                "give either cell_id, or robot and thermal, not both",
            ));
        }
        (None, None, _) => {
            return Err(invalid(
                "robot",
                "give cell_id, or robot and thermal inline",
            ));
        }
        (None, Some(_), None) => {
            return Err(invalid(
                "thermal",
                "an inline robot needs its thermal model",
            ));
        }
    };
    let built = robot.build().map_err(ApiError::from)?;
    let model = thermal.model(built.axes()).map_err(ApiError::from)?;
    Ok((built, model))
}

pub(super) async fn generate(
    State(state): State<AppState>,
    Json(input): Json<ProfileInput>,
) -> Result<Json<ProfileBody>, ApiError> {
    let generator: GeneratorSettings = typed("generator", input.generator.clone())?;
    if let GeneratorSettings::Spline { settings } = &generator {
        if settings.knots > MAX_PROFILE_KNOTS {
            return Err(invalid(
                "generator.settings.knots",
                format!(
                    "{} knots asked, at most {MAX_PROFILE_KNOTS} are served",
                    settings.knots
                ),
            ));
        }
        if settings.max_iterations > MAX_PROFILE_ITERATIONS {
            return Err(invalid(
                "generator.settings.max_iterations",
                format!(
                    "{} iterations asked, at most {MAX_PROFILE_ITERATIONS} are served",
                    settings.max_iterations
                ),
            ));
        }
    }
    if let GeneratorSettings::Convex { settings } = &generator {
        if settings.grid_points > MAX_PROFILE_GRID_POINTS {
            return Err(invalid(
                "generator.settings.grid_points",
                format!(
                    "{} grid points asked, at most {MAX_PROFILE_GRID_POINTS} are served",
                    settings.grid_points
                ),
            ));
        }
        if settings.max_iterations > MAX_PROFILE_CONVEX_ITERATIONS {
            return Err(invalid(
                "generator.settings.max_iterations",
                format!(
                    "{} iterations asked, at most {MAX_PROFILE_CONVEX_ITERATIONS} are served",
                    settings.max_iterations
                ),
            ));
        }
    }
    if !input.budget.is_finite() {
        return Err(invalid(
            "budget",
            format!("{} must be finite", input.budget),
        ));
    }
    if let Some(period) = input.sample_period
        && !(period.is_finite() && period > 0.0)
    {
        return Err(invalid(
            "sample_period",
            format!("{period} s must be finite and > 0"),
        ));
    }
    let (robot, thermal) = robot_and_thermal(&state, &input).await?;
    let limits = robot.limits();
    let path = path_spec(input.motion, &limits)?
        .build()
        .map_err(|err| invalid(posted_field(&join("path", err.field())), err.to_string()))?;
    let request = ProfileRequest {
        generator,
        budget: input.budget,
        sample_period: None,
        joint_limits: input.joint_limits,
    };
    let sample_period = input.sample_period;
    let body = tokio::task::spawn_blocking(move || -> Result<ProfileBody, ApiError> {
        let dynamics = ReducedPath::new(robot, path)
            .map_err(|err| invalid(posted_field(&join("path", err.field())), err.to_string()))?;
        let report = generate_profile(&dynamics, &limits, &thermal, &request)?;
        let samples = match sample_period {
            Some(period) => {
                let count = (report.duration / period).floor() + 2.0;
                if count > MAX_PROFILE_SAMPLES as f64 {
                    return Err(invalid(
                        "sample_period",
                        format!(
                            "{period} s over the {:.6} s profile gives {count:.0} samples, at \
                             most {MAX_PROFILE_SAMPLES} are served: use a longer period",
                            report.duration
                        ),
                    ));
                }
                let profile = Profile {
                    law: report.law.clone(),
                    active_limit: report.active_limit,
                };
                profile.sample(&dynamics, period)?
            }
            None => Vec::new(),
        };
        Ok(ProfileBody {
            duration: report.duration,
            active_limit: report.active_limit,
            law: report.law,
            evaluation: report.evaluation,
            budget_margin: report.budget_margin,
            samples,
            solver: report.solver,
            joint_limits: report.joint_limits,
        })
    })
    .await
    .map_err(|err| ApiError::internal(format!("profile task: {err}")))??;
    Ok(Json(body))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_generator_members_are_named() {
        let err = typed::<GeneratorSettings>(
            "generator",
            serde_json::json!({"kind": "spline", "settings": {"knot": 16}}),
        )
        .unwrap_err();
        match err {
            ApiError::Validation { field, .. } => assert_eq!(field, "generator.settings.knot"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn profile_fields_are_named_as_posted() {
        assert_eq!(
            posted_field("limits.velocity_pct"),
            "generator.limits.velocity_pct"
        );
        assert_eq!(posted_field("path"), "motion");
        assert_eq!(posted_field("path.waypoints[1]"), "motion.waypoints[1]");
        assert_eq!(posted_field("budget"), "budget");
    }
}
