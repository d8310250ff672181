//! Which constraint binds each motion at a measured point: a thermal point, a joint limit, a
//! scale bound set by the user, or none.
//!
//! A BANG-zero-BANG motion has three settings s ∈ {acceleration, velocity, deceleration}, each a
//! scale x_s ∈ [l_s, u_s] of its nominal value, with u_s = min(max_scale, 100/nominal_pct_s).
//! A setting binds
//! - at its upper bound, x_s ≥ (1 − [`SCALE_BINDING_TOLERANCE`])·u_s: the joint limit of its
//!   quantity on the most limiting joint (the k of min_k limit_k/|Δq_k| along the straight path)
//!   when u_s = 100/nominal_pct_s, else the user's `max_scale`;
//! - at its lower bound, the `min_scale`;
//! - inside the box: a joint torque within [`LIMIT_BINDING_TOLERANCE`] of its limit (faster
//!   settings run stretched in time down to it), else the hottest thermal point when its scaled
//!   constraint c̃_j = (T_pred − T_max)/(T_max − γ − T_amb) ≥ −[`THERMAL_BINDING_TOLERANCE`],
//!   else nothing.
//!
//! A velocity setting that the law never reaches (triangular profile) binds nothing. The motion
//! as a whole is bound by the first of its settings' bindings in the order thermal point, joint
//! limit, user bound. A spline motion (one thermal budget) is bound by the hottest thermal point
//! when it is active, else by the joint quantity closest to its limit when within
//! [`LIMIT_BINDING_TOLERANCE`], else by nothing.

use serde::{Deserialize, Serialize};

use super::plan::{CellModel, MotionRequest, PreparedMotion};
use crate::profile::TimeLaw;

/// A thermal point binds when its scaled constraint c̃_j is at least −this [-]: within 2 % of
/// its headroom T_max − γ − T_amb of the limit, above the 0.5 % the optimizer aims below it.
pub const THERMAL_BINDING_TOLERANCE: f64 = 0.02;
/// A scale binds at a bound when within this fraction of the bound's value [-].
pub const SCALE_BINDING_TOLERANCE: f64 = 0.01;
/// A joint quantity binds when its peak is within this fraction of its limit [-].
pub const LIMIT_BINDING_TOLERANCE: f64 = 0.01;

/// A joint quantity the controller limits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointQuantity {
    /// Joint speed [rad/s].
    Velocity,
    /// Joint acceleration while speeding up [rad/s²].
    Acceleration,
    /// Joint deceleration while slowing down, on the acceleration limit [rad/s²].
    Deceleration,
    /// Joint torque [N·m].
    Torque,
}

/// One of the session's scale bounds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScaleBound {
    /// `generator.min_scale`.
    MinScale,
    /// `generator.max_scale`.
    MaxScale,
}

/// What keeps a motion, or one of its settings, from running faster.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Binding {
    /// The predicted stabilized temperature of a thermal point is at its limit.
    ThermalLimit {
        /// Thermal point, from 0, as in the thermal model's rows.
        point: usize,
    },
    /// A joint limit of the controller is reached.
    JointLimit {
        /// Which limit.
        quantity: JointQuantity,
        /// Joint, from 0.
        joint: usize,
    },
    /// A scale bound set in the session's settings is reached.
    UserBound {
        /// Which bound.
        bound: ScaleBound,
        /// Its value, a multiple of the nominal setting [-].
        scale: f64,
    },
    /// Nothing binds: the motion could still run faster.
    None,
}

impl Binding {
    /// Order of precedence when one binding stands for a motion (lowest first).
    fn rank(&self) -> u8 {
        match self {
            Self::ThermalLimit { .. } => 0,
            Self::JointLimit { .. } => 1,
            Self::UserBound { .. } => 2,
            Self::None => 3,
        }
    }
}

/// What binds each BANG-zero-BANG setting of a motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettingBindings {
    /// The acceleration setting.
    pub acceleration: Binding,
    /// The velocity setting; none when the law never reaches it.
    pub velocity: Binding,
    /// The deceleration setting.
    pub deceleration: Binding,
}

/// What binds one motion of a cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MotionBinding {
    /// Index of the motion in the task.
    pub motion: usize,
    /// The constraint that keeps the motion from running faster.
    pub binding: Binding,
    /// Per setting, for BANG-zero-BANG motions; absent for spline motions.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settings: Option<SettingBindings>,
}

/// The parameter box of a BANG-zero-BANG session and where its upper bounds come from.
pub(crate) struct ScaleBox<'a> {
    pub(crate) lower: &'a [f64],
    pub(crate) upper: &'a [f64],
    /// Per parameter, whether the upper bound is the joint limit (100/nominal_pct) rather than
    /// the user's `max_scale`.
    pub(crate) upper_is_joint_limit: &'a [bool],
}

/// The hottest thermal point when it binds.
fn thermal_binding(constraints: &[f64]) -> Option<Binding> {
    constraints
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .filter(|(_, c)| **c >= -THERMAL_BINDING_TOLERANCE)
        .map(|(point, _)| Binding::ThermalLimit { point })
}

/// The joint's torque closest to its limit, when within tolerance: from `torques`, the peaks
/// the motion was planned with [N·m], when known.
fn torque_binding(
    cell: &CellModel,
    motion: &PreparedMotion,
    request: &MotionRequest,
    torques: Option<&[f64]>,
) -> Option<Binding> {
    let Some(torques) = torques.filter(|t| t.len() == cell.limits().len()) else {
        return limit_binding(cell, motion, request, &[JointQuantity::Torque]);
    };
    closest_to_limit(
        torques
            .iter()
            .zip(cell.limits())
            .enumerate()
            .map(|(joint, (peak, limit))| (JointQuantity::Torque, joint, peak / limit.torque)),
    )
}

/// The binding of the largest of `ratios` (quantity, joint, peak / limit), when within
/// tolerance of 1; the first of equal ones.
fn closest_to_limit(ratios: impl Iterator<Item = (JointQuantity, usize, f64)>) -> Option<Binding> {
    let mut closest: Option<(f64, Binding)> = None;
    for (quantity, joint, ratio) in ratios {
        if ratio >= 1.0 - LIMIT_BINDING_TOLERANCE && closest.is_none_or(|(r, _)| ratio > r) {
            closest = Some((ratio, Binding::JointLimit { quantity, joint }));
        }
    }
    closest.map(|(_, b)| b)
}

/// The joint quantity of `quantities` closest to its limit, when within tolerance.
fn limit_binding(
    cell: &CellModel,
    motion: &PreparedMotion,
    request: &MotionRequest,
    quantities: &[JointQuantity],
) -> Option<Binding> {
    let peaks = &request.profile().joint_peaks(&motion.path);
    let ratios = quantities.iter().flat_map(|quantity| {
        cell.limits().iter().enumerate().map(move |(joint, limit)| {
            let (peak, cap) = match quantity {
                JointQuantity::Velocity => (peaks.velocity[joint].value, limit.velocity),
                // A joint that turns back brakes and speeds up at once: its |q̈| against both.
                JointQuantity::Acceleration | JointQuantity::Deceleration
                    if peaks.reverses[joint] =>
                {
                    (peaks.acceleration[joint].value, limit.either_way())
                }
                JointQuantity::Acceleration => (peaks.speeding_up[joint].value, limit.acceleration),
                JointQuantity::Deceleration => (peaks.braking[joint].value, limit.braking()),
                JointQuantity::Torque => (peaks.torque[joint].value, limit.torque),
            };
            (*quantity, joint, peak / cap)
        })
    });
    closest_to_limit(ratios)
}

/// The joint whose `cap` is reached first along the straight path of `motion`: the k of
/// min_k cap_k/|Δq_k|.
fn limiting_joint(motion: &PreparedMotion, cap: impl Fn(usize) -> f64) -> usize {
    motion
        .start
        .iter()
        .zip(&motion.end)
        .enumerate()
        .filter(|(_, (a, b))| (*b - *a).abs() > 0.0)
        .map(|(k, (a, b))| (k, cap(k) / (b - a).abs()))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |(k, _)| k)
}

/// The binding of each motion of a BANG-zero-BANG point `parameters` (a, v, d per motion);
/// `torques`, the joints' torque peaks of each motion as planned [N·m], if known (else empty).
pub(crate) fn bang_zero_bang_bindings(
    cell: &CellModel,
    motions: &[PreparedMotion],
    requests: &[MotionRequest],
    parameters: &[f64],
    scales: &ScaleBox<'_>,
    constraints: &[f64],
    torques: &[Vec<f64>],
) -> Vec<MotionBinding> {
    let thermal = thermal_binding(constraints);
    motions
        .iter()
        .zip(requests)
        .enumerate()
        .map(|(i, (motion, request))| {
            let planned = torques.get(i).map(Vec::as_slice);
            let torque = torque_binding(cell, motion, request, planned);
            let reaches_velocity = match &request.law {
                TimeLaw::BangZeroBang(law) => law.cruise_time > 0.0,
                _ => true,
            };
            let quantities = [
                JointQuantity::Acceleration,
                JointQuantity::Velocity,
                JointQuantity::Deceleration,
            ];
            let settings: Vec<Binding> = quantities
                .iter()
                .enumerate()
                .map(|(s, quantity)| {
                    let p = 3 * i + s;
                    let (x, lower, upper) = (parameters[p], scales.lower[p], scales.upper[p]);
                    if *quantity == JointQuantity::Velocity && !reaches_velocity {
                        Binding::None
                    } else if x >= upper * (1.0 - SCALE_BINDING_TOLERANCE) {
                        if scales.upper_is_joint_limit[p] {
                            let limits = cell.limits();
                            let joint = limiting_joint(motion, |k| match quantity {
                                JointQuantity::Velocity => limits[k].velocity,
                                JointQuantity::Deceleration => limits[k].braking(),
                                _ => limits[k].acceleration,
                            });
                            Binding::JointLimit {
                                quantity: *quantity,
                                joint,
                            }
                        } else {
                            Binding::UserBound {
                                bound: ScaleBound::MaxScale,
                                scale: upper,
                            }
                        }
                    } else if x <= lower * (1.0 + SCALE_BINDING_TOLERANCE) {
                        Binding::UserBound {
                            bound: ScaleBound::MinScale,
                            scale: lower,
                        }
                    } else {
                        torque.or(thermal).unwrap_or(Binding::None)
                    }
                })
                .collect();
            let binding = settings
                .iter()
                .copied()
                .min_by_key(Binding::rank)
                .unwrap_or(Binding::None);
            MotionBinding {
                motion: i,
                binding,
                settings: Some(SettingBindings {
                    acceleration: settings[0],
                    velocity: settings[1],
                    deceleration: settings[2],
                }),
            }
        })
        .collect()
}

/// The binding of each spline motion of a cycle.
pub(crate) fn spline_bindings(
    cell: &CellModel,
    motions: &[PreparedMotion],
    requests: &[MotionRequest],
    constraints: &[f64],
) -> Vec<MotionBinding> {
    let thermal = thermal_binding(constraints);
    motions
        .iter()
        .zip(requests)
        .enumerate()
        .map(|(i, (motion, request))| {
            let binding = thermal
                .or_else(|| {
                    limit_binding(
                        cell,
                        motion,
                        request,
                        &[
                            JointQuantity::Velocity,
                            JointQuantity::Acceleration,
                            JointQuantity::Torque,
                        ],
                    )
                })
                .unwrap_or(Binding::None);
            MotionBinding {
                motion: i,
                binding,
                settings: None,
            }
        })
        .collect()
}
