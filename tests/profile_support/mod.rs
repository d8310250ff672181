//! Shared fixtures of the profile tests: single axes, straight paths, thermal models, a seeded
//! generator.
#![allow(dead_code)]

use cycletune::model::{
    AxisModel, IndependentAxes, JointLimits, LinearPath, ReducedPath, ThermalModel,
};
use nalgebra::{DMatrix, DVector};

/// Generous joint limits that never bind unless a test says so.
pub fn wide_limits() -> JointLimits {
    JointLimits {
        position_min: -10.0,
        position_max: 10.0,
        velocity: 1e3,
        acceleration: 1e5,
        deceleration: None,
        torque: 1e6,
    }
}

/// An axis of eq. (8).
pub fn axis(inertia: f64, viscous: f64, coulomb: f64) -> AxisModel {
    AxisModel {
        inertia,
        viscous,
        coulomb,
        limits: wide_limits(),
    }
}

/// Independent axes along a straight path.
pub type Straight = ReducedPath<IndependentAxes, LinearPath>;

/// Axes moved along a straight path from `start` to `end` [rad].
pub fn straight(axes: Vec<AxisModel>, start: &[f64], end: &[f64]) -> Straight {
    let robot = IndependentAxes::new(axes).unwrap();
    let path = LinearPath::new(
        DVector::from_column_slice(start),
        DVector::from_column_slice(end),
    )
    .unwrap();
    ReducedPath::new(robot, path).unwrap()
}

/// One thermal point over `n` axes: ΔT = Σ a·I_k + b·V_k + γ, headroom T_max − γ − T_amb.
pub fn thermal(a: &[f64], b: &[f64], headroom: f64) -> ThermalModel {
    let n = a.len();
    ThermalModel::new(
        DMatrix::from_row_slice(1, n, a),
        DMatrix::from_row_slice(1, n, b),
        DVector::from_element(1, 2.0),
        25.0,
        DVector::from_element(1, 27.0 + headroom),
        n,
    )
    .unwrap()
}

/// cycletune's SplitMix64, seeded from `CYCLETUNE_PROPTEST_SEED` or `default`.
pub struct Rng(cycletune::sim::SplitMix64);

impl Rng {
    pub fn from_env(default: u64) -> Self {
        let seed = std::env::var("CYCLETUNE_PROPTEST_SEED")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(default);
        Self(cycletune::sim::SplitMix64::new(seed))
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    /// Uniform in [low, high).
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Log-uniform in [low, high).
    pub fn log_uniform(&mut self, low: f64, high: f64) -> f64 {
        self.uniform(low.ln(), high.ln()).exp()
    }
}

/// Number of randomized cases, from `CYCLETUNE_PROPTEST_CASES` or `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("CYCLETUNE_PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}
