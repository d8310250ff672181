//! A simulated robot cell: runs a [`CycleRequest`] with the "true" dynamics and returns the
//! [`Measurement`] a PLC gateway would post. It serves as the truth in tests, benches, the demo
//! and `cycletune sim`, so it computes its physics on its own, not through the service's profile
//! code: a wrong law there would otherwise be copied here and never caught.
//!
//! **Motions.** Each motion i of the request runs its time law λ(t) on [0, d_i] along the
//! straight joint-space line from `start` to `end`. The sim reads λ, λ̇, λ̈ off the law's data
//! fields itself (`law.rs`: BANG-zero-BANG phases, the cubic pieces of eq. 33 between knot times,
//! the closed form of eq. 21–22), with its own smooth segments (phases, knot intervals, the
//! boundary layers of the analytic law). With Δq = end − start:
//! q = start + λΔq, q̇ = λ̇Δq, q̈ = λ̈Δq, and the true torque is
//! Γ = κ·Γ_rigid(q, q̇, q̈) + φ·(F_v∘q̇ + F_s∘sign(q̇)), sign(0) = 0 (eq. 8 and 23),
//! with Γ_rigid the cell's inverse dynamics (gravity included), κ the load factor and φ the
//! friction factor. After a motion the robot rests at its end for the task's dwell plus the
//! extra dwell, holding κ·G(q) (Coulomb friction is 0 at rest); after the last, for the PLC wait.
//!
//! **Cycle time.** t_c = Σ_i (d_i + dwell_i + extra_i) + wait, with
//! wait = max(0, `plc_wait_s` + `cycle_time_jitter_s`·ξ), ξ ~ N(0, 1).
//!
//! **True mean squares.** I_k = (1/t_c)∫Γ_k² dt and V_k = (1/t_c)∫q̇_k² dt, integrated per smooth
//! segment by the sim's own adaptive Gauss–Kronrod quadrature (`quadrature.rs`, relative
//! tolerance 1e-10 per axis, interval and depth limits); rests add Γ_hold²·duration. With no
//! perturbation they equal the model's prediction (`Profile::thermal_integrals`), computed
//! independently. [`SimulatedCell::true_mean_squares`] and [`SimulatedCell::true_temperature`]
//! (eq. 1: T_j = T_amb + γ_j + Σ_k A_jk I_k + B_jk V_k) give them for a cycle at wait =
//! `plc_wait_s`, with no jitter, gain error, noise or abort, and draw no randomness.
//!
//! **Measurement.** Every measured torque of a cycle is (1 + g)·Γ + e, g ~ N(0,
//! `torque_gain_error`) drawn once per cycle (a calibration error or a load that varies from cycle
//! to cycle), e per sample ~ N(0, σ_k) with σ_k² = `torque_noise_std`² +
//! (`torque_noise_relative`·√I_k)², I_k the true mean square of the cycle; every measured
//! velocity is q̇ + e_v, e_v ~ N(0, `velocity_noise_std`). The gateway posts either
//! - traces sampled every `sample_period_s` from 0 to t_c (the last sample at t_c; a sample on a
//!   piece boundary belongs to the later piece), or
//! - mean squares (1 + g)²I_k plus the effect of the noise of the N = t_c/period samples the
//!   gateway averages: (1/N)Σe_i² + 2(1 + g)√I_k·(1/N)Σe'_i, the second term having the variance
//!   of (2/N)Σ(1 + g)Γ_i e_i; V_k likewise with e_v and no gain. A cycle may be aborted instead.
//!
//! **Randomness.** All of it comes from a SplitMix64 generator seeded by the caller (Steele, Lea,
//! Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014), normal deviates by
//! Box–Muller; nothing depends on a clock. Per cycle, in this order: one normal for the wait
//! jitter (drawn even for a jitter of 0, so that setting one does not shift the other draws); one
//! uniform for the abort if `abort_probability` > 0 (an aborted cycle draws nothing more); one
//! normal for the gain if `torque_gain_error` > 0; then the noise. Mean squares: for each axis
//! whose σ_k > 0, 2N normals (e_i, e'_i alternating), then the same for each velocity axis if
//! `velocity_noise_std` > 0. Traces: per sample, per axis, one torque normal if σ_k > 0 then one
//! velocity normal if `velocity_noise_std` > 0. A request that does not fit the cell is an error
//! before any draw.

mod law;
mod quadrature;

use std::sync::Arc;

use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use thiserror::Error;

use crate::model::{RobotDynamics, SampledTrace, ThermalModel};
use crate::session::{CellModel, CycleRequest, MeasuredDuty, Measurement};
use law::{LawPoint, MotionLaw};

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
    /// Standard deviation of the torque sensor noise per sample, as a fraction of the axis's
    /// true RMS torque over the cycle, combined with `torque_noise_std` by variances [-].
    pub torque_noise_relative: f64,
    /// Standard deviation of a relative gain error on every measured torque, drawn once per
    /// cycle (calibration error, load varying from cycle to cycle); not part of the truth [-].
    pub torque_gain_error: f64,
    /// Standard deviation of the velocity sensor noise per sample [rad/s].
    pub velocity_noise_std: f64,
    /// Probability that a cycle is aborted [-].
    pub abort_probability: f64,
    /// Thermal time constant of the motors [s]: with it, every measurement carries the motor
    /// temperatures, which move each cycle toward that cycle's stabilized temperature,
    /// T ← T_ss + (T − T_ss)·exp(−t_c/τ); 0 for no readings.
    pub motor_time_constant_s: f64,
    /// Motor temperatures before the first cycle, per thermal point [°C]; empty for ambient.
    pub motor_initial_c: Vec<f64>,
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
            torque_noise_relative: 0.0,
            torque_gain_error: 0.0,
            velocity_noise_std: 0.0,
            abort_probability: 0.0,
            motor_time_constant_s: 0.0,
            motor_initial_c: Vec::new(),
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
        check(
            "torque_noise_relative".into(),
            self.torque_noise_relative,
            false,
        )?;
        check("torque_gain_error".into(), self.torque_gain_error, false)?;
        check("velocity_noise_std".into(), self.velocity_noise_std, false)?;
        check("abort_probability".into(), self.abort_probability, false)?;
        check(
            "motor_time_constant_s".into(),
            self.motor_time_constant_s,
            false,
        )?;
        for (j, t) in self.motor_initial_c.iter().enumerate() {
            if !(t.is_finite() && (-60.0..=400.0).contains(t)) {
                return Err(SimError::InvalidPerturbation {
                    field: format!("motor_initial_c[{j}]"),
                    reason: format!("{t} °C must be in [-60, 400]"),
                });
            }
        }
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

/// What the true robot does over one cycle, free of any measurement error.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrueDuty {
    /// Cycle time t_c, waits included [s].
    pub cycle_time_s: f64,
    /// I_k = (1/t_c)∫Γ_k² dt per axis [N²·m²].
    pub mean_sq_torque: Vec<f64>,
    /// V_k = (1/t_c)∫q̇_k² dt per axis [rad²/s²].
    pub mean_sq_velocity: Vec<f64>,
}

/// Sign of a joint velocity for Coulomb friction, 0 at rest (eq. 8).
fn velocity_sign(v: f64) -> f64 {
    if v > 0.0 {
        1.0
    } else if v < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// The true robot: the cell's inverse dynamics with its rigid-body torques and friction scaled.
struct TrueRobot {
    model: Arc<dyn RobotDynamics>,
    load_factor: f64,
    /// φ·F_v per axis [N·m·s/rad].
    viscous: DVector<f64>,
    /// φ·F_s per axis [N·m].
    coulomb: DVector<f64>,
}

impl TrueRobot {
    fn axes(&self) -> usize {
        self.model.axes()
    }

    /// Γ = κ·Γ_rigid(q, q̇, q̈) + φ·(F_v∘q̇ + F_s∘sign(q̇)) [N·m].
    fn torque(&self, q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
        let rigid = self.model.rigid_torque(q, qd, qdd, true) * self.load_factor;
        DVector::from_fn(q.len(), |k, _| {
            rigid[k] + self.viscous[k] * qd[k] + self.coulomb[k] * velocity_sign(qd[k])
        })
    }

    /// Torque held at rest at `q`: gravity only (Coulomb friction is 0 at rest, eq. 8) [N·m].
    fn holding(&self, q: &DVector<f64>) -> DVector<f64> {
        let zero = DVector::zeros(q.len());
        self.model.rigid_torque(q, &zero, &zero, true) * self.load_factor
    }
}

/// One piece of a cycle: a motion along a straight line, or a rest.
enum Piece {
    Motion {
        /// Start configuration [rad].
        start: DVector<f64>,
        /// Δq = end − start [rad].
        delta: DVector<f64>,
        law: MotionLaw,
        duration: f64,
    },
    Rest {
        torque: DVector<f64>,
        duration: f64,
    },
}

impl Piece {
    fn duration(&self) -> f64 {
        match self {
            Self::Motion { duration, .. } | Self::Rest { duration, .. } => *duration,
        }
    }
}

/// Joint velocity and torque of the true robot at one instant.
struct JointSample {
    velocity: DVector<f64>,
    torque: DVector<f64>,
}

/// q = start + λΔq, q̇ = λ̇Δq, q̈ = λ̈Δq and the true torque.
fn motion_sample(
    robot: &TrueRobot,
    start: &DVector<f64>,
    delta: &DVector<f64>,
    point: LawPoint,
) -> JointSample {
    let q = start + delta * point.position;
    let velocity = delta * point.speed;
    let acceleration = delta * point.acceleration;
    let torque = robot.torque(&q, &velocity, &acceleration);
    JointSample { velocity, torque }
}

/// A simulated robot cell with its own seeded randomness.
pub struct SimulatedCell {
    robot: TrueRobot,
    thermal: ThermalModel,
    perturbation: Perturbation,
    output: SimOutput,
    rng: SplitMix64,
    /// Motor temperatures now, per point [°C], when the cell reports them.
    motors: Option<Vec<f64>>,
}

impl SimulatedCell {
    /// A typical plant gateway's cell on `cell`'s model: its PLC waits 50 ms between cycles and
    /// its torque readings carry noise (σ 0.3 N·m); it posts mean squares sampled every 4 ms.
    /// What the load test and the concurrent-session tests and benches feed their sessions.
    pub fn gateway(cell: &CellModel, seed: u64) -> Result<Self, SimError> {
        Self::new(
            cell,
            Perturbation {
                plc_wait_s: 0.05,
                torque_noise_std: 0.3,
                ..Perturbation::default()
            },
            SimOutput::MeanSquares {
                sample_period_s: 0.004,
            },
            seed,
        )
    }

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
        let points = cell.thermal().points();
        let initial = &perturbation.motor_initial_c;
        if !initial.is_empty() && initial.len() != points {
            return Err(SimError::InvalidPerturbation {
                field: "motor_initial_c".into(),
                reason: format!(
                    "has {} entries, the cell has {points} thermal points",
                    initial.len()
                ),
            });
        }
        let motors = (perturbation.motor_time_constant_s > 0.0).then(|| {
            if initial.is_empty() {
                vec![cell.thermal().ambient_c(); points]
            } else {
                initial.clone()
            }
        });
        let model = cell.robot().clone();
        let friction = model.friction();
        let robot = TrueRobot {
            viscous: &friction.viscous * perturbation.friction_factor,
            coulomb: &friction.coulomb * perturbation.friction_factor,
            load_factor: perturbation.load_factor,
            model,
        };
        Ok(Self {
            robot,
            thermal: cell.thermal().clone(),
            perturbation,
            output,
            rng: SplitMix64::new(seed),
            motors,
        })
    }

    /// Runs the cycle and returns what the gateway posts.
    pub fn run(&mut self, request: &CycleRequest) -> Result<Measurement, SimError> {
        let (mut pieces, end) = self.motion_pieces(request)?;
        let jitter = self.perturbation.cycle_time_jitter_s * self.rng.normal();
        self.push_wait(&mut pieces, &end, self.perturbation.plc_wait_s + jitter);
        let cycle_time: f64 = pieces.iter().map(Piece::duration).sum();
        if self.perturbation.abort_probability > 0.0
            && self.rng.uniform() < self.perturbation.abort_probability
        {
            return Ok(Measurement::Aborted {
                cycle: request.cycle,
                reason: "simulated safety stop".into(),
                motor_temperature_c: self.motors.clone(),
            });
        }
        let gain = if self.perturbation.torque_gain_error > 0.0 {
            1.0 + self.perturbation.torque_gain_error * self.rng.normal()
        } else {
            1.0
        };
        let duty = match self.output {
            SimOutput::MeanSquares { sample_period_s } => {
                self.mean_squares(&pieces, cycle_time, sample_period_s, gain)
            }
            SimOutput::Traces { sample_period_s } => {
                MeasuredDuty::Traces(self.traces(&pieces, cycle_time, sample_period_s, gain))
            }
        };
        let motor_temperature_c = self.warm_motors(&pieces, cycle_time);
        Ok(Measurement::Completed {
            cycle: request.cycle,
            cycle_time_s: cycle_time,
            duty,
            motor_temperature_c,
        })
    }

    /// Moves the motor temperatures one cycle toward the cycle's stabilized temperature, by
    /// the first-order response of eq. (1)'s model with time constant τ; `None` without
    /// readings. Draws no randomness.
    fn warm_motors(&mut self, pieces: &[Piece], cycle_time: f64) -> Option<Vec<f64>> {
        let tau = self.perturbation.motor_time_constant_s;
        self.motors.as_ref()?;
        let stabilized = self.stabilized(&self.true_duty(pieces, cycle_time));
        let decay = (-cycle_time / tau).exp();
        let motors = self.motors.as_mut()?;
        for (t, ss) in motors.iter_mut().zip(&stabilized) {
            *t = ss + (*t - ss) * decay;
        }
        Some(motors.clone())
    }

    /// The motor temperatures now, per point [°C], when the cell reports them.
    pub fn motor_temperatures(&self) -> Option<&[f64]> {
        self.motors.as_deref()
    }

    /// Mean squares of the cycle as the true robot runs it with the PLC wait at its mean
    /// `plc_wait_s`: no jitter, gain error, sensor noise or abort; draws no randomness.
    pub fn true_mean_squares(&self, request: &CycleRequest) -> Result<TrueDuty, SimError> {
        let (mut pieces, end) = self.motion_pieces(request)?;
        self.push_wait(&mut pieces, &end, self.perturbation.plc_wait_s);
        let cycle_time: f64 = pieces.iter().map(Piece::duration).sum();
        Ok(self.true_duty(&pieces, cycle_time))
    }

    /// Stabilized temperature per thermal point [°C] of the cycle as the true robot runs it,
    /// eq. (1) on [`Self::true_mean_squares`]: T_j = T_amb + γ_j + Σ_k A_jk I_k + B_jk V_k.
    pub fn true_temperature(&self, request: &CycleRequest) -> Result<Vec<f64>, SimError> {
        Ok(self.stabilized(&self.true_mean_squares(request)?))
    }

    /// Eq. (1) on true mean squares, per point [°C].
    fn stabilized(&self, duty: &TrueDuty) -> Vec<f64> {
        let (a, b) = (
            self.thermal.torque_resistance(),
            self.thermal.velocity_resistance(),
        );
        let gamma = self.thermal.constant_rise();
        (0..self.thermal.points())
            .map(|j| {
                let heating: f64 = (0..self.robot.axes())
                    .map(|k| {
                        a[(j, k)] * duty.mean_sq_torque[k] + b[(j, k)] * duty.mean_sq_velocity[k]
                    })
                    .sum();
                self.thermal.ambient_c() + gamma[j] + heating
            })
            .collect()
    }

    /// The thermal model of the cell.
    pub fn thermal(&self) -> &ThermalModel {
        &self.thermal
    }

    /// Motions and rests after them, checked against the cell, and the last end position.
    fn motion_pieces(
        &self,
        request: &CycleRequest,
    ) -> Result<(Vec<Piece>, DVector<f64>), SimError> {
        let axes = self.robot.axes();
        if request.motions.is_empty() {
            return Err(SimError::InvalidRequest {
                field: "motions".into(),
                reason: format!("cycle {} has no motion", request.cycle),
            });
        }
        let mut pieces = Vec::with_capacity(2 * request.motions.len() + 1);
        let mut last_end = DVector::zeros(axes);
        for (i, motion) in request.motions.iter().enumerate() {
            let invalid = |field: String, reason: String| SimError::InvalidRequest {
                field: format!("motions[{i}].{field}"),
                reason,
            };
            for (side, q) in [("start", &motion.start), ("end", &motion.end)] {
                if q.len() != axes {
                    return Err(invalid(
                        side.into(),
                        format!("has {} positions, the cell has {axes} axes", q.len()),
                    ));
                }
                if let Some(k) = q.iter().position(|v| !v.is_finite()) {
                    return Err(invalid(
                        format!("{side}[{k}]"),
                        format!("{} rad must be finite", q[k]),
                    ));
                }
            }
            let law =
                MotionLaw::read(&motion.law).map_err(|(field, reason)| invalid(field, reason))?;
            let start = DVector::from_column_slice(&motion.start);
            let end = DVector::from_column_slice(&motion.end);
            pieces.push(Piece::Motion {
                delta: &end - &start,
                start,
                duration: law.duration(),
                law,
            });
            let rest = motion.dwell_s
                + self
                    .perturbation
                    .extra_dwell_s
                    .get(i)
                    .copied()
                    .unwrap_or(0.0);
            if !(rest.is_finite() && rest >= 0.0) {
                return Err(invalid(
                    "dwell_s".into(),
                    format!("{} s must be finite and >= 0", motion.dwell_s),
                ));
            }
            if rest > 0.0 {
                pieces.push(Piece::Rest {
                    torque: self.robot.holding(&end),
                    duration: rest,
                });
            }
            last_end = end;
        }
        Ok((pieces, last_end))
    }

    /// Appends the PLC wait, truncated at 0, resting at `end`.
    fn push_wait(&self, pieces: &mut Vec<Piece>, end: &DVector<f64>, wait: f64) {
        let wait = wait.max(0.0);
        if wait > 0.0 {
            pieces.push(Piece::Rest {
                torque: self.robot.holding(end),
                duration: wait,
            });
        }
    }

    /// ∫Γ_k² dt and ∫q̇_k² dt over one motion, by adaptive quadrature per smooth segment.
    fn motion_integrals(
        &self,
        start: &DVector<f64>,
        delta: &DVector<f64>,
        law: &MotionLaw,
    ) -> (DVector<f64>, DVector<f64>) {
        let axes = self.robot.axes();
        let mut torque = DVector::zeros(axes);
        let mut velocity = DVector::zeros(axes);
        for segment in law.segments() {
            let mut integrand = |t: f64, out: &mut [f64]| {
                let sample =
                    motion_sample(&self.robot, start, delta, law.state_on(segment.formula, t));
                for k in 0..axes {
                    out[k] = sample.torque[k] * sample.torque[k];
                    out[axes + k] = sample.velocity[k] * sample.velocity[k];
                }
            };
            let integral =
                quadrature::integrate(&mut integrand, 2 * axes, axes, segment.start, segment.end);
            if !integral.converged {
                tracing::warn!(
                    start = segment.start,
                    end = segment.end,
                    intervals = integral.intervals,
                    "simulated cell: a thermal integral missed its tolerance"
                );
            }
            for k in 0..axes {
                torque[k] += integral.value[k];
                velocity[k] += integral.value[axes + k];
            }
        }
        (torque, velocity)
    }

    /// True mean squares of a cycle's pieces.
    fn true_duty(&self, pieces: &[Piece], cycle_time: f64) -> TrueDuty {
        let axes = self.robot.axes();
        let mut torque = DVector::zeros(axes);
        let mut velocity = DVector::zeros(axes);
        for piece in pieces {
            match piece {
                Piece::Motion {
                    start, delta, law, ..
                } => {
                    let (t, v) = self.motion_integrals(start, delta, law);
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
        TrueDuty {
            cycle_time_s: cycle_time,
            mean_sq_torque: (torque / cycle_time).iter().copied().collect(),
            mean_sq_velocity: (velocity / cycle_time).iter().copied().collect(),
        }
    }

    /// Torque noise per axis [N·m]: absolute and relative to the true RMS torque, by variances.
    fn torque_noise(&self, true_mean_sq_torque: Option<&[f64]>) -> Vec<f64> {
        let absolute = self.perturbation.torque_noise_std;
        let relative = self.perturbation.torque_noise_relative;
        (0..self.robot.axes())
            .map(|k| match true_mean_sq_torque {
                Some(i) if relative > 0.0 => {
                    (absolute * absolute + relative * relative * i[k]).sqrt()
                }
                _ => absolute,
            })
            .collect()
    }

    fn mean_squares(
        &mut self,
        pieces: &[Piece],
        cycle_time: f64,
        period: f64,
        gain: f64,
    ) -> MeasuredDuty {
        let truth = self.true_duty(pieces, cycle_time);
        let torque_std = self.torque_noise(Some(&truth.mean_sq_torque));
        let velocity_std = vec![self.perturbation.velocity_noise_std; self.robot.axes()];
        let mut mean_sq_torque: Vec<f64> = truth
            .mean_sq_torque
            .iter()
            .map(|i| gain * gain * i)
            .collect();
        let mut mean_sq_velocity = truth.mean_sq_velocity;
        let samples = ((cycle_time / period).round() as usize).max(1);
        for (values, stds) in [
            (&mut mean_sq_torque, &torque_std),
            (&mut mean_sq_velocity, &velocity_std),
        ] {
            for (value, &std) in values.iter_mut().zip(stds) {
                if std == 0.0 {
                    continue;
                }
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

    fn traces(
        &mut self,
        pieces: &[Piece],
        cycle_time: f64,
        period: f64,
        gain: f64,
    ) -> SampledTrace {
        let axes = self.robot.axes();
        let torque_std = if self.perturbation.torque_noise_relative > 0.0 {
            let truth = self.true_duty(pieces, cycle_time);
            self.torque_noise(Some(&truth.mean_sq_torque))
        } else {
            self.torque_noise(None)
        };
        let velocity_std = self.perturbation.velocity_noise_std;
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
            let sample = match &pieces[piece] {
                Piece::Motion {
                    start,
                    delta,
                    law,
                    duration,
                } => {
                    let local = (t - piece_start).clamp(0.0, *duration);
                    motion_sample(&self.robot, start, delta, law.state(local))
                }
                Piece::Rest { torque, .. } => JointSample {
                    velocity: DVector::zeros(axes),
                    torque: torque.clone(),
                },
            };
            for a in 0..axes {
                let et = if torque_std[a] > 0.0 {
                    torque_std[a] * self.rng.normal()
                } else {
                    0.0
                };
                let ev = if velocity_std > 0.0 {
                    velocity_std * self.rng.normal()
                } else {
                    0.0
                };
                torque[a].push(gain * sample.torque[a] + et);
                velocity[a].push(sample.velocity[a] + ev);
            }
        }
        SampledTrace {
            timestamps,
            torque,
            velocity,
        }
    }
}
