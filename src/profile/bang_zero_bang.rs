//! BANG-zero-BANG time law (§4.1, Fig. 4): constant path acceleration a up to the cruise
//! speed v, cruise, constant deceleration d down to rest, covering λ from 0 to 1.
//!
//! With v² (1/(2a) + 1/(2d)) ≤ 1 the phases last v/a, (1 − v²/(2a) − v²/(2d))/v and v/d;
//! otherwise the profile is triangular with peak speed √(2ad/(a + d)). Limits are given along
//! the abscissa λ [1/s, 1/s²], as joint limits, or as percentages of nominal joint limits. For
//! joint limits the most limiting joint decides: along a straight path the λ-limits are
//! min_k limit_k/|Δq_k|; along a curved path the same ratio with the largest |Q'_k(λ)| over
//! [`PATH_SCAN_SAMPLES`] abscissae, shrunk until the dense check of q̇ and q̈ holds.

use nalgebra::DVector;
use serde::{Deserialize, Serialize};

use super::error::{ProfileError, positive, shape};
use super::law::{ActiveLimit, LimitSet, PathState, Profile, TimeLaw, excesses};
use super::peaks::{JointLimitMode, JointPeaks};
use crate::model::{GeometricPath, JointLimits, PathDynamics};

/// Abscissae scanned for the largest |Q'_k| when converting joint limits to path limits.
pub const PATH_SCAN_SAMPLES: usize = 64;
/// Factor applied to all path limits when a curved path violates a joint limit.
const CURVED_PATH_SHRINK: f64 = 0.95;
/// Most shrink steps before a curved path is declared out of reach of the joint limits.
const CURVED_PATH_MAX_SHRINKS: usize = 200;

/// A BANG-zero-BANG time law along λ ∈ [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BangZeroBang {
    /// Path acceleration of the first phase [1/s²].
    pub acceleration: f64,
    /// Path deceleration of the last phase, > 0 [1/s²].
    pub deceleration: f64,
    /// Speed reached, the cruise speed unless the profile is triangular [1/s].
    pub peak_speed: f64,
    /// Duration of the acceleration phase [s].
    pub accel_time: f64,
    /// Duration of the cruise phase, 0 for a triangular profile [s].
    pub cruise_time: f64,
    /// Duration of the deceleration phase [s].
    pub decel_time: f64,
}

impl BangZeroBang {
    /// Fastest law under a path speed limit [1/s], acceleration and deceleration [1/s²].
    pub fn new(max_speed: f64, acceleration: f64, deceleration: f64) -> Result<Self, ProfileError> {
        positive("velocity", max_speed)?;
        positive("acceleration", acceleration)?;
        positive("deceleration", deceleration)?;
        let ramps = max_speed * max_speed * (0.5 / acceleration + 0.5 / deceleration);
        let (peak, cruise) = if ramps <= 1.0 {
            (max_speed, (1.0 - ramps) / max_speed)
        } else {
            (
                (2.0 * acceleration * deceleration / (acceleration + deceleration)).sqrt(),
                0.0,
            )
        };
        Ok(Self {
            acceleration,
            deceleration,
            peak_speed: peak,
            accel_time: peak / acceleration,
            cruise_time: cruise,
            decel_time: peak / deceleration,
        })
    }

    /// The same law run `factor` times slower (all durations × factor) [-].
    pub fn stretched(&self, factor: f64) -> Result<Self, ProfileError> {
        positive("stretch factor", factor)?;
        Ok(Self {
            acceleration: self.acceleration / (factor * factor),
            deceleration: self.deceleration / (factor * factor),
            peak_speed: self.peak_speed / factor,
            accel_time: self.accel_time * factor,
            cruise_time: self.cruise_time * factor,
            decel_time: self.decel_time * factor,
        })
    }

    /// Duration [s].
    pub fn duration(&self) -> f64 {
        self.accel_time + self.cruise_time + self.decel_time
    }

    /// The limit that shapes the law: velocity when it cruises, acceleration otherwise.
    pub fn active_limit(&self) -> ActiveLimit {
        if self.cruise_time > 0.0 {
            ActiveLimit::Velocity
        } else {
            ActiveLimit::Acceleration
        }
    }

    /// λ, λ̇, λ̈ at `t` in [0, t_f], closed form; a phase boundary belongs to the later phase.
    pub fn state(&self, t: f64) -> PathState {
        let t1 = self.accel_time;
        let t2 = t1 + self.cruise_time;
        let v = self.peak_speed;
        let lambda1 = 0.5 * v * t1;
        if t < t1 {
            PathState {
                position: 0.5 * self.acceleration * t * t,
                speed: self.acceleration * t,
                acceleration: self.acceleration,
            }
        } else if t < t2 {
            PathState {
                position: lambda1 + v * (t - t1),
                speed: v,
                acceleration: 0.0,
            }
        } else {
            // Measured back from the end so that λ(t_f) = 1 holds to rounding.
            let remaining = (self.duration() - t).max(0.0);
            PathState {
                position: 1.0 - 0.5 * self.deceleration * remaining * remaining,
                speed: self.deceleration * remaining,
                acceleration: -self.deceleration,
            }
        }
    }

    /// λ, λ̇, λ̈ at `t` by the formula of `phase` (0 accelerate, 1 cruise, 2 decelerate), so
    /// that a phase's state at its own end is seen (the law jumps in λ̈ there).
    pub fn phase_state(&self, phase: usize, t: f64) -> PathState {
        let v = self.peak_speed;
        match phase {
            0 => PathState {
                position: 0.5 * self.acceleration * t * t,
                speed: self.acceleration * t,
                acceleration: self.acceleration,
            },
            1 => PathState {
                position: 0.5 * v * self.accel_time + v * (t - self.accel_time),
                speed: v,
                acceleration: 0.0,
            },
            _ => {
                let remaining = (self.duration() - t).max(0.0);
                PathState {
                    position: 1.0 - 0.5 * self.deceleration * remaining * remaining,
                    speed: self.deceleration * remaining,
                    acceleration: -self.deceleration,
                }
            }
        }
    }

    /// The phase (0, 1, 2) that holds time `t`, a boundary belonging to the later phase.
    pub(crate) fn phase_at(&self, t: f64) -> usize {
        if t < self.accel_time {
            0
        } else if t < self.accel_time + self.cruise_time {
            1
        } else {
            2
        }
    }

    /// Phase boundaries [s], 0 and t_f included, zero-length phases dropped.
    pub fn breakpoints(&self) -> Vec<f64> {
        let (times, count) = self.breakpoint_array();
        times[..count].to_vec()
    }

    /// [`Self::breakpoints`] without allocating: the first `count` entries of the array.
    pub(crate) fn breakpoint_array(&self) -> ([f64; 4], usize) {
        let mut out = [0.0; 4];
        let mut count = 1;
        for t in [
            self.accel_time,
            self.accel_time + self.cruise_time,
            self.duration(),
        ] {
            if t > out[count - 1] {
                out[count] = t;
                count += 1;
            }
        }
        (out, count)
    }

    /// Time [s] at which the law reaches abscissa `s` ∈ [0, 1] (inverse of λ(t)).
    pub fn time_at(&self, s: f64) -> f64 {
        let s = s.clamp(0.0, 1.0);
        let v = self.peak_speed;
        let lambda1 = 0.5 * v * self.accel_time;
        let lambda2 = lambda1 + v * self.cruise_time;
        if s <= lambda1 {
            (2.0 * s / self.acceleration).sqrt()
        } else if s <= lambda2 {
            self.accel_time + (s - lambda1) / v
        } else {
            self.duration() - (2.0 * (1.0 - s) / self.deceleration).sqrt()
        }
    }
}

/// How the limits of a BANG-zero-BANG profile are given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BangZeroBangLimits {
    /// Along the path abscissa λ.
    Path {
        /// Largest path speed [1/s].
        velocity: f64,
        /// Path acceleration [1/s²].
        acceleration: f64,
        /// Path deceleration, > 0 [1/s²].
        deceleration: f64,
    },
    /// Per joint; the most limiting joint decides.
    Joint {
        /// Joint speed limits [rad/s].
        velocity: Vec<f64>,
        /// Joint acceleration limits [rad/s²].
        acceleration: Vec<f64>,
        /// Joint deceleration limits [rad/s²].
        deceleration: Vec<f64>,
    },
    /// As percentages of the nominal joint limits, the way robot controllers take them.
    Percent {
        /// Acceleration, percent of the nominal joint acceleration, in (0, 100] [%].
        acceleration_pct: f64,
        /// Velocity, percent of the nominal joint velocity, in (0, 100] [%].
        velocity_pct: f64,
        /// Deceleration, percent of the nominal joint acceleration, in (0, 100] [%].
        deceleration_pct: f64,
    },
}

/// Joint-space limits a BANG-zero-BANG profile is built from, per axis.
struct JointCaps {
    velocity: DVector<f64>,
    acceleration: DVector<f64>,
    deceleration: DVector<f64>,
}

/// BANG-zero-BANG profile along `dynamics`' path; `nominal` (one per joint, may be empty for
/// [`BangZeroBangLimits::Path`]) are the cell's joint limits, used by the percentage form and
/// enforced: velocity, acceleration and torque (exact peaks, Coulomb friction at 0⁺ and t_f⁻).
/// A law over one of them is [`ProfileError::LimitExceeded`] naming it.
pub fn bang_zero_bang(
    dynamics: &dyn PathDynamics,
    nominal: &[JointLimits],
    limits: &BangZeroBangLimits,
) -> Result<Profile, ProfileError> {
    bang_zero_bang_with(dynamics, nominal, limits, JointLimitMode::Enforce)
}

/// [`bang_zero_bang`], the cell's joint limits `nominal` enforced or not as `mode` says.
pub fn bang_zero_bang_with(
    dynamics: &dyn PathDynamics,
    nominal: &[JointLimits],
    limits: &BangZeroBangLimits,
    mode: JointLimitMode,
) -> Result<Profile, ProfileError> {
    bang_zero_bang_and_peaks(dynamics, nominal, limits, mode).map(|(profile, _)| profile)
}

/// [`bang_zero_bang_with`] and the joint peaks of the profile, those its verification computed
/// (the same as [`Profile::joint_peaks`], computed once).
pub(crate) fn bang_zero_bang_and_peaks(
    dynamics: &dyn PathDynamics,
    nominal: &[JointLimits],
    limits: &BangZeroBangLimits,
    mode: JointLimitMode,
) -> Result<(Profile, JointPeaks), ProfileError> {
    let (profile, peaks) = unchecked(dynamics, nominal, limits)?;
    if mode == JointLimitMode::Enforce && !nominal.is_empty() {
        shape("nominal_limits", dynamics.axes(), nominal.len())?;
        if let Some(excess) = excesses(&peaks, nominal).first() {
            return Err(ProfileError::LimitExceeded {
                excess: *excess,
                advice: "lower the BANG-zero-BANG limits of generator.limits".into(),
            });
        }
    }
    Ok((profile, peaks))
}

/// The profile of `limits`, verified against the limits it was built from only, and the joint
/// peaks that verification computed.
fn unchecked(
    dynamics: &dyn PathDynamics,
    nominal: &[JointLimits],
    limits: &BangZeroBangLimits,
) -> Result<(Profile, JointPeaks), ProfileError> {
    let axes = dynamics.axes();
    let caps = match limits {
        BangZeroBangLimits::Path {
            velocity,
            acceleration,
            deceleration,
        } => {
            let law = BangZeroBang::new(*velocity, *acceleration, *deceleration)?;
            let profile = Profile {
                active_limit: law.active_limit(),
                law: TimeLaw::BangZeroBang(law),
            };
            let peaks = profile.verify_limits(dynamics, &LimitSet::default())?;
            return Ok((profile, peaks));
        }
        BangZeroBangLimits::Joint {
            velocity,
            acceleration,
            deceleration,
        } => {
            shape("limits.velocity", axes, velocity.len())?;
            shape("limits.acceleration", axes, acceleration.len())?;
            shape("limits.deceleration", axes, deceleration.len())?;
            for k in 0..axes {
                positive(format!("limits.velocity[{k}]"), velocity[k])?;
                positive(format!("limits.acceleration[{k}]"), acceleration[k])?;
                positive(format!("limits.deceleration[{k}]"), deceleration[k])?;
            }
            JointCaps {
                velocity: DVector::from_column_slice(velocity),
                acceleration: DVector::from_column_slice(acceleration),
                deceleration: DVector::from_column_slice(deceleration),
            }
        }
        BangZeroBangLimits::Percent {
            acceleration_pct,
            velocity_pct,
            deceleration_pct,
        } => {
            shape("nominal_limits", axes, nominal.len())?;
            for (name, pct) in [
                ("limits.acceleration_pct", *acceleration_pct),
                ("limits.velocity_pct", *velocity_pct),
                ("limits.deceleration_pct", *deceleration_pct),
            ] {
                if !(pct.is_finite() && pct > 0.0 && pct <= 100.0) {
                    return Err(ProfileError::OutOfRange {
                        field: name.into(),
                        value: pct,
                        requirement: "must be in (0, 100]",
                    });
                }
            }
            for (k, joint) in nominal.iter().enumerate() {
                joint.validate(&format!("nominal_limits[{k}]"))?;
            }
            JointCaps {
                velocity: DVector::from_fn(axes, |k, _| nominal[k].velocity * velocity_pct / 100.0),
                acceleration: DVector::from_fn(axes, |k, _| {
                    nominal[k].acceleration * acceleration_pct / 100.0
                }),
                deceleration: DVector::from_fn(axes, |k, _| {
                    nominal[k].braking() * deceleration_pct / 100.0
                }),
            }
        }
    };
    from_joint_caps(dynamics, &caps)
}

fn from_joint_caps(
    dynamics: &dyn PathDynamics,
    caps: &JointCaps,
) -> Result<(Profile, JointPeaks), ProfileError> {
    let path = dynamics.path();
    let reach = largest_tangent(path);
    let axes = dynamics.axes();
    let mut speed = f64::INFINITY;
    let mut accel = f64::INFINITY;
    let mut decel = f64::INFINITY;
    for k in 0..axes {
        if reach[k] > 0.0 {
            speed = speed.min(caps.velocity[k] / reach[k]);
            accel = accel.min(caps.acceleration[k] / reach[k]);
            decel = decel.min(caps.deceleration[k] / reach[k]);
        }
    }
    if !speed.is_finite() {
        return Err(ProfileError::Invalid {
            field: "path".into(),
            reason: "the path does not move any joint".into(),
        });
    }
    let checks = LimitSet {
        velocity: Some(caps.velocity.clone()),
        acceleration: Some(caps.acceleration.clone()),
        deceleration: Some(caps.deceleration.clone()),
        torque: None,
        position: None,
    };
    let mut last_err = None;
    for _ in 0..CURVED_PATH_MAX_SHRINKS {
        let law = BangZeroBang::new(speed, accel, decel)?;
        let profile = Profile {
            active_limit: law.active_limit(),
            law: TimeLaw::BangZeroBang(law),
        };
        // The limits only: the thermal integrals of a full verification are not used here.
        match profile.verify_limits(dynamics, &checks) {
            Ok(peaks) => return Ok((profile, peaks)),
            Err(err) => last_err = Some(err),
        }
        // Q''λ̇² adds to the joint acceleration on a curved path; shrinking the speed by s and
        // the accelerations by s² scales that term by s², so the loop ends.
        speed *= CURVED_PATH_SHRINK;
        accel *= CURVED_PATH_SHRINK * CURVED_PATH_SHRINK;
        decel *= CURVED_PATH_SHRINK * CURVED_PATH_SHRINK;
    }
    Err(last_err.unwrap_or_else(|| ProfileError::Invalid {
        field: "path".into(),
        reason: "no BANG-zero-BANG profile respects the joint limits".into(),
    }))
}

/// Largest |Q'_k(λ)| per joint over the scanned abscissae [rad].
pub(crate) fn largest_tangent(path: &dyn GeometricPath) -> DVector<f64> {
    let mut reach = DVector::zeros(path.axes());
    for i in 0..=PATH_SCAN_SAMPLES {
        let tangent = path.first_derivative(i as f64 / PATH_SCAN_SAMPLES as f64);
        reach = reach.zip_map(&tangent, |r: f64, t: f64| r.max(t.abs()));
    }
    reach
}
