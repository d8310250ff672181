//! Modifier adaptation: the cell's model proposes the cycles, corrected by what was measured
//! (Marchetti, Chachuat & Bonvin, "Modifier-adaptation methodology for real-time optimization",
//! Ind. Eng. Chem. Res. 48, 2009).
//!
//! The upper level is problem (7): minimize the cycle time over the parameter box subject to
//! c̃_j ≤ 0 at every thermal point. The model predicts the cycle time and every c̃_j of any
//! parameter vector without running the robot; a measured cycle says how far off it is. At the
//! centre p_c (the fastest point measured within the limits) the mismatch δ(p) = measured −
//! predicted of the objective and of each constraint is taken affine, δ(p) ≈ ε + gᵀ(p − p_c),
//! ε and g fitted by least squares to the measured points nearest p_c with g of least norm in
//! the directions they do not span: zero-order modifiers from one point, first-order ones as
//! points accrue, and no cycle spent on finite differences. The next cycle is the optimum of the
//! corrected model inside a trust region around p_c, found by the derivative-free optimizer of
//! the upper level on the model alone (no robot cycle).
//!
//! Before the affine modifiers, each constraint's torque heating (A·I of eq. 1, the part an
//! undeclared payload or a wrong friction changes) is scaled by the ratio measured at the centre,
//! measured over predicted: the corrected model then trades torque heating against velocity
//! heating (which the commanded motion fixes) as the cell does, from one measured cycle, and
//! the affine modifiers only fit what that scaling leaves.
//!
//! The trust region (in units of the box, ∞-norm) starts as the whole box, so an exact model
//! hands out its optimum on the first proposal. It grows when a proposal measured within the
//! limits gains about what was predicted and shrinks to half the step otherwise. The strategy
//! ends converged when the corrected model predicts no gain beyond the noise or the trust region
//! is down to the session's `rho_end`, and hands over to the derivative-free optimizer when
//! [`MAX_REJECTIONS`] proposals in a row were not better than the centre by more than the
//! noise explains: the model is then too wrong to help.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::optim::{
    BoxTransform, ConstrainedAsk, ConstrainedOptimizer, ConstrainedSettings, Evaluation,
    NewuoaSettings, PenaltyMethod,
};

/// Proposals in a row not better than the centre after which the model is judged too wrong and
/// the derivative-free optimizer takes over.
pub const MAX_REJECTIONS: u32 = 4;
/// A proposal whose measured gain is at least this fraction of the predicted one grows the
/// trust region [-].
const GOOD_AGREEMENT: f64 = 0.5;
/// A measurement within this many standard deviations of the corrected model's prediction is
/// explained by the noise [-].
const EXPLAINED_BY_NOISE: f64 = 3.0;
/// Accuracy of the model's optimum, relative to the trust region's half-width [-].
const INNER_RHO_END: f64 = 1e-4;
/// Model evaluations allowed per proposal, per parameter.
const INNER_EVALUATIONS_PER_PARAMETER: usize = 150;
/// Tolerance of the inner optimizer on the corrected constraints [-]: the model's optimum is
/// sought this much inside them, so that an exact model's proposal meets the aim.
const INNER_FEASIBILITY: f64 = 1e-6;
/// Weight of the least-norm regularization of the fitted gradients, relative to the squared
/// spread of the points [-].
const RIDGE: f64 = 1e-8;
/// Prior scale of a mismatch's change over the width of the box, in units of the objective
/// and of the scaled constraints [-]: noisy points tilt the corrected model only where their
/// spread beats the noise at that scale.
const MISMATCH_SCALE: f64 = 0.3;
/// Measured points farther from the centre than this many trust-region radii (box units) stay
/// out of the modifiers' fits [-].
const FIT_REACH: f64 = 2.0;

/// Torque scales outside this range are taken as a measurement the scaling cannot explain, and
/// clamped to it [-].
const TORQUE_SCALE_RANGE: (f64, f64) = (0.25, 4.0);

/// What the cell's model predicts of a point.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Prediction {
    /// The optimizer's evaluation of the point, as for a measured cycle.
    pub(crate) evaluation: Evaluation,
    /// Per constraint, the part of it the torque model carries (torque heating over the
    /// headroom) [-]; empty when there is none to scale.
    pub(crate) torque_heating: Vec<f64>,
}

impl From<Evaluation> for Prediction {
    fn from(evaluation: Evaluation) -> Self {
        Self {
            evaluation,
            torque_heating: Vec::new(),
        }
    }
}

impl Prediction {
    /// The constraints with each torque heating scaled by `scale` (1 where it has none).
    fn scaled_constraints(&self, scale: &[f64]) -> Vec<f64> {
        self.evaluation
            .constraints
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let part = self.torque_heating.get(j).copied().unwrap_or(0.0);
                let s = scale.get(j).copied().unwrap_or(1.0);
                c + (s - 1.0) * part
            })
            .collect()
    }
}

/// One measured point: parameters, the measured and the predicted evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Observed {
    /// The caller's name for the point (the session's history row).
    tag: usize,
    point: Vec<f64>,
    measured: Evaluation,
    /// What the model predicts there; `None` until a fit first needs it (a point observed
    /// without it is recalled then).
    model: Option<Prediction>,
    /// Per constraint, the measured torque heating over the predicted one [-] (empty: 1).
    torque_scale: Vec<f64>,
    feasible: bool,
}

impl Observed {
    /// The model's prediction, recalled before any fit reads it.
    fn prediction(&self) -> &Prediction {
        self.model.as_ref().expect("recalled for the fit")
    }
}

/// Measured torque scales clamped to [`TORQUE_SCALE_RANGE`], 1 for a non-finite one.
fn clamped_scale(scale: &[f64]) -> Vec<f64> {
    let (low, high) = TORQUE_SCALE_RANGE;
    scale
        .iter()
        .map(|s| {
            if s.is_finite() {
                s.clamp(low, high)
            } else {
                1.0
            }
        })
        .collect()
}

/// Recalls what the model predicts at the observed point of a tag, and the measured torque
/// scale there (empty: 1); `None` if the model cannot generate the point.
pub(crate) type Recall<'a> = dyn FnMut(usize) -> Option<(Prediction, Vec<f64>)> + 'a;

/// The proposal being measured.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Proposal {
    point: Vec<f64>,
    /// Corrected-model objective at the proposal [-].
    predicted: f64,
    /// Corrected-model constraints at the proposal [-].
    predicted_constraints: Vec<f64>,
    /// Standard deviation of one evaluation when proposed: objective, then constraints [-].
    noise: Vec<f64>,
    /// Measured objective of the centre when proposed [-].
    center: f64,
}

/// What the strategy asks for next.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Next {
    /// Measure this point.
    Cycle(Vec<f64>),
    /// The corrected model predicts no gain beyond the noise at the centre.
    Converged,
    /// The model is too wrong to help; the reason, for the operator.
    HandOver(String),
}

/// Modifier adaptation as an ask/tell state machine over the session's parameter box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub(crate) struct Adaptation {
    lower: Vec<f64>,
    upper: Vec<f64>,
    observed: Vec<Observed>,
    center: Option<usize>,
    /// Trust-region half-width in units of the box width, ∞-norm [-].
    radius: f64,
    /// Smallest trust region, in the same units [-].
    radius_end: f64,
    /// Smallest predicted gain worth a cycle, in units of the objective [-].
    threshold: f64,
    proposal: Option<Proposal>,
    rejections: u32,
}

impl Adaptation {
    /// A strategy over the box [`lower`, `upper`] that stops proposing steps shorter than
    /// `radius_end` (box units) or gains below `threshold` (objective units).
    pub(crate) fn new(lower: Vec<f64>, upper: Vec<f64>, radius_end: f64, threshold: f64) -> Self {
        Self {
            lower,
            upper,
            observed: Vec::new(),
            center: None,
            radius: 1.0,
            radius_end,
            threshold,
            proposal: None,
            rejections: 0,
        }
    }

    /// Trust-region half-width in units of the box width [-].
    pub(crate) fn radius(&self) -> f64 {
        self.radius
    }

    /// The tag of the centre, the fastest point measured within the limits.
    pub(crate) fn center_tag(&self) -> Option<usize> {
        self.center.map(|c| self.observed[c].tag)
    }

    /// Tells the measurement of `point` (its mean evaluation as the optimizer sees it, `None`
    /// when it failed), what the model predicted there, the measured over the predicted torque
    /// heating per constraint (`torque_scale`, empty when not known), and whether it was
    /// screened within the limits.
    pub(crate) fn tell(
        &mut self,
        tag: usize,
        point: &[f64],
        measured: Option<Evaluation>,
        model: Option<Prediction>,
        torque_scale: &[f64],
        feasible: bool,
    ) {
        let proposal = self.proposal.take();
        let step = proposal
            .as_ref()
            .zip(self.center_point())
            .map(|(p, c)| self.distance(&p.point, c));
        let (Some(measured), Some(model)) = (measured, model) else {
            self.reject(step);
            return;
        };
        let objective = measured.objective;
        let better = self.remember(tag, point, measured, Some(model), torque_scale, feasible);
        if !better {
            // A miss the noise explains says nothing against the model: it only shrinks the
            // trust region, so that a noisy session converges instead of handing over.
            let explained = proposal.as_ref().is_some_and(|p| {
                let o = self.observed.last().expect("just pushed");
                let sigma = |k: usize| p.noise.get(k).copied().unwrap_or(0.0);
                o.measured.objective - p.predicted <= EXPLAINED_BY_NOISE * sigma(0) + self.threshold
                    && o.measured
                        .constraints
                        .iter()
                        .zip(&p.predicted_constraints)
                        .enumerate()
                        .all(|(j, (m, c))| m - c <= EXPLAINED_BY_NOISE * sigma(j + 1))
            });
            self.reject(step);
            if explained {
                self.rejections -= 1;
            }
            return;
        }
        let first = self.center.is_none();
        self.center = Some(self.observed.len() - 1);
        if first {
            return;
        }
        self.rejections = 0;
        if let (Some(p), Some(step)) = (proposal, step) {
            let predicted = p.center - p.predicted;
            let actual = p.center - objective;
            if predicted > 0.0 && actual >= GOOD_AGREEMENT * predicted {
                self.radius = self.radius.max(2.0 * step).min(1.0);
            }
        }
    }

    /// Whether a measurement would become the centre. A centre must meet the constraints as
    /// aimed (the optimizer's view, noise allowance included), not only the screening: its
    /// corrected model is anchored there. The start is the centre until one does.
    fn improves_on_center(&self, measured: &Evaluation, feasible: bool) -> bool {
        let aimed = measured.constraints.iter().all(|c| *c <= 0.0);
        feasible
            && (self.center.is_none()
                || (aimed
                    && (!self.center_aimed()
                        || self.center.is_some_and(|c| {
                            measured.objective < self.observed[c].measured.objective
                        }))))
    }

    /// Records a point another search measured, without judging a proposal: the strategy then
    /// starts from everything measured so far, its centre the fastest point within the aim.
    /// Without `model` the point's prediction and torque scale are recalled when a fit first
    /// needs them (most points another search measured lie too far from the centre for any).
    pub(crate) fn observe(
        &mut self,
        tag: usize,
        point: &[f64],
        measured: Evaluation,
        model: Option<Prediction>,
        torque_scale: &[f64],
        feasible: bool,
    ) {
        if self.remember(tag, point, measured, model, torque_scale, feasible) {
            self.center = Some(self.observed.len() - 1);
        }
    }

    /// Keeps a measured point for the modifiers' fits: whether it improves on the centre.
    fn remember(
        &mut self,
        tag: usize,
        point: &[f64],
        measured: Evaluation,
        model: Option<Prediction>,
        torque_scale: &[f64],
        feasible: bool,
    ) -> bool {
        let better = self.improves_on_center(&measured, feasible);
        self.observed.push(Observed {
            tag,
            point: point.to_vec(),
            measured,
            model,
            torque_scale: clamped_scale(torque_scale),
            feasible,
        });
        better
    }

    /// Makes sure observed point `i` has its model prediction, recalling it if needed; whether
    /// it has one.
    fn recalled(&mut self, i: usize, recall: &mut Recall) -> bool {
        let o = &mut self.observed[i];
        if o.model.is_none()
            && let Some((model, torque_scale)) = recall(o.tag)
        {
            o.model = Some(model);
            o.torque_scale = clamped_scale(&torque_scale);
        }
        o.model.is_some()
    }

    /// The points of the modifiers' fits around `center`, the centre first: its 2n nearest
    /// neighbours (box units) with a model prediction, within [`FIT_REACH`] radii. `None` if
    /// the centre has no prediction.
    fn fit_order(&mut self, center: usize, recall: &mut Recall) -> Option<Vec<usize>> {
        if !self.recalled(center, recall) {
            return None;
        }
        let c = &self.observed[center].point;
        let n = c.len();
        let mut nearest: Vec<(f64, usize)> = (0..self.observed.len())
            .filter(|i| *i != center)
            .map(|i| (self.distance(&self.observed[i].point, c), i))
            .collect();
        nearest.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        // A mismatch is affine only near the centre: farther points (the nominal, a retreat, the
        // first long steps) would tilt the fitted gradients and stall the corrected model short
        // of the cell's optimum.
        let reach = FIT_REACH * self.radius;
        let mut order = Vec::with_capacity(2 * n + 1);
        order.push(center);
        for (distance, i) in nearest {
            if order.len() > 2 * n || distance > reach {
                break;
            }
            if self.recalled(i, recall) {
                order.push(i);
            }
        }
        Some(order)
    }

    /// The same strategy with a trust region `radius` box widths wide at first, for a start
    /// near an optimum already found.
    pub(crate) fn with_radius(mut self, radius: f64) -> Self {
        self.radius = radius.clamp(self.radius_end, 1.0);
        self
    }

    fn reject(&mut self, step: Option<f64>) {
        if self.center.is_none() {
            return;
        }
        self.rejections += 1;
        if let Some(step) = step {
            self.radius = (0.5 * step).min(self.radius);
        } else {
            self.radius *= 0.5;
        }
    }

    /// Whether the centre meets the constraints as aimed.
    fn center_aimed(&self) -> bool {
        self.center.is_some_and(|c| {
            self.observed[c]
                .measured
                .constraints
                .iter()
                .all(|c| *c <= 0.0)
        })
    }

    fn center_point(&self) -> Option<&[f64]> {
        self.center.map(|c| self.observed[c].point.as_slice())
    }

    /// ∞-norm distance in units of the box width [-].
    fn distance(&self, a: &[f64], b: &[f64]) -> f64 {
        a.iter()
            .zip(b)
            .zip(self.lower.iter().zip(&self.upper))
            .map(|((a, b), (l, u))| (a - b).abs() / (u - l))
            .fold(0.0, f64::max)
    }

    /// The next point to measure: the optimum of the corrected model in the trust region.
    /// `model` predicts the optimizer's evaluation of a point (`None` if no motion can be
    /// generated there).
    /// `noise` is the standard deviation of one measured evaluation: the objective's, then each
    /// constraint's [-]; it sets how far the fitted gradients may trust nearby points.
    pub(crate) fn next(
        &mut self,
        model: &mut dyn FnMut(&[f64]) -> Option<Prediction>,
        recall: &mut Recall,
        noise: &[f64],
    ) -> Next {
        let Some(center) = self.center else {
            return Next::HandOver("no point measured within the limits yet".into());
        };
        if self.rejections >= MAX_REJECTIONS {
            return Next::HandOver(format!(
                "the cell's model, corrected by the measurements, proposed {MAX_REJECTIONS} \
                 cycles in a row that were not faster within the limits"
            ));
        }
        if self.radius < self.radius_end {
            return self.converged();
        }
        let Some(order) = self.fit_order(center, recall) else {
            return Next::HandOver("the cell's model cannot generate the centre's cycle".into());
        };
        let scale = self.torque_scale(center, noise);
        let (objective_fit, constraint_fits) = self.modifiers(&order, noise, &scale);
        let c = &self.observed[center];
        let x_c = c.point.clone();
        let f_c = c.measured.objective;
        let corrected = |x: &[f64], p: &Prediction| -> Evaluation {
            let d: Vec<f64> = x.iter().zip(&x_c).map(|(a, b)| a - b).collect();
            Evaluation {
                objective: p.evaluation.objective + objective_fit.at(&d),
                constraints: p
                    .scaled_constraints(&scale)
                    .iter()
                    .zip(&constraint_fits)
                    .map(|(c, fit)| c + fit.at(&d))
                    .collect(),
            }
        };
        let Some(optimum) = self.solve(&x_c, model, &corrected) else {
            return self.converged();
        };
        let predicted_constraints = model(&optimum.0)
            .map(|e| corrected(&optimum.0, &e).constraints)
            .unwrap_or_default();
        let step = self.distance(&optimum.0, &x_c);
        // A centre over the aim must be left even for a slower cycle.
        let gain_needed = self.center_aimed();
        if step < self.radius_end || (gain_needed && f_c - optimum.1 <= self.threshold) {
            return self.converged();
        }
        self.proposal = Some(Proposal {
            point: optimum.0.clone(),
            predicted: optimum.1,
            predicted_constraints,
            noise: noise.to_vec(),
            center: f_c,
        });
        Next::Cycle(optimum.0)
    }

    /// The end of the strategy: converged, unless no measured point improved on the start
    /// (nothing better within the aim), when the derivative-free optimizer gets its turn.
    fn converged(&self) -> Next {
        if self.center == Some(0) && self.observed.len() > 1 {
            Next::HandOver(
                "the cell's model, corrected by the measurements, found no cycle faster than \
                 the start within the limits as aimed"
                    .into(),
            )
        } else {
            Next::Converged
        }
    }

    /// Per constraint, the scale of the model's torque heating measured at the centre, shrunk
    /// toward 1 as far as the noise explains it: a scale off 1 by d, whose measurement has the
    /// standard deviation σ, counts with the weight d²/(d² + (3σ)²), so that an exact model
    /// under noise is not bent by the noise of one cycle.
    fn torque_scale(&self, center: usize, noise: &[f64]) -> Vec<f64> {
        let c = &self.observed[center];
        c.torque_scale
            .iter()
            .enumerate()
            .map(|(j, scale)| {
                let heating = c
                    .model
                    .as_ref()
                    .and_then(|m| m.torque_heating.get(j).copied())
                    .unwrap_or(0.0);
                let sigma = noise.get(j + 1).copied().unwrap_or(0.0);
                let d = scale - 1.0;
                if heating <= 0.0 || sigma <= 0.0 {
                    return *scale;
                }
                let spread = EXPLAINED_BY_NOISE * sigma / heating;
                1.0 + d * d * d / (d * d + spread * spread).max(f64::MIN_POSITIVE)
            })
            .collect()
    }

    /// Affine fits of the mismatch of the objective and of each constraint at the centre, what
    /// the torque scaling `scale` of the model leaves.
    fn modifiers(
        &self,
        order: &[usize],
        noise: &[f64],
        scale: &[f64],
    ) -> (AffineFit, Vec<AffineFit>) {
        let c = &self.observed[order[0]];
        let displacements: Vec<Vec<f64>> = order
            .iter()
            .map(|i| {
                self.observed[*i]
                    .point
                    .iter()
                    .zip(&c.point)
                    .map(|(a, b)| a - b)
                    .collect()
            })
            .collect();
        let widths: Vec<f64> = self
            .lower
            .iter()
            .zip(&self.upper)
            .map(|(l, u)| u - l)
            .collect();
        // `values` in the order of `order`.
        let fit = |values: Vec<f64>, sigma: f64| {
            // Prior on the mismatch gradient: about MISMATCH_SCALE over the box width; the
            // ridge is the noise over that prior, so noisy neighbours cannot tilt the model.
            let ridge: Vec<f64> = widths.iter().map(|w| sigma * w / MISMATCH_SCALE).collect();
            AffineFit::least_norm(&displacements, &values, &ridge)
        };
        let sigma = |k: usize| noise.get(k).copied().unwrap_or(0.0);
        let points: Vec<&Observed> = order.iter().map(|i| &self.observed[*i]).collect();
        let objective = fit(
            points
                .iter()
                .map(|o| o.measured.objective - o.prediction().evaluation.objective)
                .collect(),
            sigma(0),
        );
        // The model as the torque scale corrects it, at every point of the fit.
        let modelled: Vec<Vec<f64>> = points
            .iter()
            .map(|o| o.prediction().scaled_constraints(scale))
            .collect();
        let constraints = (0..c.measured.constraints.len())
            .map(|j| {
                let values = points
                    .iter()
                    .zip(&modelled)
                    .map(|(o, m)| o.measured.constraints[j] - m[j])
                    .collect();
                fit(values, sigma(j + 1))
            })
            .collect();
        (objective, constraints)
    }

    /// Minimizes the corrected model in the trust region around `x_c`; the point and its
    /// corrected objective, or `None` when no feasible point better than the centre is found.
    fn solve(
        &self,
        x_c: &[f64],
        model: &mut dyn FnMut(&[f64]) -> Option<Prediction>,
        corrected: &dyn Fn(&[f64], &Prediction) -> Evaluation,
    ) -> Option<(Vec<f64>, f64)> {
        let n = x_c.len();
        let lower: Vec<f64> = (0..n)
            .map(|k| {
                let w = self.upper[k] - self.lower[k];
                (x_c[k] - self.radius * w).max(self.lower[k])
            })
            .collect();
        let upper: Vec<f64> = (0..n)
            .map(|k| {
                let w = self.upper[k] - self.lower[k];
                (x_c[k] + self.radius * w).min(self.upper[k])
            })
            .collect();
        let m = self.observed[0].measured.constraints.len();
        let settings = ConstrainedSettings {
            method: PenaltyMethod::AugmentedLagrangian,
            constraints: m,
            feasibility_tolerance: INNER_FEASIBILITY,
            bounds: Some(BoxTransform::new(lower, upper).ok()?),
            newuoa: NewuoaSettings {
                interpolation_points: None,
                rho_begin: 0.5,
                rho_end: INNER_RHO_END,
                max_evaluations: INNER_EVALUATIONS_PER_PARAMETER * n.max(1),
                noise_std: 0.0,
            },
            ..ConstrainedSettings::default()
        };
        let mut inner = ConstrainedOptimizer::new(x_c, settings).ok()?;
        let mut best: Option<(Vec<f64>, f64)> = None;
        while let ConstrainedAsk::Evaluate(query) = inner.ask() {
            let told = match model(&query.point) {
                Some(e) => {
                    // Shifted by the inner tolerance, so that the optimum it accepts is within
                    // the corrected constraints, not up to the tolerance over them: a proposal
                    // over the aim cannot become the centre, and the trust region would shrink
                    // around the limit instead of reaching it.
                    let mut e = corrected(&query.point, &e);
                    e.constraints
                        .iter_mut()
                        .for_each(|c| *c += INNER_FEASIBILITY);
                    let feasible = e.constraints.iter().all(|c| *c <= INNER_FEASIBILITY);
                    if feasible && best.as_ref().is_none_or(|b| e.objective < b.1) {
                        best = Some((query.point.clone(), e.objective));
                    }
                    inner.tell(query.seq, e)
                }
                None => inner.tell_failed(query.seq),
            };
            told.ok()?;
        }
        best
    }
}

/// An affine model δ(x_c + d) ≈ ε + gᵀd of a mismatch.
#[derive(Debug, Clone, PartialEq)]
struct AffineFit {
    offset: f64,
    gradient: Vec<f64>,
}

impl AffineFit {
    fn at(&self, d: &[f64]) -> f64 {
        self.offset + self.gradient.iter().zip(d).map(|(g, d)| g * d).sum::<f64>()
    }

    /// Least squares over the points (displacements from the centre, values), the gradient
    /// regularized toward least norm so that directions the points do not span get none.
    /// `ridge` per component adds to the least-norm regularization: the noise of the values
    /// over the prior scale of that gradient component.
    fn least_norm(displacements: &[Vec<f64>], values: &[f64], ridge: &[f64]) -> Self {
        let rows = displacements.len();
        let n = displacements.first().map_or(0, Vec::len);
        if rows < 2 || n == 0 {
            return Self {
                offset: values.first().copied().unwrap_or(0.0),
                gradient: vec![0.0; n],
            };
        }
        let spread = displacements
            .iter()
            .flatten()
            .map(|d| d * d)
            .fold(0.0, f64::max)
            .max(f64::MIN_POSITIVE);
        let floor = (RIDGE * spread).sqrt();
        // Rows of the data, then one ridge row per gradient component (none on the offset).
        let mut a = DMatrix::zeros(rows + n, n + 1);
        let mut b = DVector::zeros(rows + n);
        for (r, (d, v)) in displacements.iter().zip(values).enumerate() {
            a[(r, 0)] = 1.0;
            for k in 0..n {
                a[(r, k + 1)] = d[k];
            }
            b[r] = *v;
        }
        for k in 0..n {
            a[(rows + k, k + 1)] = floor.max(ridge.get(k).copied().unwrap_or(0.0));
        }
        match a.svd(true, true).solve(&b, 1e-14) {
            Ok(x) if x.iter().all(|v| v.is_finite()) => Self {
                offset: x[0],
                gradient: x.iter().skip(1).copied().collect(),
            },
            _ => Self {
                offset: values[0],
                gradient: vec![0.0; n],
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_fit_recovers_an_affine_mismatch_and_leaves_unseen_directions_flat() {
        // δ = 0.3 + 2 d₀ − d₁ seen along d₀ and d₁ only; d₂ never moves.
        let d = vec![
            vec![0.0, 0.0, 0.0],
            vec![0.1, 0.0, 0.0],
            vec![0.0, 0.2, 0.0],
            vec![-0.1, 0.1, 0.0],
        ];
        let v: Vec<f64> = d.iter().map(|d| 0.3 + 2.0 * d[0] - d[1]).collect();
        let fit = AffineFit::least_norm(&d, &v, &[]);
        assert!((fit.offset - 0.3).abs() < 1e-6, "{fit:?}");
        assert!((fit.gradient[0] - 2.0).abs() < 1e-5, "{fit:?}");
        assert!((fit.gradient[1] + 1.0).abs() < 1e-5, "{fit:?}");
        assert!(fit.gradient[2].abs() < 1e-12, "{fit:?}");
    }

    /// min x₀ + x₁ s.t. x₀² + x₁² ≤ 2 on [−2, 2]², x* = (−1, −1); the model is the plant
    /// shifted: objective + 0.5, constraint − 0.4 (so the model alone would overshoot).
    fn plant(x: &[f64]) -> Evaluation {
        Evaluation {
            objective: x[0] + x[1],
            constraints: vec![x[0] * x[0] + x[1] * x[1] - 2.0],
        }
    }

    fn shifted_model(x: &[f64]) -> Option<Evaluation> {
        let p = plant(x);
        Some(Evaluation {
            objective: p.objective + 0.5,
            constraints: vec![p.constraints[0] - 0.4],
        })
    }

    /// The plant with `mismatch(x)` added to its constraint: a model with a wrong constraint.
    fn mismatched(x: &[f64], mismatch: f64) -> Option<Evaluation> {
        let p = plant(x);
        Some(Evaluation {
            objective: p.objective,
            constraints: vec![p.constraints[0] + mismatch],
        })
    }

    /// Euclidean distance of `x` from x* = (−1, −1).
    fn from_optimum(x: &[f64]) -> f64 {
        ((x[0] + 1.0).powi(2) + (x[1] + 1.0).powi(2)).sqrt()
    }

    fn run(model: &mut dyn FnMut(&[f64]) -> Option<Evaluation>, x0: &[f64]) -> (Vec<f64>, usize) {
        let mut a = Adaptation::new(vec![-2.0; 2], vec![2.0; 2], 1e-6, 1e-9);
        let p = plant(x0);
        a.tell(
            0,
            x0,
            Some(p.clone()),
            model(x0).map(Prediction::from),
            &[],
            p.constraints[0] <= 1e-6,
        );
        let mut measured = 1;
        loop {
            match a.next(&mut |x| model(x).map(Prediction::from), &mut |_| None, &[]) {
                Next::Cycle(x) => {
                    let p = plant(&x);
                    let feasible = p.constraints[0] <= 1e-6;
                    a.tell(
                        measured,
                        &x,
                        Some(p),
                        model(&x).map(Prediction::from),
                        &[],
                        feasible,
                    );
                    measured += 1;
                    assert!(measured < 60, "no convergence");
                }
                Next::Converged => break,
                Next::HandOver(reason) => panic!("{reason}"),
            }
        }
        (a.observed[a.center.unwrap()].point.clone(), measured)
    }

    #[test]
    fn an_exact_model_hands_out_its_optimum_on_the_first_proposal() {
        let mut exact = |x: &[f64]| Some(plant(x));
        let (x, measured) = run(&mut exact, &[0.0, 0.0]);
        assert!(
            (x[0] + 1.0).abs() < 1e-3 && (x[1] + 1.0).abs() < 1e-3,
            "{x:?}"
        );
        assert_eq!(measured, 2, "one proposal beyond the start");
    }

    #[test]
    fn zero_order_modifiers_correct_a_biased_model() {
        let (x, measured) = run(&mut shifted_model, &[0.0, 0.0]);
        let plant_value = plant(&x);
        assert!(plant_value.constraints[0] <= 1e-6, "{x:?}");
        assert!(
            (x[0] + 1.0).abs() < 1e-3 && (x[1] + 1.0).abs() < 1e-3,
            "{x:?}"
        );
        assert!(measured <= 6, "{measured} measured points");
    }

    #[test]
    fn first_order_modifiers_correct_a_model_with_a_wrong_gradient() {
        // The model's constraint is tilted: its optimum is off x*; the measured points' fit of
        // the mismatch gradient moves the corrected optimum onto x*.
        let mut tilted = |x: &[f64]| mismatched(x, 0.3 * (x[0] - x[1]));
        let (x, measured) = run(&mut tilted, &[0.0, 0.0]);
        assert!(plant(&x).constraints[0] <= 1e-6, "{x:?}");
        let distance = from_optimum(&x);
        assert!(distance < 2e-2, "{x:?} after {measured} points");
    }

    #[test]
    fn a_curved_mismatch_is_fitted_near_the_centre_only() {
        // The model's constraint misses a curved term: affine fits over the start and the first
        // long steps tilt the corrected gradient (fitted over every point, it ends 4e-4 from
        // x*). Fitted near the centre, the strategy reaches x* to 1e-5.
        let mut curved = |x: &[f64]| {
            let p = plant(x);
            Some(Evaluation {
                objective: p.objective,
                constraints: vec![
                    p.constraints[0] - 0.4 + 0.2 * (x[0] - x[1]).powi(2) - 0.15 * x[0] * x[0],
                ],
            })
        };
        let (x, measured) = run(&mut curved, &[0.0, 0.0]);
        assert!(plant(&x).constraints[0] <= 1e-6, "{x:?}");
        let distance = from_optimum(&x);
        assert!(distance < 1e-4, "{x:?} after {measured} points");
    }

    #[test]
    fn points_observed_from_another_search_are_refined_without_a_hand_over() {
        // Another search stopped short of x* = (−1, −1): its points, observed in any order,
        // make the fastest one within the aim the centre (not the infeasible x*-beyond point,
        // not the first), and count as no rejection; a small trust region then walks to x*.
        // Observed without their predictions, the points are recalled only when a fit needs
        // them, and the walk is the same to the bit.
        let model = shifted_model;
        let seen = [
            vec![0.0, 0.0],
            vec![-1.2, -1.2],
            vec![-0.9, -0.9],
            vec![-0.95, -0.9],
            vec![-0.5, -0.5],
        ];
        let run = |lazy: bool| {
            let mut a = Adaptation::new(vec![-2.0; 2], vec![2.0; 2], 1e-6, 1e-9).with_radius(0.05);
            for (tag, x) in seen.iter().enumerate() {
                let p = plant(x);
                let feasible = p.constraints[0] <= 1e-6;
                let prediction = (!lazy).then(|| model(x).unwrap().into());
                a.observe(tag, x, p, prediction, &[], feasible);
            }
            assert_eq!(
                a.center_tag(),
                Some(3),
                "x₀ + x₁ = −1.85 is the fastest within"
            );
            assert_eq!(a.rejections, 0);
            assert!((a.radius() - 0.05).abs() < 1e-15);
            let mut recalled = Vec::new();
            let mut proposals = Vec::new();
            let mut tag = seen.len();
            let x = loop {
                let mut recall = |tag: usize| {
                    recalled.push(tag);
                    model(&seen[tag]).map(|e| (Prediction::from(e), Vec::new()))
                };
                match a.next(&mut |x| model(x).map(Prediction::from), &mut recall, &[]) {
                    Next::Cycle(x) => {
                        proposals.push(x.clone());
                        let p = plant(&x);
                        let feasible = p.constraints[0] <= 1e-6;
                        a.tell(
                            tag,
                            &x,
                            Some(p),
                            model(&x).map(Prediction::from),
                            &[],
                            feasible,
                        );
                        tag += 1;
                        assert!(tag < 40, "no convergence");
                    }
                    Next::Converged => break a.observed[a.center.unwrap()].point.clone(),
                    Next::HandOver(reason) => panic!("{reason}"),
                }
            };
            (x, proposals, recalled)
        };
        let (x, proposals, recalled) = run(false);
        assert!(recalled.is_empty(), "{recalled:?}");
        assert!(plant(&x).constraints[0] <= 1e-6, "{x:?}");
        let distance = from_optimum(&x);
        assert!(distance < 1e-2, "{x:?} after {} proposals", proposals.len());
        let (lazy_x, lazy_proposals, mut recalled) = run(true);
        assert_eq!(lazy_x, x);
        assert_eq!(lazy_proposals, proposals);
        // Each point at most once; (0, 0) and (−0.5, −0.5) lie beyond the fits' reach of
        // 2 × 0.05 box widths from the centre, and are never asked for.
        let asked = recalled.len();
        recalled.sort_unstable();
        recalled.dedup();
        assert_eq!(recalled.len(), asked);
        assert_eq!(recalled, vec![1, 2, 3]);
    }

    /// min x₀ + x₁ on [−2, 2]² s.t. torque heating + velocity heating ≤ 1, where the cell's
    /// torque heating 0.75 x₀² is 1.5 times the model's 0.5 x₀² (an undeclared payload) and the
    /// velocity heating 0.5 x₁² is the commanded motion's: x* = −(√(6/5)·2/3, √(6/5)).
    fn heating_plant(x: &[f64]) -> (Evaluation, f64) {
        let torque = 0.75 * x[0] * x[0];
        let evaluation = Evaluation {
            objective: x[0] + x[1],
            constraints: vec![torque + 0.5 * x[1] * x[1] - 1.0],
        };
        (evaluation, torque)
    }

    fn heating_model(x: &[f64]) -> Option<Prediction> {
        let torque = 0.5 * x[0] * x[0];
        Some(Prediction {
            evaluation: Evaluation {
                objective: x[0] + x[1],
                constraints: vec![torque + 0.5 * x[1] * x[1] - 1.0],
            },
            torque_heating: vec![torque],
        })
    }

    /// Runs the strategy on the heating plant from (−0.5, −0.5), telling each point's measured
    /// over predicted torque heating when `scaled`: the first proposal, the end and the points
    /// measured.
    fn heating_run(scaled: bool) -> (Vec<f64>, Vec<f64>, usize) {
        let mut a = Adaptation::new(vec![-2.0; 2], vec![2.0; 2], 1e-6, 1e-9);
        let tell = |a: &mut Adaptation, tag: usize, x: &[f64]| {
            let (measured, torque) = heating_plant(x);
            let model = heating_model(x).unwrap();
            let scale = if scaled {
                vec![torque / model.torque_heating[0]]
            } else {
                Vec::new()
            };
            let feasible = measured.constraints[0] <= 1e-6;
            a.tell(tag, x, Some(measured), Some(model), &scale, feasible);
        };
        tell(&mut a, 0, &[-0.5, -0.5]);
        let mut first = None;
        let mut measured = 1;
        loop {
            match a.next(&mut heating_model, &mut |_| None, &[]) {
                Next::Cycle(x) => {
                    first.get_or_insert_with(|| x.clone());
                    tell(&mut a, measured, &x);
                    measured += 1;
                    assert!(measured < 60, "no convergence");
                }
                Next::Converged => break,
                Next::HandOver(reason) => panic!("{reason}"),
            }
        }
        let end = a.observed[a.center.unwrap()].point.clone();
        (first.expect("a proposal"), end, measured)
    }

    #[test]
    fn a_measured_torque_scale_corrects_the_trade_of_torque_against_velocity_heating() {
        let mu = (5.0f64 / 6.0).sqrt();
        let optimum = [-1.0 / (1.5 * mu), -1.0 / mu];
        let from = |x: &[f64]| ((x[0] - optimum[0]).powi(2) + (x[1] - optimum[1]).powi(2)).sqrt();
        let (first, end, measured) = heating_run(true);
        assert!(from(&first) < 1e-3, "first proposal {first:?}");
        assert!(heating_plant(&end).0.constraints[0] <= 1e-6, "{end:?}");
        assert!(from(&end) < 1e-4, "{end:?}");
        assert!(measured <= 4, "{measured} measured points");
        // Additive modifiers alone keep the model's trade at first: their proposal lands on
        // x₀ = x₁, far from x*.
        let (first, _, _) = heating_run(false);
        assert!(from(&first) > 0.1, "first proposal {first:?}");
    }
}
