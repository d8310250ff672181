//! A simulated robot cell: runs a [`CycleRequest`] with the "true" dynamics and returns the
//! [`Measurement`] a PLC gateway would post.
//!
//! The true robot is the cell's model with an optional perturbation the service does not know:
//! a load factor κ on the rigid-body torques (payload: inertia, Coriolis and gravity terms of
//! eq. 23 × κ), a friction factor on F_v and F_s, extra dwell per motion and a PLC wait per
//! cycle, jitter on that wait (cycle time), Gaussian sensor noise on torque [N·m] and velocity
//! [rad/s] samples, and aborted cycles. Each motion follows the request's time law λ(t) along
//! its straight path; between motions the robot rests at the end position, holding gravity.
//!
//! The cycle time is t_c = Σ_i (d_i + dwell_i + extra_i) + wait. The measurement is either
//! - traces sampled every `sample_period_s` from 0 to t_c (the last sample at t_c), or
//! - mean squares I_k = (1/t_c)∫Γ_k² dt, V_k = (1/t_c)∫q̇_k² dt, integrated exactly per piece
//!   (Gauss–Legendre per smooth piece of the law, as the profile module does) plus, with sensor
//!   noise, the contribution of the noise of N = t_c/period samples averaged by the gateway:
//!   (1/N)Σ e_i² + 2·√I·(1/N)Σ e'_i, the second term having the variance of (2/N)Σ x_i e_i.
//!
//! With no perturbation the mean squares equal the model's prediction exactly.
//! All randomness comes from a SplitMix64 generator seeded by the caller (Steele, Lea, Flood,
//! "Fast splittable pseudorandom number generators", OOPSLA 2014), normal deviates by
//! Box–Muller; nothing depends on a clock.

use std::sync::Arc;

use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::{Friction, LinearPath, ReducedPath, RobotDynamics, SampledTrace, ThermalModel};
use crate::profile::Profile;
use crate::session::{CellModel, CycleRequest, MeasuredDuty, Measurement};

/// Why a simulation could not run; messages name the field.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SimError {
    /// A perturbation value is outside its range.
    #[error("{field}: {reason}")]
    InvalidPerturbation {
        /// Path of the field (`extra_dwell_s[2]`).
        field: String,
        /// What is wrong, with the value.
        reason: String,
    },
    /// The request does not fit the cell.
    #[error("{field}: {reason}")]
    InvalidRequest {
        /// Path of the field (`motions[1].start`).
        field: String,
        /// What is wrong, with the value.
        reason: String,
    },
}

/// What the true cell does that the model does not say. `Default` is no perturbation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Perturbation {
    /// Factor on the rigid-body torques, inertia and gravity (a payload) [-]; 1 for none.
    pub load_factor: f64,
    /// Factor on the viscous and Coulomb friction [-]; 1 for none.
    pub friction_factor: f64,
    /// Extra rest after each motion, beyond the task's dwell; empty for none [s].
    pub extra_dwell_s: Vec<f64>,
    /// PLC wait at the end of every cycle [s].
    pub plc_wait_s: f64,
    /// Standard deviation of the PLC wait, truncated at 0 (cycle-time jitter) [s].
    pub cycle_time_jitter_s: f64,
    /// Standard deviation of the torque sensor noise per sample [N·m].
    pub torque_noise_std: f64,
    /// Standard deviation of the velocity sensor noise per sample [rad/s].
    pub velocity_noise_std: f64,
    /// Probability that a cycle is aborted [-].
    pub abort_probability: f64,
}

impl Default for Perturbation {
    fn default() -> Self {
        Self {
            load_factor: 1.0,
            friction_factor: 1.0,
            extra_dwell_s: Vec::new(),
            plc_wait_s: 0.0,
            cycle_time_jitter_s: 0.0,
            torque_noise_std: 0.0,
            velocity_noise_std: 0.0,
            abort_probability: 0.0,
        }
    }
}

impl Perturbation {
    fn validate(&self) -> Result<(), SimError> {
        let check = |field: String, v: f64, positive: bool| {
            let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
            if ok {
                Ok(())
            } else {
                Err(SimError::InvalidPerturbation {
                    reason: format!(
                        "{v} must be finite and {}",
                        if positive { "> 0" } else { ">= 0" }
                    ),
                    field,
                })
            }
        };
        check("load_factor".into(), self.load_factor, true)?;
        check("friction_factor".into(), self.friction_factor, false)?;
        for (i, d) in self.extra_dwell_s.iter().enumerate() {
            check(format!("extra_dwell_s[{i}]"), *d, false)?;
        }
        check("plc_wait_s".into(), self.plc_wait_s, false)?;
        check(
            "cycle_time_jitter_s".into(),
            self.cycle_time_jitter_s,
            false,
        )?;
        check("torque_noise_std".into(), self.torque_noise_std, false)?;
        check("velocity_noise_std".into(), self.velocity_noise_std, false)?;
        check("abort_probability".into(), self.abort_probability, false)?;
        if self.abort_probability >= 1.0 {
            return Err(SimError::InvalidPerturbation {
                field: "abort_probability".into(),
                reason: format!("{} must be < 1", self.abort_probability),
            });
        }
        Ok(())
    }
}

/// What the simulated gateway posts.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum SimOutput {
    /// Raw traces at this sample period [s].
    Traces {
        /// Sample period [s].
        sample_period_s: f64,
    },
    /// Mean squares per axis, as a gateway averaging at this sample period [s] computes them.
    MeanSquares {
        /// Sample period [s], only used for the averaging of sensor noise.
        sample_period_s: f64,
    },
}

/// SplitMix64: a small, fast, seeded generator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SplitMix64 {
    state: u64,
}

impl SplitMix64 {
    /// A generator from `seed`.
    pub fn new(seed: u64) -> Self {
        Self { state: seed }
    }

    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.state = self.state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// Uniform deviate in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Standard normal deviate (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 1.0 - self.uniform();
        let u2 = self.uniform();
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
}

/// The true robot: the model with its rigid-body torques and friction scaled.
struct TrueRobot {
    model: Arc<dyn RobotDynamics>,
    load_factor: f64,
    friction: Friction,
}

impl RobotDynamics for TrueRobot {
    fn axes(&self) -> usize {
        self.model.axes()
    }

    fn rigid_torque(
        &self,
        q: &DVector<f64>,
        qd: &DVector<f64>,
        qdd: &DVector<f64>,
        with_gravity: bool,
    ) -> DVector<f64> {
        self.model.rigid_torque(q, qd, qdd, with_gravity) * self.load_factor
    }

    fn friction(&self) -> &Friction {
        &self.friction
    }
}

/// One piece of a cycle: a motion, or a rest at a position.
enum Piece {
    Motion {
        path: ReducedPath<Arc<TrueRobot>, LinearPath>,
        profile: Profile,
    },
    Rest {
        torque: DVector<f64>,
        duration: f64,
    },
}

impl Piece {
    fn duration(&self) -> f64 {
        match self {
            Self::Motion { profile, .. } => profile.duration(),
            Self::Rest { duration, .. } => *duration,
        }
    }
}

/// A simulated robot cell with its own seeded randomness.
pub struct SimulatedCell {
    robot: Arc<TrueRobot>,
    thermal: ThermalModel,
    perturbation: Perturbation,
    output: SimOutput,
    rng: SplitMix64,
}

impl SimulatedCell {
    /// A cell whose true dynamics are `cell`'s model under `perturbation`, posting `output`,
    /// with randomness from `seed`.
    pub fn new(
        cell: &CellModel,
        perturbation: Perturbation,
        output: SimOutput,
        seed: u64,
    ) -> Result<Self, SimError> {
        perturbation.validate()?;
        let period = match output {
            SimOutput::Traces { sample_period_s } | SimOutput::MeanSquares { sample_period_s } => {
                sample_period_s
            }
        };
        if !(period.is_finite() && period > 0.0) {
            return Err(SimError::InvalidPerturbation {
                field: "output.sample_period_s".into(),
                reason: format!("{period} s must be finite and > 0"),
            });
        }
        let model = cell.robot().clone();
        let friction = Friction {
            viscous: &model.friction().viscous * perturbation.friction_factor,
            coulomb: &model.friction().coulomb * perturbation.friction_factor,
        };
        let robot = Arc::new(TrueRobot {
            model,
            load_factor: perturbation.load_factor,
            friction,
        });
        Ok(Self {
            robot,
            thermal: cell.thermal().clone(),
            perturbation,
            output,
            rng: SplitMix64::new(seed),
        })
    }

    /// Runs the cycle and returns what the gateway posts.
    pub fn run(&mut self, request: &CycleRequest) -> Result<Measurement, SimError> {
        let pieces = self.pieces(request)?;
        if self.perturbation.abort_probability > 0.0
            && self.rng.uniform() < self.perturbation.abort_probability
        {
            return Ok(Measurement::Aborted {
                cycle: request.cycle,
                reason: "simulated safety stop".into(),
                motor_temperature_c: None,
            });
        }
        let cycle_time: f64 = pieces.iter().map(Piece::duration).sum();
        let duty = match self.output {
            SimOutput::MeanSquares { sample_period_s } => {
                self.mean_squares(&pieces, cycle_time, sample_period_s)
            }
            SimOutput::Traces { sample_period_s } => {
                MeasuredDuty::Traces(self.traces(&pieces, cycle_time, sample_period_s))
            }
        };
        Ok(Measurement::Completed {
            cycle: request.cycle,
            cycle_time_s: cycle_time,
            duty,
            motor_temperature_c: None,
        })
    }

    /// The thermal model of the cell.
    pub fn thermal(&self) -> &ThermalModel {
        &self.thermal
    }

    /// Motions and rests of the cycle, with the unknown waits and the jitter drawn.
    fn pieces(&mut self, request: &CycleRequest) -> Result<Vec<Piece>, SimError> {
        let axes = self.robot.axes();
        let mut pieces = Vec::with_capacity(2 * request.motions.len() + 1);
        let mut last_end = None;
        for (i, motion) in request.motions.iter().enumerate() {
            for (side, q) in [("start", &motion.start), ("end", &motion.end)] {
                if q.len() != axes {
                    return Err(SimError::InvalidRequest {
                        field: format!("motions[{i}].{side}"),
                        reason: format!("has {} positions, the cell has {axes} axes", q.len()),
                    });
                }
            }
            let invalid = |e: crate::model::ModelError| SimError::InvalidRequest {
                field: format!("motions[{i}].{}", e.field()),
                reason: e.to_string(),
            };
            let path = LinearPath::new(
                DVector::from_column_slice(&motion.start),
                DVector::from_column_slice(&motion.end),
            )
            .map_err(invalid)?;
            let path = ReducedPath::new(self.robot.clone(), path).map_err(invalid)?;
            let profile = Profile {
                active_limit: crate::profile::ActiveLimit::None,
                law: motion.law.clone(),
            };
            let duration = profile.duration();
            if !(duration.is_finite() && duration > 0.0) {
                return Err(SimError::InvalidRequest {
                    field: format!("motions[{i}].law"),
                    reason: format!("duration {duration} s must be finite and > 0"),
                });
            }
            pieces.push(Piece::Motion { path, profile });
            let rest = motion.dwell_s
                + self
                    .perturbation
                    .extra_dwell_s
                    .get(i)
                    .copied()
                    .unwrap_or(0.0);
            let end = DVector::from_column_slice(&motion.end);
            if rest > 0.0 {
                pieces.push(Piece::Rest {
                    torque: self.rest_torque(&end),
                    duration: rest,
                });
            }
            last_end = Some(end);
        }
        let jitter = self.perturbation.cycle_time_jitter_s * self.rng.normal();
        let wait = (self.perturbation.plc_wait_s + jitter).max(0.0);
        if wait > 0.0 {
            let end = last_end.unwrap_or_else(|| DVector::zeros(axes));
            pieces.push(Piece::Rest {
                torque: self.rest_torque(&end),
                duration: wait,
            });
        }
        Ok(pieces)
    }

    /// Torque held at rest at `q`: gravity only (Coulomb friction is 0 at rest, eq. 8).
    fn rest_torque(&self, q: &DVector<f64>) -> DVector<f64> {
        let zero = DVector::zeros(q.len());
        self.robot.rigid_torque(q, &zero, &zero, true)
    }

    fn mean_squares(&mut self, pieces: &[Piece], cycle_time: f64, period: f64) -> MeasuredDuty {
        let axes = self.robot.axes();
        let mut torque = DVector::zeros(axes);
        let mut velocity = DVector::zeros(axes);
        for piece in pieces {
            match piece {
                Piece::Motion { path, profile } => {
                    let (t, v) = profile.thermal_integrals(path);
                    torque += t;
                    velocity += v;
                }
                Piece::Rest {
                    torque: hold,
                    duration,
                } => {
                    torque += hold.map(|x| x * x) * *duration;
                }
            }
        }
        let mut mean_sq_torque: Vec<f64> = (torque / cycle_time).iter().copied().collect();
        let mut mean_sq_velocity: Vec<f64> = (velocity / cycle_time).iter().copied().collect();
        let samples = ((cycle_time / period).round() as usize).max(1);
        for (values, std) in [
            (&mut mean_sq_torque, self.perturbation.torque_noise_std),
            (&mut mean_sq_velocity, self.perturbation.velocity_noise_std),
        ] {
            if std == 0.0 {
                continue;
            }
            for value in values.iter_mut() {
                let (mut squares, mut plain) = (0.0, 0.0);
                for _ in 0..samples {
                    let e = std * self.rng.normal();
                    squares += e * e;
                    plain += std * self.rng.normal();
                }
                let n = samples as f64;
                *value = (*value + squares / n + 2.0 * value.sqrt() * plain / n).max(0.0);
            }
        }
        MeasuredDuty::MeanSquares {
            mean_sq_torque,
            mean_sq_velocity,
        }
    }

    fn traces(&mut self, pieces: &[Piece], cycle_time: f64, period: f64) -> SampledTrace {
        let axes = self.robot.axes();
        let mut timestamps = Vec::new();
        let mut k = 0usize;
        loop {
            let t = k as f64 * period;
            // A sample closer to t_c than a thousandth of the period is the end sample.
            if t >= cycle_time - 1e-3 * period {
                break;
            }
            timestamps.push(t);
            k += 1;
        }
        timestamps.push(cycle_time);
        let mut torque = vec![Vec::with_capacity(timestamps.len()); axes];
        let mut velocity = vec![Vec::with_capacity(timestamps.len()); axes];
        let mut piece = 0usize;
        let mut piece_start = 0.0;
        for &t in &timestamps {
            while piece + 1 < pieces.len() && t >= piece_start + pieces[piece].duration() {
                piece_start += pieces[piece].duration();
                piece += 1;
            }
            let (tau, qd) = match &pieces[piece] {
                Piece::Motion { path, profile } => {
                    let state = profile.joint_state(path, t - piece_start);
                    (state.torque, state.velocity)
                }
                Piece::Rest { torque, .. } => (torque.iter().copied().collect(), vec![0.0; axes]),
            };
            for a in 0..axes {
                let noise_t = self.perturbation.torque_noise_std;
                let noise_v = self.perturbation.velocity_noise_std;
                let et = if noise_t > 0.0 {
                    noise_t * self.rng.normal()
                } else {
                    0.0
                };
                let ev = if noise_v > 0.0 {
                    noise_v * self.rng.normal()
                } else {
                    0.0
                };
                torque[a].push(tau[a] + et);
                velocity[a].push(qd[a] + ev);
            }
        }
        SampledTrace {
            timestamps,
            torque,
            velocity,
        }
    }
}
