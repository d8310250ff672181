//! Globally adaptive Gauss–Kronrod quadrature of a vector integrand on [a, b] (the 7-point
//! Gauss and 15-point Kronrod pair of QUADPACK's QK15: Piessens, de Doncker-Kapenga, Überhuber,
//! Kahaner, "QUADPACK", Springer 1983): the interval with the largest error relative to its
//! tolerance is halved until every component meets
//! |K − G| summed over the intervals ≤ [`RELATIVE_TOLERANCE`]·max(|∫f_k|, [`GROUP_FLOOR`]·max_j |∫f_j|)
//! (j over the components of the same group, which share a unit), or [`MAX_INTERVALS`] intervals
//! are in use, or the worst intervals are [`MAX_DEPTH`] halvings deep. The value returned is the
//! Kronrod sum, far more accurate than the |K − G| bound it is held to.

/// Relative tolerance on each component of an integral [-].
pub(crate) const RELATIVE_TOLERANCE: f64 = 1e-10;
/// A component whose integral is below this fraction of the largest of its group is held to
/// the group's scale instead of its own, so rounding noise in a near-zero component does not
/// exhaust the interval budget [-].
pub(crate) const GROUP_FLOOR: f64 = 1e-6;
/// Most intervals per integral.
pub(crate) const MAX_INTERVALS: usize = 1000;
/// Most halvings of the initial interval.
pub(crate) const MAX_DEPTH: u32 = 40;

/// Kronrod nodes on [0, 1] of the half-rule, largest first; the odd entries and 0 are the
/// Gauss nodes (QUADPACK `qk15`, `xgk`).
const KRONROD_NODES: [f64; 8] = [
    0.991_455_371_120_812_6,
    0.949_107_912_342_758_5,
    0.864_864_423_359_769_1,
    0.741_531_185_599_394_4,
    0.586_087_235_467_691_1,
    0.405_845_151_377_397_2,
    0.207_784_955_007_898_5,
    0.0,
];
/// Kronrod weights matching [`KRONROD_NODES`] (QUADPACK `wgk`).
const KRONROD_WEIGHTS: [f64; 8] = [
    0.022_935_322_010_529_22,
    0.063_092_092_629_978_55,
    0.104_790_010_322_250_18,
    0.140_653_259_715_525_92,
    0.169_004_726_639_267_9,
    0.190_350_578_064_785_4,
    0.204_432_940_075_298_9,
    0.209_482_141_084_727_83,
];
/// Gauss weights of the nodes `KRONROD_NODES[1, 3, 5, 7]` (QUADPACK `wg`).
const GAUSS_WEIGHTS: [f64; 4] = [
    0.129_484_966_168_869_7,
    0.279_705_391_489_276_7,
    0.381_830_050_505_118_9,
    0.417_959_183_673_469_4,
];

/// An integral and whether it met its tolerance.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Integral {
    /// ∫f_k over [a, b], per component.
    pub value: Vec<f64>,
    /// Bound on the error per component (Σ|K − G|).
    pub error: Vec<f64>,
    /// Intervals used.
    pub intervals: usize,
    /// Every component met its tolerance.
    pub converged: bool,
}

struct Interval {
    start: f64,
    end: f64,
    depth: u32,
    value: Vec<f64>,
    error: Vec<f64>,
}

/// One G7/K15 step on [a, b]: the Kronrod estimate and |K − G| per component.
fn kronrod(
    f: &mut dyn FnMut(f64, &mut [f64]),
    dim: usize,
    start: f64,
    end: f64,
    depth: u32,
    scratch: &mut [f64],
) -> Interval {
    let center = 0.5 * (start + end);
    let half = 0.5 * (end - start);
    let mut kronrod = vec![0.0; dim];
    let mut gauss = vec![0.0; dim];
    for (i, (&node, &weight)) in KRONROD_NODES.iter().zip(&KRONROD_WEIGHTS).enumerate() {
        let gauss_weight = if i % 2 == 1 {
            GAUSS_WEIGHTS[i / 2]
        } else {
            0.0
        };
        let points: &[f64] = if node == 0.0 {
            &[center]
        } else {
            &[center - half * node, center + half * node]
        };
        for &t in points {
            f(t, scratch);
            for k in 0..dim {
                kronrod[k] += weight * scratch[k];
                gauss[k] += gauss_weight * scratch[k];
            }
        }
    }
    let value: Vec<f64> = kronrod.iter().map(|v| v * half).collect();
    let error = kronrod
        .iter()
        .zip(&gauss)
        .map(|(k, g)| ((k - g) * half).abs())
        .collect();
    Interval {
        start,
        end,
        depth,
        value,
        error,
    }
}

/// ∫_a^b f dt per component, f writing its `dim` components into the slice it is given;
/// components form consecutive groups of `group` (module doc).
pub(crate) fn integrate(
    f: &mut dyn FnMut(f64, &mut [f64]),
    dim: usize,
    group: usize,
    start: f64,
    end: f64,
) -> Integral {
    let group = group.max(1);
    let mut scratch = vec![0.0; dim];
    let mut intervals = vec![kronrod(f, dim, start, end, 0, &mut scratch)];
    loop {
        let mut value = vec![0.0; dim];
        let mut error = vec![0.0; dim];
        for interval in &intervals {
            for k in 0..dim {
                value[k] += interval.value[k];
                error[k] += interval.error[k];
            }
        }
        let tolerance: Vec<f64> = (0..dim)
            .map(|k| {
                let first = k - k % group;
                let largest = value[first..(first + group).min(dim)]
                    .iter()
                    .fold(0.0_f64, |m, v| m.max(v.abs()));
                RELATIVE_TOLERANCE * value[k].abs().max(GROUP_FLOOR * largest)
            })
            .collect();
        let converged = (0..dim).all(|k| error[k] <= tolerance[k]);
        // The splittable interval whose error is largest against the tolerance.
        let worst = intervals
            .iter()
            .enumerate()
            .filter(|(_, i)| i.depth < MAX_DEPTH)
            .map(|(n, i)| {
                let excess = (0..dim)
                    .map(|k| i.error[k] / tolerance[k].max(f64::MIN_POSITIVE))
                    .fold(0.0_f64, f64::max);
                (n, excess)
            })
            .max_by(|a, b| a.1.total_cmp(&b.1));
        let done = converged || intervals.len() >= MAX_INTERVALS;
        match worst {
            Some((n, excess)) if !done && excess > 0.0 => {
                let old = intervals.swap_remove(n);
                let middle = 0.5 * (old.start + old.end);
                let depth = old.depth + 1;
                intervals.push(kronrod(f, dim, old.start, middle, depth, &mut scratch));
                intervals.push(kronrod(f, dim, middle, old.end, depth, &mut scratch));
            }
            _ => {
                return Integral {
                    value,
                    error,
                    intervals: intervals.len(),
                    converged,
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rules_are_exact_for_polynomials_of_their_degree() {
        // K15 is exact to degree 22, G7 to degree 13: one step integrates t^13 with no error
        // estimate, and t^22 to rounding.
        for degree in [0, 5, 13, 22] {
            let mut f = |t: f64, out: &mut [f64]| out[0] = t.powi(degree);
            let step = kronrod(&mut f, 1, -0.3, 1.1, 0, &mut [0.0]);
            let exact =
                (1.1f64.powi(degree + 1) - (-0.3f64).powi(degree + 1)) / (degree + 1) as f64;
            assert!(
                (step.value[0] - exact).abs() < 1e-14 * exact.abs(),
                "{degree}"
            );
            if degree <= 13 {
                assert!(step.error[0] < 1e-14 * exact.abs(), "{degree}");
            }
        }
        let weights: f64 = KRONROD_WEIGHTS[..7].iter().sum::<f64>() * 2.0 + KRONROD_WEIGHTS[7];
        let gauss: f64 = GAUSS_WEIGHTS[..3].iter().sum::<f64>() * 2.0 + GAUSS_WEIGHTS[3];
        assert!((weights - 2.0).abs() < 1e-15 && (gauss - 2.0).abs() < 1e-15);
    }

    #[test]
    fn adapts_to_an_oscillating_integrand_and_a_boundary_layer() {
        // ∫_0^{20π} sin²(t) dt = 10π; ∫_0^1 e^{−200 t} dt = (1 − e^{−200})/200.
        let mut f = |t: f64, out: &mut [f64]| {
            out[0] = t.sin().powi(2);
            out[1] = (-200.0 * t / (20.0 * std::f64::consts::PI)).exp();
        };
        let tf = 20.0 * std::f64::consts::PI;
        let got = integrate(&mut f, 2, 1, 0.0, tf);
        assert!(got.converged && got.intervals > 1, "{got:?}");
        let exact = [
            10.0 * std::f64::consts::PI,
            tf * (1.0 - (-200f64).exp()) / 200.0,
        ];
        for (value, exact) in got.value.iter().zip(exact) {
            assert!((value - exact).abs() < 1e-12 * exact, "{got:?}");
        }
    }

    #[test]
    fn a_zero_component_converges_at_once() {
        let mut f = |t: f64, out: &mut [f64]| {
            out[0] = 0.0;
            out[1] = t * t;
        };
        let got = integrate(&mut f, 2, 2, 0.0, 3.0);
        assert!(got.converged && got.intervals == 1);
        assert_eq!(got.value[0], 0.0);
    }

    #[test]
    fn a_discontinuity_stops_at_the_interval_budget() {
        let mut f = |t: f64, out: &mut [f64]| out[0] = if t < 1.0 / 3.0 { 0.0 } else { 1.0 };
        let got = integrate(&mut f, 1, 1, 0.0, 1.0);
        assert!((got.value[0] - 2.0 / 3.0).abs() < 1e-9);
        assert!(got.intervals <= MAX_INTERVALS + 1);
    }
}
