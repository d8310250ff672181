//! Constrained upper-level optimization, ask/tell: paper §5.2, eq. (42)–(45), Tables 3–5.
//!
//! Problem (7): minimize the measured cycle time `t_c(p)` [s] over `p ∈ ℝⁿ` inside an optional box,
//! subject to `m` measured constraints `c_i(p) ≤ 0`, each scaled as `c̃_i = c_i / s_i` by a user
//! scale `s_i > 0` [units of c_i]. Each evaluation gives `t_c` and every `c_i` separately; they are
//! stored separately ([`EvaluationRecord`]) and every penalty function below is recomputed from
//! them, so a change of multipliers or penalties never needs a new cycle.
//!
//! Penalty functions Φ minimized by NEWUOA:
//! - Courant (42): `Φ = t_c + σ Σ max(c̃_i, 0)²`, σ multiplied by `penalty_growth` (Table 3:
//!   1, 10, 10², …) until `max c̃_i ≤ feasibility_tolerance`.
//! - Exponential (43): `Φ = t_c + Σ σ_i exp(c̃_i)`. With fixed σ (the paper's use) its minimizer
//!   is strictly feasible and biased (min x₁ + x₂ s.t. x₁² + x₂² ≤ 2 with σ = 50 lands 1.3
//!   from x*); here σ_i is updated after each inner run to the multiplier estimate
//!   σ_i exp(c̃_i), the exponential multiplier method (Tseng & Bertsekas 1993), which converges
//!   to a KKT point. It reports `Converged` only with KKT evidence ([`super::kkt`]).
//! - Exact L1 (44): `Φ = t_c + σ Σ max(c̃_i, 0)`, fixed σ (one run; exact for σ > max λ*_i). Φ
//!   has a kink on the boundary where NEWUOA's quadratic models may stall; without KKT evidence
//!   the run ends `NotCertified`, never `Converged`.
//! - Augmented Lagrangian (45): `Φ = t_c + ½ Σ σ_i max(c̃_i − θ_i, 0)²`, `θ_i = −λ_i/σ_i`, with
//!   multipliers `λ_i ≥ 0` and the outer updates of Table 4 in the textbook
//!   Powell–Hestenes–Rockafellar form (Nocedal & Wright, Numerical Optimization, 2nd ed., §17.4;
//!   Bertsekas, Constrained Optimization and Lagrange Multiplier Methods, 1982, §3.1):
//!   `λ_i ← max(0, λ_i + σ_i c̃_i)`; progress measure `ψ_i = max(c̃_i, −λ_i/σ_i)`.
//!   The paper writes Table 4 with multipliers of the opposite sign, `λ^paper = −λ ≤ 0`, so that
//!   `θ_i = λ_i^paper/σ_i` as stated under (45); under that convention its update
//!   `λ ← λ − max(σc, λ)` and its measure `−max(c, λ/σ)` are the textbook ones (the unit test
//!   `paper_table4_is_textbook_phr_with_negated_multipliers` checks the identities). Read with
//!   `λ ≥ 0`, as multipliers of `c ≤ 0` usually are, the update drives λ negative on a violated
//!   constraint and the shift of (45) the wrong way; cycletune stores λ ≥ 0. One more change: step
//!   (iii) raises σ_i where `|c_i| > ¼‖c^(k)‖∞`, which also raises it for inactive constraints with
//!   a large negative `c_i`; here it is raised where `|ψ_i| > ¼‖ψ^(k)‖∞` (Conn, Gould, Toint,
//!   LANCELOT, 1992), ψ being zero for such constraints.
//!
//! Re-use of measurements: a single NEWUOA state lives through all outer iterations. When σ or λ
//! change, the values of its `npt` interpolation points are recomputed from their stored `t_c`
//! and `c_i`, and the quadratic model is revised by the least Frobenius norm change that
//! interpolates the new values ([`Newuoa`]'s warm restart, the same rule as NEWUOA's own
//! updates), so the curvature learnt so far is kept. The next inner run starts with zero new
//! cycles, instead of the `npt = 2n+1` cycles of a cold start (25 for the 12-parameter
//! pick-and-place, 109 for the 54-parameter load/unload) plus the cycles a cold model needs to
//! relearn the curvature. The minimizer `p(λ, σ)` of an inner run is the stored evaluation of
//! least Φ over all evaluations so far, with the current λ, σ.
//!
//! Noise: each point is measured `samples_per_point` times (k) and the means are used. The noise
//! standard deviation of the averaged Φ is `max(noise_std/√k, pooled sample deviation/√k)`, the
//! pooled deviation being estimated from the repeated samples; NEWUOA stops an inner run when
//! its predicted reductions fall below that noise (see [`super::newuoa::NOISE_MULTIPLE`]).
//!
//! Box: with bounds, NEWUOA works on `z` through [`BoxTransform`]; ρ is then in units of the
//! box half-width, and every asked point lies in the box.

use serde::{Deserialize, Serialize};

use super::OptimError;
use super::bounds::BoxTransform;
use super::kkt::{self, KktEvidence, NoEvidence, Sample};
use super::newuoa::{Ask, Newuoa, NewuoaSettings, TerminationReason};

/// Factor of the σ increase in the augmented Lagrangian when ψ does not decrease enough (Table 4).
const AUGMENTED_LAGRANGIAN_SIGMA_GROWTH: f64 = 10.0;
/// ψ must decrease by this factor per outer iteration, else σ grows (Table 4, step iii).
const PSI_DECREASE: f64 = 0.25;
/// Inner runs of the Courant and augmented-Lagrangian schemes stop at
/// `max(ρ_end, ρ_begin · INNER_RHO_END_FACTOR^(k+1))` in outer iteration k: early multipliers are
/// rough, so solving their subproblems to full accuracy wastes cycles (the decreasing inner
/// tolerances of LANCELOT, Conn, Gould & Toint 1992). Only a run that reached ρ_end itself can end
/// the scheme as converged.
const INNER_RHO_END_FACTOR: f64 = 1.0e-2;

/// Penalty method of the upper level.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum PenaltyMethod {
    /// Quadratic penalty (42) with the increasing σ sequence of Table 3.
    Courant,
    /// Exponential penalty (43), fixed weights.
    Exponential,
    /// Exact L1 penalty (44), fixed σ.
    ExactL1,
    /// Augmented Lagrangian (45) with the outer updates of Table 4.
    AugmentedLagrangian,
}

/// Settings of a constrained run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedSettings {
    /// Penalty method.
    pub method: PenaltyMethod,
    /// Number of constraints m.
    pub constraints: usize,
    /// Scale s_i of each constraint [units of c_i]; c̃_i = c_i / s_i. Empty means all 1.
    pub constraint_scale: Vec<f64>,
    /// Initial σ_i per constraint (Table 5: 100 for the augmented Lagrangian, 50 for the
    /// exponential penalty); empty means all `default_penalty`.
    pub penalty_initial: Vec<f64>,
    /// σ used when `penalty_initial` is empty.
    pub default_penalty: f64,
    /// Growth factor of σ between Courant outer iterations (Table 3: 10).
    pub penalty_growth: f64,
    /// Initial multipliers λ_i ≥ 0 of the augmented Lagrangian (Table 5: 0); empty means 0.
    pub multipliers_initial: Vec<f64>,
    /// Largest accepted scaled violation max(c̃_i, 0) (and ‖ψ‖∞ for the augmented Lagrangian).
    pub feasibility_tolerance: f64,
    /// Maximum number of outer iterations (inner NEWUOA runs).
    pub max_outer_iterations: usize,
    /// Cycles measured per point and averaged (k ≥ 1).
    pub samples_per_point: usize,
    /// ρ [units of z] at which each inner run after the first starts; `None` means the ρ at which
    /// the previous inner run stopped.
    pub restart_rho: Option<f64>,
    /// Box on the parameters, `None` for none.
    pub bounds: Option<BoxTransform>,
    /// NEWUOA settings; `max_evaluations` is the total number of measured points, over all
    /// outer iterations; `noise_std` is the standard deviation of one measured Φ.
    pub newuoa: NewuoaSettings,
}

impl Default for ConstrainedSettings {
    fn default() -> Self {
        Self {
            method: PenaltyMethod::AugmentedLagrangian,
            constraints: 0,
            constraint_scale: Vec::new(),
            penalty_initial: Vec::new(),
            default_penalty: 100.0,
            penalty_growth: 10.0,
            multipliers_initial: Vec::new(),
            feasibility_tolerance: 1.0e-6,
            max_outer_iterations: 30,
            samples_per_point: 1,
            restart_rho: None,
            bounds: None,
            newuoa: NewuoaSettings::default(),
        }
    }
}

/// What one measured cycle gives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Evaluation {
    /// Objective, e.g. the measured cycle time t_c [s].
    pub objective: f64,
    /// Constraint values c_i, feasible when ≤ 0 [units of c_i].
    pub constraints: Vec<f64>,
}

/// One measured point with its samples and their means. Its numbers are in one allocation, the
/// parameters then each sample's objective and constraint values, since every record is kept
/// for the whole run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvaluationRecord {
    /// Parameters p [units of p], then per sample its objective and constraint values.
    values: Vec<f64>,
    /// Parameters at the start of `values`.
    dimension: usize,
    /// Constraint values per sample.
    constraints: usize,
    /// Whether the point failed (an aborted cycle).
    pub failed: bool,
    /// Outer iteration during which the point was measured.
    pub outer_iteration: usize,
}

impl EvaluationRecord {
    /// A record of `point` without samples, with room for `samples` of `constraints` values.
    fn new(point: Vec<f64>, samples: usize, constraints: usize, outer_iteration: usize) -> Self {
        let dimension = point.len();
        let mut values = point;
        values.reserve_exact(samples * (1 + constraints));
        Self {
            values,
            dimension,
            constraints,
            failed: false,
            outer_iteration,
        }
    }

    /// Parameters p [units of p].
    pub fn point(&self) -> &[f64] {
        &self.values[..self.dimension]
    }

    /// Samples measured at that point, in order: each its objective and constraint values.
    pub fn samples(&self) -> impl ExactSizeIterator<Item = (f64, &[f64])> + '_ {
        self.values[self.dimension..]
            .chunks_exact(1 + self.constraints)
            .map(|s| (s[0], &s[1..]))
    }

    /// Samples measured at that point.
    pub fn sample_count(&self) -> usize {
        (self.values.len() - self.dimension) / (1 + self.constraints)
    }

    /// Keeps `evaluation`, which has the record's number of constraint values.
    fn push(&mut self, evaluation: &Evaluation) {
        debug_assert_eq!(evaluation.constraints.len(), self.constraints);
        self.values.push(evaluation.objective);
        self.values.extend_from_slice(&evaluation.constraints);
    }

    /// Mean objective over the samples [units of the objective].
    pub fn objective(&self) -> f64 {
        self.samples().map(|(objective, _)| objective).sum::<f64>() / self.sample_count() as f64
    }

    /// Mean of each constraint over the samples [units of c_i].
    pub fn constraints(&self) -> Vec<f64> {
        let m = if self.sample_count() == 0 {
            0
        } else {
            self.constraints
        };
        (0..m)
            .map(|i| self.samples().map(|(_, c)| c[i]).sum::<f64>() / self.sample_count() as f64)
            .collect()
    }
}

/// A point to measure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedQuery {
    /// Sequence number to give back to `tell`.
    pub seq: u64,
    /// Parameters p to run [units of p], inside the box.
    pub point: Vec<f64>,
    /// Which of the `samples_per_point` repeated cycles of this point (0-based).
    pub sample: usize,
}

/// How a constrained run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum ConstrainedStatus {
    /// The last inner run converged and the scaled violation (and ψ) is within tolerance.
    Converged,
    /// The last inner run converged but the point violates the constraints beyond tolerance
    /// (fixed-penalty methods with too small a σ).
    Infeasible,
    /// The evaluation budget is used up.
    BudgetExhausted,
    /// The maximum number of outer iterations is reached.
    OuterIterationsExhausted,
    /// An inner run ended without converging.
    InnerRunFailed(TerminationReason),
    /// The run stopped on a feasible point the measurements do not certify as a KKT point
    /// ([`super::kkt`]): the exact L1 penalty stalled on its kink, or no gradient could be
    /// estimated there. The point is reported, not claimed optimal.
    NotCertified(NotCertifiedReason),
}

/// Why a result is not certified.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[non_exhaustive]
pub enum NotCertifiedReason {
    /// The estimated ∇t + Σλ∇c̃ is far from zero: a descent direction is left.
    NotStationary,
    /// Too few measured points around the result to estimate its gradients.
    NoEvidence(NoEvidence),
}

/// The end of a constrained run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedOutcome {
    /// Parameters of the result [units of p]; the start point if no point was measured.
    pub point: Vec<f64>,
    /// Mean objective there [units of the objective]; `None` if no point was measured.
    pub objective: Option<f64>,
    /// Mean constraints there [units of c_i]; empty if no point was measured.
    pub constraints: Vec<f64>,
    /// Largest scaled violation max(c̃_i, 0) there.
    pub max_violation: f64,
    /// How the run ended.
    pub status: ConstrainedStatus,
    /// Cycles measured, failed ones included.
    pub cycles: usize,
    /// Points measured (each averaging `samples_per_point` cycles).
    pub points: usize,
    /// Outer iterations done.
    pub outer_iterations: usize,
    /// Final multipliers λ_i ≥ 0 (augmented Lagrangian) or empty.
    pub multipliers: Vec<f64>,
    /// Final penalties σ_i.
    pub penalties: Vec<f64>,
    /// First-order evidence at the result (exact L1 and exponential methods).
    #[serde(default)]
    pub kkt: Option<KktEvidence>,
}

/// What `ask` answers.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum ConstrainedAsk {
    /// Measure this point and tell the evaluation.
    Evaluate(ConstrainedQuery),
    /// The run has ended.
    Done(ConstrainedOutcome),
}

/// The pending cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct PendingCycle {
    seq: u64,
    inner_seq: u64,
    sample: usize,
}

/// Penalty or augmented-Lagrangian optimization as an ask/tell state machine.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConstrainedOptimizer {
    settings: ConstrainedSettings,
    /// Start point [units of p].
    start: Vec<f64>,
    inner: Newuoa,
    /// Every measured point; record i is the inner NEWUOA evaluation with sequence number i.
    records: Vec<EvaluationRecord>,
    penalties: Vec<f64>,
    multipliers: Vec<f64>,
    scale: Vec<f64>,
    outer_iteration: usize,
    /// ‖ψ^(k)‖∞ of the last multiplier update (Table 4's ‖∇Ψ^(k)‖∞), `None` before the first.
    last_psi_norm: Option<f64>,
    cycles: usize,
    next_seq: u64,
    pending: Option<PendingCycle>,
    outcome: Option<ConstrainedOutcome>,
    /// KKT evidence of the last outer update, reported with the outcome.
    #[serde(default)]
    evidence: Option<KktEvidence>,
}

impl ConstrainedOptimizer {
    /// A run from `p0` [units of p]; nothing is measured yet.
    pub fn new(p0: &[f64], settings: ConstrainedSettings) -> Result<Self, OptimError> {
        let m = settings.constraints;
        let per_constraint = |field: &'static str, v: &[f64], default: f64| {
            if v.is_empty() {
                Ok(vec![default; m])
            } else if v.len() != m {
                Err(OptimError::DimensionMismatch {
                    field,
                    expected: m,
                    actual: v.len(),
                })
            } else {
                Ok(v.to_vec())
            }
        };
        let scale = per_constraint("constraint_scale", &settings.constraint_scale, 1.0)?;
        let penalties = per_constraint(
            "penalty_initial",
            &settings.penalty_initial,
            settings.default_penalty,
        )?;
        let multipliers =
            per_constraint("multipliers_initial", &settings.multipliers_initial, 0.0)?;
        for (field, v, min_ok) in [
            ("constraint_scale", &scale, f64::MIN_POSITIVE),
            ("penalty_initial", &penalties, f64::MIN_POSITIVE),
            ("multipliers_initial", &multipliers, 0.0),
        ] {
            if let Some(i) = v.iter().position(|x| !(x.is_finite() && *x >= min_ok)) {
                return Err(OptimError::InvalidSetting {
                    field,
                    value: format!("{} for constraint {i}", v[i]),
                    reason: "must be finite and > 0 (multipliers >= 0)",
                });
            }
        }
        if settings.samples_per_point == 0 {
            return Err(OptimError::InvalidSetting {
                field: "samples_per_point",
                value: "0".into(),
                reason: "must be >= 1",
            });
        }
        if !(settings.penalty_growth.is_finite() && settings.penalty_growth > 1.0) {
            return Err(OptimError::InvalidSetting {
                field: "penalty_growth",
                value: settings.penalty_growth.to_string(),
                reason: "must be > 1",
            });
        }
        if !(settings.feasibility_tolerance.is_finite() && settings.feasibility_tolerance > 0.0) {
            return Err(OptimError::InvalidSetting {
                field: "feasibility_tolerance",
                value: settings.feasibility_tolerance.to_string(),
                reason: "must be > 0",
            });
        }
        if settings.max_outer_iterations == 0 {
            return Err(OptimError::InvalidSetting {
                field: "max_outer_iterations",
                value: "0".into(),
                reason: "must be >= 1",
            });
        }
        let z0 = match &settings.bounds {
            Some(b) => {
                if b.dimension() != p0.len() {
                    return Err(OptimError::DimensionMismatch {
                        field: "bounds",
                        expected: p0.len(),
                        actual: b.dimension(),
                    });
                }
                b.from_box(p0)
            }
            None => p0.to_vec(),
        };
        let mut inner_settings = settings.newuoa.clone();
        inner_settings.noise_std /= (settings.samples_per_point as f64).sqrt();
        inner_settings.rho_end = stage_rho_end(&settings, 0);
        let inner = Newuoa::new(&z0, inner_settings)?;
        let mut run = Self {
            settings,
            start: p0.to_vec(),
            inner,
            records: Vec::new(),
            penalties,
            multipliers,
            scale,
            outer_iteration: 0,
            last_psi_norm: None,
            cycles: 0,
            next_seq: 0,
            pending: None,
            outcome: None,
            evidence: None,
        };
        run.next_from_inner();
        Ok(run)
    }

    /// The next cycle to measure, or the end. Asking again without telling returns the same.
    pub fn ask(&self) -> ConstrainedAsk {
        match (&self.pending, &self.outcome) {
            (Some(p), _) => ConstrainedAsk::Evaluate(ConstrainedQuery {
                seq: p.seq,
                point: self.records[p.inner_seq as usize].point().to_vec(),
                sample: p.sample,
            }),
            (None, Some(o)) => ConstrainedAsk::Done(o.clone()),
            (None, None) => unreachable!("a run always has a pending cycle or an outcome"),
        }
    }

    /// Tells what the cycle `seq` measured.
    pub fn tell(&mut self, seq: u64, evaluation: Evaluation) -> Result<(), OptimError> {
        let pending = self.check_seq(seq)?;
        if evaluation.constraints.len() != self.settings.constraints {
            return Err(OptimError::DimensionMismatch {
                field: "constraints",
                expected: self.settings.constraints,
                actual: evaluation.constraints.len(),
            });
        }
        if !evaluation.objective.is_finite() {
            return Err(OptimError::NonFiniteValue {
                field: "objective".into(),
                value: evaluation.objective,
                seq,
            });
        }
        if let Some(i) = evaluation.constraints.iter().position(|c| !c.is_finite()) {
            return Err(OptimError::NonFiniteValue {
                field: format!("constraint {i}"),
                value: evaluation.constraints[i],
                seq,
            });
        }
        self.pending = None;
        self.cycles += 1;
        let record = &mut self.records[pending.inner_seq as usize];
        record.push(&evaluation);
        if record.sample_count() < self.settings.samples_per_point {
            self.propose_sample(pending.inner_seq, pending.sample + 1);
            return Ok(());
        }
        self.update_noise();
        let phi = self.merit(&self.records[pending.inner_seq as usize]);
        if phi.is_finite() {
            self.inner
                .tell(pending.inner_seq, phi)
                .expect("inner sequence numbers follow the records");
        } else {
            self.records[pending.inner_seq as usize].failed = true;
            self.inner
                .tell_failed(pending.inner_seq)
                .expect("inner sequence numbers follow the records");
        }
        self.next_from_inner();
        Ok(())
    }

    /// Reports that the cycle `seq` was aborted: its point counts as failed (see [`Newuoa`]).
    pub fn tell_failed(&mut self, seq: u64) -> Result<(), OptimError> {
        let pending = self.check_seq(seq)?;
        self.pending = None;
        self.cycles += 1;
        self.records[pending.inner_seq as usize].failed = true;
        self.inner
            .tell_failed(pending.inner_seq)
            .expect("inner sequence numbers follow the records");
        self.next_from_inner();
        Ok(())
    }

    /// Every measured point so far, in order.
    pub fn records(&self) -> &[EvaluationRecord] {
        &self.records
    }

    /// Current multipliers λ_i ≥ 0 (augmented Lagrangian).
    pub fn multipliers(&self) -> &[f64] {
        &self.multipliers
    }

    /// Current penalties σ_i.
    pub fn penalties(&self) -> &[f64] {
        &self.penalties
    }

    /// Current outer iteration (0-based).
    pub fn outer_iteration(&self) -> usize {
        self.outer_iteration
    }

    /// Cycles measured so far, failed ones included.
    pub fn cycles(&self) -> usize {
        self.cycles
    }

    /// Current inner trust-region radius ρ [units of z].
    pub fn rho(&self) -> f64 {
        self.inner.rho()
    }

    /// Standard deviation of the averaged Φ used by the stopping rule [units of Φ].
    pub fn noise_std(&self) -> f64 {
        self.inner.noise_std()
    }

    /// Penalty function Φ of a record with the current σ, λ [units of the objective].
    pub fn merit(&self, record: &EvaluationRecord) -> f64 {
        self.merit_of(record.objective(), &record.constraints())
    }

    /// The stored point of least Φ with the current σ, λ, with its index.
    pub fn best_record(&self) -> Option<(usize, &EvaluationRecord)> {
        self.records
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.failed && r.sample_count() == self.settings.samples_per_point)
            .min_by(|a, b| self.merit(a.1).total_cmp(&self.merit(b.1)))
    }

    fn merit_of(&self, objective: f64, constraints: &[f64]) -> f64 {
        let scaled = constraints.iter().zip(&self.scale).map(|(c, s)| c / s);
        let penalty: f64 = match self.settings.method {
            PenaltyMethod::Courant => scaled
                .zip(&self.penalties)
                .map(|(c, sigma)| sigma * c.max(0.0).powi(2))
                .sum(),
            PenaltyMethod::Exponential => scaled
                .zip(&self.penalties)
                .map(|(c, sigma)| sigma * c.exp())
                .sum(),
            PenaltyMethod::ExactL1 => scaled
                .zip(&self.penalties)
                .map(|(c, sigma)| sigma * c.max(0.0))
                .sum(),
            PenaltyMethod::AugmentedLagrangian => scaled
                .zip(self.penalties.iter().zip(&self.multipliers))
                .map(|(c, (sigma, lambda))| augmented_lagrangian_term(c, *sigma, *lambda))
                .sum(),
        };
        objective + penalty
    }

    fn check_seq(&self, seq: u64) -> Result<PendingCycle, OptimError> {
        match &self.pending {
            Some(p) if p.seq == seq => Ok(p.clone()),
            Some(p) => Err(OptimError::UnexpectedSequence {
                told: seq,
                pending: p.seq,
            }),
            None => Err(OptimError::NothingPending { told: seq }),
        }
    }

    fn propose_sample(&mut self, inner_seq: u64, sample: usize) {
        let seq = self.next_seq;
        self.next_seq += 1;
        self.pending = Some(PendingCycle {
            seq,
            inner_seq,
            sample,
        });
    }

    /// Pooled noise estimate of the averaged Φ from repeated samples, and the given floor.
    fn update_noise(&mut self) {
        let k = self.settings.samples_per_point;
        let floor = self.settings.newuoa.noise_std / (k as f64).sqrt();
        if k < 2 {
            self.inner.set_noise_std(floor);
            return;
        }
        let (mut sum_sq, mut dof) = (0.0, 0usize);
        for r in self
            .records
            .iter()
            .filter(|r| !r.failed && r.sample_count() == k)
        {
            let values: Vec<f64> = r
                .samples()
                .map(|(objective, constraints)| self.merit_of(objective, constraints))
                .collect();
            let mean = values.iter().sum::<f64>() / k as f64;
            sum_sq += values.iter().map(|v| (v - mean).powi(2)).sum::<f64>();
            dof += k - 1;
        }
        let estimate = if dof > 0 {
            (sum_sq / dof as f64).sqrt() / (k as f64).sqrt()
        } else {
            0.0
        };
        self.inner.set_noise_std(floor.max(estimate));
    }

    /// Takes the next inner point, or performs the outer update when the inner run has ended.
    fn next_from_inner(&mut self) {
        loop {
            match self.inner.ask() {
                Ask::Evaluate(q) => {
                    debug_assert_eq!(q.seq as usize, self.records.len());
                    let point = match &self.settings.bounds {
                        // The first cycle runs the start point itself, not its image through
                        // asin and sin, which may differ in the last bit.
                        Some(b) if self.records.is_empty() => b.project(&self.start),
                        Some(b) => b.to_box(&q.point),
                        None => q.point.clone(),
                    };
                    self.records.push(EvaluationRecord::new(
                        point,
                        self.settings.samples_per_point,
                        self.settings.constraints,
                        self.outer_iteration,
                    ));
                    self.propose_sample(q.seq, 0);
                    return;
                }
                Ask::Done(inner) => {
                    if !self.outer_update(inner.reason) {
                        return;
                    }
                }
            }
        }
    }

    /// Outer step after an inner run: true if a new inner run was started.
    fn outer_update(&mut self, reason: TerminationReason) -> bool {
        let converged_inner = matches!(
            reason,
            TerminationReason::RhoEndReached | TerminationReason::NoiseLevelReached
        );
        let Some((_, best)) = self.best_record() else {
            self.finish(ConstrainedStatus::InnerRunFailed(reason));
            return false;
        };
        let scaled: Vec<f64> = best
            .constraints()
            .iter()
            .zip(&self.scale)
            .map(|(c, s)| c / s)
            .collect();
        let violation = scaled.iter().fold(0.0f64, |a, c| a.max(*c));
        let tol = self.settings.feasibility_tolerance;
        if !converged_inner {
            self.finish(match reason {
                TerminationReason::BudgetExhausted => ConstrainedStatus::BudgetExhausted,
                other => ConstrainedStatus::InnerRunFailed(other),
            });
            return false;
        }
        let last_outer = self.outer_iteration + 1 >= self.settings.max_outer_iterations;
        // A run stopped by noise cannot be refined by more cycles: it counts as a final run.
        let final_run = self.inner.rho_end() <= self.settings.newuoa.rho_end
            || reason == TerminationReason::NoiseLevelReached;
        match self.settings.method {
            PenaltyMethod::ExactL1 => {
                // One run: the minimizer of (44) is the solution for σ > max λ*, but NEWUOA's
                // quadratic models of a function with a kink on the boundary may stall on it.
                let status = if violation > tol {
                    ConstrainedStatus::Infeasible
                } else {
                    self.certify()
                };
                self.finish(status);
                return false;
            }
            PenaltyMethod::Exponential => {
                let status = self.certify();
                if violation <= tol && final_run && status == ConstrainedStatus::Converged {
                    self.finish(status);
                    return false;
                }
                if last_outer {
                    self.finish(ConstrainedStatus::OuterIterationsExhausted);
                    return false;
                }
                // Exponential multiplier method: the multiplier of (43) at the inner minimizer
                // is σ_i exp(c̃_i), the next weight.
                let initial = self.initial_penalties();
                for ((sigma, c), initial) in self.penalties.iter_mut().zip(&scaled).zip(&initial) {
                    *sigma = exponential_weight_update(*sigma, *c, *initial);
                }
            }
            PenaltyMethod::Courant => {
                if violation <= tol && final_run {
                    self.finish(ConstrainedStatus::Converged);
                    return false;
                }
                if last_outer {
                    self.finish(ConstrainedStatus::OuterIterationsExhausted);
                    return false;
                }
                if violation > tol {
                    let growth = self.settings.penalty_growth;
                    self.penalties.iter_mut().for_each(|s| *s *= growth);
                }
            }
            PenaltyMethod::AugmentedLagrangian => {
                // ψ_i = max(c̃_i, −λ_i/σ_i): zero iff c̃_i ≤ 0, λ_i ≥ 0 and λ_i c̃_i = 0.
                let psi: Vec<f64> = scaled
                    .iter()
                    .zip(self.multipliers.iter().zip(&self.penalties))
                    .map(|(c, (l, s))| complementarity(*c, *s, *l))
                    .collect();
                let psi_norm = psi.iter().fold(0.0f64, |a, p| a.max(p.abs()));
                if psi_norm <= tol && violation <= tol && final_run {
                    self.finish(ConstrainedStatus::Converged);
                    return false;
                }
                if last_outer {
                    self.finish(ConstrainedStatus::OuterIterationsExhausted);
                    return false;
                }
                match self.last_psi_norm {
                    // Table 4 (iii): not enough progress, raise σ where ψ is large.
                    Some(last) if psi_norm > PSI_DECREASE * last => {
                        for (sigma, p) in self.penalties.iter_mut().zip(&psi) {
                            if p.abs() > PSI_DECREASE * last {
                                *sigma *= AUGMENTED_LAGRANGIAN_SIGMA_GROWTH;
                            }
                        }
                    }
                    // Table 4 (iv)–(v): first-order multiplier update.
                    _ => {
                        self.last_psi_norm = Some(psi_norm);
                        for ((lambda, sigma), c) in self
                            .multipliers
                            .iter_mut()
                            .zip(&self.penalties)
                            .zip(&scaled)
                        {
                            *lambda = multiplier_update(*lambda, *sigma, *c);
                        }
                    }
                }
            }
        }
        self.outer_iteration += 1;
        let rho_end = stage_rho_end(&self.settings, self.outer_iteration);
        let restart_rho = self.settings.restart_rho.unwrap_or(self.inner.rho());
        let values: Vec<f64> = self.records.iter().map(|r| self.merit(r)).collect();
        let budget = self.settings.newuoa.max_evaluations;
        self.inner
            .restart_with_values(|seq| values[seq as usize], restart_rho, rho_end, budget);
        true
    }

    fn finish(&mut self, status: ConstrainedStatus) {
        let (point, objective, constraints) = match self.best_record() {
            Some((_, r)) => (r.point().to_vec(), Some(r.objective()), r.constraints()),
            None => (self.start.clone(), None, Vec::new()),
        };
        let max_violation = constraints
            .iter()
            .zip(&self.scale)
            .fold(0.0f64, |a, (c, s)| a.max(c / s));
        let multipliers = if self.settings.method == PenaltyMethod::AugmentedLagrangian {
            self.multipliers.clone()
        } else {
            Vec::new()
        };
        self.pending = None;
        self.outcome = Some(ConstrainedOutcome {
            point,
            objective,
            constraints,
            max_violation,
            status,
            cycles: self.cycles,
            points: self.records.len(),
            outer_iterations: self.outer_iteration + 1,
            multipliers,
            penalties: self.penalties.clone(),
            kkt: self.evidence.clone(),
        });
    }

    /// σ of the settings, per constraint.
    fn initial_penalties(&self) -> Vec<f64> {
        if self.settings.penalty_initial.is_empty() {
            vec![self.settings.default_penalty; self.settings.constraints]
        } else {
            self.settings.penalty_initial.clone()
        }
    }

    /// KKT evidence at the best record ([`super::kkt`]), kept for the outcome, and the status
    /// it supports: `Converged` when certified.
    fn certify(&mut self) -> ConstrainedStatus {
        let Some((best, _)) = self.best_record() else {
            return ConstrainedStatus::NotCertified(NotCertifiedReason::NoEvidence(
                NoEvidence::Geometry,
            ));
        };
        let k = self.settings.samples_per_point;
        let scaled: Vec<(usize, Vec<f64>)> = self
            .records
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.failed && r.sample_count() == k)
            .map(|(i, r)| {
                let c = r
                    .constraints()
                    .iter()
                    .zip(&self.scale)
                    .map(|(c, s)| c / s)
                    .collect();
                (i, c)
            })
            .collect();
        let samples: Vec<Sample<'_>> = scaled
            .iter()
            .map(|(i, c)| {
                let r = &self.records[*i];
                Sample {
                    z: match &self.settings.bounds {
                        Some(b) => b.from_box(r.point()),
                        None => r.point().to_vec(),
                    },
                    objective: r.objective(),
                    constraints: c,
                }
            })
            .collect();
        let Some(center) = scaled.iter().position(|(i, _)| *i == best) else {
            return ConstrainedStatus::NotCertified(NotCertifiedReason::NoEvidence(
                NoEvidence::Geometry,
            ));
        };
        match kkt::evidence(&samples, center, self.settings.feasibility_tolerance) {
            Ok(evidence) => {
                let certified = evidence.certified;
                self.evidence = Some(evidence);
                if certified {
                    ConstrainedStatus::Converged
                } else {
                    ConstrainedStatus::NotCertified(NotCertifiedReason::NotStationary)
                }
            }
            Err(reason) => {
                self.evidence = None;
                ConstrainedStatus::NotCertified(NotCertifiedReason::NoEvidence(reason))
            }
        }
    }
}

/// Largest scaled step exp(c̃) of one exponential multiplier update, against overflow.
const EXPONENTIAL_MAX_STEP: f64 = 5.0;
/// Smallest weight of the exponential penalty, relative to its initial σ, against underflow.
const EXPONENTIAL_MIN_WEIGHT: f64 = 1e-12;

/// Exponential multiplier update (Tseng & Bertsekas, "On the convergence of the exponential
/// multiplier method for convex programming", Math. Programming 60, 1993): σ ← σ·exp(c̃).
fn exponential_weight_update(sigma: f64, scaled_c: f64, initial: f64) -> f64 {
    (sigma * scaled_c.min(EXPONENTIAL_MAX_STEP).exp()).max(EXPONENTIAL_MIN_WEIGHT * initial)
}

/// ρ_end of the inner run of outer iteration `k` (see [`INNER_RHO_END_FACTOR`]).
fn stage_rho_end(settings: &ConstrainedSettings, k: usize) -> f64 {
    let rho_end = settings.newuoa.rho_end;
    match settings.method {
        PenaltyMethod::Courant
        | PenaltyMethod::AugmentedLagrangian
        | PenaltyMethod::Exponential => {
            let exponent = i32::try_from(k + 1).unwrap_or(i32::MAX);
            (settings.newuoa.rho_begin * INNER_RHO_END_FACTOR.powi(exponent)).max(rho_end)
        }
        PenaltyMethod::ExactL1 => rho_end,
    }
}

/// Term of eq. (45) for one scaled constraint: `½ σ max(c̃ − θ, 0)²` with `θ = −λ/σ`.
fn augmented_lagrangian_term(scaled_c: f64, sigma: f64, lambda: f64) -> f64 {
    0.5 * sigma * (scaled_c + lambda / sigma).max(0.0).powi(2)
}

/// Powell–Hestenes–Rockafellar update for `c ≤ 0`: `λ ← max(0, λ + σ c̃)`.
fn multiplier_update(lambda: f64, sigma: f64, scaled_c: f64) -> f64 {
    (lambda + sigma * scaled_c).max(0.0)
}

/// Progress measure `ψ = max(c̃, −λ/σ)`: zero iff `c̃ ≤ 0`, `λ ≥ 0` and `λ c̃ = 0`.
fn complementarity(scaled_c: f64, sigma: f64, lambda: f64) -> f64 {
    scaled_c.max(-lambda / sigma)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Table 4 and eq. (45) as printed, with the paper's multiplier μ = −λ ≤ 0 and θ = μ/σ,
    /// give the textbook quantities: same Φ, update μ − max(σc, μ) = −max(0, λ + σc), and
    /// measure |−max(c, μ/σ)| = |max(c, −λ/σ)|. Read with μ ≥ 0 instead, the printed update
    /// turns a violated constraint's multiplier negative.
    #[test]
    fn paper_table4_is_textbook_phr_with_negated_multipliers() {
        let mut state = 2024u64;
        let mut unit = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..1000 {
            let sigma = 0.1 + 100.0 * unit();
            let lambda = if unit() < 0.3 { 0.0 } else { 10.0 * unit() };
            let c = 4.0 * unit() - 2.0;
            let mu = -lambda;
            let theta = mu / sigma;
            let paper_phi = 0.5 * sigma * (c - theta).max(0.0).powi(2);
            let ours = augmented_lagrangian_term(c, sigma, lambda);
            assert!((paper_phi - ours).abs() <= 1e-12 * (1.0 + ours));
            let paper_update = mu - (sigma * c).max(mu);
            assert!((paper_update + multiplier_update(lambda, sigma, c)).abs() < 1e-12);
            let paper_measure = -(c.max(mu / sigma));
            assert!((paper_measure.abs() - complementarity(c, sigma, lambda).abs()).abs() < 1e-12);
        }
        // Literal reading with a nonnegative multiplier: violated constraint, λ = 0.
        let (sigma, c, lambda): (f64, f64, f64) = (100.0, 0.01, 0.0);
        let literal = lambda - (sigma * c).max(lambda);
        assert!(literal < 0.0);
        assert!(multiplier_update(lambda, sigma, c) > 0.0);
    }

    /// HS22 (Hock & Schittkowski 1981): min (x1−2)² + (x2−1)², x1 + x2 ≤ 2, x1² ≤ x2.
    fn hs22(x: &[f64]) -> Evaluation {
        Evaluation {
            objective: (x[0] - 2.0).powi(2) + (x[1] - 1.0).powi(2),
            constraints: vec![x[0] + x[1] - 2.0, x[0] * x[0] - x[1]],
        }
    }

    /// After each outer update the inner model's values are exactly the new Φ of the stored
    /// evaluations at its interpolation points: no point is measured again.
    #[test]
    fn outer_updates_revalue_stored_evaluations_without_new_cycles() {
        let settings = ConstrainedSettings {
            constraints: 2,
            newuoa: NewuoaSettings {
                rho_begin: 0.1,
                rho_end: 1e-7,
                ..Default::default()
            },
            ..Default::default()
        };
        let mut run = ConstrainedOptimizer::new(&[0.0, 0.0], settings).unwrap();
        let mut outer = 0;
        let mut restarts_checked = 0;
        while let ConstrainedAsk::Evaluate(q) = run.ask() {
            let cycles_before = run.cycles();
            run.tell(q.seq, hs22(&q.point)).unwrap();
            assert_eq!(run.cycles(), cycles_before + 1);
            if run.outer_iteration() != outer && run.outcome.is_none() {
                outer = run.outer_iteration();
                for (seq, value) in run.inner.interpolation_values() {
                    let expected = run.merit(&run.records[seq as usize]);
                    assert_eq!(value.to_bits(), expected.to_bits());
                }
                restarts_checked += 1;
            }
        }
        assert!(restarts_checked >= 2);
        // One record per measured point, none measured twice.
        assert_eq!(run.records.len(), run.cycles());
        for (i, a) in run.records.iter().enumerate() {
            for b in &run.records[..i] {
                assert_ne!(a.point(), b.point());
            }
        }
    }
}
