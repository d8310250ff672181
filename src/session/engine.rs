use std::collections::hash_map::Entry;
use std::collections::{BTreeMap, HashMap};
use std::hash::{DefaultHasher, Hash, Hasher};

use serde::{Deserialize, Serialize};

use super::adaptation::{Adaptation, Next, Prediction};
use super::binding::{MotionBinding, ScaleBox, bang_zero_bang_bindings, spline_bindings};
use super::confidence::{MOTOR_TEMPERATURE_RANGE_C, ThermalNoise, upper_bounds};
use super::error::SessionError;
use super::measurement::{CycleEvaluation, Measurement, check_reason, evaluate, fingerprint};
use super::plan::{
    CellModel, CyclePurpose, CycleRequest, MotionRequest, PreparedMotion, bang_zero_bang_motion,
    bang_zero_bang_within_limits, convex_motion, predict_cycle, predicted_cycle_time, prepare,
    spline_motion,
};
use super::spec::{
    BudgetSolver, MAX_CONVEX_WORK, MAX_CYCLE_MOTIONS, MIN_SESSION_GRID_POINTS, SessionKind,
    SessionSpec, Strategy, max_session_grid_points, max_session_knots,
};
use crate::cell::TaskSpec;
use crate::optim::{
    BoxTransform, ConstrainedAsk, ConstrainedOptimizer, ConstrainedSettings, ConstrainedStatus,
    Evaluation, NewuoaSettings, TerminationReason,
};

/// Largest scaled violation max(c_j, 0) the optimizer accepts at its end [-]: 0.1 % of the
/// thermal headroom, well under the 5 % error of the thermal model (§2.2).
pub const FEASIBILITY_TOLERANCE: f64 = 1e-3;
/// A retreat moves every parameter this fraction of the way to its lower bound (§6.2).
pub const RETREAT_FRACTION: f64 = 0.3;
/// Most retreats before a session gives up on finding a feasible start.
pub const MAX_RETREATS: u32 = 12;
/// Aborted cycles in a row on the nominal, start or retreat point before the session fails.
pub const MAX_ABORTED_IN_A_ROW: u32 = 3;
/// The derivative-free search over BANG-zero-BANG settings aims this fraction of the headroom
/// below the limit [-]: with Table 5's σ the penalty's optimum overshoots c̃ = 0 by about
/// (∂t_c/∂c̃)/σ, a few thousandths on the cells tried; the margin puts it on the feasible side,
/// so the best feasible cycle follows it (with less, its iterates land over the limit and the
/// search stalls behind them).
pub const CONSTRAINT_MARGIN: f64 = 5e-3;
/// The model strategy and the spline budgets aim this fraction of the headroom below the limit
/// [-]: the model's optimum is feasible for its corrected constraints, and the budgets' cycle
/// time changes little with the penalty's overshoot; 0.1 % of the headroom costs about 0.03 %
/// of the cycle time on the simple task, where 0.5 % cost 0.15 %.
pub const TIGHT_CONSTRAINT_MARGIN: f64 = 1e-3;
/// Torque heating of a point, over its headroom, below which modifier adaptation leaves the
/// model's torque unscaled there [-]: the ratio of two small numbers says nothing.
const MIN_SCALED_TORQUE_HEATING: f64 = 0.02;

/// What modifier adaptation is told of a history row.
struct AdaptationObservation {
    point: Vec<f64>,
    /// The mean evaluation as the optimizer sees it, `None` without a measured cycle.
    measured: Option<Evaluation>,
    /// The model's prediction, `None` when no motion can be generated.
    model: Option<Prediction>,
    /// Per point, measured over predicted torque heating (empty without both).
    torque_scale: Vec<f64>,
    /// Screened within the limits.
    feasible: bool,
}

/// Smallest gain [-] of the cycle time that modifier adaptation spends a cycle on, as predicted
/// by the corrected model: 0.01 %, half a millisecond on a 5 s cycle.
pub const ADAPTATION_IMPROVEMENT_FLOOR: f64 = 1e-4;
/// Smallest relative improvement of the best feasible cycle time that counts as progress [-]:
/// the resolution of a PLC's cycle-time measurement, 1 ms on a 1 s cycle.
pub const IMPROVEMENT_FLOOR: f64 = 1e-3;
/// Fewest evaluations without progress before a session stops as converged, by default.
pub const MIN_PATIENCE: usize = 20;
/// Margin of the spline budgets above the fastest BANG-zero-BANG budget, as a fraction of the
/// budget span [-].
const SPLINE_UPPER_MARGIN: f64 = 0.25;
/// Most candidates confirmed by fresh cycles when a session concludes.
pub const MAX_CONFIRMATION_ATTEMPTS: u32 = 4;
/// Extra σ of one cycle the optimizer aims under, and a candidate for confirmation must be
/// read under, beyond the screening quantile [-]: the fastest of many noisy readings reads
/// about one σ cool (the winner's curse), and fresh cycles must still confirm it.
pub const SELECTION_ALLOWANCE: f64 = 1.0;
/// Trust-region half-width, in box widths, of the model's refinement after a derivative-free
/// BANG-zero-BANG search converged: the derivative-free search ends near the optimum.
pub const POLISH_RADIUS: f64 = 0.05;
/// Confirmation attempts left to the model's refinement, whatever the search before used.
const POLISH_CONFIRMATIONS: u32 = 2;

/// Where a session is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SessionState {
    /// Waiting for the measurement of the pending cycle.
    Running,
    /// The optimizer converged with evidence that no more gain is available: at the result,
    /// every motion is bound by a thermal point, a joint limit or a scale bound.
    Converged,
    /// Stopped by the stop rule before convergence (cycle budget, outer iterations).
    Stopped,
    /// The session cannot go on (no feasible start, too many aborted cycles).
    Failed,
}

/// Why a session ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The trust region reached rho_end, or steps fell below the measured noise.
    Converged,
    /// The maximum number of cycles is used up.
    MaxCycles,
    /// The penalty method ran out of outer iterations.
    OuterIterationsExhausted,
    /// The fixed penalty (exponential) ended on a point over the limit.
    PenaltyTooWeak,
    /// Even the slowest settings are measured over the temperature limit.
    InfeasibleStart,
    /// Too many cycles in a row were aborted, or (optimizer points) could not be generated.
    TooManyAbortedCycles,
    /// The optimizer could not make progress (rounding errors dominate).
    OptimizerFailed,
    /// The best feasible cycle time improved by less than the measured noise (or
    /// [`IMPROVEMENT_FLOOR`]) over the last `stop.patience` evaluations.
    NoImprovement,
    /// The trust region reached rho_end (or steps fell below the measured noise), but at the
    /// best cycle some motion is bound by nothing: more gain may be available.
    TrustRegionExhausted,
}

/// Which stage of the algorithm the session is in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SessionPhase {
    /// Measuring the nominal settings.
    Nominal,
    /// Measuring the start point of the optimizer (spline sessions).
    Start,
    /// Looking for a feasible start below the measured limit.
    Retreat,
    /// The optimizer runs.
    Optimize,
    /// Fresh cycles confirm the fastest candidate before it becomes the result.
    Confirm,
    /// Ended.
    Ended,
}

/// One evaluation (one point, averaged over its cycles), for plots.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HistoryRow {
    /// Evaluation index, from 0.
    pub evaluation: usize,
    /// Why it was run.
    pub purpose: CyclePurpose,
    /// Parameters of the point [-] (see [`CycleRequest::parameters`]).
    pub parameters: Vec<f64>,
    /// Cycle numbers measured for it, aborted ones included.
    pub cycles: Vec<u64>,
    /// Mean measured cycle time [s], `None` while incomplete or failed.
    pub cycle_time_s: Option<f64>,
    /// Mean scaled constraint per point, (T_pred − T_max)/(T_max − γ − T_amb) [-].
    pub constraints: Vec<f64>,
    /// Mean predicted stabilized temperature per point [°C].
    pub predicted_temperature_c: Vec<f64>,
    /// Whether every mean constraint is ≤ 0.
    pub feasible: bool,
    /// Whether the point failed (aborted cycle, or no motion could be generated).
    pub failed: bool,
    /// Why no motion could be generated, when that is the failure.
    pub generation_error: Option<String>,
    /// Outer iteration of the penalty method, `None` before the optimizer starts.
    pub outer_iteration: Option<usize>,
    /// Upper bound of the mean stabilized temperature per point [°C] the evaluation was judged
    /// on: the confirmation bound on fresh cycles for nominal and confirmation rows, the
    /// screening bound mean + z·σ/√n otherwise; empty while incomplete.
    #[serde(default)]
    pub upper_bound_c: Vec<f64>,
    /// For a confirmation row, the evaluation it repeats.
    #[serde(default)]
    pub confirms: Option<usize>,
    /// Whether fresh cycles confirmed this cycle within the limits (nominal, confirmation and
    /// confirmed candidate rows); `None` when not tried.
    #[serde(default)]
    pub confirmed: Option<bool>,
}

/// The live guard while it holds the session on its safest known cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuardStatus {
    /// Cycle whose motor temperature reading went above the guard.
    pub since_cycle: u64,
    /// Last readings per point [°C]; `None` when the last measurement carried none.
    pub readings_c: Option<Vec<f64>>,
    /// Guard per point [°C].
    pub guard_c: Vec<f64>,
    /// Evaluation whose cycle is handed out meanwhile.
    pub safe_evaluation: usize,
}

/// What a dashboard shows.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionStatus {
    /// Where the session is.
    pub state: SessionState,
    /// Why it ended, once it has.
    pub stop_reason: Option<StopReason>,
    /// Stage of the algorithm.
    pub phase: SessionPhase,
    /// Cycles measured so far, aborted ones included.
    pub cycles_used: u64,
    /// Evaluations so far (history rows).
    pub evaluations: usize,
    /// Cycle number the session waits for.
    pub pending_cycle: Option<u64>,
    /// Measured cycle time of the nominal settings [s].
    pub nominal_cycle_time_s: Option<f64>,
    /// Whether the nominal settings were measured within the temperature limits.
    pub nominal_feasible: Option<bool>,
    /// Retreats made to find a feasible start.
    pub retreats: u32,
    /// Mean cycle time of the last completed evaluation [s].
    pub current_cycle_time_s: Option<f64>,
    /// Best cycle time measured within the temperature limits [s].
    pub best_cycle_time_s: Option<f64>,
    /// Gain of the best feasible cycle over nominal, 1 − best/nominal [-].
    pub gain: Option<f64>,
    /// Scaled constraint per point of the last completed evaluation [-].
    pub constraints: Vec<f64>,
    /// Predicted stabilized temperature per point of the last completed evaluation [°C].
    pub predicted_temperature_c: Vec<f64>,
    /// Predicted stabilized temperature per point of the best feasible evaluation [°C].
    pub best_predicted_temperature_c: Vec<f64>,
    /// Maximum authorized temperature per point [°C].
    pub max_temperature_c: Vec<f64>,
    /// Multipliers λ_i ≥ 0 of the augmented Lagrangian (empty for the other methods).
    pub multipliers: Vec<f64>,
    /// Penalties σ_i.
    pub penalties: Vec<f64>,
    /// Outer iteration of the penalty method.
    pub outer_iteration: usize,
    /// Trust-region radius of NEWUOA, in units of the box half-width [-].
    pub trust_radius: Option<f64>,
    /// A sentence for the operator when something needs attention.
    pub message: Option<String>,
    /// Per motion, the constraint that binds at the last completed evaluation.
    #[serde(default)]
    pub limited_by: Vec<MotionBinding>,
    /// Per motion, the constraint that binds at the best feasible evaluation.
    #[serde(default)]
    pub best_limited_by: Vec<MotionBinding>,
    /// Fastest cycle time screened within the limits but not yet confirmed [s].
    #[serde(default)]
    pub candidate_cycle_time_s: Option<f64>,
    /// The noise of one cycle's temperature prediction, told or learnt.
    pub thermal_noise: ThermalNoise,
    /// The live guard, while a reading holds the session on its safest cycle.
    #[serde(default)]
    pub guard: Option<GuardStatus>,
    /// Cycles handed out by the live guard so far.
    #[serde(default)]
    pub guard_cycles: u64,
    /// The upper-level strategy running now (`derivative_free` once the model handed over).
    pub strategy: Strategy,
    /// Cycles of points that became the fastest cycle screened within the limits.
    #[serde(default)]
    pub improving_cycles: u64,
    /// Cycles of start, retreat and optimizer points that did not (exploration).
    #[serde(default)]
    pub exploring_cycles: u64,
}

/// The best feasible cycle found, ready to deploy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SessionResult {
    /// Whether the session has ended (else this is the best so far).
    pub is_final: bool,
    /// Evaluation the result comes from.
    pub evaluation: usize,
    /// Its parameters [-].
    pub parameters: Vec<f64>,
    /// Mean measured cycle time [s].
    pub cycle_time_s: f64,
    /// Measured cycle time of the nominal settings [s].
    pub nominal_cycle_time_s: f64,
    /// 1 − cycle_time/nominal [-].
    pub gain: f64,
    /// Mean predicted stabilized temperature per point [°C].
    pub predicted_temperature_c: Vec<f64>,
    /// Maximum authorized temperature per point [°C].
    pub max_temperature_c: Vec<f64>,
    /// Mean scaled constraint per point [-], all ≤ 0.
    pub constraints: Vec<f64>,
    /// The motions to run, with their profiles.
    pub motions: Vec<MotionRequest>,
    /// Per motion, the constraint that keeps it from running faster.
    #[serde(default)]
    pub limited_by: Vec<MotionBinding>,
    /// Fresh cycles the result was confirmed on (the nominal's own cycles for the nominal).
    pub measurements: usize,
    /// Standard deviation of one cycle's predicted temperature per point at the result [K].
    pub temperature_std_k: Vec<f64>,
    /// Upper confidence bound of the mean stabilized temperature per point [°C], ≤ T_max.
    pub upper_bound_c: Vec<f64>,
    /// Confidence level of the bound [-].
    pub confidence: f64,
}

/// What recording a measurement did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RecordOutcome {
    /// Cycle number recorded.
    pub cycle: u64,
    /// Evaluation it belongs to.
    pub evaluation: usize,
    /// Thermal evaluation of this cycle, `None` for an aborted cycle.
    pub measured: Option<CycleEvaluation>,
    /// Whether this cycle completed its evaluation.
    pub evaluation_complete: bool,
    /// State after the cycle.
    pub state: SessionState,
    /// Next cycle to run, `None` once the session has ended.
    pub next_cycle: Option<u64>,
}

/// One evaluation as the engine keeps it while its session is active. Its numbers are in one
/// allocation: the parameters, the upper bound per point it was judged on (zeros until it is
/// complete), then t_c, T_pred per point and c̃ per point of each completed cycle. Its means and
/// its [`HistoryRow`] are computed when asked, from the same numbers in the same order as when
/// it completed, so that they are the ones the session was judged on; a [`HistoryRow`] kept
/// whole would hold them twice, with its cycle numbers, which [`Recorded`] already holds.
struct Row {
    values: Vec<f64>,
    /// Why no motion could be generated, when that is the failure.
    generation_error: Option<Box<str>>,
    outer_iteration: Option<u32>,
    /// For a confirmation row, the evaluation it repeats.
    confirms: Option<u32>,
    /// Parameters at the start of `values`.
    parameters: u32,
    /// Cycles measured for it, aborted ones included.
    cycles: u32,
    purpose: CyclePurpose,
    /// Whether its cycles are all measured and its means final.
    complete: bool,
    feasible: bool,
    failed: bool,
    confirmed: Option<bool>,
}

impl Row {
    /// A row of `parameters` without cycles yet, for a cell of `points` thermal points.
    fn new(
        purpose: CyclePurpose,
        parameters: Vec<f64>,
        outer_iteration: Option<usize>,
        points: usize,
    ) -> Self {
        let count = parameters.len() as u32;
        let mut values = parameters;
        values.reserve_exact(points);
        values.resize(count as usize + points, 0.0);
        Self {
            values,
            generation_error: None,
            outer_iteration: outer_iteration.map(|o| o as u32),
            confirms: None,
            parameters: count,
            cycles: 0,
            purpose,
            complete: false,
            feasible: false,
            failed: false,
            confirmed: None,
        }
    }

    /// Parameters of the point [-].
    fn parameters(&self) -> &[f64] {
        &self.values[..self.parameters as usize]
    }

    /// Replaces the parameters, before any cycle is measured.
    fn set_parameters(&mut self, parameters: Vec<f64>, points: usize) {
        debug_assert_eq!(self.sample_count(points), 0);
        let count = parameters.len();
        let mut values = parameters;
        values.reserve_exact(points);
        values.resize(count + points, 0.0);
        self.values = values;
        self.parameters = count as u32;
    }

    /// The upper bound per point the row was judged on [°C] (meaningful once complete).
    fn upper_bound(&self, points: usize) -> &[f64] {
        let start = self.parameters as usize;
        &self.values[start..start + points]
    }

    fn set_upper_bound(&mut self, bound: &[f64]) {
        let start = self.parameters as usize;
        self.values[start..start + bound.len()].copy_from_slice(bound);
    }

    /// The completed cycles, in the order they were measured.
    fn samples(&self, points: usize) -> std::slice::ChunksExact<'_, f64> {
        self.values[self.parameters as usize + points..].chunks_exact(1 + 2 * points)
    }

    fn sample_count(&self, points: usize) -> usize {
        self.samples(points).len()
    }

    /// Keeps what the engine reads of a completed cycle's `evaluation`.
    fn push_sample(&mut self, evaluation: &CycleEvaluation) {
        debug_assert!(!self.complete, "a complete row takes no more cycles");
        let points = evaluation.constraints.len();
        // Rows mostly hold one cycle: no room is kept for more.
        self.values.reserve_exact(1 + 2 * points);
        self.values.push(evaluation.cycle_time_s);
        self.values
            .extend_from_slice(&evaluation.predicted_temperature_c);
        self.values.extend_from_slice(&evaluation.constraints);
    }
}

/// A completed cycle as a row keeps it: t_c, then T_pred per point, then c̃ per point.
#[derive(Clone, Copy)]
struct Kept<'a>(&'a [f64]);

impl Kept<'_> {
    fn points(&self) -> usize {
        (self.0.len() - 1) / 2
    }
}

/// Mean of `f` over the completed cycles `samples` (as the row's figures were computed when it
/// completed).
fn mean(samples: std::slice::ChunksExact<'_, f64>, f: impl Fn(Kept<'_>) -> f64) -> f64 {
    let count = samples.len() as f64;
    samples.map(|s| f(Kept(s))).sum::<f64>() / count
}

/// What the engine reads of a cycle's evaluation, just measured or kept.
trait CycleFigures {
    /// Measured cycle time t_c [s].
    fn cycle_time_s(&self) -> f64;
    /// Predicted stabilized temperature per point [°C].
    fn predicted_temperature_c(&self) -> &[f64];
    /// Scaled constraint per point [-].
    fn constraints(&self) -> &[f64];
}

impl CycleFigures for CycleEvaluation {
    fn cycle_time_s(&self) -> f64 {
        self.cycle_time_s
    }
    fn predicted_temperature_c(&self) -> &[f64] {
        &self.predicted_temperature_c
    }
    fn constraints(&self) -> &[f64] {
        &self.constraints
    }
}

impl CycleFigures for Kept<'_> {
    fn cycle_time_s(&self) -> f64 {
        self.0[0]
    }
    fn predicted_temperature_c(&self) -> &[f64] {
        &self.0[1..1 + self.points()]
    }
    fn constraints(&self) -> &[f64] {
        &self.0[1 + self.points()..]
    }
}

/// A recorded cycle as the engine keeps it, 16 bytes: the fingerprint of its measurement and
/// its [`RecordOutcome`]. The outcome's evaluation of the cycle is computed again from the
/// re-posted measurement, whose values are the recorded ones, and its next cycle is the one
/// after it.
struct Recorded {
    fingerprint: u64,
    evaluation: u32,
    state: SessionState,
    /// Whether the cycle completed (else it was aborted).
    measured: bool,
    evaluation_complete: bool,
    /// Whether a next cycle was pending after it.
    next: bool,
}

/// The motions of a parameter vector, the parameters they run, and their joints' torque peaks
/// as planned (see [`Engine::plan`]).
type Planned = (Vec<MotionRequest>, Vec<f64>, Vec<Vec<f64>>);

/// The pending cycle and what it is for.
struct Pending {
    request: CycleRequest,
    /// Sequence number of the optimizer's query, in the optimize phase.
    optimizer_seq: Option<u64>,
    /// Torque peaks of each motion's joints as planned (BANG-zero-BANG) [N·m]; empty when
    /// not known, and then computed again where needed.
    torques: Vec<Vec<f64>>,
}

/// The parameter box and the start of the optimizer.
struct Parameters {
    lower: Vec<f64>,
    upper: Vec<f64>,
    /// Per parameter, whether the upper bound is the joint limit rather than the user's
    /// `max_scale` (BANG-zero-BANG); empty otherwise.
    upper_is_joint_limit: Vec<bool>,
    /// Budget units of the spline kind, H_min·d_i^nominal per motion [K·s]; empty otherwise.
    budget_unit: Vec<f64>,
    /// First point of the optimizer's own parameters before any retreat [-].
    start: Vec<f64>,
}

/// The completed cycles grouped by the bits of their row's parameters, the groups of repeated
/// cycles the noise is learnt from, kept up to date as cycles are recorded: learning then walks
/// the repeated groups only, not the whole history. A row's parameters are final before its
/// first cycle is measured.
#[derive(Default)]
struct NoiseGroups {
    /// Per 64-bit hash of a parameter vector's bits, a row of its group.
    first: HashMap<u64, usize>,
    /// A row of each group whose hash another group took first (a hash collision).
    collided: Vec<usize>,
    /// The groups of two cycles or more, in the order of their parameters' bits.
    repeated: BTreeMap<Vec<u64>, RepeatedGroup>,
}

/// The cycles of one group of repeated cycles, in history order (row, then sample).
#[derive(Default)]
struct RepeatedGroup {
    /// (row, sample) of each cycle.
    cycles: Vec<(u32, u32)>,
    /// Duty part of the rise per point of each cycle, T_j − T_amb − γ_j [K], one cycle after
    /// another.
    duty: Vec<f64>,
}

impl NoiseGroups {
    /// Adds cycle `sample` of row `row`, whose parameters' bits are `bits`: `same(r)` tells
    /// whether row `r` has the same parameters, `duty(r, s)` is the duty part of the rise of
    /// cycle `s` of row `r`.
    fn add(
        &mut self,
        row: usize,
        sample: usize,
        bits: Vec<u64>,
        same: impl Fn(usize) -> bool,
        duty: impl Fn(usize, usize) -> Vec<f64>,
    ) {
        let mut hasher = DefaultHasher::new();
        bits.hash(&mut hasher);
        let hash = hasher.finish();
        let known = match self.first.get(&hash) {
            Some(&r) if same(r) => Some(r),
            _ => self.collided.iter().copied().find(|&r| same(r)),
        };
        let Some(known) = known else {
            // The first cycle of its group: alone, it tells nothing about the noise.
            match self.first.entry(hash) {
                Entry::Occupied(_) => self.collided.push(row),
                Entry::Vacant(slot) => {
                    slot.insert(row);
                }
            }
            return;
        };
        let group = self.repeated.entry(bits).or_default();
        if group.cycles.is_empty() {
            // The group's first cycle, the first sample of the row that opened the group.
            group.cycles.push((known as u32, 0));
            group.duty.extend(duty(known, 0));
        }
        let cycle = (row as u32, sample as u32);
        let at = group.cycles.partition_point(|c| *c < cycle);
        group.cycles.insert(at, cycle);
        let values = duty(row, sample);
        let start = at * values.len();
        group.duty.splice(start..start, values);
    }
}

/// An optimization session as a deterministic state machine: paper §3.3, Table 1 and Fig. 3.
///
/// The measurement log is the source of truth: [`Engine::new`] followed by [`Engine::record`]
/// of the stored measurements, in order, reproduces every request, the status and the result
/// bit for bit. Idempotence is decided here: a re-post of an already recorded cycle with the
/// same values (compared by a 64-bit fingerprint of its values, however its JSON was spelled)
/// returns the recorded outcome and changes nothing; with other values it is refused.
pub struct Engine {
    cell: CellModel,
    motions: Vec<PreparedMotion>,
    spec: SessionSpec,
    parameters: Parameters,
    phase: SessionPhase,
    state: SessionState,
    stop_reason: Option<StopReason>,
    optimizer: Option<ConstrainedOptimizer>,
    pending: Option<Pending>,
    /// One per evaluation, in order.
    rows: Vec<Row>,
    /// The completed cycles grouped by their parameters, for learning the noise.
    noise_groups: NoiseGroups,
    /// Per recorded cycle (index k − 1): fingerprint and outcome.
    recorded: Vec<Recorded>,
    retreats: u32,
    aborted_in_a_row: u32,
    /// Measured nominal cycle time, the objective's unit [s].
    nominal_time: Option<f64>,
    best: Option<usize>,
    best_motions: Vec<MotionRequest>,
    best_bindings: Vec<MotionBinding>,
    last_complete: Option<usize>,
    last_bindings: Vec<MotionBinding>,
    /// Best feasible cycle time when it last improved beyond the noise, and the number of
    /// completed optimizer evaluations then [s].
    progress: Option<(f64, usize)>,
    /// Completed optimizer evaluations.
    optimizer_evaluations: usize,
    /// Request of the last optimizer point, for its repeated cycles.
    last_request: Option<CycleRequest>,
    message: Option<String>,
    /// The nominal motions, the safest cycle before any is measured.
    nominal_motions: Vec<MotionRequest>,
    /// Fastest evaluation screened within the limits, not yet confirmed.
    candidate: Option<usize>,
    /// Noise of one cycle's temperature prediction.
    noise: ThermalNoise,
    /// State and reason the session ends with once its confirmation is done.
    concluding: Option<(SessionState, StopReason)>,
    confirm_attempts: u32,
    /// The live guard and the request it holds back.
    guard: Option<(GuardStatus, Option<Pending>)>,
    guard_cycles: u64,
    /// Modifier adaptation while it proposes the cycles ([`Strategy::Model`]).
    adaptation: Option<Adaptation>,
    /// Whether the model strategy handed over to the derivative-free optimizer.
    handed_over: bool,
    /// How a converged derivative-free BANG-zero-BANG search ended, once the cell's model
    /// refines its result ([`POLISH_RADIUS`]).
    polish_of: Option<(SessionState, StopReason)>,
    /// The search's confirmed best when the refinement started.
    polish_from: Option<usize>,
    /// Cycles of start, retreat and optimizer points that became the fastest screened
    /// candidate, and those that did not.
    improving_cycles: u64,
    exploring_cycles: u64,
}

impl Engine {
    /// Starts a session for `task` on `cell`; the first pending cycle runs the nominal settings.
    /// Refuses a spline session whose cycles would take longer to compute than a request may
    /// wait (motions × knots² above [`super::MAX_SPLINE_WORK`], motions × grid points above
    /// [`super::MAX_CONVEX_WORK`]), and a session whose history would outgrow
    /// [`MAX_CYCLE_MOTIONS`].
    pub fn new(cell: CellModel, task: &TaskSpec, spec: SessionSpec) -> Result<Self, SessionError> {
        if let SessionKind::Spline {
            knots,
            solver: None | Some(BudgetSolver::Spline),
            ..
        } = &spec.generator
        {
            let motions = task.motions.len();
            let most = max_session_knots(motions);
            if *knots > most {
                return Err(SessionError::spec(
                    "generator.knots",
                    format!(
                        "{knots} knots on each of {motions} motions is more than a cycle may \
                         compute within a request; at most {most} for this task"
                    ),
                ));
            }
        }
        if let SessionKind::Spline {
            grid_points,
            solver: Some(BudgetSolver::Convex),
            ..
        } = &spec.generator
        {
            let motions = task.motions.len();
            let most = max_session_grid_points(motions);
            if most < MIN_SESSION_GRID_POINTS {
                return Err(SessionError::spec(
                    "generator.solver",
                    format!(
                        "convex motions on each of {motions} motions are more than a cycle may \
                         compute within a request (at most {} motions); use the spline solver",
                        MAX_CONVEX_WORK / MIN_SESSION_GRID_POINTS
                    ),
                ));
            }
            if *grid_points > most {
                return Err(SessionError::spec(
                    "generator.grid_points",
                    format!(
                        "{grid_points} grid points on each of {motions} motions is more than a \
                         cycle may compute within a request; at most {most} for this task"
                    ),
                ));
            }
        }
        let motions = task.motions.len().max(1) as u64;
        if spec.stop.max_cycles.saturating_mul(motions) > MAX_CYCLE_MOTIONS {
            return Err(SessionError::spec(
                "stop.max_cycles",
                format!(
                    "{} cycles of {motions} motions is more history than a session keeps; at \
                     most {} for this task",
                    spec.stop.max_cycles,
                    MAX_CYCLE_MOTIONS / motions
                ),
            ));
        }
        Self::set_up(cell, task, spec)
    }

    /// [`Self::new`] without the bound on the cost of a cycle, which sessions stored before
    /// it existed must not fail on when they are replayed.
    fn set_up(cell: CellModel, task: &TaskSpec, spec: SessionSpec) -> Result<Self, SessionError> {
        spec.validate()?;
        let motions = prepare(&cell, task)?;
        let mut nominal = Vec::with_capacity(motions.len());
        for (i, m) in motions.iter().enumerate() {
            let request = bang_zero_bang_motion(&cell, i, m, [1.0; 3])
                .map_err(|e| SessionError::task(format!("motions[{i}].nominal"), e.to_string()))?;
            nominal.push(request);
        }
        let parameters = match &spec.generator {
            SessionKind::BangZeroBang {
                min_scale,
                max_scale,
            } => {
                let (mut lower, mut upper, mut joint) = (Vec::new(), Vec::new(), Vec::new());
                for m in &motions {
                    let n = &m.nominal;
                    for pct in [n.acceleration_pct, n.velocity_pct, n.deceleration_pct] {
                        // 100 % of the joint limit, unless the user bounds the scale lower.
                        let joint_limit = 100.0 / pct;
                        lower.push(*min_scale);
                        match max_scale {
                            Some(user) if *user < joint_limit => {
                                upper.push(*user);
                                joint.push(false);
                            }
                            _ => {
                                upper.push(joint_limit);
                                joint.push(true);
                            }
                        }
                    }
                }
                Parameters {
                    start: vec![1.0; lower.len()],
                    lower,
                    upper,
                    upper_is_joint_limit: joint,
                    budget_unit: Vec::new(),
                }
            }
            SessionKind::Spline { budget_span, .. } => {
                let thermal = cell.thermal();
                let least_headroom = thermal.headroom().min();
                let (mut lower, mut upper, mut unit, mut start) =
                    (Vec::new(), Vec::new(), Vec::new(), Vec::new());
                for (i, m) in motions.iter().enumerate() {
                    let row = |request: &MotionRequest| {
                        request
                            .profile()
                            .evaluate(&m.path, thermal)
                            .constraint
                            .iter()
                            .fold(f64::NEG_INFINITY, |a, c| a.max(*c))
                    };
                    let duration = nominal[i].duration_s;
                    let scale = least_headroom * duration;
                    let (fastest, _, _) = bang_zero_bang_within_limits(&cell, i, m, [100.0; 3])
                        .map_err(|e| SessionError::task(format!("motions[{i}]"), e.to_string()))?;
                    // Budgets of problem (6) that reproduce the nominal and the fastest
                    // BANG-zero-BANG motion's heating, in units of H_min·d_i^nominal.
                    let x0 = row(&nominal[i]) / scale;
                    let x_fast = row(&fastest) / scale;
                    start.push(x0);
                    lower.push(x0 - budget_span);
                    upper.push(x0.max(x_fast) + SPLINE_UPPER_MARGIN * budget_span);
                    unit.push(scale);
                }
                Parameters {
                    lower,
                    upper,
                    upper_is_joint_limit: Vec::new(),
                    budget_unit: unit,
                    start,
                }
            }
        };
        let points = cell.thermal().points();
        spec.safety
            .validate(points)
            .map_err(|(field, reason)| SessionError::spec(field, reason))?;
        let noise = ThermalNoise::new(spec.safety.temperature_noise_k.as_deref());
        let nominal_parameters = match spec.generator {
            SessionKind::BangZeroBang { .. } => vec![1.0; motions.len() * 3],
            SessionKind::Spline { .. } => Vec::new(),
        };
        let request = CycleRequest {
            cycle: 1,
            evaluation: 0,
            sample: 0,
            purpose: CyclePurpose::Nominal,
            parameters: nominal_parameters.clone(),
            predicted_cycle_time_s: predicted_cycle_time(&nominal),
            motions: nominal.clone(),
        };
        let mut engine = Self {
            cell,
            motions,
            spec,
            parameters,
            phase: SessionPhase::Nominal,
            state: SessionState::Running,
            stop_reason: None,
            optimizer: None,
            pending: None,
            rows: Vec::new(),
            noise_groups: NoiseGroups::default(),
            recorded: Vec::new(),
            retreats: 0,
            aborted_in_a_row: 0,
            nominal_time: None,
            best: None,
            best_motions: Vec::new(),
            best_bindings: Vec::new(),
            last_complete: None,
            last_bindings: Vec::new(),
            last_request: None,
            progress: None,
            optimizer_evaluations: 0,
            message: None,
            nominal_motions: nominal,
            candidate: None,
            noise,
            concluding: None,
            confirm_attempts: 0,
            guard: None,
            guard_cycles: 0,
            adaptation: None,
            handed_over: false,
            polish_of: None,
            polish_from: None,
            improving_cycles: 0,
            exploring_cycles: 0,
        };
        engine.push_row(CyclePurpose::Nominal, nominal_parameters, None);
        engine.pending = Some(Pending {
            request,
            optimizer_seq: None,
            torques: Vec::new(),
        });
        Ok(engine)
    }

    /// Starts a session and records `measurements` in order: the state of a session whose
    /// measurement log this is.
    pub fn replay(
        cell: CellModel,
        task: &TaskSpec,
        spec: SessionSpec,
        measurements: &[Measurement],
    ) -> Result<Self, SessionError> {
        let mut engine = Self::set_up(cell, task, spec)?;
        for m in measurements {
            engine.record(m)?;
        }
        Ok(engine)
    }

    /// The cycle to run next, `None` once the session has ended.
    pub fn pending(&self) -> Option<&CycleRequest> {
        self.pending.as_ref().map(|p| &p.request)
    }

    /// The session's settings.
    pub fn spec(&self) -> &SessionSpec {
        &self.spec
    }

    /// The cell the session runs on.
    pub fn cell(&self) -> &CellModel {
        &self.cell
    }

    /// Cycles measured so far, aborted ones included.
    pub fn cycles_used(&self) -> u64 {
        self.recorded.len() as u64
    }

    /// Whether the session has ended.
    pub fn is_finished(&self) -> bool {
        self.state != SessionState::Running
    }

    /// Lower and upper bounds of the parameters [-].
    pub fn bounds(&self) -> (&[f64], &[f64]) {
        (&self.parameters.lower, &self.parameters.upper)
    }

    /// One row per evaluation, in order, built from what the engine keeps of each.
    pub fn history(&self) -> Vec<HistoryRow> {
        let mut cycles: Vec<Vec<u64>> = self
            .rows
            .iter()
            .map(|r| Vec::with_capacity(r.cycles as usize))
            .collect();
        for (i, recorded) in self.recorded.iter().enumerate() {
            cycles[recorded.evaluation as usize].push(i as u64 + 1);
        }
        cycles
            .into_iter()
            .enumerate()
            .map(|(index, cycles)| self.history_row(index, cycles))
            .collect()
    }

    /// The history row of evaluation `index`, whose cycles are `cycles`.
    fn history_row(&self, index: usize, cycles: Vec<u64>) -> HistoryRow {
        let row = &self.rows[index];
        HistoryRow {
            evaluation: index,
            purpose: row.purpose,
            parameters: row.parameters().to_vec(),
            cycles,
            cycle_time_s: self.cycle_time(index),
            constraints: self.mean_constraints(index),
            predicted_temperature_c: self.mean_temperatures(index),
            feasible: row.feasible,
            failed: row.failed,
            generation_error: row.generation_error.as_deref().map(str::to_owned),
            outer_iteration: row.outer_iteration.map(|o| o as usize),
            upper_bound_c: if row.complete {
                row.upper_bound(self.points()).to_vec()
            } else {
                Vec::new()
            },
            confirms: row.confirms.map(|c| c as usize),
            confirmed: row.confirmed,
        }
    }

    /// Whether cycle `cycle` has been recorded.
    pub fn is_recorded(&self, cycle: u64) -> bool {
        cycle >= 1 && cycle <= self.cycles_used()
    }

    /// The outcome of cycle `cycle`, recorded as `recorded` from `measurement` (the re-post
    /// of it, whose values are the recorded ones).
    fn outcome(
        &self,
        cycle: u64,
        recorded: &Recorded,
        measurement: &Measurement,
    ) -> Result<RecordOutcome, SessionError> {
        let measured = match measurement {
            Measurement::Completed {
                cycle_time_s, duty, ..
            } if recorded.measured => Some(evaluate(self.cell.thermal(), *cycle_time_s, duty)?),
            _ => None,
        };
        Ok(RecordOutcome {
            cycle,
            evaluation: recorded.evaluation as usize,
            measured,
            evaluation_complete: recorded.evaluation_complete,
            state: recorded.state,
            next_cycle: recorded.next.then_some(cycle + 1),
        })
    }

    /// Thermal points of the cell.
    fn points(&self) -> usize {
        self.cell.thermal().points()
    }

    /// The completed cycles of row `row`, in order.
    fn kept(&self, row: usize) -> std::slice::ChunksExact<'_, f64> {
        self.rows[row].samples(self.points())
    }

    /// Completed cycles of row `row`.
    fn sample_count(&self, row: usize) -> usize {
        self.kept(row).len()
    }

    /// Mean measured cycle time of row `row` [s], `None` while incomplete.
    fn cycle_time(&self, row: usize) -> Option<f64> {
        self.rows[row]
            .complete
            .then(|| mean(self.kept(row), |s| s.cycle_time_s()))
    }

    /// Mean scaled constraint per point of row `row` [-], empty while incomplete.
    fn mean_constraints(&self, row: usize) -> Vec<f64> {
        if !self.rows[row].complete {
            return Vec::new();
        }
        (0..self.points())
            .map(|j| mean(self.kept(row), |s| s.constraints()[j]))
            .collect()
    }

    /// Mean predicted stabilized temperature per point of row `row` [°C], empty while
    /// incomplete.
    fn mean_temperatures(&self, row: usize) -> Vec<f64> {
        if !self.rows[row].complete {
            return Vec::new();
        }
        (0..self.points())
            .map(|j| mean(self.kept(row), |s| s.predicted_temperature_c()[j]))
            .collect()
    }

    /// Records the measurement of the pending cycle and advances the optimizer. On error
    /// nothing changes. A re-post of a recorded cycle with an identical body returns the
    /// recorded outcome.
    pub fn record(&mut self, measurement: &Measurement) -> Result<RecordOutcome, SessionError> {
        let cycle = measurement.cycle();
        let print = fingerprint(measurement);
        if let Some(recorded) = cycle
            .checked_sub(1)
            .and_then(|i| self.recorded.get(i as usize))
        {
            return if recorded.fingerprint == print {
                self.outcome(cycle, recorded, measurement)
            } else {
                Err(SessionError::ConflictingRepost {
                    cycle,
                    pending: self.pending().map_or(0, |p| p.cycle),
                })
            };
        }
        let Some(pending) = &self.pending else {
            return Err(SessionError::Ended {
                cycle,
                cycles_used: self.cycles_used(),
            });
        };
        if pending.request.cycle != cycle {
            return Err(SessionError::WrongCycle {
                cycle,
                pending: pending.request.cycle,
            });
        }
        if let Some(readings) = measurement.motor_temperatures() {
            self.check_readings(readings)?;
        }
        let measured = match measurement {
            Measurement::Completed {
                cycle_time_s, duty, ..
            } => Some(evaluate(self.cell.thermal(), *cycle_time_s, duty)?),
            Measurement::Aborted { reason, .. } => {
                check_reason(reason)?;
                None
            }
        };
        // Validated: from here on the session moves.
        let pending = self.pending.take().expect("checked above");
        let row = pending.request.evaluation;
        let purpose = self.rows[row].purpose;
        self.rows[row].cycles += 1;
        let complete = match &measured {
            Some(evaluation) => {
                self.aborted_in_a_row = 0;
                self.rows[row].push_sample(evaluation);
                self.group_sample(row);
                let complete = self.sample_count(row) == self.required_samples(purpose);
                if complete {
                    self.finish_row(row, &pending.request.motions, &pending.torques);
                }
                complete
            }
            None => {
                self.aborted_in_a_row += 1;
                false
            }
        };
        if purpose == CyclePurpose::Guard {
            if measured.is_none() {
                self.rows[row].failed = true;
                if self.aborted_in_a_row >= MAX_ABORTED_IN_A_ROW {
                    self.end(SessionState::Failed, StopReason::TooManyAbortedCycles);
                }
            }
        } else {
            self.advance(pending, measured.as_ref(), complete);
        }
        self.watch(cycle, measurement.motor_temperatures());
        if self.state == SessionState::Running && self.pending.is_some() {
            let used = self.recorded.len() as u64 + 1;
            let max = self.spec.stop.max_cycles;
            let reserve = u64::from(self.spec.safety.confirmations);
            if used >= max {
                self.end(SessionState::Stopped, StopReason::MaxCycles);
            } else if used + reserve >= max
                && self.guard.is_none()
                && !matches!(self.phase, SessionPhase::Confirm | SessionPhase::Nominal)
            {
                // The last cycles confirm the fastest candidate (the nominal's repeats are its
                // own confirmation).
                self.conclude(SessionState::Stopped, StopReason::MaxCycles);
            }
        }
        let outcome = RecordOutcome {
            cycle,
            evaluation: row,
            measured,
            evaluation_complete: complete,
            state: self.state,
            next_cycle: self.pending().map(|p| p.cycle),
        };
        debug_assert!(outcome.next_cycle.is_none_or(|next| next == cycle + 1));
        self.recorded.push(Recorded {
            fingerprint: print,
            evaluation: row as u32,
            state: outcome.state,
            measured: outcome.measured.is_some(),
            evaluation_complete: complete,
            next: outcome.next_cycle.is_some(),
        });
        Ok(outcome)
    }

    /// Status for dashboards.
    pub fn status(&self) -> SessionStatus {
        let nominal = self.nominal_time;
        let best_time = self.best.and_then(|b| self.cycle_time(b));
        let (multipliers, penalties, outer_iteration, mut trust_radius) = match &self.optimizer {
            Some(o) => (
                if self.spec.penalty.method == super::spec::PenaltyKind::AugmentedLagrangian {
                    o.multipliers().to_vec()
                } else {
                    Vec::new()
                },
                o.penalties().to_vec(),
                o.outer_iteration(),
                Some(o.rho()),
            ),
            None => (Vec::new(), Vec::new(), 0, None),
        };
        if let Some(a) = &self.adaptation {
            trust_radius = Some(a.radius());
        }
        SessionStatus {
            state: self.state,
            stop_reason: self.stop_reason,
            phase: self.phase,
            cycles_used: self.cycles_used(),
            evaluations: self.rows.len(),
            pending_cycle: self.pending().map(|p| p.cycle),
            nominal_cycle_time_s: nominal,
            nominal_feasible: self.rows.first().filter(|r| r.complete).map(|r| r.feasible),
            retreats: self.retreats,
            current_cycle_time_s: self.last_complete.and_then(|r| self.cycle_time(r)),
            best_cycle_time_s: best_time,
            gain: best_time.zip(nominal).map(|(b, n)| gain(b, n)),
            constraints: self
                .last_complete
                .map(|r| self.mean_constraints(r))
                .unwrap_or_default(),
            predicted_temperature_c: self
                .last_complete
                .map(|r| self.mean_temperatures(r))
                .unwrap_or_default(),
            best_predicted_temperature_c: self
                .best
                .map(|r| self.mean_temperatures(r))
                .unwrap_or_default(),
            max_temperature_c: self.max_temperatures(),
            multipliers,
            penalties,
            outer_iteration,
            trust_radius,
            message: self.message.clone(),
            limited_by: self.last_bindings.clone(),
            best_limited_by: self.best_bindings.clone(),
            candidate_cycle_time_s: self.candidate.and_then(|c| self.cycle_time(c)),
            thermal_noise: self.noise.clone(),
            guard: self.guard.as_ref().map(|(g, _)| g.clone()),
            guard_cycles: self.guard_cycles,
            strategy: if self.handed_over {
                Strategy::DerivativeFree
            } else {
                self.spec.strategy()
            },
            improving_cycles: self.improving_cycles,
            exploring_cycles: self.exploring_cycles,
        }
    }

    /// The best feasible cycle so far (final once the session has ended), `None` before any
    /// feasible measurement.
    pub fn result(&self) -> Option<SessionResult> {
        let index = self.best?;
        let row = &self.rows[index];
        let nominal = self.nominal_time?;
        let cycle_time = self.cycle_time(index)?;
        let temperature = self.mean_temperatures(index);
        Some(SessionResult {
            is_final: self.is_finished(),
            evaluation: index,
            parameters: row.parameters().to_vec(),
            cycle_time_s: cycle_time,
            nominal_cycle_time_s: nominal,
            gain: gain(cycle_time, nominal),
            max_temperature_c: self.max_temperatures(),
            constraints: self.mean_constraints(index),
            motions: self.best_motions.clone(),
            limited_by: self.best_bindings.clone(),
            measurements: self.sample_count(index),
            temperature_std_k: self.temperature_std(&temperature),
            predicted_temperature_c: temperature,
            upper_bound_c: row.upper_bound(self.points()).to_vec(),
            confidence: self.spec.safety.confidence,
        })
    }

    /// σ of one cycle's predicted temperature per point at mean temperatures `mean_c` [K].
    fn temperature_std(&self, mean_c: &[f64]) -> Vec<f64> {
        let duty = self.duty(mean_c);
        (0..mean_c.len())
            .map(|j| self.noise.std_k(j, duty[j]))
            .collect()
    }

    /// Duty part of the rise per point, T_j − T_amb − γ_j [K].
    fn duty(&self, temperature_c: &[f64]) -> Vec<f64> {
        let thermal = self.cell.thermal();
        let gamma = thermal.constant_rise();
        temperature_c
            .iter()
            .enumerate()
            .map(|(j, t)| t - thermal.ambient_c() - gamma[j])
            .collect()
    }

    /// Guard per point [°C]: the session's, else T_max.
    fn guard_c(&self) -> Vec<f64> {
        self.spec
            .safety
            .guard_c
            .clone()
            .unwrap_or_else(|| self.max_temperatures())
    }

    /// Checks motor temperature readings; errors name the field.
    fn check_readings(&self, readings: &[f64]) -> Result<(), SessionError> {
        let points = self.cell.thermal().points();
        if readings.len() != points {
            return Err(SessionError::measurement(
                "motor_temperature_c",
                format!(
                    "has {} entries, the cell has {points} thermal points",
                    readings.len()
                ),
            ));
        }
        let (low, high) = MOTOR_TEMPERATURE_RANGE_C;
        if let Some(j) = readings
            .iter()
            .position(|r| !(r.is_finite() && (low..=high).contains(r)))
        {
            return Err(SessionError::measurement(
                format!("motor_temperature_c[{j}]"),
                format!("{} °C must be in [{low}, {high}]", readings[j]),
            ));
        }
        Ok(())
    }

    /// Samples a row needs before it is complete: the nominal is measured as often as a
    /// confirmation, so that the noise is known before the optimizer starts.
    fn required_samples(&self, purpose: CyclePurpose) -> usize {
        let k = self.spec.cycles_per_evaluation as usize;
        let confirmations = self.spec.safety.confirmations as usize;
        match purpose {
            CyclePurpose::Nominal => k.max(confirmations),
            CyclePurpose::Confirm => confirmations,
            CyclePurpose::Guard => 1,
            CyclePurpose::Start | CyclePurpose::Retreat | CyclePurpose::Optimize => k,
        }
    }

    /// Files the last completed cycle of row `row` in its group of the same parameters.
    fn group_sample(&mut self, row: usize) {
        let sample = self.sample_count(row) - 1;
        let bits = |r: usize| self.rows[r].parameters().iter().map(|p| p.to_bits());
        let key: Vec<u64> = bits(row).collect();
        let mut groups = std::mem::take(&mut self.noise_groups);
        groups.add(
            row,
            sample,
            key.clone(),
            |r| bits(r).eq(key.iter().copied()),
            |r, s| {
                let kept = Kept(self.kept(r).nth(s).expect("a completed cycle of the row"));
                self.duty(kept.predicted_temperature_c())
            },
        );
        self.noise_groups = groups;
    }

    /// Learns the noise from every group of repeated cycles (rows with the same parameters),
    /// in the order of their parameters' bits and within a group in history order; groups of
    /// one cycle tell nothing and are left out.
    fn refresh_noise(&mut self) {
        let points = self.cell.thermal().points();
        self.noise.learn(
            points,
            self.noise_groups
                .repeated
                .values()
                .map(|g| g.duty.as_slice()),
        );
    }

    /// Upper bound of the confirmation of a row measured on fresh cycles, `None` while the
    /// noise is unknown.
    fn confirmation_bound(&self, row: usize) -> Option<Vec<f64>> {
        let q = self
            .noise
            .confirmation_quantile(self.spec.safety.confidence)?;
        let temperature = self.mean_temperatures(row);
        let duty = self.duty(&temperature);
        Some(upper_bounds(
            &self.noise,
            &temperature,
            &duty,
            self.sample_count(row),
            q,
        ))
    }

    /// Ends the optimization: confirms the fastest screened candidate faster than the
    /// confirmed best by fresh cycles first, if the cycle budget allows, then ends with
    /// `state` and `reason`.
    fn conclude(&mut self, state: SessionState, reason: StopReason) {
        if state == SessionState::Failed {
            self.end(state, reason);
            return;
        }
        let confirmations = u64::from(self.spec.safety.confirmations);
        let best_time = self.best.and_then(|b| self.cycle_time(b));
        let offset = self.confirmation_offset();
        let max_c = self.max_temperatures();
        let z = self.spec.safety.screening_quantile() + SELECTION_ALLOWANCE;
        let k = self.spec.cycles_per_evaluation as usize;
        let next = (0..self.rows.len())
            .filter_map(|i| {
                let r = &self.rows[i];
                let eligible = matches!(
                    r.purpose,
                    CyclePurpose::Start | CyclePurpose::Retreat | CyclePurpose::Optimize
                ) && r.feasible
                    && !r.failed
                    && r.confirmed.is_none();
                let time = self.cycle_time(i).filter(|_| eligible)?;
                (best_time.is_none_or(|b| time < b) && {
                    let temperature = self.mean_temperatures(i);
                    let duty = self.duty(&temperature);
                    upper_bounds(&self.noise, &temperature, &duty, k, z)
                        .iter()
                        .enumerate()
                        .all(|(j, b)| b + offset[j] <= max_c[j])
                })
                .then_some((i, time))
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i);
        let fits = self.recorded.len() as u64 + 1 + confirmations <= self.spec.stop.max_cycles;
        match next {
            Some(candidate) if fits && self.confirm_attempts < MAX_CONFIRMATION_ATTEMPTS => {
                self.confirm_attempts += 1;
                self.concluding = Some((state, reason));
                self.phase = SessionPhase::Confirm;
                let parameters = self.rows[candidate].parameters().to_vec();
                let row = self.push_row(CyclePurpose::Confirm, parameters, None);
                self.rows[row].confirms = Some(candidate as u32);
                if !self.propose(row, None) {
                    self.rows[candidate].confirmed = Some(false);
                    self.conclude(state, reason);
                }
            }
            // The model's search ended without a confirmed gain (a candidate read hot on its
            // fresh cycles): the derivative-free optimizer gets its turn, from the nominal.
            _ if self.adaptation.is_some()
                && !self.handed_over
                && self.polish_of.is_none()
                && self.best.is_none_or(|b| b == 0)
                && self.recorded.len() as u64 + 1 + 2 * confirmations
                    < self.spec.stop.max_cycles =>
            {
                self.adaptation = None;
                self.handed_over = true;
                self.concluding = None;
                self.message = Some(
                    "the cell's model, corrected by the measurements, found no cycle that fresh \
                     cycles confirmed under the limits; the derivative-free optimizer takes over \
                     from the nominal settings"
                        .into(),
                );
                let x0 = self.rows[0].parameters().to_vec();
                self.start_derivative_free(0, x0);
            }
            _ if self.may_polish(state) => self.start_polish(state, reason),
            _ => {
                self.note_polish();
                let (state, reason) = self.with_evidence(state, reason);
                if self.best.is_none_or(|b| b == 0) && self.candidate.is_some() {
                    self.message = Some(format!(
                        "no cycle faster than the nominal one was confirmed under the \
                         temperature limits at {} % confidence by {confirmations} fresh cycles",
                        100.0 * self.spec.safety.confidence
                    ));
                }
                self.end(state, reason);
            }
        }
    }

    /// `Converged` only with evidence that no more gain is available: every motion of the
    /// result is bound by something (issue: honest stops); otherwise stopped, saying what ran
    /// out.
    fn with_evidence(
        &mut self,
        state: SessionState,
        reason: StopReason,
    ) -> (SessionState, StopReason) {
        if state != SessionState::Converged {
            return (state, reason);
        }
        let free: Vec<String> = self
            .best_bindings
            .iter()
            .filter(|m| m.binding == super::binding::Binding::None)
            .map(|m| m.motion.to_string())
            .collect();
        if self.best.is_some() && !self.best_bindings.is_empty() && free.is_empty() {
            return (state, reason);
        }
        self.message = Some(if self.best.is_none_or(|b| b == 0) {
            "stopped without a confirmed cycle faster than the nominal one".to_owned()
        } else {
            format!(
                "stopped without evidence that no more gain is available: at the result, \
                 motion(s) {} are bound by no thermal point, joint limit or scale bound",
                free.join(", ")
            )
        });
        let reason = match reason {
            StopReason::Converged => StopReason::TrustRegionExhausted,
            other => other,
        };
        (SessionState::Stopped, reason)
    }

    /// Per point, the largest amount by which a failed confirmation's bound exceeded its
    /// candidate's own reading plus allowance [K]: candidates after a failure must be read that
    /// much cooler, so that the next attempt learns from the last (0 before any failure).
    fn confirmation_offset(&self) -> Vec<f64> {
        let points = self.cell.thermal().points();
        let z = self.spec.safety.screening_quantile() + SELECTION_ALLOWANCE;
        let k = self.spec.cycles_per_evaluation as usize;
        let mut offset = vec![0.0_f64; points];
        for row in &self.rows {
            let (Some(candidate), Some(false)) = (row.confirms, row.confirmed) else {
                continue;
            };
            let candidate = candidate as usize;
            if !row.complete || !self.rows[candidate].complete {
                continue;
            }
            let temperature = self.mean_temperatures(candidate);
            let duty = self.duty(&temperature);
            let aimed = upper_bounds(&self.noise, &temperature, &duty, k, z);
            let bound = row.upper_bound(points);
            for j in 0..points {
                offset[j] = offset[j].max(bound[j] - aimed[j]);
            }
        }
        offset
    }

    /// The live guard: after a reading above it, hands out the safest known cycle until a
    /// reading is back under it, then the cycle it held back.
    fn watch(&mut self, cycle: u64, readings: Option<&[f64]>) {
        if self.state != SessionState::Running {
            self.guard = None;
            return;
        }
        let guard_c = self.guard_c();
        let hot: Option<Vec<usize>> =
            readings.map(|r| (0..r.len()).filter(|&j| r[j] > guard_c[j]).collect());
        let describe = |r: &[f64], hot: &[usize]| {
            hot.iter()
                .map(|&j| {
                    // Thermal points are P1, P2, … for people, as on the dashboard.
                    format!(
                        "P{}: {:.1} °C over a guard of {:.1} °C",
                        j + 1,
                        r[j],
                        guard_c[j]
                    )
                })
                .collect::<Vec<_>>()
                .join(", ")
        };
        match (self.guard.take(), hot) {
            (None, Some(hot)) if !hot.is_empty() && self.pending.is_some() => {
                let readings = readings.expect("hot points come from readings");
                let deferred = self.pending.take();
                let safe = self.safest_row();
                self.message = Some(format!(
                    "motor temperature read above the guard after cycle {cycle} ({}): handing \
                     out the safest known cycle (evaluation {safe}) until the readings are back \
                     under the guard",
                    describe(readings, &hot)
                ));
                let status = GuardStatus {
                    since_cycle: cycle,
                    readings_c: Some(readings.to_vec()),
                    guard_c,
                    safe_evaluation: safe,
                };
                self.guard = Some((status, deferred));
                self.propose_guard();
            }
            (None, _) => {}
            (Some((status, deferred)), Some(hot)) if hot.is_empty() => {
                self.message = Some(format!(
                    "motor temperatures back under the guard after cycle {cycle}, {} cycles \
                     after the reading of cycle {}; the session goes on",
                    cycle - status.since_cycle,
                    status.since_cycle
                ));
                if let Some(mut pending) = deferred {
                    pending.request.cycle = self.next_cycle();
                    self.pending = Some(pending);
                }
            }
            (Some((mut status, deferred)), _) => {
                status.readings_c = readings.map(<[f64]>::to_vec);
                if readings.is_none() {
                    self.message = Some(format!(
                        "cycle {cycle} carried no motor temperature reading: the guard holds the \
                         safest known cycle until a reading is under it"
                    ));
                }
                self.guard = Some((status, deferred));
                self.propose_guard();
            }
        }
    }

    /// The completed evaluation with the lowest worst-point temperature, else the nominal.
    fn safest_row(&self) -> usize {
        (0..self.rows.len())
            .filter(|&r| self.rows[r].complete && !self.rows[r].failed)
            .map(|r| {
                let worst = self
                    .mean_constraints(r)
                    .iter()
                    .fold(f64::NEG_INFINITY, |a, c| a.max(*c));
                (r, worst)
            })
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map_or(0, |(row, _)| row)
    }

    /// Makes a cycle of the safest known evaluation pending, as a guard row.
    fn propose_guard(&mut self) {
        let Some((status, _)) = &self.guard else {
            return;
        };
        let safe = status.safe_evaluation;
        let parameters = self.rows[safe].parameters().to_vec();
        let motions = if self.rows[safe].purpose == CyclePurpose::Nominal {
            self.nominal_motions.clone()
        } else {
            self.plan(&parameters)
                .map(|(motions, _, _)| motions)
                .unwrap_or_else(|_| self.nominal_motions.clone())
        };
        let row = self.push_row(CyclePurpose::Guard, parameters.clone(), None);
        self.guard_cycles += 1;
        self.pending = Some(Pending {
            request: CycleRequest {
                cycle: self.next_cycle(),
                evaluation: row,
                sample: 0,
                purpose: CyclePurpose::Guard,
                parameters,
                predicted_cycle_time_s: predicted_cycle_time(&motions),
                motions,
            },
            optimizer_seq: None,
            torques: Vec::new(),
        });
    }

    /// Maximum authorized temperature per point [°C].
    fn max_temperatures(&self) -> Vec<f64> {
        self.cell.thermal().max_c().iter().copied().collect()
    }

    fn push_row(
        &mut self,
        purpose: CyclePurpose,
        parameters: Vec<f64>,
        outer_iteration: Option<usize>,
    ) -> usize {
        let index = self.rows.len();
        let points = self.points();
        self.rows
            .push(Row::new(purpose, parameters, outer_iteration, points));
        index
    }

    /// Means of a completed evaluation; the best feasible one is kept with its motions.
    fn finish_row(&mut self, row: usize, motions: &[MotionRequest], torques: &[Vec<f64>]) {
        // Complete from here on: its means are final.
        self.rows[row].complete = true;
        let cycle_time = self.cycle_time(row).expect("complete");
        let temperature = self.mean_temperatures(row);
        let n = self.sample_count(row);
        self.refresh_noise();
        // Screening: the mean plus z·σ/√n under T_max at every point.
        let duty = self.duty(&temperature);
        let z = self.spec.safety.screening_quantile();
        let screen = upper_bounds(&self.noise, &temperature, &duty, n, z);
        let max_c = self.max_temperatures();
        let feasible = screen.iter().zip(&max_c).all(|(b, m)| b <= m);
        let entry = &mut self.rows[row];
        entry.feasible = feasible;
        entry.set_upper_bound(&screen);
        let purpose = entry.purpose;
        self.last_complete = Some(row);
        self.last_bindings = self.bindings(row, motions, torques);
        let faster_than = |other: Option<usize>| {
            other
                .and_then(|b| self.cycle_time(b))
                .is_none_or(|b| cycle_time < b)
        };
        match purpose {
            // Fresh cycles of a candidate, or the nominal's own repeats: the confirmation bound.
            CyclePurpose::Nominal | CyclePurpose::Confirm => {
                let bound = self.confirmation_bound(row);
                let confirmed = bound
                    .as_ref()
                    .is_some_and(|b| b.iter().zip(&max_c).all(|(b, m)| b <= m));
                let better = faster_than(self.best);
                let entry = &mut self.rows[row];
                entry.confirmed = Some(confirmed);
                if let Some(bound) = bound {
                    entry.set_upper_bound(&bound);
                }
                if let Some(candidate) = entry.confirms {
                    self.rows[candidate as usize].confirmed = Some(confirmed);
                }
                if confirmed && better {
                    self.best = Some(row);
                    self.best_motions = motions.to_vec();
                    self.best_bindings = self.last_bindings.clone();
                }
            }
            CyclePurpose::Guard => {}
            CyclePurpose::Start | CyclePurpose::Retreat | CyclePurpose::Optimize => {
                let cycles = u64::from(self.rows[row].cycles);
                if feasible && faster_than(self.candidate) {
                    self.candidate = Some(row);
                    self.improving_cycles += cycles;
                } else {
                    self.exploring_cycles += cycles;
                }
            }
        }
    }

    /// The scaled constraints of a completed row as the optimizer is held to them under noise,
    /// c̃_j + (z + allowance)·σ_j/(√k·headroom_j): a thermal point binds when this reaches 0,
    /// whatever the backoff the noise demands (the plain c̃_j when noise-free).
    fn aimed_constraints(&self, row: usize) -> Vec<f64> {
        let z = self.spec.safety.screening_quantile() + SELECTION_ALLOWANCE;
        let root = f64::from(self.spec.cycles_per_evaluation).sqrt();
        let headroom = self.cell.thermal().headroom();
        let duty = self.duty(&self.mean_temperatures(row));
        self.mean_constraints(row)
            .iter()
            .enumerate()
            .map(|(j, c)| c + z * self.noise.std_k(j, duty[j]) / (root * headroom[j]))
            .collect()
    }

    /// What binds each motion of the completed evaluation `row`, run as `motions` (with the
    /// joints' torque peaks `torques` as planned, if known).
    fn bindings(
        &self,
        row: usize,
        motions: &[MotionRequest],
        torques: &[Vec<f64>],
    ) -> Vec<MotionBinding> {
        let parameters = self.rows[row].parameters();
        let bang_zero_bang = matches!(self.spec.generator, SessionKind::BangZeroBang { .. });
        // The nominal cycle of a spline session has no parameters of its own.
        if bang_zero_bang && parameters.len() == 3 * self.motions.len() {
            let scales = ScaleBox {
                lower: &self.parameters.lower,
                upper: &self.parameters.upper,
                upper_is_joint_limit: &self.parameters.upper_is_joint_limit,
            };
            bang_zero_bang_bindings(
                &self.cell,
                &self.motions,
                motions,
                parameters,
                &scales,
                &self.aimed_constraints(row),
                torques,
            )
        } else {
            spline_bindings(
                &self.cell,
                &self.motions,
                motions,
                &self.aimed_constraints(row),
            )
        }
    }

    /// Decides the next cycle after a recorded one.
    fn advance(&mut self, pending: Pending, measured: Option<&CycleEvaluation>, complete: bool) {
        let row = pending.request.evaluation;
        match self.phase {
            SessionPhase::Optimize if self.adaptation.is_some() => {
                if measured.is_some() && !complete {
                    self.repeat(pending.request);
                    return;
                }
                if measured.is_none() && self.aborted_in_a_row < MAX_ABORTED_IN_A_ROW {
                    // The same point again: an abort says nothing about it.
                    self.repeat(pending.request);
                    return;
                }
                if measured.is_none() {
                    self.rows[row].failed = true;
                }
                self.tell_adaptation(row);
                if self.state == SessionState::Running && self.phase == SessionPhase::Optimize {
                    self.next_from_adaptation();
                }
            }
            SessionPhase::Optimize => {
                let seq = pending
                    .optimizer_seq
                    .expect("optimizer cycles carry a sequence");
                // Moved, not copied: the request is not needed otherwise.
                self.last_request = Some(pending.request);
                let evaluation = measured.map(|m| self.objective(m));
                if evaluation.is_none() {
                    self.rows[row].failed = true;
                }
                let optimizer = self
                    .optimizer
                    .as_mut()
                    .expect("optimize phase has an optimizer");
                let told = match evaluation {
                    Some(e) => optimizer.tell(seq, e),
                    None => optimizer.tell_failed(seq),
                };
                told.expect("the engine tells the optimizer's own pending sequence");
                if complete || measured.is_none() {
                    self.check_progress();
                }
                // Not once the session concludes (confirmation) or ends.
                if self.state == SessionState::Running && self.phase == SessionPhase::Optimize {
                    self.next_from_optimizer();
                }
            }
            SessionPhase::Nominal | SessionPhase::Start | SessionPhase::Retreat => {
                if measured.is_none() {
                    if self.aborted_in_a_row >= MAX_ABORTED_IN_A_ROW {
                        self.end(SessionState::Failed, StopReason::TooManyAbortedCycles);
                    } else {
                        self.repeat(pending.request);
                    }
                    return;
                }
                if !complete {
                    self.repeat(pending.request);
                    return;
                }
                if self.phase == SessionPhase::Nominal {
                    self.nominal_time = self.cycle_time(row);
                }
                let feasible = self.rows[row].feasible;
                let point = match (self.phase, &self.spec.generator) {
                    (SessionPhase::Nominal, SessionKind::Spline { .. }) => None,
                    _ => Some(self.rows[row].parameters().to_vec()),
                };
                match point {
                    Some(x) if feasible => self.start_optimizer(row, x),
                    Some(x) => {
                        if self.phase == SessionPhase::Nominal {
                            self.message = Some(format!(
                                "the nominal settings are measured over the temperature limit \
                                 (predicted {}); retreating to slower settings before optimizing",
                                describe_temperatures(
                                    &self.mean_temperatures(row),
                                    self.cell.thermal().max_c().as_slice()
                                )
                            ));
                        }
                        self.retreat(&x);
                    }
                    None => {
                        if !feasible {
                            self.message = Some(format!(
                                "the nominal settings are measured over the temperature limit \
                                 (predicted {}); the spline start will retreat if it is too",
                                describe_temperatures(
                                    &self.mean_temperatures(row),
                                    self.cell.thermal().max_c().as_slice()
                                )
                            ));
                        }
                        let start = self.parameters.start.clone();
                        self.propose_start(CyclePurpose::Start, start);
                    }
                }
            }
            SessionPhase::Confirm => {
                if measured.is_none() && self.aborted_in_a_row >= MAX_ABORTED_IN_A_ROW {
                    // The candidate cannot be confirmed; the next one may.
                    if let Some(candidate) = self.rows[row].confirms {
                        self.rows[candidate as usize].confirmed = Some(false);
                    }
                    self.rows[row].failed = true;
                } else if !complete {
                    self.repeat(pending.request);
                    return;
                }
                let (state, reason) = self
                    .concluding
                    .take()
                    .unwrap_or((SessionState::Stopped, StopReason::MaxCycles));
                self.conclude(state, reason);
            }
            SessionPhase::Ended => {}
        }
    }

    /// Next sample of the same point, or the same sample again after an aborted cycle.
    fn repeat(&mut self, previous: CycleRequest) {
        let sample = self.sample_count(previous.evaluation) as u32;
        let request = CycleRequest {
            cycle: previous.cycle + 1,
            sample,
            ..previous
        };
        self.pending = Some(Pending {
            request,
            optimizer_seq: None,
            torques: Vec::new(),
        });
    }

    fn next_cycle(&self) -> u64 {
        self.recorded.len() as u64 + 2
    }

    /// Moves `from` toward the lower bounds and proposes it.
    fn retreat(&mut self, from: &[f64]) {
        if self.retreats >= MAX_RETREATS {
            self.message = Some(format!(
                "no feasible start found after {MAX_RETREATS} retreats: even slow settings are \
                 measured over the temperature limit"
            ));
            self.end(SessionState::Failed, StopReason::InfeasibleStart);
            return;
        }
        self.retreats += 1;
        let point: Vec<f64> = from
            .iter()
            .zip(&self.parameters.lower)
            .map(|(x, l)| x - RETREAT_FRACTION * (x - l))
            .collect();
        self.propose_start(CyclePurpose::Retreat, point);
    }

    /// Proposes a start or retreat point (its first cycle).
    fn propose_start(&mut self, purpose: CyclePurpose, point: Vec<f64>) {
        self.phase = if purpose == CyclePurpose::Retreat {
            SessionPhase::Retreat
        } else {
            SessionPhase::Start
        };
        let row = self.push_row(purpose, point.clone(), None);
        if !self.propose(row, None) {
            self.retreat(&point);
        }
    }

    /// Makes the first cycle of the new history row `row` pending, with the motions of its
    /// parameters (the row then holds the parameters the motions run, see [`Engine::plan`]);
    /// when they cannot be generated, marks the row failed and returns false.
    fn propose(&mut self, row: usize, optimizer_seq: Option<u64>) -> bool {
        match self.plan(self.rows[row].parameters()) {
            Ok((motions, ran, torques)) => {
                let points = self.points();
                self.rows[row].set_parameters(ran, points);
                let entry = &self.rows[row];
                self.pending = Some(Pending {
                    request: CycleRequest {
                        cycle: self.next_cycle(),
                        evaluation: row,
                        sample: 0,
                        purpose: entry.purpose,
                        parameters: entry.parameters().to_vec(),
                        predicted_cycle_time_s: predicted_cycle_time(&motions),
                        motions,
                    },
                    optimizer_seq,
                    torques,
                });
                true
            }
            Err(reason) => {
                self.rows[row].failed = true;
                self.rows[row].generation_error = Some(reason.into_boxed_str());
                false
            }
        }
    }

    /// Starts the upper level at the feasible point of row `row`, whose cycles it re-uses: modifier
    /// adaptation for [`Strategy::Model`] (until it hands over), else NEWUOA.
    fn start_optimizer(&mut self, row: usize, x0: Vec<f64>) {
        if self.spec.strategy() == Strategy::Model && !self.handed_over {
            self.adaptation = Some(self.new_adaptation());
            self.phase = SessionPhase::Optimize;
            self.tell_adaptation(row);
            self.next_from_adaptation();
            return;
        }
        self.start_derivative_free(row, x0);
    }

    /// Modifier adaptation over the session's box, its improvement threshold the cycle-time
    /// noise.
    fn new_adaptation(&self) -> Adaptation {
        let k = f64::from(self.spec.cycles_per_evaluation).sqrt();
        let nominal = self
            .nominal_time
            .expect("nominal measured before the optimizer");
        let threshold = (2.0 * self.spec.stop.cycle_time_noise_s / (k * nominal))
            .max(ADAPTATION_IMPROVEMENT_FLOOR);
        Adaptation::new(
            self.parameters.lower.clone(),
            self.parameters.upper.clone(),
            self.spec.stop.rho_end,
            threshold,
        )
    }

    /// Whether a derivative-free BANG-zero-BANG search that ended `state` has its result
    /// refined by the cell's model: it converged with a confirmed gain and the budget allows.
    /// The search aims 0.5 % below the limits, since its own iterates would cross them closer
    /// in; the model, corrected by the cycles measured near the result, aims 0.1 % below.
    fn may_polish(&self, state: SessionState) -> bool {
        let confirmations = u64::from(self.spec.safety.confirmations);
        state == SessionState::Converged
            && matches!(self.spec.generator, SessionKind::BangZeroBang { .. })
            && self.spec.strategy() == Strategy::DerivativeFree
            && self.adaptation.is_none()
            && self.polish_of.is_none()
            && self.best.is_some_and(|b| b != 0)
            && self.recorded.len() as u64 + 1 + 2 * confirmations < self.spec.stop.max_cycles
    }

    /// Starts the model's refinement of a converged derivative-free search, from every cycle
    /// measured so far; the search's own ending stands if the model finds nothing faster.
    fn start_polish(&mut self, state: SessionState, reason: StopReason) {
        self.polish_of = Some((state, reason));
        self.polish_from = self.best;
        self.concluding = None;
        self.confirm_attempts = self
            .confirm_attempts
            .min(MAX_CONFIRMATION_ATTEMPTS - POLISH_CONFIRMATIONS);
        // Set first: the measurements are then seen with the model's tighter margin.
        self.adaptation = Some(self.new_adaptation().with_radius(POLISH_RADIUS));
        // The model's prediction of a row is recalled only if a fit needs it: most rows of a
        // search lie too far from its result for any, and each would cost a planned cycle.
        for row in 0..self.rows.len() {
            let Some(measured) = self.measured_evaluation(row) else {
                continue;
            };
            let entry = &self.rows[row];
            let feasible = entry.feasible && !entry.failed && entry.confirmed != Some(false);
            let point = entry.parameters().to_vec();
            self.adaptation.as_mut().expect("just set").observe(
                row,
                &point,
                measured,
                None,
                &[],
                feasible,
            );
        }
        self.message = Some(
            "the derivative-free search converged; the cell's model, corrected by the cycles              measured near its result, refines it closer to the limits"
                .into(),
        );
        self.phase = SessionPhase::Optimize;
        self.next_from_adaptation();
    }

    /// Says at the end what the model's refinement of the search changed.
    fn note_polish(&mut self) {
        let Some(from) = self.polish_from else {
            return;
        };
        let time = |row: Option<usize>| row.and_then(|r| self.cycle_time(r));
        let (Some(before), Some(after)) = (time(Some(from)), time(self.best)) else {
            return;
        };
        self.message = Some(if self.best == Some(from) {
            format!(
                "the derivative-free search converged at {before:.4} s; the cell's model, \
                 corrected by the cycles measured near it, confirmed nothing faster"
            )
        } else {
            format!(
                "the derivative-free search converged at {before:.4} s; the cell's model, \
                 corrected by the cycles measured near it, refined it to {after:.4} s"
            )
        });
    }

    /// Tells modifier adaptation the completed (or failed) row `row`.
    fn tell_adaptation(&mut self, row: usize) {
        let seen = self.adaptation_observation(row);
        let mut adaptation = self.adaptation.take().expect("adaptation runs");
        adaptation.tell(
            row,
            &seen.point,
            seen.measured,
            seen.model,
            &seen.torque_scale,
            seen.feasible,
        );
        self.adaptation = Some(adaptation);
    }

    /// What modifier adaptation is told of row `row`.
    fn adaptation_observation(&self, row: usize) -> AdaptationObservation {
        let entry = &self.rows[row];
        let point = entry.parameters().to_vec();
        let measured = self.measured_evaluation(row);
        let model = self.model_prediction(&point);
        // Near a converged search's result its many cycles fit the mismatch locally, and a
        // scaled torque model only bends that fit (on the simple task with 20 % more friction
        // the refinement then ended 0.21 % above the cell's optimum instead of 0.005 %).
        let torque_scale = match (&measured, &model) {
            (Some(_), Some((prediction, cycle_time))) if self.polish_of.is_none() => {
                self.torque_scale(row, prediction, *cycle_time)
            }
            _ => Vec::new(),
        };
        AdaptationObservation {
            point,
            measured,
            model: model.map(|(p, _)| p),
            torque_scale,
            feasible: entry.feasible && !entry.failed,
        }
    }

    /// The mean evaluation of row `row`'s measured cycles as the optimizer sees it; `None` when
    /// it failed or has none.
    fn measured_evaluation(&self, row: usize) -> Option<Evaluation> {
        let entry = &self.rows[row];
        (!entry.failed && self.sample_count(row) > 0).then(|| {
            let evaluations: Vec<Evaluation> =
                self.kept(row).map(|s| self.objective(&Kept(s))).collect();
            let count = evaluations.len() as f64;
            Evaluation {
                objective: evaluations.iter().map(|e| e.objective).sum::<f64>() / count,
                constraints: (0..evaluations[0].constraints.len())
                    .map(|j| evaluations.iter().map(|e| e.constraints[j]).sum::<f64>() / count)
                    .collect(),
            }
        })
    }

    /// The model's prediction of row `row` and its measured torque scale, for a fit that
    /// recalls a row observed without them.
    fn recall_prediction(&self, row: usize) -> Option<(Prediction, Vec<f64>)> {
        let seen = self.adaptation_observation(row);
        seen.model.map(|model| (model, seen.torque_scale))
    }

    /// Per point, the torque heating of row `row`'s measured cycles over the model's
    /// `prediction` of it (whose cycle takes `cycle_time` [s]), as integrals over the cycle:
    /// eq. (1) with the velocity heating of the commanded motion taken from the model. 1 where
    /// the model predicts almost no torque heating.
    fn torque_scale(&self, row: usize, prediction: &Prediction, cycle_time: f64) -> Vec<f64> {
        let measured_time = mean(self.kept(row), |s| s.cycle_time_s());
        let predicted = &prediction.evaluation.constraints;
        (0..self.points())
            .map(|j| {
                let torque = prediction.torque_heating[j];
                if torque < MIN_SCALED_TORQUE_HEATING {
                    return 1.0;
                }
                let measured = mean(self.kept(row), |s| s.constraints()[j]) + 1.0;
                let velocity = predicted[j] + 1.0 - torque;
                (measured * measured_time - velocity * cycle_time) / (torque * cycle_time)
            })
            .collect()
    }

    /// What the cell's model predicts of a point, as the optimizer sees a measurement: t_c over
    /// the nominal t_c and the scaled constraints; `None` when no motion can be generated.
    fn model_evaluation(&self, point: &[f64]) -> Option<Prediction> {
        self.model_prediction(point).map(|(p, _)| p)
    }

    /// [`Self::model_evaluation`] and the predicted cycle time [s].
    fn model_prediction(&self, point: &[f64]) -> Option<(Prediction, f64)> {
        let (motions, _, _) = self.plan(point).ok()?;
        let predicted = predict_cycle(&self.cell, &self.motions, &motions);
        let nominal = self.nominal_time?;
        Some((
            Prediction {
                evaluation: Evaluation {
                    objective: predicted.cycle_time / nominal,
                    constraints: predicted.constraints,
                },
                torque_heating: predicted.torque_heating,
            },
            predicted.cycle_time,
        ))
    }

    /// Standard deviation of one evaluation as the optimizer sees it at history row `row`:
    /// the objective's (told cycle-time noise), then each scaled constraint's [-].
    fn adaptation_noise(&self, row: Option<usize>) -> Vec<f64> {
        let Some(row) = row else {
            return Vec::new();
        };
        let root = f64::from(self.spec.cycles_per_evaluation).sqrt();
        let nominal = self.nominal_time.unwrap_or(1.0);
        let duty = self.duty(&self.mean_temperatures(row));
        let headroom = self.cell.thermal().headroom();
        std::iter::once(self.spec.stop.cycle_time_noise_s / (root * nominal))
            .chain((0..duty.len()).map(|j| self.noise.std_k(j, duty[j]) / (root * headroom[j])))
            .collect()
    }

    /// Takes modifier adaptation's next proposal; points that cannot be generated fail
    /// without a cycle.
    fn next_from_adaptation(&mut self) {
        loop {
            let mut adaptation = self.adaptation.take().expect("adaptation runs");
            let noise = self.adaptation_noise(adaptation.center_tag());
            let next = adaptation.next(
                &mut |x| self.model_evaluation(x),
                &mut |row| self.recall_prediction(row),
                &noise,
            );
            self.adaptation = Some(adaptation);
            match next {
                Next::Cycle(point) => {
                    let row = self.push_row(CyclePurpose::Optimize, point, None);
                    if self.propose(row, None) {
                        return;
                    }
                    self.tell_adaptation(row);
                }
                Next::Converged => {
                    self.conclude(SessionState::Converged, StopReason::Converged);
                    return;
                }
                Next::HandOver(reason) => {
                    if let Some((state, reason_before)) = self.polish_of {
                        self.conclude(state, reason_before);
                        return;
                    }
                    let center = self
                        .adaptation
                        .take()
                        .and_then(|a| a.center_tag())
                        .expect("a hand-over has a centre");
                    self.handed_over = true;
                    self.message = Some(format!(
                        "{reason}; the derivative-free optimizer takes over from the fastest \
                         cycle measured within the limits"
                    ));
                    let x0 = self.rows[center].parameters().to_vec();
                    self.start_derivative_free(center, x0);
                    return;
                }
            }
        }
    }

    /// Starts NEWUOA at the feasible point of row `row`, whose cycles it re-uses.
    fn start_derivative_free(&mut self, row: usize, x0: Vec<f64>) {
        let m = self.cell.thermal().points();
        let n = x0.len();
        let cycles_left = self
            .spec
            .stop
            .max_cycles
            .saturating_sub(self.recorded.len() as u64 + 1) as usize;
        let settings = ConstrainedSettings {
            method: self.spec.penalty.method.method(),
            constraints: m,
            constraint_scale: Vec::new(),
            penalty_initial: vec![self.spec.initial_penalty(); m],
            default_penalty: self.spec.initial_penalty(),
            penalty_growth: 10.0,
            multipliers_initial: vec![self.spec.penalty.initial_multiplier; m],
            feasibility_tolerance: FEASIBILITY_TOLERANCE,
            max_outer_iterations: 30,
            samples_per_point: self.spec.cycles_per_evaluation as usize,
            restart_rho: None,
            bounds: Some(
                BoxTransform::new(self.parameters.lower.clone(), self.parameters.upper.clone())
                    .expect("bounds are ordered by construction"),
            ),
            newuoa: NewuoaSettings {
                interpolation_points: None,
                rho_begin: self.spec.rho_begin,
                rho_end: self.spec.stop.rho_end,
                // The engine enforces the cycle budget; this only has to be large enough.
                max_evaluations: (cycles_left + 1).max(2 * n + 3),
                noise_std: self.spec.stop.cycle_time_noise_s
                    / self
                        .nominal_time
                        .expect("nominal measured before the optimizer"),
            },
        };
        let mut optimizer = ConstrainedOptimizer::new(&x0, settings)
            .expect("optimizer settings are valid by construction");
        // The first point NEWUOA asks for is its start: the cycles already measured there are
        // told again, without running the robot.
        let per_point = self.spec.cycles_per_evaluation as usize;
        let evaluations: Vec<Evaluation> = self
            .kept(row)
            .take(per_point)
            .map(|s| self.objective(&Kept(s)))
            .collect();
        for evaluation in evaluations {
            if let ConstrainedAsk::Evaluate(q) = optimizer.ask() {
                optimizer
                    .tell(q.seq, evaluation)
                    .expect("the pending sequence is told");
            }
        }
        self.rows[row].outer_iteration = Some(0);
        self.optimizer = Some(optimizer);
        self.phase = SessionPhase::Optimize;
        self.next_from_optimizer();
    }

    /// The optimizer's evaluation of a measured cycle: t_c over the nominal t_c, and the scaled
    /// constraints (eq. 7 divided by headroom·t_c), shifted by the margin and by the screening
    /// bound z·σ_j/√k of the noise, so that the optimizer aims at cycles that pass screening.
    fn objective(&self, measured: &impl CycleFigures) -> Evaluation {
        let z = self.spec.safety.screening_quantile() + SELECTION_ALLOWANCE;
        let root = f64::from(self.spec.cycles_per_evaluation).sqrt();
        let headroom = self.cell.thermal().headroom();
        let duty = self.duty(measured.predicted_temperature_c());
        Evaluation {
            objective: measured.cycle_time_s()
                / self
                    .nominal_time
                    .expect("nominal measured before the optimizer"),
            constraints: measured
                .constraints()
                .iter()
                .enumerate()
                .map(|(j, c)| {
                    c + self.margin() + z * self.noise.std_k(j, duty[j]) / (root * headroom[j])
                })
                .collect(),
        }
    }

    /// Fraction of the headroom the upper level aims below the limit [-]: see
    /// [`CONSTRAINT_MARGIN`] and [`TIGHT_CONSTRAINT_MARGIN`].
    fn margin(&self) -> f64 {
        let bang_zero_bang = matches!(self.spec.generator, SessionKind::BangZeroBang { .. });
        if bang_zero_bang && self.adaptation.is_none() {
            CONSTRAINT_MARGIN
        } else {
            TIGHT_CONSTRAINT_MARGIN
        }
    }

    /// Stops the session when the best feasible cycle time has stalled within the noise.
    fn check_progress(&mut self) {
        self.optimizer_evaluations += 1;
        let Some(best) = self.candidate.and_then(|b| self.cycle_time(b)) else {
            return;
        };
        let k = self.spec.cycles_per_evaluation as f64;
        let threshold =
            (2.0 * self.spec.stop.cycle_time_noise_s / k.sqrt()).max(IMPROVEMENT_FLOOR * best);
        let initial_set = 2 * self.parameters.lower.len() + 1;
        match self.progress {
            // NEWUOA's initial interpolation set explores; patience counts from its end.
            Some((reference, _))
                if best >= reference - threshold && self.optimizer_evaluations > initial_set => {}
            _ => self.progress = Some((best, self.optimizer_evaluations)),
        }
        let window = self
            .spec
            .stop
            .patience
            .unwrap_or((2 * self.parameters.lower.len() + 1).max(MIN_PATIENCE));
        if let Some((_, at)) = self.progress
            && self.optimizer_evaluations - at >= window
        {
            self.conclude(SessionState::Converged, StopReason::NoImprovement);
        }
    }

    /// Takes the optimizer's next query; points that cannot be generated fail without a cycle.
    fn next_from_optimizer(&mut self) {
        loop {
            let optimizer = self.optimizer.as_ref().expect("optimize phase");
            match optimizer.ask() {
                ConstrainedAsk::Evaluate(query) => {
                    let outer = optimizer.outer_iteration();
                    if query.sample > 0 {
                        // Another cycle of the point just measured: the same request again.
                        let previous = self
                            .last_request
                            .clone()
                            .expect("a repeated sample follows a generated point");
                        self.pending = Some(Pending {
                            request: CycleRequest {
                                cycle: self.next_cycle(),
                                sample: query.sample as u32,
                                ..previous
                            },
                            optimizer_seq: Some(query.seq),
                            torques: Vec::new(),
                        });
                        return;
                    }
                    let row = self.push_row(CyclePurpose::Optimize, query.point, Some(outer));
                    if self.propose(row, Some(query.seq)) {
                        return;
                    }
                    self.optimizer
                        .as_mut()
                        .expect("optimize phase")
                        .tell_failed(query.seq)
                        .expect("the pending sequence is told");
                }
                ConstrainedAsk::Done(outcome) => {
                    let (state, reason) = match outcome.status {
                        ConstrainedStatus::Converged => {
                            (SessionState::Converged, StopReason::Converged)
                        }
                        ConstrainedStatus::Infeasible => {
                            (SessionState::Stopped, StopReason::PenaltyTooWeak)
                        }
                        ConstrainedStatus::BudgetExhausted => {
                            (SessionState::Stopped, StopReason::MaxCycles)
                        }
                        ConstrainedStatus::OuterIterationsExhausted => {
                            (SessionState::Stopped, StopReason::OuterIterationsExhausted)
                        }
                        ConstrainedStatus::InnerRunFailed(
                            TerminationReason::TooManyFailedEvaluations,
                        ) => (SessionState::Failed, StopReason::TooManyAbortedCycles),
                        // A feasible point without first-order evidence: stopped, not converged.
                        ConstrainedStatus::NotCertified(_) => {
                            (SessionState::Stopped, StopReason::OptimizerFailed)
                        }
                        ConstrainedStatus::InnerRunFailed(TerminationReason::RhoEndReached)
                        | ConstrainedStatus::InnerRunFailed(TerminationReason::NoiseLevelReached) => {
                            (SessionState::Converged, StopReason::Converged)
                        }
                        _ => (SessionState::Failed, StopReason::OptimizerFailed),
                    };
                    self.conclude(state, reason);
                    return;
                }
            }
        }
    }

    fn end(&mut self, state: SessionState, reason: StopReason) {
        self.state = state;
        self.stop_reason = Some(reason);
        self.phase = SessionPhase::Ended;
        self.pending = None;
    }

    /// The motions of a parameter vector and the parameters they run: a BANG-zero-BANG motion
    /// whose settings exceed a joint limit the percentages do not cap (torque) runs them
    /// stretched in time down to that limit ([`bang_zero_bang_within_limits`]); the optimizer
    /// sees the cycle time and temperatures of what ran, a plateau beyond the limit.
    /// Also returns the joints' torque peaks of each BANG-zero-BANG motion (none for splines).
    fn plan(&self, point: &[f64]) -> Result<Planned, String> {
        match &self.spec.generator {
            SessionKind::BangZeroBang { .. } => {
                let mut motions = Vec::with_capacity(self.motions.len());
                let mut ran = Vec::with_capacity(point.len());
                let mut torques = Vec::with_capacity(self.motions.len());
                for (i, m) in self.motions.iter().enumerate() {
                    let s = [point[3 * i], point[3 * i + 1], point[3 * i + 2]];
                    let (request, scales, peaks) =
                        bang_zero_bang_within_limits(&self.cell, i, m, s)
                            .map_err(|e| format!("motion {i}: {e}"))?;
                    motions.push(request);
                    ran.extend(scales);
                    torques.push(peaks);
                }
                Ok((motions, ran, torques))
            }
            SessionKind::Spline {
                solver,
                knots,
                grid_points,
                ..
            } => {
                let period = self.spec.sample_period_s;
                let motions = self
                    .motions
                    .iter()
                    .enumerate()
                    .map(|(i, m)| {
                        let budget = point[i] * self.parameters.budget_unit[i];
                        // A session stored before the choice existed ran the §4.2 spline.
                        match solver.unwrap_or(BudgetSolver::Spline) {
                            BudgetSolver::Convex => {
                                convex_motion(&self.cell, i, m, budget, *grid_points, period)
                            }
                            BudgetSolver::Spline => {
                                spline_motion(&self.cell, i, m, budget, *knots, period)
                            }
                        }
                        .map_err(|e| format!("motion {i}: {e}"))
                    })
                    .collect::<Result<Vec<_>, _>>()?;
                Ok((motions, point.to_vec(), Vec::new()))
            }
        }
    }
}

/// Gain of a cycle over the nominal one, 1 − cycle_time/nominal [-].
fn gain(cycle_time: f64, nominal: f64) -> f64 {
    1.0 - cycle_time / nominal
}

fn describe_temperatures(predicted: &[f64], max: &[f64]) -> String {
    predicted
        .iter()
        .zip(max)
        .enumerate()
        .map(|(j, (t, m))| format!("P{}: {t:.2} °C for a limit of {m:.2} °C", j + 1))
        .collect::<Vec<_>>()
        .join(", ")
}
