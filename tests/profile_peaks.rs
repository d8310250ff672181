//! Peaks of a profile are maxima of its law, not of samples: against closed forms of the
//! analytic law (eq. 21–22), exact vertices of the quadratic pieces of cubic splines along a
//! straight path, the one-sided Coulomb torque at t = 0⁺ and t_f⁻, and never below any sample.

mod profile_support;

use cycletune::profile::{AnalyticLaw, BangZeroBang, CubicSplineLaw, Profile, TimeLaw};
use profile_support::{Rng, axis, straight};

/// Relative agreement demanded of a peak with its closed form [-].
const PEAK_AGREEMENT: f64 = 1e-10;

fn cases() -> usize {
    std::env::var("CYCLETUNE_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(40)
}

fn profile(law: TimeLaw) -> Profile {
    Profile {
        law,
        active_limit: cycletune::profile::ActiveLimit::None,
    }
}

/// Largest |a + bθ + cθ²| over θ ∈ [0, 1]: the ends, and the vertex when it lies inside.
fn quadratic_peak(a: f64, b: f64, c: f64) -> f64 {
    let at = |x: f64| (a + b * x + c * x * x).abs();
    let mut peak = at(0.0).max(at(1.0));
    if c != 0.0 {
        let vertex = -b / (2.0 * c);
        if vertex > 0.0 && vertex < 1.0 {
            peak = peak.max(at(vertex));
        }
    }
    peak
}

/// The quadratic through the values at θ = 0, ½, 1: coefficients (a, b, c) of a + bθ + cθ².
fn quadratic_through(f0: f64, fm: f64, f1: f64) -> (f64, f64, f64) {
    (f0, 4.0 * fm - 3.0 * f0 - f1, 2.0 * (f1 + f0) - 4.0 * fm)
}

/// Along a straight path with the dynamics of eq. (8), q̇ = Δq·λ̇ and Γ = JΔq·λ̈ + F_vΔq·λ̇ + F_s
/// are quadratics of time on each cubic segment (λ̇ quadratic, λ̈ linear): their maxima are the
/// vertices, computed here from three values of the law per segment.
#[test]
fn spline_peaks_are_the_vertices_of_their_quadratic_pieces() {
    let mut rng = Rng::from_env(0x5eed_0012);
    let mut worst = 0.0f64;
    for case in 0..cases() {
        let n = 4 + (rng.next_u64() % 12) as usize;
        let mut knots: Vec<f64> = (0..n).map(|_| rng.uniform(0.0, 1.0)).collect();
        knots.sort_by(f64::total_cmp);
        knots[0] = 0.0;
        knots[n - 1] = 1.0;
        if knots.windows(2).any(|w| w[1] - w[0] < 1e-3) {
            continue;
        }
        let intervals: Vec<f64> = (0..n - 1).map(|_| rng.uniform(0.05, 0.4)).collect();
        let law = CubicSplineLaw::new(knots, intervals, 0.0, 0.0).unwrap();
        let (inertia, viscous, coulomb) = (
            rng.uniform(0.5, 5.0),
            rng.uniform(0.0, 3.0),
            rng.uniform(0.0, 10.0),
        );
        let dq = rng.uniform(-3.0, 3.0);
        let robot = straight(vec![axis(inertia, viscous, coulomb)], &[0.0], &[dq]);
        let sign = dq.signum();
        let (mut velocity, mut acceleration, mut torque) = (0.0f64, 0.0f64, 0.0f64);
        for j in 0..n - 1 {
            let s = |theta: f64| law.segment_state_at(j, law.times[j] + theta * law.intervals[j]);
            let (s0, sm, s1) = (s(0.0), s(0.5), s(1.0));
            let (a, b, c) = quadratic_through(s0.speed, sm.speed, s1.speed);
            velocity = velocity.max(dq.abs() * quadratic_peak(a, b, c));
            acceleration = acceleration
                .max(dq.abs() * s0.acceleration.abs())
                .max(dq.abs() * s1.acceleration.abs());
            // Coulomb on everywhere in [0, t_f]: the robot moves on (0, t_f), and at the ends
            // sign(q̇) is the direction of motion (the one-sided limits).
            let g = |x: cycletune::profile::PathState| {
                inertia * dq * x.acceleration + viscous * dq * x.speed + coulomb * sign
            };
            let (a, b, c) = quadratic_through(g(s0), g(sm), g(s1));
            torque = torque.max(quadratic_peak(a, b, c));
        }
        let peaks = profile(TimeLaw::Spline(law)).joint_peaks(&robot);
        for (name, found, exact) in [
            ("velocity", peaks.velocity[0].value, velocity),
            ("acceleration", peaks.acceleration[0].value, acceleration),
            ("torque", peaks.torque[0].value, torque),
        ] {
            let error = (found - exact) / exact;
            worst = worst.max(error.abs());
            assert!(
                error.abs() <= PEAK_AGREEMENT,
                "case {case}: {name} peak {found} vs exact {exact} ({error:e})"
            );
        }
    }
    println!("spline peaks: worst relative error {worst:e}");
}

/// The analytic law x(t) = sinh(ut/2) sinh(u(t_f − t)/2)/Ψ (eq. 21–22) with
/// Ψ = ½(t_f cosh y − 2 sinh y/u), y = u t_f/2, from sinh A sinh B = ½(cosh(A+B) − cosh(A−B)):
/// its speed peaks at t_f/2, x(t_f/2) = sinh²(y/2)/Ψ, and its acceleration at the ends,
/// ẋ(0) = (u/2) sinh y/Ψ. Without viscous friction the torque JΔq·λ̈ + F_s peaks at t = 0⁺.
#[test]
fn analytic_law_peaks_match_their_closed_forms_and_coulomb_counts_at_the_start() {
    for (tf, u) in [(1.36, 0.7), (0.8, 4.0), (2.0, 9.0), (1.5, 1e-3)] {
        let (inertia, coulomb, dq) = (3.5, 6.0, 4.52);
        let robot = straight(vec![axis(inertia, 0.0, coulomb)], &[-2.26], &[2.26]);
        let law = AnalyticLaw::new(tf, u).unwrap();
        let y: f64 = 0.5 * u * tf;
        let psi = 0.5 * (tf * y.cosh() - 2.0 * y.sinh() / u);
        let speed = (0.5 * y).sinh().powi(2) / psi;
        let accel = 0.5 * u * y.sinh() / psi;
        let peaks = profile(TimeLaw::Analytic(law)).joint_peaks(&robot);
        let tolerance = if u < 1e-2 { 1e-6 } else { PEAK_AGREEMENT };
        let check = |name: &str, found: f64, exact: f64| {
            assert!(
                ((found - exact) / exact).abs() <= tolerance,
                "t_f {tf}, u {u}: {name} {found} vs {exact}"
            );
        };
        check("velocity", peaks.velocity[0].value, dq * speed);
        check("acceleration", peaks.acceleration[0].value, dq * accel);
        check(
            "torque",
            peaks.torque[0].value,
            inertia * dq * accel + coulomb,
        );
        assert!(peaks.torque[0].time.min(tf - peaks.torque[0].time) < 1e-9 * tf);
        assert!((peaks.velocity[0].time - 0.5 * tf).abs() < 1e-6 * tf);
    }
}

/// BANG-zero-BANG braking harder than it accelerates, J = 2, F_v = 3, F_s = 1.5, a = 2,
/// d = 8, v = 1: braking Γ = −J·d + F_v·v + F_s runs from −11.5 at the start of braking to
/// −14.5 at t_f⁻, where the speed is 0⁺ and Coulomb friction still brakes; accelerating it runs
/// from J·a + F_s = 5.5 at 0⁺ to 8.5. The peak is 14.5 at t_f (not 16, the torque with the
/// Coulomb term dropped at rest).
#[test]
fn bang_zero_bang_torque_peak_at_the_end_is_one_sided() {
    let robot = straight(vec![axis(2.0, 3.0, 1.5)], &[0.0], &[1.0]);
    let law = BangZeroBang::new(1.0, 2.0, 8.0).unwrap();
    let duration = law.duration();
    let peaks = profile(TimeLaw::BangZeroBang(law)).joint_peaks(&robot);
    assert!(
        (peaks.torque[0].value - 14.5).abs() < 1e-12,
        "{:?}",
        peaks.torque
    );
    assert!((peaks.torque[0].time - duration).abs() < 1e-9);
    assert!((peaks.velocity[0].value - 1.0).abs() < 1e-12);
    assert!((peaks.acceleration[0].value - 8.0).abs() < 1e-12);
    // Reversed motion: the same magnitudes, Coulomb friction along −q̇.
    let robot = straight(vec![axis(2.0, 3.0, 1.5)], &[1.0], &[0.0]);
    let law = BangZeroBang::new(1.0, 2.0, 8.0).unwrap();
    let peaks = profile(TimeLaw::BangZeroBang(law)).joint_peaks(&robot);
    assert!(
        (peaks.torque[0].value - 14.5).abs() < 1e-12,
        "{:?}",
        peaks.torque
    );
}

/// Peaks are never below any sample of the law, on random splines along a straight path.
#[test]
fn peaks_are_never_below_a_sample() {
    let mut rng = Rng::from_env(0x5eed_0013);
    for _ in 0..cases() / 4 {
        let n = 5 + (rng.next_u64() % 20) as usize;
        let knots = cycletune::profile::default_knots(n);
        let intervals: Vec<f64> = (0..n - 1).map(|_| rng.uniform(0.02, 0.2)).collect();
        let law = CubicSplineLaw::new(knots, intervals, 0.0, 0.0).unwrap();
        let robot = straight(
            vec![axis(2.0, 1.0, 3.0), axis(0.5, 0.2, 0.0)],
            &[0.0, 1.0],
            &[2.0, -1.5],
        );
        let profile = profile(TimeLaw::Spline(law));
        let peaks = profile.joint_peaks(&robot);
        let samples = profile.sample(&robot, profile.duration() / 5000.0).unwrap();
        for s in &samples {
            for k in 0..2 {
                assert!(s.velocity[k].abs() <= peaks.velocity[k].value * (1.0 + 1e-14));
                assert!(s.acceleration[k].abs() <= peaks.acceleration[k].value * (1.0 + 1e-14));
                assert!(s.torque[k].abs() <= peaks.torque[k].value * (1.0 + 1e-14));
            }
        }
    }
}
