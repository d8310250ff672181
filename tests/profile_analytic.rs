//! The analytic single-axis optimum (§4.1.2) against independent truths: the paper's eq. (22)
//! evaluated literally, the Euler–Lagrange equation (20), the transversality condition (15),
//! closed-form limits, and quadrature of the profile itself.

mod profile_support;

use cycletune::profile::{
    ActiveLimit, AnalyticLaw, Profile, ProfileError, TimeLaw, analytic_optimum,
};
use profile_support::{axis, straight, thermal};

/// Paper eq. (21)–(22) as printed, for a displacement `d` over `tf` with rate u = √r.
fn paper_velocity(d: f64, tf: f64, u: f64, t: f64) -> (f64, f64, f64) {
    let w = u * tf;
    let den = -2.0 * w.cosh() + 2.0 + w * w.sinh();
    let zeta = d * u * (w.cosh() - 1.0) / den;
    let nu = -d * u * w.sinh() / den;
    let c = u * u * nu;
    let v = zeta * (u * t).sinh() + nu * (u * t).cosh() - c / (u * u);
    (v, nu, zeta)
}

#[test]
fn the_law_is_eq_22_of_the_paper_with_nu_negative_and_c_equal_r_nu() {
    for (tf, u) in [(1.38, 0.7), (0.5, 8.0), (2.0, 3.0)] {
        let law = AnalyticLaw::new(tf, u).unwrap();
        for i in 0..=20 {
            let t = tf * i as f64 / 20.0;
            let (paper, nu, zeta) = paper_velocity(1.0, tf, u, t);
            assert!(nu < 0.0 && zeta > 0.0, "ν {nu} ζ {zeta}");
            let ours = law.state(t).speed;
            assert!(
                (ours - paper).abs() < 1e-9 * (1.0 + paper.abs()),
                "t {t}: {ours} vs {paper}"
            );
        }
    }
}

#[test]
fn the_law_solves_the_euler_lagrange_equation_and_its_boundary_conditions() {
    // ẍ − r x = C (eq. 20, in the speed x = λ̇) with a constant C, x(0) = x(t_f) = 0, ∫x = 1.
    let (tf, u) = (1.2, 4.0);
    let law = AnalyticLaw::new(tf, u).unwrap();
    let step = 1e-4;
    let residual = |t: f64| {
        let a_plus = law.state(t + step).acceleration;
        let a_minus = law.state(t - step).acceleration;
        (a_plus - a_minus) / (2.0 * step) - u * u * law.state(t).speed
    };
    let c0 = residual(0.1);
    for t in [0.3, 0.6, 0.9, 1.1] {
        assert!(
            (residual(t) - c0).abs() < 1e-5 * c0.abs(),
            "{} vs {c0}",
            residual(t)
        );
    }
    assert!(c0 < 0.0, "C = rν < 0 for a forward motion");
    assert!(law.state(0.0).speed.abs() < 1e-15);
    assert!(law.state(tf).speed.abs() < 1e-12);
    assert!(law.state(0.0).position.abs() < 1e-15);
    assert!((law.state(tf).position - 1.0).abs() < 1e-15);
    // ∫λ̇ = 1 by Simpson on a fine grid, and λ(t) is that integral.
    let n = 2000;
    let mut integral = 0.0;
    for i in 0..n {
        let (a, b) = (tf * i as f64 / n as f64, tf * (i + 1) as f64 / n as f64);
        integral += (b - a) / 6.0
            * (law.state(a).speed + 4.0 * law.state(0.5 * (a + b)).speed + law.state(b).speed);
        if i == n / 3 {
            assert!((integral - law.state(b).position).abs() < 1e-10);
        }
    }
    assert!((integral - 1.0).abs() < 1e-12, "{integral}");
}

#[test]
fn closed_form_integrals_match_quadrature_and_the_parabolic_limit() {
    // The parabola λ̇ = 6t(t_f − t)/t_f³ of r → 0: ∫λ̇² = 6/(5t_f), ∫λ̈² = 12/t_f³.
    let tf = 0.8;
    let (speed_sq, accel_sq) = AnalyticLaw::new(tf, 1e-4).unwrap().integrals();
    assert!((speed_sq - 1.2 / tf).abs() < 1e-7 * speed_sq);
    assert!((accel_sq - 12.0 / tf.powi(3)).abs() < 1e-7 * accel_sq);
    // Against Simpson quadrature of the law's own speed and acceleration, from mild to
    // boundary-layer shapes (y = u t_f/2 up to 800, where cosh overflows a naive formula).
    for (tf, u) in [(1.0, 0.5), (1.0, 2.5), (0.7, 30.0), (2.0, 800.0)] {
        let law = AnalyticLaw::new(tf, u).unwrap();
        let (speed_sq, accel_sq) = law.integrals();
        let n = 400_000;
        let (mut s2, mut a2) = (0.0, 0.0);
        for i in 0..n {
            let (a, b) = (tf * i as f64 / n as f64, tf * (i + 1) as f64 / n as f64);
            let m = 0.5 * (a + b);
            let (sa, sm, sb) = (law.state(a), law.state(m), law.state(b));
            s2 += (b - a) / 6.0 * (sa.speed.powi(2) + 4.0 * sm.speed.powi(2) + sb.speed.powi(2));
            a2 += (b - a) / 6.0
                * (sa.acceleration.powi(2)
                    + 4.0 * sm.acceleration.powi(2)
                    + sb.acceleration.powi(2));
        }
        assert!(
            (s2 - speed_sq).abs() < 1e-7 * speed_sq,
            "u {u}: {s2} vs {speed_sq}"
        );
        assert!(
            (a2 - accel_sq).abs() < 1e-6 * accel_sq,
            "u {u}: {a2} vs {accel_sq}"
        );
    }
}

/// Row of problem (6) of the analytic shape of rate `u` stretched to duration `tf`.
fn row(
    robot: &profile_support::Straight,
    model: &cycletune::model::ThermalModel,
    tf: f64,
    u: f64,
) -> f64 {
    let profile = Profile {
        law: TimeLaw::Analytic(AnalyticLaw::new(tf, u).unwrap()),
        active_limit: ActiveLimit::Thermal,
    };
    profile.evaluate(robot, model).constraint[0]
}

#[test]
fn optimum_meets_the_budget_exactly_and_satisfies_transversality() {
    // J = 0.8, F_v = 0.6, F_s = 1.5 along Δq = 4.52 rad; a = 2e-3, b = 0.05, headroom 30 K.
    let robot = straight(vec![axis(0.8, 0.6, 1.5)], &[-2.26], &[2.26]);
    let model = thermal(&[2e-3], &[0.05], 30.0);
    for budget in [0.0, 5.0, -3.0] {
        let profile = analytic_optimum(&robot, &model, budget, &[]).unwrap();
        let TimeLaw::Analytic(law) = profile.law.clone() else {
            panic!()
        };
        let (tf, u) = (law.duration, law.rate);
        let (m, f, s, dq) = (0.8 * 4.52, 0.6 * 4.52, 1.5, 4.52);
        let (a, b, h) = (2e-3, 0.05 * dq * dq, 30.0);
        assert!((u * u - (a * f * f + b) / (a * m * m)).abs() < 1e-12 * u * u);
        // The row, by the profile's own quadrature, is exactly the budget.
        let c = profile.evaluate(&robot, &model).constraint[0];
        assert!(
            (c - budget).abs() < 1e-8 * h * tf,
            "row {c} vs budget {budget}"
        );
        // Transversality (15) at t_f: the multiplier μ = 1/(a m² λ̈(t_f)² + h − a s²) equals
        // −1/G'(t_f), G the least row at fixed duration (envelope theorem).
        let acc_end = law.state(tf).acceleration;
        let expected = a * m * m * acc_end * acc_end + h - a * s * s;
        let step = 1e-5 * tf;
        let slope =
            (row(&robot, &model, tf + step, u) - row(&robot, &model, tf - step, u)) / (2.0 * step);
        assert!(
            (-slope - expected).abs() < 1e-5 * expected,
            "−G' {} vs {expected}",
            -slope
        );
        // More budget, faster motion.
        let faster = analytic_optimum(&robot, &model, budget + 1.0, &[]).unwrap();
        assert!(faster.duration() < tf);
    }
}

#[test]
fn coulomb_friction_alone_over_the_headroom_is_infeasible_with_the_smallest_budget() {
    // a·F_s² = 1e-2·60² = 36 K > headroom 30 K: the row grows with the duration in the end.
    let robot = straight(vec![axis(0.05, 0.2, 60.0)], &[0.0], &[1.0]);
    let model = thermal(&[1e-2], &[0.01], 30.0);
    let err = analytic_optimum(&robot, &model, 0.0, &[]).unwrap_err();
    let ProfileError::Infeasible {
        smallest_budget: Some(smallest),
        ref constraint,
        ..
    } = err
    else {
        panic!("{err}")
    };
    assert_eq!(constraint, "thermal point 0");
    assert_eq!(err.field(), Some("budget"));
    assert!(smallest > 0.0);
    let just_enough = analytic_optimum(&robot, &model, smallest * 1.001, &[]).unwrap();
    assert!(just_enough.duration() > 0.0);
    assert!(analytic_optimum(&robot, &model, smallest * 0.999, &[]).is_err());
}

#[test]
fn joint_limits_are_checked_not_silently_violated() {
    let robot = straight(vec![axis(0.8, 0.6, 1.5)], &[-2.26], &[2.26]);
    let model = thermal(&[2e-3], &[0.05], 30.0);
    let mut limits = profile_support::wide_limits();
    limits.velocity = 1.0;
    let err = analytic_optimum(&robot, &model, 0.0, &[limits]).unwrap_err();
    // A request fault naming the limit (a 422 on `joint_limits`), not a failed verification.
    let ProfileError::LimitExceeded { excess, .. } = &err else {
        panic!("{err}")
    };
    assert_eq!(excess.quantity, cycletune::profile::LimitKind::Velocity);
    assert_eq!(excess.limit, 1.0);
    assert!(excess.peak > 1.0);
    assert_eq!(err.field(), Some("joint_limits"));
}

#[test]
fn a_robot_with_gravity_or_two_axes_is_refused_by_name() {
    let two = straight(
        vec![axis(1.0, 0.0, 0.0), axis(1.0, 0.0, 0.0)],
        &[0.0, 0.0],
        &[1.0, 1.0],
    );
    let model = thermal(&[1e-3, 1e-3], &[0.0, 0.0], 30.0);
    let err = analytic_optimum(&two, &model, 0.0, &[]).unwrap_err();
    assert_eq!(err.field(), Some("robot"));
}
