//! First-order (KKT) evidence for the result of a penalty run, from measurements already made.
//!
//! At a local solution x* of min t(x) s.t. c̃_i(x) ≤ 0 (Nocedal & Wright, Numerical
//! Optimization, 2nd ed., Theorem 12.1) there are λ_i ≥ 0, zero for inactive constraints, with
//! ∇t + Σ λ_i ∇c̃_i = 0. A penalty run stores t and every c̃_i of each measured point
//! separately, so their gradients at the result x_b can be estimated without a new cycle: least
//! squares of the affine models t(x_b) + g·(x − x_b) over the measured points nearest x_b (the
//! last trust-region iterates cluster there). With the constraints that may be active within
//! that neighbourhood (c̃_i ≥ −max(tolerance, ‖∇c̃_i‖·radius)), the multipliers solve the
//! nonnegative least squares min_{λ≥0} ‖∇t + Σ λ_i ∇c̃_i‖ (by enumeration of the active
//! subsets, at most [`MAX_ACTIVE_CONSTRAINTS`]). The point is certified stationary when that
//! residual is at most [`STATIONARITY_TOLERANCE`] · ‖∇t‖ plus three standard errors of the
//! estimated Lagrangian gradient (curvature and noise over the neighbourhood, from the
//! residuals of its fit); the test is absolute, so an interior minimum with ∇t → 0 passes.
//!
//! Coordinates are NEWUOA's: inside a box the transformed z, in which a bound binds as a
//! stationary point of the map (the gradient in z vanishes there), so bounds need no multiplier.

// Checks are written `!(value > limit)` on purpose: a NaN must fail them.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Largest accepted ‖∇t + Σλ∇c̃‖, relative to ‖∇t‖, beyond the estimation error [-].
pub const STATIONARITY_TOLERANCE: f64 = 1e-3;
/// Most constraints that may be active together for the subset enumeration of the NNLS.
pub const MAX_ACTIVE_CONSTRAINTS: usize = 12;
/// Smallest singular value of the displacements relative to the largest, below which the
/// neighbourhood does not span every direction and no gradient is estimated [-].
const GEOMETRY_TOLERANCE: f64 = 1e-8;

/// What the measurements say about first-order optimality at a result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct KktEvidence {
    /// ‖∇t + Σλ∇c̃‖ / ‖∇t‖ at the estimated multipliers [-].
    pub stationarity: f64,
    /// Allowance for the estimation error of the gradients, same units [-].
    pub allowance: f64,
    /// Estimated multipliers λ_i ≥ 0 of the scaled constraints, 0 for inactive ones.
    pub multipliers: Vec<f64>,
    /// Measured points the gradients were fitted on.
    pub points: usize,
    /// Largest distance of those points from the result [units of NEWUOA's coordinates].
    pub radius: f64,
    /// Whether the evidence certifies the result as a KKT point.
    pub certified: bool,
}

/// Why no evidence could be formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NoEvidence {
    /// Too few measured points around the result, or all on a lower-dimensional set.
    Geometry,
    /// More constraints may be active than the enumeration handles.
    TooManyActive,
}

/// One measured point: coordinates, objective, scaled constraints.
pub(crate) struct Sample<'a> {
    pub z: Vec<f64>,
    pub objective: f64,
    pub constraints: &'a [f64],
}

/// KKT evidence at `samples[best]` from its `2n + 1` nearest neighbours among `samples`.
pub(crate) fn evidence(
    samples: &[Sample<'_>],
    best: usize,
    active_tolerance: f64,
) -> Result<KktEvidence, NoEvidence> {
    let center = &samples[best];
    let n = center.z.len();
    let m = center.constraints.len();
    let distance = |s: &Sample<'_>| {
        s.z.iter()
            .zip(&center.z)
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    };
    let mut others: Vec<(f64, usize)> = samples
        .iter()
        .enumerate()
        .filter(|(i, s)| *i != best && distance(s) > 0.0)
        .map(|(i, s)| (distance(s), i))
        .collect();
    others.sort_by(|a, b| a.0.total_cmp(&b.0));
    others.truncate(2 * n + 1);
    if others.len() < n + 1 {
        return Err(NoEvidence::Geometry);
    }
    let k = others.len();
    let radius = others.last().map_or(0.0, |o| o.0);
    let displacements = DMatrix::from_fn(k, n, |r, c| samples[others[r].1].z[c] - center.z[c]);
    let svd = displacements.clone().svd(true, true);
    let largest = svd.singular_values.max();
    let smallest = svd.singular_values.min();
    if !(smallest > GEOMETRY_TOLERANCE * largest) {
        return Err(NoEvidence::Geometry);
    }
    let fit = |value: &dyn Fn(&Sample<'_>) -> f64| -> DVector<f64> {
        let rhs = DVector::from_fn(k, |r, _| value(&samples[others[r].1]) - value(center));
        svd.solve(&rhs, 0.0).unwrap_or_else(|_| DVector::zeros(n))
    };
    let objective = fit(&|s| s.objective);
    let gradients: Vec<DVector<f64>> = (0..m).map(|i| fit(&|s| s.constraints[i])).collect();
    let active: Vec<usize> = (0..m)
        .filter(|&i| center.constraints[i] >= -active_tolerance.max(gradients[i].norm() * radius))
        .collect();
    if active.len() > MAX_ACTIVE_CONSTRAINTS {
        return Err(NoEvidence::TooManyActive);
    }
    // Nonnegative least squares by enumeration of the subsets of the active constraints.
    let mut best_fit = (objective.norm(), vec![0.0; m]);
    for mask in 1u32..(1u32 << active.len()) {
        let chosen: Vec<usize> = (0..active.len())
            .filter(|b| mask & (1 << b) != 0)
            .map(|b| active[b])
            .collect();
        let g = DMatrix::from_fn(n, chosen.len(), |r, c| gradients[chosen[c]][r]);
        let Ok(lambda) = g.clone().svd(true, true).solve(&(-&objective), 1e-14) else {
            continue;
        };
        if lambda.iter().any(|l| !(*l >= 0.0)) {
            continue;
        }
        let residual = (&objective + &g * &lambda).norm();
        if residual < best_fit.0 {
            let mut full = vec![0.0; m];
            for (c, &i) in chosen.iter().enumerate() {
                full[i] = lambda[c];
            }
            best_fit = (residual, full);
        }
    }
    let (residual, multipliers) = best_fit;
    // Standard error of the Lagrangian gradient: residual scatter of its affine fit over the
    // neighbourhood (noise and curvature) through the smallest singular value.
    let lagrangian = |s: &Sample<'_>| {
        s.objective
            + multipliers
                .iter()
                .zip(s.constraints)
                .map(|(l, c)| l * c)
                .sum::<f64>()
    };
    let gradient = fit(&lagrangian);
    let scatter: f64 = others
        .iter()
        .map(|&(_, i)| {
            let d = DVector::from_fn(n, |c, _| samples[i].z[c] - center.z[c]);
            let predicted = lagrangian(center) + gradient.dot(&d);
            (lagrangian(&samples[i]) - predicted).powi(2)
        })
        .sum();
    let dof = (k - n).max(1) as f64;
    let standard_error = (scatter / dof).sqrt() / smallest * (n as f64).sqrt();
    let scale = objective.norm().max(f64::MIN_POSITIVE);
    // Absolute test, so that an interior minimum (∇t → 0) is certified by its small residual.
    let certified = residual <= STATIONARITY_TOLERANCE * objective.norm() + 3.0 * standard_error;
    Ok(KktEvidence {
        stationarity: residual / scale,
        allowance: 3.0 * standard_error / scale,
        certified,
        multipliers,
        points: k,
        radius,
    })
}
