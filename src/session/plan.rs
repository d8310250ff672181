use std::sync::Arc;

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::error::SessionError;
use crate::cell::{CellSpec, Motion, NominalSettings, TaskSpec};
use crate::model::{JointLimits, LinearPath, ReducedPath, RobotDynamics, ThermalModel};
use crate::profile::{
    BangZeroBangLimits, JointLimitMode, JointPeaks, LimitExcess, LimitKind, PathState, Profile,
    ProfileError, SplineSettings, TimeLaw, bang_zero_bang_and_peaks, optimal_spline,
};
use crate::profile::{ConvexSettings, convex_optimum};

/// Most SQP iterations of one spline motion.
const SPLINE_MAX_ITERATIONS: usize = 100;
/// Bisection steps on the time stretch of a BANG-zero-BANG motion over a joint limit: the
/// stretch is then known to 2⁻³⁰, its torque within about 1e-9 of the limit's reach.
const LIMIT_STRETCH_BISECTIONS: usize = 30;

/// A robot cell as the engine and the simulator use it: the robot's dynamics, its joint limits
/// and its thermal model.
#[derive(Clone)]
pub struct CellModel {
    robot: Arc<dyn RobotDynamics>,
    limits: Vec<JointLimits>,
    thermal: ThermalModel,
}

impl std::fmt::Debug for CellModel {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("CellModel")
            .field("axes", &self.robot.axes())
            .field("limits", &self.limits)
            .field("thermal", &self.thermal)
            .finish()
    }
}

impl CellModel {
    /// A cell from its robot, one set of joint limits per axis, and its thermal model.
    pub fn new(
        robot: Arc<dyn RobotDynamics>,
        limits: Vec<JointLimits>,
        thermal: ThermalModel,
    ) -> Result<Self, SessionError> {
        let axes = robot.axes();
        if limits.len() != axes {
            return Err(SessionError::task(
                "limits",
                format!("has {} entries, the robot has {axes} axes", limits.len()),
            ));
        }
        for (k, l) in limits.iter().enumerate() {
            l.validate(&format!("limits[{k}]"))
                .map_err(|e| SessionError::task(e.field(), e.to_string()))?;
        }
        if thermal.axes() != axes {
            return Err(SessionError::task(
                "thermal",
                format!(
                    "is written for {} axes, the robot has {axes}",
                    thermal.axes()
                ),
            ));
        }
        Ok(Self {
            robot,
            limits,
            thermal,
        })
    }

    /// The cell of a validated cell description.
    pub fn from_spec(spec: &CellSpec) -> Result<Self, SessionError> {
        let robot = spec
            .robot
            .build()
            .map_err(|e| SessionError::task(e.field(), e.to_string()))?;
        let limits = spec.robot.joint_limits();
        let thermal = spec
            .thermal
            .model(spec.axis_count())
            .map_err(|e| SessionError::task(e.field(), e.to_string()))?;
        Self::new(Arc::new(robot), limits, thermal)
    }

    /// Number of axes.
    pub fn axes(&self) -> usize {
        self.robot.axes()
    }

    /// The robot's dynamics.
    pub fn robot(&self) -> &Arc<dyn RobotDynamics> {
        &self.robot
    }

    /// Joint limits per axis.
    pub fn limits(&self) -> &[JointLimits] {
        &self.limits
    }

    /// Thermal model of eq. (1).
    pub fn thermal(&self) -> &ThermalModel {
        &self.thermal
    }

    /// Straight-line path of a motion, reduced through the robot's dynamics (eq. 37).
    pub(crate) fn reduced_path(
        &self,
        start: &[f64],
        end: &[f64],
    ) -> Result<ReducedPath<Arc<dyn RobotDynamics>, LinearPath>, crate::model::ModelError> {
        let path = LinearPath::new(
            DVector::from_column_slice(start),
            DVector::from_column_slice(end),
        )?;
        ReducedPath::new(self.robot.clone(), path)
    }
}

/// Percentages of the acceleration, velocity and deceleration settings [%].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Percentages {
    /// Acceleration [%].
    pub acceleration_pct: f64,
    /// Velocity [%].
    pub velocity_pct: f64,
    /// Deceleration [%].
    pub deceleration_pct: f64,
}

/// BANG-zero-BANG limits along the path abscissa λ ∈ [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PathLimits {
    /// Largest path speed λ̇ [1/s].
    pub velocity: f64,
    /// Path acceleration λ̈ [1/s²].
    pub acceleration: f64,
    /// Path deceleration −λ̈ [1/s²].
    pub deceleration: f64,
}

/// BANG-zero-BANG limits per joint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct JointCaps {
    /// Joint speed limit per axis [rad/s].
    pub velocity: Vec<f64>,
    /// Joint acceleration limit per axis [rad/s²].
    pub acceleration: Vec<f64>,
    /// Joint deceleration limit per axis [rad/s²].
    pub deceleration: Vec<f64>,
}

/// Samples of a motion at the gateway's period, from its start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionSamples {
    /// Sample period [s].
    pub period_s: f64,
    /// Sample times from the start of the motion, the last one at its end [s].
    pub time_s: Vec<f64>,
    /// Joint positions, `position[axis][sample]` [rad].
    pub position: Vec<Vec<f64>>,
    /// Joint velocities, `velocity[axis][sample]` [rad/s].
    pub velocity: Vec<Vec<f64>>,
}

/// How the controller must run one motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum MotionSettings {
    /// A BANG-zero-BANG motion from the controller's own generator.
    BangZeroBang {
        /// Settings as percentages of the joint limits, as the controller takes them [%].
        percent_of_limits: Percentages,
        /// Settings as percentages of the task's nominal settings [%].
        percent_of_nominal: Percentages,
        /// The same limits along the path abscissa.
        path: PathLimits,
        /// The same limits per joint (the most limiting joint decides).
        joint: JointCaps,
    },
    /// An optimal spline time law (§4.2) for the thermal budget p_i of problem (6).
    Spline {
        /// Thermal budget p_i of the motion [K·s].
        budget_k_s: f64,
        /// Knot abscissae Λ_i ∈ [0, 1] [-].
        knots: Vec<f64>,
        /// Knot times t_i from the start of the motion [s].
        knot_times_s: Vec<f64>,
        /// Joint positions and velocities to stream at the gateway's period.
        samples: MotionSamples,
    },
    /// A time-optimal motion of the convex generator for the thermal budget p_i of problem (6):
    /// constant path acceleration between grid abscissae.
    Convex {
        /// Thermal budget p_i of the motion [K·s].
        budget_k_s: f64,
        /// Grid abscissae s_i ∈ [0, 1] [-].
        abscissae: Vec<f64>,
        /// Times t_i at which the grid abscissae are reached, from the start of the motion [s].
        times_s: Vec<f64>,
        /// Joint positions and velocities to stream at the gateway's period.
        samples: MotionSamples,
    },
}

/// One motion of a cycle request.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionRequest {
    /// Index of the motion in the task.
    pub motion: usize,
    /// Joint positions at the start [rad].
    pub start: Vec<f64>,
    /// Joint positions at the end [rad].
    pub end: Vec<f64>,
    /// Dwell at the end, from the task [s].
    pub dwell_s: f64,
    /// Duration of the motion predicted by the model [s].
    pub duration_s: f64,
    /// Time law λ(t) along the straight path from `start` to `end`.
    pub law: TimeLaw,
    /// What the controller runs.
    pub settings: MotionSettings,
    /// Joint positions and velocities at a period the gateway asked for in `next`
    /// (`sample_period_s`), whatever the law; absent unless asked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub samples: Option<MotionSamples>,
}

impl MotionRequest {
    /// Joint positions and velocities every `period_s` [s] from the start of the motion, the
    /// last sample at its end: q = q_start + λ(t)·(q_end − q_start), q̇ = λ̇(t)·(q_end − q_start)
    /// along the straight path (eq. 37).
    pub fn joint_samples(&self, period_s: f64) -> Result<MotionSamples, ProfileError> {
        let profile = self.profile();
        let time_s = profile.sample_times(period_s)?;
        let states: Vec<PathState> = time_s.iter().map(|&t| profile.at(t)).collect();
        let axes = self.start.len();
        let travel = |k: usize| self.end[k] - self.start[k];
        Ok(MotionSamples {
            period_s,
            position: (0..axes)
                .map(|k| {
                    let q0 = self.start[k];
                    states.iter().map(|s| q0 + travel(k) * s.position).collect()
                })
                .collect(),
            velocity: (0..axes)
                .map(|k| states.iter().map(|s| travel(k) * s.speed).collect())
                .collect(),
            time_s,
        })
    }

    /// The motion's profile, as generated.
    pub fn profile(&self) -> Profile {
        Profile {
            active_limit: match &self.law {
                TimeLaw::BangZeroBang(law) => law.active_limit(),
                _ => crate::profile::ActiveLimit::Thermal,
            },
            law: self.law.clone(),
        }
    }
}

/// Why a cycle is run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CyclePurpose {
    /// The nominal settings, the reference of the gain.
    Nominal,
    /// The first point of the optimizer's own parameters (spline sessions).
    Start,
    /// A slower point after a measurement over the temperature limit (§6.2).
    Retreat,
    /// A point asked by the optimizer.
    Optimize,
    /// A fresh repeat of a measured cycle before it may become the result.
    Confirm,
    /// The safest known cycle, while a motor temperature reading is above the guard.
    Guard,
}

/// The cycle the cell must run next.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleRequest {
    /// Cycle number k, from 1; the measurement must carry it.
    pub cycle: u64,
    /// Evaluation this cycle belongs to (one row of the history), from 0.
    pub evaluation: usize,
    /// Which of the evaluation's repeated cycles this is, from 0.
    pub sample: u32,
    /// Why the cycle is run.
    pub purpose: CyclePurpose,
    /// Parameters of the evaluation: scales of nominal (BANG-zero-BANG, a, v, d per motion) or
    /// budgets scaled by the nominal motion's duration times the least headroom (spline) [-].
    pub parameters: Vec<f64>,
    /// The motions of the cycle, in task order.
    pub motions: Vec<MotionRequest>,
    /// Model-predicted cycle time: motions and dwells, without unmodelled waits [s].
    pub predicted_cycle_time_s: f64,
}

/// One motion of the task, prepared for generation.
pub(crate) struct PreparedMotion {
    pub(crate) start: Vec<f64>,
    pub(crate) end: Vec<f64>,
    pub(crate) dwell_s: f64,
    pub(crate) nominal: NominalSettings,
    pub(crate) path: ReducedPath<Arc<dyn RobotDynamics>, LinearPath>,
}

/// Checks a task against the cell and prepares its motions.
pub(crate) fn prepare(
    cell: &CellModel,
    task: &TaskSpec,
) -> Result<Vec<PreparedMotion>, SessionError> {
    if task.motions.len() < 2 {
        return Err(SessionError::task(
            "motions",
            format!(
                "has {} motion(s); a cycle needs at least two",
                task.motions.len()
            ),
        ));
    }
    let axes = cell.axes();
    task.motions
        .iter()
        .enumerate()
        .map(|(i, m)| prepare_motion(cell, i, m, axes))
        .collect()
}

fn prepare_motion(
    cell: &CellModel,
    index: usize,
    motion: &Motion,
    axes: usize,
) -> Result<PreparedMotion, SessionError> {
    for (side, q) in [("start", &motion.start), ("end", &motion.end)] {
        if q.len() != axes {
            return Err(SessionError::task(
                format!("motions[{index}].{side}"),
                format!("has {} joint positions, the cell has {axes} axes", q.len()),
            ));
        }
    }
    if !(motion.dwell_s.is_finite() && motion.dwell_s >= 0.0) {
        return Err(SessionError::task(
            format!("motions[{index}].dwell_s"),
            format!("{} s must be finite and >= 0", motion.dwell_s),
        ));
    }
    let n = &motion.nominal;
    for (name, pct) in [
        ("acceleration_pct", n.acceleration_pct),
        ("velocity_pct", n.velocity_pct),
        ("deceleration_pct", n.deceleration_pct),
    ] {
        if !(pct.is_finite() && pct > 0.0 && pct <= 100.0) {
            return Err(SessionError::task(
                format!("motions[{index}].nominal.{name}"),
                format!("{pct} % must be > 0 and <= 100"),
            ));
        }
    }
    let path = cell.reduced_path(&motion.start, &motion.end).map_err(|e| {
        SessionError::task(format!("motions[{index}].{}", e.field()), e.to_string())
    })?;
    Ok(PreparedMotion {
        start: motion.start.clone(),
        end: motion.end.clone(),
        dwell_s: motion.dwell_s,
        nominal: motion.nominal.clone(),
        path,
    })
}

/// BANG-zero-BANG motion at `scales` = (acceleration, velocity, deceleration) × nominal.
pub(crate) fn bang_zero_bang_motion(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    scales: [f64; 3],
) -> Result<MotionRequest, ProfileError> {
    bang_zero_bang_motion_and_peaks(cell, index, motion, scales).map(|(request, _)| request)
}

/// [`bang_zero_bang_motion`] and the joint peaks of its profile, computed once by the
/// generator's verification.
fn bang_zero_bang_motion_and_peaks(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    scales: [f64; 3],
) -> Result<(MotionRequest, JointPeaks), ProfileError> {
    let n = &motion.nominal;
    // Never above 100 % of the joint limits; rounding of pct × (100/pct) must not exceed it.
    let pct = |nominal: f64, scale: f64| (nominal * scale).min(100.0);
    let limits = Percentages {
        acceleration_pct: pct(n.acceleration_pct, scales[0]),
        velocity_pct: pct(n.velocity_pct, scales[1]),
        deceleration_pct: pct(n.deceleration_pct, scales[2]),
    };
    let (profile, peaks) = bang_zero_bang_and_peaks(
        &motion.path,
        cell.limits(),
        &BangZeroBangLimits::Percent {
            acceleration_pct: limits.acceleration_pct,
            velocity_pct: limits.velocity_pct,
            deceleration_pct: limits.deceleration_pct,
        },
        JointLimitMode::Enforce,
    )?;
    let joint = JointCaps {
        velocity: cell
            .limits()
            .iter()
            .map(|l| l.velocity * limits.velocity_pct / 100.0)
            .collect(),
        acceleration: cell
            .limits()
            .iter()
            .map(|l| l.acceleration * limits.acceleration_pct / 100.0)
            .collect(),
        deceleration: cell
            .limits()
            .iter()
            .map(|l| l.braking() * limits.deceleration_pct / 100.0)
            .collect(),
    };
    // Along a straight path q̇ = Δq·λ̇: the most limiting joint gives the path limit.
    let path_limit = |caps: &[f64]| {
        caps.iter()
            .zip(motion.start.iter().zip(&motion.end))
            .filter(|(_, (a, b))| (*b - *a).abs() > 0.0)
            .map(|(c, (a, b))| c / (b - a).abs())
            .fold(f64::INFINITY, f64::min)
    };
    let path = PathLimits {
        velocity: path_limit(&joint.velocity),
        acceleration: path_limit(&joint.acceleration),
        deceleration: path_limit(&joint.deceleration),
    };
    let request = MotionRequest {
        motion: index,
        start: motion.start.clone(),
        end: motion.end.clone(),
        dwell_s: motion.dwell_s,
        duration_s: profile.duration(),
        law: profile.law,
        settings: MotionSettings::BangZeroBang {
            percent_of_nominal: Percentages {
                acceleration_pct: 100.0 * limits.acceleration_pct / n.acceleration_pct,
                velocity_pct: 100.0 * limits.velocity_pct / n.velocity_pct,
                deceleration_pct: 100.0 * limits.deceleration_pct / n.deceleration_pct,
            },
            percent_of_limits: limits,
            path,
            joint,
        },
        samples: None,
    };
    Ok((request, peaks))
}

/// BANG-zero-BANG motion at `scales` × nominal, or, when that motion exceeds a joint limit the
/// percentages do not cap (torque), the same settings stretched in time as little as needed:
/// acceleration and deceleration × s², velocity × s, for the largest s ∈ (0, 1) found by
/// bisection whose motion holds every limit, its exact torque peaks at most the limits without
/// the verification's slack. Returns the motion, the scales it runs [-] and its joints' torque
/// peaks [N·m], which the generator's verification computed.
pub(crate) fn bang_zero_bang_within_limits(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    scales: [f64; 3],
) -> Result<(MotionRequest, [f64; 3], Vec<f64>), ProfileError> {
    // The peaks the generator verified the motion on: the same law along the same path.
    let torque_within = |peaks: &JointPeaks| {
        peaks
            .torque
            .iter()
            .zip(cell.limits())
            .all(|(peak, limit)| peak.value <= limit.torque)
    };
    let torques = |peaks: &JointPeaks| peaks.torque.iter().map(|peak| peak.value).collect();
    let err = match bang_zero_bang_motion_and_peaks(cell, index, motion, scales) {
        Ok((request, peaks)) if torque_within(&peaks) => {
            return Ok((request, scales, torques(&peaks)));
        }
        // Over a torque limit by less than the verification's slack: the PLC must not get it
        // either, so it is stretched like a motion over the limit.
        Ok((_, peaks)) => {
            let (joint, peak, limit) = peaks
                .torque
                .iter()
                .zip(cell.limits())
                .enumerate()
                .map(|(k, (peak, limit))| (k, peak, limit.torque))
                .max_by(|a, b| (a.1.value / a.2).total_cmp(&(b.1.value / b.2)))
                .expect("a motion has joints");
            ProfileError::LimitExceeded {
                excess: LimitExcess {
                    joint,
                    quantity: LimitKind::Torque,
                    peak: peak.value,
                    limit,
                    time: peak.time,
                },
                advice: "lower the BANG-zero-BANG limits of generator.limits".into(),
            }
        }
        Err(err @ ProfileError::LimitExceeded { .. }) => err,
        Err(err) => return Err(err),
    };
    let stretched = |s: f64| [scales[0] * s * s, scales[1] * s, scales[2] * s * s];
    let (mut fits, mut exceeds) = (0.0, 1.0);
    let mut best = None;
    for _ in 0..LIMIT_STRETCH_BISECTIONS {
        let s = 0.5 * (fits + exceeds);
        match bang_zero_bang_motion_and_peaks(cell, index, motion, stretched(s)) {
            Ok((request, peaks)) if torque_within(&peaks) => {
                fits = s;
                best = Some((request, torques(&peaks)));
            }
            Ok(_) | Err(ProfileError::LimitExceeded { .. }) => exceeds = s,
            Err(other) => return Err(other),
        }
    }
    let (request, torque_peaks) = best.ok_or(err)?;
    let MotionSettings::BangZeroBang {
        percent_of_nominal, ..
    } = &request.settings
    else {
        unreachable!("a BANG-zero-BANG motion has BANG-zero-BANG settings")
    };
    let ran = [
        percent_of_nominal.acceleration_pct / 100.0,
        percent_of_nominal.velocity_pct / 100.0,
        percent_of_nominal.deceleration_pct / 100.0,
    ];
    Ok((request, ran, torque_peaks))
}

/// Optimal spline motion (§4.2) for the thermal budget `budget` [K·s] of problem (6).
pub(crate) fn spline_motion(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    budget: f64,
    knots: usize,
    sample_period_s: f64,
) -> Result<MotionRequest, ProfileError> {
    let settings = SplineSettings {
        knots,
        enforce_velocity: true,
        enforce_acceleration: true,
        enforce_torque: true,
        max_iterations: SPLINE_MAX_ITERATIONS,
    };
    let outcome = optimal_spline(
        &motion.path,
        cell.thermal(),
        budget,
        cell.limits(),
        &settings,
    )?;
    budget_motion(
        cell,
        index,
        motion,
        budget,
        outcome.profile,
        sample_period_s,
    )
}

/// Time-optimal motion of the convex generator on `grid_points` grid points for the thermal
/// budget `budget` [K·s] of problem (6), every joint limit enforced.
pub(crate) fn convex_motion(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    budget: f64,
    grid_points: usize,
    sample_period_s: f64,
) -> Result<MotionRequest, ProfileError> {
    let settings = ConvexSettings {
        grid_points,
        enforce_velocity: true,
        enforce_acceleration: true,
        enforce_torque: true,
        ..ConvexSettings::default()
    };
    let outcome = convex_optimum(
        &motion.path,
        cell.thermal(),
        budget,
        cell.limits(),
        &settings,
    )?;
    budget_motion(
        cell,
        index,
        motion,
        budget,
        outcome.profile,
        sample_period_s,
    )
}

/// The request of a motion generated for the thermal budget `budget` [K·s]: its law, the
/// law's own data for the controller and its samples at the gateway's period.
fn budget_motion(
    cell: &CellModel,
    index: usize,
    motion: &PreparedMotion,
    budget: f64,
    profile: Profile,
    sample_period_s: f64,
) -> Result<MotionRequest, ProfileError> {
    let samples = profile.sample(&motion.path, sample_period_s)?;
    let axes = cell.axes();
    let samples = MotionSamples {
        period_s: sample_period_s,
        time_s: samples.iter().map(|s| s.time).collect(),
        position: (0..axes)
            .map(|k| samples.iter().map(|s| s.position[k]).collect())
            .collect(),
        velocity: (0..axes)
            .map(|k| samples.iter().map(|s| s.velocity[k]).collect())
            .collect(),
    };
    let settings = match &profile.law {
        TimeLaw::PiecewiseAcceleration(law) => MotionSettings::Convex {
            budget_k_s: budget,
            abscissae: law.abscissae.clone(),
            times_s: law.times.clone(),
            samples,
        },
        TimeLaw::Spline(law) => MotionSettings::Spline {
            budget_k_s: budget,
            knots: law.knots.clone(),
            knot_times_s: law.times.clone(),
            samples,
        },
        _ => MotionSettings::Spline {
            budget_k_s: budget,
            knots: Vec::new(),
            knot_times_s: Vec::new(),
            samples,
        },
    };
    Ok(MotionRequest {
        motion: index,
        start: motion.start.clone(),
        end: motion.end.clone(),
        dwell_s: motion.dwell_s,
        duration_s: profile.duration(),
        law: profile.law,
        settings,
        samples: None,
    })
}

/// Model-predicted cycle time of a list of motions: motions and dwells [s].
pub(crate) fn predicted_cycle_time(motions: &[MotionRequest]) -> f64 {
    motions.iter().map(|m| m.duration_s + m.dwell_s).sum()
}

/// What the cell's model predicts of one cycle of `motions`, dwells included (holding the
/// gravity torque at each motion's end; Coulomb friction is 0 at rest) and no PLC wait.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CyclePrediction {
    /// Cycle time [s].
    pub(crate) cycle_time: f64,
    /// Scaled constraint (T_pred − T_max)/(T_max − γ − T_amb) per point [-], the quantity a
    /// measured cycle gives (eq. 1 and 7).
    pub(crate) constraints: Vec<f64>,
    /// Torque heating per point, (A·I)_j/(T_max − γ − T_amb) [-]: with the velocity heating
    /// (B·V)_j over the same headroom, it makes constraint + 1.
    pub(crate) torque_heating: Vec<f64>,
}

/// [`CyclePrediction`] of one cycle of `motions` (eq. 1 and 7).
pub(crate) fn predict_cycle(
    cell: &CellModel,
    prepared: &[PreparedMotion],
    motions: &[MotionRequest],
) -> CyclePrediction {
    let axes = cell.axes();
    let mut torque_sq = DVector::zeros(axes);
    let mut velocity_sq = DVector::zeros(axes);
    let cycle_time = predicted_cycle_time(motions);
    for (request, motion) in motions.iter().zip(prepared) {
        let (t, v) = request.profile().thermal_integrals(&motion.path);
        torque_sq += t;
        velocity_sq += v;
        if request.dwell_s > 0.0 {
            let end = DVector::from_column_slice(&request.end);
            let zero = DVector::zeros(axes);
            let hold = cell.robot().torque(&end, &zero, &zero);
            torque_sq += hold.map(|x| x * x) * request.dwell_s;
        }
    }
    let thermal = cell.thermal();
    let torque_sq = torque_sq / cycle_time;
    let temperature = thermal.stabilized_temperature(&torque_sq, &(velocity_sq / cycle_time));
    let torque_rise = thermal.torque_resistance() * torque_sq;
    let headroom = thermal.headroom();
    let max_c = thermal.max_c();
    let points = 0..thermal.points();
    CyclePrediction {
        cycle_time,
        constraints: points
            .clone()
            .map(|j| (temperature[j] - max_c[j]) / headroom[j])
            .collect(),
        torque_heating: points.map(|j| torque_rise[j] / headroom[j]).collect(),
    }
}
