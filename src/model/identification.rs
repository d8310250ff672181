//! Identification of the thermal model (§2.2): least squares over calibration runs.
//!
//! Each run r (the paper used 100 runs of 6 hours) gives the mean squares I_rk [N²·m²] and
//! V_rk [rad²/s²] of every axis k, the ambient temperature and the stabilized temperature
//! T_rj [°C] of every point j. With ΔT_rj = T_rj − T_amb,r, eq. (1) is linear in the unknowns:
//! ΔT_rj = Σ_k A_jk·I_rk + B_jk·V_rk + γ_j, so each point j is a regression y = Xβ + ε with the
//! same design X (runs × (2·axes + 1), rows [I_r, V_r, 1]) and β = (A_j·, B_j·, γ_j).
//!
//! The fit solves it by SVD of the column-scaled design; the residual variance
//! s² = RSS/(runs − p) and Cov β = s²(XᵀX)⁻¹ give intervals β ± t_{1−α/2, runs−p}·se (Walpole &
//! Myers, *Probability and Statistics for Engineers*, §12.5), exact under Gaussian noise; the
//! quantile comes from `statrs` (inverse regularized incomplete beta).
//! Optionally A ≥ 0 and B ≥ 0 (thermal resistances cannot be negative): the same least squares
//! with those bounds, a QP solved by clarabel. The intervals are then those of the unconstrained
//! theory evaluated at the constrained estimate, an approximation that `at_bound` flags.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettingsBuilder, DefaultSolver, IPSolver, NonnegativeConeT, SolverStatus,
};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use statrs::distribution::{ContinuousCDF, StudentsT};

use super::error::{ModelError, non_negative};
use super::thermal::ThermalModel;
use super::trace::MAX_MEAN_SQUARE;

/// Singular values below this fraction of the largest (after column scaling) count as zero:
/// the runs then do not separate all parameters.
const RANK_TOLERANCE: f64 = 1e-10;
/// Bounded estimates below this (scaled, relative to the largest) are set exactly to the bound,
/// since interior-point iterates only approach it.
const BOUND_SNAP: f64 = 1e-9;

/// Confidence levels of the intervals served: closer to 1 the quantile grows without bound.
pub const CONFIDENCE_RANGE: (f64, f64) = (0.5, 0.999_999);
/// Ambient and stabilized temperatures accepted [°C].
pub const TEMPERATURE_RANGE_C: (f64, f64) = (-60.0, 400.0);

/// Quantile t with P(T ≤ t) = `probability` of Student's t with `dof` degrees of freedom.
pub fn student_t_quantile(probability: f64, dof: usize) -> f64 {
    StudentsT::new(0.0, 1.0, dof as f64)
        .expect("location 0, scale 1 and dof >= 1 are valid")
        .inverse_cdf(probability)
}

/// One calibration run: a cycle repeated until the temperatures stabilized.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CalibrationRun {
    /// Mean square torque I_k per axis [N²·m²].
    pub mean_sq_torque: Vec<f64>,
    /// Mean square velocity V_k per axis [rad²/s²].
    pub mean_sq_velocity: Vec<f64>,
    /// Ambient temperature during the run [°C].
    pub ambient_temperature_c: f64,
    /// Stabilized temperature measured at each point [°C].
    pub stabilized_temperature_c: Vec<f64>,
}

/// How to fit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IdentificationOptions {
    /// Constrain A ≥ 0 and B ≥ 0.
    #[serde(default)]
    pub non_negative_resistances: bool,
    /// Confidence level of the intervals, in (0, 1); 0.95 by default.
    #[serde(default = "default_confidence")]
    pub confidence: f64,
}

fn default_confidence() -> f64 {
    0.95
}

impl Default for IdentificationOptions {
    fn default() -> Self {
        Self {
            non_negative_resistances: false,
            confidence: default_confidence(),
        }
    }
}

/// An identified parameter with its confidence interval.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Estimated value.
    pub value: f64,
    /// Standard error.
    pub std_error: f64,
    /// Lower end of the confidence interval.
    pub lower: f64,
    /// Upper end of the confidence interval.
    pub upper: f64,
}

impl Estimate {
    /// True when the interval contains `x`.
    pub fn contains(&self, x: f64) -> bool {
        self.lower <= x && x <= self.upper
    }
}

/// A parameter whose interval contains zero: the runs cannot show it matters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FitWarning {
    /// The parameter (`a[0][1]`, `b[1][0]`, `gamma[1]`).
    pub parameter: String,
    /// Plain-language explanation.
    pub message: String,
}

/// Identified thermal model with its statistics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThermalFit {
    /// A, points × axes [K/(N·m)²].
    pub a: Vec<Vec<Estimate>>,
    /// B, points × axes [K/(rad/s)²].
    pub b: Vec<Vec<Estimate>>,
    /// γ per point [K].
    pub gamma: Vec<Estimate>,
    /// Residual standard deviation per point [K].
    pub residual_std_k: Vec<f64>,
    /// Degrees of freedom runs − (2·axes + 1).
    pub degrees_of_freedom: usize,
    /// Confidence level of the intervals.
    pub confidence: f64,
    /// Student quantile t_{1−α/2} used for the intervals.
    pub t_quantile: f64,
    /// Mean over runs and points of |ΔT predicted − ΔT measured| / |ΔT measured| [-].
    pub mean_relative_error: f64,
    /// Largest such relative error [-].
    pub max_relative_error: f64,
    /// Parameters whose interval contains zero.
    pub warnings: Vec<FitWarning>,
    /// Parameters held at zero by the non-negativity constraint (intervals approximate).
    pub at_bound: Vec<String>,
}

impl ThermalFit {
    /// Number of representative points.
    pub fn points(&self) -> usize {
        self.gamma.len()
    }

    /// Number of axes.
    pub fn axes(&self) -> usize {
        self.a.first().map_or(0, Vec::len)
    }

    /// The fitted model for a cell at ambient `ambient_c` with limits `max_c` per point [°C].
    pub fn thermal_model(&self, ambient_c: f64, max_c: &[f64]) -> Result<ThermalModel, ModelError> {
        let (points, axes) = (self.points(), self.axes());
        let value =
            |rows: &Vec<Vec<Estimate>>| DMatrix::from_fn(points, axes, |j, k| rows[j][k].value);
        ThermalModel::new(
            value(&self.a),
            value(&self.b),
            DVector::from_iterator(points, self.gamma.iter().map(|g| g.value)),
            ambient_c,
            DVector::from_column_slice(max_c),
            axes,
        )
    }
}

/// Checks a measured mean square against the plausible range of [`MAX_MEAN_SQUARE`].
fn mean_square(field: String, value: f64) -> Result<(), ModelError> {
    non_negative(field.clone(), value)?;
    if value > MAX_MEAN_SQUARE {
        return Err(ModelError::OutOfRange {
            field,
            value,
            requirement: "must be <= 1e12",
        });
    }
    Ok(())
}

/// Checks a temperature against the range a motor or a cell can have.
fn temperature(field: String, value: f64) -> Result<(), ModelError> {
    let (low, high) = TEMPERATURE_RANGE_C;
    if !(value.is_finite() && (low..=high).contains(&value)) {
        return Err(ModelError::OutOfRange {
            field,
            value,
            requirement: "must be in [-60, 400] °C",
        });
    }
    Ok(())
}

fn validate_runs(runs: &[CalibrationRun]) -> Result<(usize, usize), ModelError> {
    let first = runs.first().ok_or_else(|| ModelError::Invalid {
        field: "runs".into(),
        reason: "no calibration run given".into(),
    })?;
    let axes = first.mean_sq_torque.len();
    let points = first.stabilized_temperature_c.len();
    if axes == 0 {
        return Err(ModelError::Invalid {
            field: "runs[0].mean_sq_torque".into(),
            reason: "at least one axis is needed".into(),
        });
    }
    if points == 0 {
        return Err(ModelError::Invalid {
            field: "runs[0].stabilized_temperature_c".into(),
            reason: "at least one point is needed".into(),
        });
    }
    for (r, run) in runs.iter().enumerate() {
        let p = format!("runs[{r}]");
        super::error::shape(
            format!("{p}.mean_sq_torque"),
            axes,
            run.mean_sq_torque.len(),
        )?;
        super::error::shape(
            format!("{p}.mean_sq_velocity"),
            axes,
            run.mean_sq_velocity.len(),
        )?;
        super::error::shape(
            format!("{p}.stabilized_temperature_c"),
            points,
            run.stabilized_temperature_c.len(),
        )?;
        for k in 0..axes {
            mean_square(format!("{p}.mean_sq_torque[{k}]"), run.mean_sq_torque[k])?;
            mean_square(
                format!("{p}.mean_sq_velocity[{k}]"),
                run.mean_sq_velocity[k],
            )?;
        }
        temperature(
            format!("{p}.ambient_temperature_c"),
            run.ambient_temperature_c,
        )?;
        for j in 0..points {
            temperature(
                format!("{p}.stabilized_temperature_c[{j}]"),
                run.stabilized_temperature_c[j],
            )?;
        }
    }
    Ok((axes, points))
}

/// Fits A, B and γ of eq. (1) to calibration runs with confidence intervals (§2.2).
///
/// Needs at least 2·axes + 2 runs whose (I, V) span all 2·axes + 1 directions; otherwise the
/// error says how many independent runs are needed.
pub fn identify_thermal_model(
    runs: &[CalibrationRun],
    options: &IdentificationOptions,
) -> Result<ThermalFit, ModelError> {
    let (axes, points) = validate_runs(runs)?;
    let (low, high) = CONFIDENCE_RANGE;
    if !(options.confidence >= low && options.confidence <= high) {
        return Err(ModelError::OutOfRange {
            field: "confidence".into(),
            value: options.confidence,
            requirement: "must be in [0.5, 0.999999]",
        });
    }
    let params = 2 * axes + 1;
    let m = runs.len();
    if m <= params {
        return Err(ModelError::Invalid {
            field: "runs".into(),
            reason: format!(
                "{m} runs given; fitting {params} parameters per point ({axes} axes: A, B and gamma) with an error estimate needs at least {} runs with independent mean squares",
                params + 1
            ),
        });
    }
    let design = DMatrix::from_fn(m, params, |r, c| {
        if c < axes {
            runs[r].mean_sq_torque[c]
        } else if c < 2 * axes {
            runs[r].mean_sq_velocity[c - axes]
        } else {
            1.0
        }
    });
    // Column scaling makes the rank test and the solve independent of units (I ~ 1e3, V ~ 1).
    let scale = DVector::from_fn(params, |c, _| {
        let norm = design.column(c).norm();
        if norm > 0.0 { 1.0 / norm } else { 1.0 }
    });
    let scaled = &design * DMatrix::from_diagonal(&scale);
    let svd = scaled.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let rank = svd
        .singular_values
        .iter()
        .filter(|s| **s > RANK_TOLERANCE * largest)
        .count();
    if rank < params {
        return Err(ModelError::Invalid {
            field: "runs".into(),
            reason: format!(
                "the {m} runs span only {rank} of the {params} directions of (I, V, 1): at least {} runs are needed whose mean squares of torque and of velocity vary independently on every axis",
                params + 1
            ),
        });
    }
    let u = svd.u.as_ref().expect("svd computed with u");
    let v_t = svd.v_t.as_ref().expect("svd computed with v_t");
    let inv_s = svd.singular_values.map(|s| 1.0 / s);
    // (X_sᵀX_s)⁻¹ = V S⁻² Vᵀ in scaled coordinates.
    let v = v_t.transpose();
    let cov_scaled = &v * DMatrix::from_diagonal(&inv_s.component_mul(&inv_s)) * v.transpose();
    let dof = m - params;
    let t_quantile = student_t_quantile(0.5 + 0.5 * options.confidence, dof);

    let mut a = vec![Vec::with_capacity(axes); points];
    let mut b = vec![Vec::with_capacity(axes); points];
    let mut gamma = Vec::with_capacity(points);
    let mut residual_std_k = Vec::with_capacity(points);
    let mut at_bound = Vec::new();
    let mut warnings = Vec::new();
    let mut relative_errors = Vec::new();
    for j in 0..points {
        let y = DVector::from_fn(m, |r, _| {
            runs[r].stabilized_temperature_c[j] - runs[r].ambient_temperature_c
        });
        let mut beta_scaled = &v * inv_s.component_mul(&(u.transpose() * &y));
        if options.non_negative_resistances {
            beta_scaled = non_negative_least_squares(&scaled, &y, 2 * axes)?;
        }
        let beta = beta_scaled.component_mul(&scale);
        let fitted = &design * &beta;
        let residual = &y - &fitted;
        let variance = residual.norm_squared() / dof as f64;
        residual_std_k.push(variance.sqrt());
        for r in 0..m {
            if y[r] != 0.0 {
                relative_errors.push((residual[r] / y[r]).abs());
            }
        }
        for c in 0..params {
            let std_error = (variance * cov_scaled[(c, c)]).sqrt() * scale[c];
            let estimate = Estimate {
                value: beta[c],
                std_error,
                lower: beta[c] - t_quantile * std_error,
                upper: beta[c] + t_quantile * std_error,
            };
            let name = if c < axes {
                format!("a[{j}][{c}]")
            } else if c < 2 * axes {
                format!("b[{j}][{}]", c - axes)
            } else {
                format!("gamma[{j}]")
            };
            if options.non_negative_resistances && c < 2 * axes && beta[c] == 0.0 {
                at_bound.push(name.clone());
            }
            if estimate.contains(0.0) {
                warnings.push(FitWarning {
                    message: format!(
                        "the {:.0} % interval [{:.4e}, {:.4e}] of {name} contains 0: the runs do not show that this term matters",
                        100.0 * options.confidence,
                        estimate.lower,
                        estimate.upper
                    ),
                    parameter: name,
                });
            }
            if c < axes {
                a[j].push(estimate);
            } else if c < 2 * axes {
                b[j].push(estimate);
            } else {
                gamma.push(estimate);
            }
        }
    }
    // Bounded inputs keep the fit finite; a run set so ill-conditioned that it is not is refused
    // rather than answered with numbers a client cannot use.
    let finite_estimates = a.iter().chain(&b).flatten().chain(&gamma).all(|e| {
        [e.value, e.std_error, e.lower, e.upper]
            .iter()
            .all(|x| x.is_finite())
    });
    if !(finite_estimates && residual_std_k.iter().all(|s| s.is_finite())) {
        return Err(ModelError::Invalid {
            field: "runs".into(),
            reason: "the runs are too ill-conditioned for a finite fit: vary the mean squares more"
                .into(),
        });
    }
    let count = relative_errors.len().max(1) as f64;
    Ok(ThermalFit {
        a,
        b,
        gamma,
        residual_std_k,
        degrees_of_freedom: dof,
        confidence: options.confidence,
        t_quantile,
        mean_relative_error: relative_errors.iter().sum::<f64>() / count,
        max_relative_error: relative_errors.iter().copied().fold(0.0, f64::max),
        warnings,
        at_bound,
    })
}

/// min ‖Xβ − y‖² subject to β_c ≥ 0 for the first `bounded` columns, by clarabel.
fn non_negative_least_squares(
    design: &DMatrix<f64>,
    y: &DVector<f64>,
    bounded: usize,
) -> Result<DVector<f64>, ModelError> {
    let n = design.ncols();
    let gram = design.transpose() * design;
    let linear = -(design.transpose() * y);
    // clarabel takes the upper triangle of P.
    let (mut rows, mut cols, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    for c in 0..n {
        for r in 0..=c {
            rows.push(r);
            cols.push(c);
            vals.push(gram[(r, c)]);
        }
    }
    let p = CscMatrix::new_from_triplets(n, n, rows, cols, vals);
    // −β_c + s = 0, s ≥ 0.
    let a = CscMatrix::new_from_triplets(
        bounded,
        n,
        (0..bounded).collect(),
        (0..bounded).collect(),
        vec![-1.0; bounded],
    );
    let b = vec![0.0; bounded];
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .build()
        .expect("valid clarabel settings");
    let cones = [NonnegativeConeT(bounded)];
    let mut solver =
        DefaultSolver::new(&p, linear.as_slice(), &a, &b, &cones, settings).map_err(|e| {
            ModelError::Invalid {
                field: "runs".into(),
                reason: format!("constrained least squares could not be set up: {e}"),
            }
        })?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {}
        status => {
            return Err(ModelError::Invalid {
                field: "runs".into(),
                reason: format!("constrained least squares did not converge ({status:?})"),
            });
        }
    }
    // Interior-point iterates only approach the bounds. Polish: take as active every bound whose
    // multiplier exceeds its slack, and solve the least squares on the remaining columns
    // exactly; keep it if it is feasible, else the snapped interior-point solution.
    let active: Vec<bool> = (0..n)
        .map(|c| c < bounded && solver.solution.z[c] > solver.solution.s[c])
        .collect();
    let free: Vec<usize> = (0..n).filter(|c| !active[*c]).collect();
    let reduced = design.select_columns(&free);
    if let Ok(solution) = reduced.clone().svd(true, true).solve(y, RANK_TOLERANCE) {
        let mut polished = DVector::zeros(n);
        for (i, c) in free.iter().enumerate() {
            polished[*c] = solution[i];
        }
        if (0..bounded).all(|c| polished[c] >= 0.0) {
            return Ok(polished);
        }
    }
    let mut beta = DVector::from_column_slice(&solver.solution.x);
    for c in 0..bounded {
        if beta[c] <= BOUND_SNAP * beta.amax().max(1.0) {
            beta[c] = 0.0;
        }
    }
    Ok(beta)
}
