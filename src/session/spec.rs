use serde::{Deserialize, Serialize};

use super::confidence::SafetySpec;
use super::error::SessionError;
use crate::optim::PenaltyMethod;
use crate::profile::MIN_KNOTS;

/// Initial σ of the augmented Lagrangian, Table 5 of the paper.
pub const AUGMENTED_LAGRANGIAN_INITIAL_PENALTY: f64 = 100.0;
/// Initial σ of the exponential penalty, Table 5 of the paper.
pub const EXPONENTIAL_INITIAL_PENALTY: f64 = 50.0;
/// First σ of the Courant sequence {1, 10, 10², …}, Table 3 of the paper.
pub const COURANT_INITIAL_PENALTY: f64 = 1.0;

/// What a session optimizes: the generator of every motion and its parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum SessionKind {
    /// BANG-zero-BANG motions; 3 parameters per motion, the acceleration, velocity and
    /// deceleration as multiples of their nominal values (§6.3).
    BangZeroBang {
        /// Lowest multiple of the nominal value [-], e.g. 0.1 for 10 % of nominal.
        #[serde(default = "default_min_scale")]
        min_scale: f64,
        /// Highest multiple of the nominal value set by the user [-], e.g. 1.5; by default
        /// (absent) each setting may go up to 100 % of the joint limits, 100/nominal_pct, and
        /// never above them, whatever this says.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        max_scale: Option<f64>,
    },
    /// Time-optimal motions for one thermal budget p_i per motion: the complete two-level
    /// algorithm of Fig. 3, each motion from the convex generator or the §4.2 spline.
    Spline {
        /// Generator of each motion for its budget. A request may leave it out or give null
        /// for the default; a stored session has none only if it was stored before the choice
        /// existed, and it ran the §4.2 spline (a new session is given the default,
        /// [`BudgetSolver::Spline`], by [`SessionSpec::with_current_defaults`]).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        solver: Option<BudgetSolver>,
        /// Knots of each spline time law (solver `spline`), in [4, 64].
        #[serde(default = "default_knots")]
        knots: usize,
        /// Grid points of each convex motion (solver `convex`), both ends included.
        #[serde(default = "default_grid_points")]
        grid_points: usize,
        /// Range of the budgets explored below the nominal ones, in units of the nominal motion's
        /// duration times the smallest thermal headroom [-].
        #[serde(default = "default_budget_span")]
        budget_span: f64,
    },
}

/// How each motion of a budget (`spline`) session is generated for its thermal budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BudgetSolver {
    /// The convex time-optimal generator (`POST /v1/profiles` kind `convex`): constant path
    /// acceleration on a grid, the fastest motion within the budget and every limit.
    Convex,
    /// The cubic-spline time law of §4.2, by SQP, as in the paper.
    Spline,
}

/// Fewest grid points of a session's convex motions.
pub const MIN_SESSION_GRID_POINTS: usize = 8;
/// Most grid points of a session's convex motions.
pub const MAX_SESSION_GRID_POINTS: usize = 400;

fn default_grid_points() -> usize {
    100
}
fn default_min_scale() -> f64 {
    0.1
}
fn default_knots() -> usize {
    16
}
fn default_budget_span() -> f64 {
    1.0
}

/// Penalty method of the upper level (§5.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum PenaltyKind {
    /// Augmented Lagrangian, eq. (45) and Table 4.
    #[default]
    AugmentedLagrangian,
    /// Exponential penalty, eq. (43).
    Exponential,
    /// Courant's quadratic penalty with an increasing σ, eq. (42) and Table 3.
    Courant,
}

impl PenaltyKind {
    /// The optimizer's method.
    pub(crate) fn method(self) -> PenaltyMethod {
        match self {
            Self::AugmentedLagrangian => PenaltyMethod::AugmentedLagrangian,
            Self::Exponential => PenaltyMethod::Exponential,
            Self::Courant => PenaltyMethod::Courant,
        }
    }

    /// Initial σ of the paper (Tables 3 and 5).
    pub fn default_initial_penalty(self) -> f64 {
        match self {
            Self::AugmentedLagrangian => AUGMENTED_LAGRANGIAN_INITIAL_PENALTY,
            Self::Exponential => EXPONENTIAL_INITIAL_PENALTY,
            Self::Courant => COURANT_INITIAL_PENALTY,
        }
    }
}

/// Penalty method and its initial coefficients.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub struct PenaltySpec {
    /// Method; augmented Lagrangian by default.
    #[serde(default)]
    pub method: PenaltyKind,
    /// Initial σ_i of every constraint; `None` for the paper's values (Table 5: 100 for the
    /// augmented Lagrangian, 50 for the exponential penalty; Table 3: 1 for Courant).
    #[serde(default)]
    pub initial_penalty: Option<f64>,
    /// Initial multiplier λ_i ≥ 0 of every constraint (Table 5: 0).
    #[serde(default)]
    pub initial_multiplier: f64,
}

/// When a session stops.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StopRule {
    /// Final trust-region radius of NEWUOA, in units of the parameter box half-width [-].
    #[serde(default = "default_rho_end")]
    pub rho_end: f64,
    /// Most measured cycles, nominal and retreat cycles included.
    #[serde(default = "default_max_cycles")]
    pub max_cycles: u64,
    /// Standard deviation of one measured cycle time [s]; steps whose predicted gain is below
    /// twice the noise of an evaluation stop the search. 0 to rely on repeated cycles only.
    #[serde(default)]
    pub cycle_time_noise_s: f64,
    /// Evaluations without an improvement of the best feasible cycle time beyond the noise
    /// (or 0.1 %) after which the session stops as converged; `None` for max(2n+1, 20)
    /// (n parameters), counted after NEWUOA's 2n+1 initial points.
    #[serde(default)]
    pub patience: Option<usize>,
}

fn default_rho_end() -> f64 {
    1e-2
}
fn default_max_cycles() -> u64 {
    300
}

impl Default for StopRule {
    fn default() -> Self {
        Self {
            rho_end: default_rho_end(),
            max_cycles: default_max_cycles(),
            cycle_time_noise_s: 0.0,
            patience: None,
        }
    }
}

/// How the upper level picks the next cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Strategy {
    /// The cell's model, corrected by what was measured, proposes each cycle (modifier
    /// adaptation); NEWUOA takes over when the measurements say the model is too wrong to help.
    /// BANG-zero-BANG sessions only.
    Model,
    /// NEWUOA inside the penalty method (§5.2), the paper's upper level.
    DerivativeFree,
}

/// Everything a session needs besides its cell and task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SessionSpec {
    /// Generator of the motions and parameters optimized.
    pub generator: SessionKind,
    /// Penalty method.
    #[serde(default)]
    pub penalty: PenaltySpec,
    /// Stop rule.
    #[serde(default)]
    pub stop: StopRule,
    /// Initial trust-region radius of NEWUOA, in units of the parameter box half-width [-].
    #[serde(default = "default_rho_begin")]
    pub rho_begin: f64,
    /// Cycles measured and averaged per evaluation (≥ 1).
    #[serde(default = "default_cycles_per_evaluation")]
    pub cycles_per_evaluation: u32,
    /// Sample period of the cell's gateway, for the samples of spline motions [s].
    #[serde(default = "default_sample_period")]
    pub sample_period_s: f64,
    /// Confidence, confirmations, thermal noise and live guard.
    #[serde(default)]
    pub safety: SafetySpec,
    /// Upper-level strategy; `None` for the default, `derivative_free` (the model strategy is
    /// faster on a cell that its model describes well, but under measurement noise it still
    /// ends without a confirmed gain in about a third of the runs measured).
    #[serde(default)]
    pub strategy: Option<Strategy>,
}

fn default_rho_begin() -> f64 {
    0.15
}
fn default_cycles_per_evaluation() -> u32 {
    1
}
fn default_sample_period() -> f64 {
    0.004
}

/// Most cycles a session may be given.
pub const MAX_CYCLES_LIMIT: u64 = 100_000;
/// Most spline knots per motion in a session: each of a cycle's motions is solved with them, so
/// the bound (with the task's bound on motions) keeps a cycle's computation within a request's
/// time; the same as `POST /v1/profiles` serves.
pub const MAX_SESSION_KNOTS: usize = 64;
/// Most spline work per cycle of a session, motions × knots²: the cost of a cycle's spline
/// solves grows about as the square of the knots (about 10 s on two cores at this bound), so
/// that each cycle's computation stays within a third of the default request timeout.
pub const MAX_SPLINE_WORK: usize = 10_240;

/// Most cycles × motions a session may run: its history holds a row per evaluation with the
/// settings of every motion, so the bound keeps `GET …/history` to a few tens of megabytes
/// (100 motions: 2 500 cycles; 4 motions: 62 500).
pub const MAX_CYCLE_MOTIONS: u64 = 250_000;

/// Most convex work per cycle of a session, motions × grid points: a convex motion's cost grows
/// with its grid, and where a low budget binds a motion at 100 points costs 2.5 to 15 times a
/// 16-knot spline's (README, "Convex motions in sessions"); at this bound a cycle's computation
/// stays within about 10 s as for splines, except at the lowest budgets of the longest motions.
pub const MAX_CONVEX_WORK: usize = 500;

/// Most grid points per motion a convex session of a task of `motions` motions may use.
pub fn max_session_grid_points(motions: usize) -> usize {
    (MAX_CONVEX_WORK / motions.max(1)).min(MAX_SESSION_GRID_POINTS)
}

/// Most knots per motion a spline session of a task of `motions` motions may use.
pub fn max_session_knots(motions: usize) -> usize {
    let by_work = (MAX_SPLINE_WORK as f64 / motions.max(1) as f64)
        .sqrt()
        .floor() as usize;
    by_work.min(MAX_SESSION_KNOTS)
}
/// Most cycles per evaluation.
pub const MAX_CYCLES_PER_EVALUATION: u32 = 100;
/// Shortest gateway sample period accepted [s].
pub const MIN_SAMPLE_PERIOD_S: f64 = 1e-4;

impl SessionSpec {
    /// A BANG-zero-BANG session with the default settings (scales from 0.1 of nominal up to
    /// 100 % of the joint limits, augmented Lagrangian with Table 5's coefficients).
    pub fn bang_zero_bang() -> Self {
        Self::with_generator(SessionKind::BangZeroBang {
            min_scale: default_min_scale(),
            max_scale: None,
        })
    }

    /// A spline session (the complete algorithm of Fig. 3) with the default settings, its
    /// motions from the §4.2 spline.
    pub fn spline() -> Self {
        Self::budgets(BudgetSolver::Spline)
    }

    /// A session of the complete algorithm of Fig. 3 with the default settings, its motions
    /// from the convex generator.
    pub fn convex() -> Self {
        Self::budgets(BudgetSolver::Convex)
    }

    fn budgets(solver: BudgetSolver) -> Self {
        Self::with_generator(SessionKind::Spline {
            solver: Some(solver),
            knots: default_knots(),
            grid_points: default_grid_points(),
            budget_span: default_budget_span(),
        })
    }

    fn with_generator(generator: SessionKind) -> Self {
        Self {
            generator,
            penalty: PenaltySpec::default(),
            stop: StopRule::default(),
            rho_begin: default_rho_begin(),
            cycles_per_evaluation: default_cycles_per_evaluation(),
            sample_period_s: default_sample_period(),
            safety: SafetySpec::default(),
            strategy: None,
        }
    }

    /// The settings a new session starts with: every choice left to the default is made
    /// explicit, so that the stored session replays the same way whatever later versions
    /// choose by default.
    pub fn with_current_defaults(mut self) -> Self {
        if let SessionKind::Spline { solver, .. } = &mut self.generator {
            // The §4.2 spline stays the default: the convex generator is as good or better in
            // duration but slower where the thermal budget binds (README, "Convex motions in
            // sessions").
            solver.get_or_insert(BudgetSolver::Spline);
        }
        self
    }

    /// The strategy the session runs: the one asked for, or `derivative_free`.
    pub fn strategy(&self) -> Strategy {
        self.strategy.unwrap_or(Strategy::DerivativeFree)
    }

    /// Initial σ of every constraint [-].
    pub fn initial_penalty(&self) -> f64 {
        self.penalty
            .initial_penalty
            .unwrap_or_else(|| self.penalty.method.default_initial_penalty())
    }

    /// Checks every setting; errors name the field.
    pub fn validate(&self) -> Result<(), SessionError> {
        let positive = |field: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(SessionError::spec(
                    field,
                    format!("{v} must be finite and > 0"),
                ))
            }
        };
        match &self.generator {
            SessionKind::BangZeroBang {
                min_scale,
                max_scale,
            } => {
                positive("generator.min_scale", *min_scale)?;
                if let Some(max_scale) = max_scale {
                    positive("generator.max_scale", *max_scale)?;
                }
                if *min_scale >= 1.0 {
                    return Err(SessionError::spec(
                        "generator.min_scale",
                        format!(
                            "{min_scale} must be < 1: the nominal settings must lie inside the bounds"
                        ),
                    ));
                }
                if let Some(max_scale) = max_scale
                    && *max_scale < 1.0
                {
                    return Err(SessionError::spec(
                        "generator.max_scale",
                        format!(
                            "{max_scale} must be >= 1: the nominal settings must lie inside the bounds"
                        ),
                    ));
                }
            }
            SessionKind::Spline {
                knots,
                grid_points,
                budget_span,
                ..
            } => {
                // A new session is bounded further by `Engine::new`, with the task in view.
                // Whatever the solver: a convex session's knots are unused, but a body outside
                // the contract's range is refused, not echoed back.
                if !(MIN_KNOTS..=MAX_SESSION_KNOTS).contains(knots) {
                    return Err(SessionError::spec(
                        "generator.knots",
                        format!("{knots} must be in [{MIN_KNOTS}, {MAX_SESSION_KNOTS}]"),
                    ));
                }
                if !(MIN_SESSION_GRID_POINTS..=MAX_SESSION_GRID_POINTS).contains(grid_points) {
                    return Err(SessionError::spec(
                        "generator.grid_points",
                        format!(
                            "{grid_points} must be in [{MIN_SESSION_GRID_POINTS}, \
                             {MAX_SESSION_GRID_POINTS}]"
                        ),
                    ));
                }
                positive("generator.budget_span", *budget_span)?;
            }
        }
        if let (SessionKind::Spline { .. }, Some(Strategy::Model)) =
            (&self.generator, self.strategy)
        {
            // Each model evaluation of a spline point solves a spline per motion: the model's
            // optimum would take minutes per cycle.
            return Err(SessionError::spec(
                "strategy",
                "model is available for bang_zero_bang sessions; spline sessions run \
                 derivative_free",
            ));
        }
        if let Some(sigma) = self.penalty.initial_penalty {
            positive("penalty.initial_penalty", sigma)?;
        }
        let lambda = self.penalty.initial_multiplier;
        if !(lambda.is_finite() && lambda >= 0.0) {
            return Err(SessionError::spec(
                "penalty.initial_multiplier",
                format!("{lambda} must be finite and >= 0"),
            ));
        }
        positive("rho_begin", self.rho_begin)?;
        positive("stop.rho_end", self.stop.rho_end)?;
        if self.stop.rho_end > self.rho_begin {
            return Err(SessionError::spec(
                "stop.rho_end",
                format!(
                    "{} must not exceed rho_begin {}",
                    self.stop.rho_end, self.rho_begin
                ),
            ));
        }
        if self.rho_begin > 1.0 {
            return Err(SessionError::spec(
                "rho_begin",
                format!(
                    "{} must be <= 1 (a fraction of the parameter box half-width)",
                    self.rho_begin
                ),
            ));
        }
        if self.stop.max_cycles < 2 || self.stop.max_cycles > MAX_CYCLES_LIMIT {
            return Err(SessionError::spec(
                "stop.max_cycles",
                format!(
                    "{} must be in [2, {MAX_CYCLES_LIMIT}]",
                    self.stop.max_cycles
                ),
            ));
        }
        let noise = self.stop.cycle_time_noise_s;
        if !(noise.is_finite() && noise >= 0.0) {
            return Err(SessionError::spec(
                "stop.cycle_time_noise_s",
                format!("{noise} must be finite and >= 0"),
            ));
        }
        if self.stop.patience == Some(0) {
            return Err(SessionError::spec("stop.patience", "0 must be >= 1"));
        }
        if !(1..=MAX_CYCLES_PER_EVALUATION).contains(&self.cycles_per_evaluation) {
            return Err(SessionError::spec(
                "cycles_per_evaluation",
                format!(
                    "{} must be in [1, {MAX_CYCLES_PER_EVALUATION}]",
                    self.cycles_per_evaluation
                ),
            ));
        }
        let period = self.sample_period_s;
        if !(period.is_finite() && (MIN_SAMPLE_PERIOD_S..=1.0).contains(&period)) {
            return Err(SessionError::spec(
                "sample_period_s",
                format!("{period} s must be in [{MIN_SAMPLE_PERIOD_S}, 1]"),
            ));
        }
        Ok(())
    }
}
