//! Spline time law with joint limits (enforced at the knots, checked densely between them),
//! against the classical time-optimal profiles those limits alone allow.

mod profile_support;

use cycletune::model::JointLimits;
use cycletune::profile::{
    ActiveLimit, BangZeroBang, LIMIT_TOLERANCE, ProfileError, SplineSettings, optimal_spline,
};
use profile_support::{axis, straight, thermal};

fn limits(velocity: f64, acceleration: f64, torque: f64) -> JointLimits {
    JointLimits {
        position_min: -5.0,
        position_max: 5.0,
        velocity,
        acceleration,
        deceleration: None,
        torque,
    }
}

#[test]
fn torque_limit_alone_approaches_bang_bang_from_above() {
    // No friction, thermal budget out of reach: the time-optimal motion under |J q̈| ≤ τ is
    // bang-bang, t* = 2√(Δq J/τ) (Pontryagin, [BH75]); a C² spline can only come close.
    let (j, dq, tau) = (2.0, 3.0, 40.0);
    let robot = straight(vec![axis(j, 0.0, 0.0)], &[0.0], &[dq]);
    let model = thermal(&[1e-4], &[1e-4], 30.0);
    let bang_bang = 2.0 * (dq * j / tau).sqrt();
    let mut previous = f64::INFINITY;
    for knots in [16, 32] {
        let out = optimal_spline(
            &robot,
            &model,
            1e6,
            &[limits(1e3, 1e4, tau)],
            &SplineSettings {
                knots,
                enforce_torque: true,
                ..SplineSettings::default()
            },
        )
        .unwrap();
        let t = out.profile.duration();
        println!("{knots} knots: {t} vs bang-bang {bang_bang}");
        assert!(t >= bang_bang, "{t} < {bang_bang}");
        assert!(t < 1.25 * bang_bang, "{t} far from {bang_bang}");
        assert!(t <= previous * (1.0 + 1e-9));
        previous = t;
        assert_eq!(out.profile.active_limit, ActiveLimit::Torque);
        let peak = out.evaluation.peak_torque[0];
        assert!(peak <= tau * (1.0 + LIMIT_TOLERANCE), "peak torque {peak}");
    }
}

#[test]
fn velocity_and_acceleration_limits_are_never_beaten_by_the_spline() {
    // With only velocity and acceleration limits the BANG-zero-BANG at those limits is time
    // optimal (§4.1, Fig. 4): the spline must be at least as slow and respect both limits.
    let robot = straight(vec![axis(0.5, 0.1, 0.2)], &[-1.0], &[2.0]);
    let model = thermal(&[1e-5], &[1e-5], 30.0);
    let (v, a) = (2.0, 8.0);
    let optimum = BangZeroBang::new(v / 3.0, a / 3.0, a / 3.0)
        .unwrap()
        .duration();
    let out = optimal_spline(
        &robot,
        &model,
        1e6,
        &[limits(v, a, 1e6)],
        &SplineSettings {
            knots: 32,
            enforce_velocity: true,
            enforce_acceleration: true,
            ..SplineSettings::default()
        },
    )
    .unwrap();
    let t = out.profile.duration();
    println!("spline {t} vs BANG-zero-BANG {optimum}");
    assert!(t >= optimum && t < 1.25 * optimum, "{t} vs {optimum}");
    assert!(out.evaluation.peak_velocity[0] <= v * (1.0 + LIMIT_TOLERANCE));
    assert!(out.evaluation.peak_acceleration[0] <= a * (1.0 + LIMIT_TOLERANCE));
    assert!(matches!(
        out.profile.active_limit,
        ActiveLimit::Velocity | ActiveLimit::Acceleration
    ));
}

#[test]
fn thermal_and_torque_limits_hold_together() {
    let robot = straight(vec![axis(1.0, 0.5, 2.0)], &[-2.26], &[2.26]);
    let model = thermal(&[1e-3], &[0.1], 30.0);
    let free = optimal_spline(&robot, &model, 0.0, &[], &SplineSettings::default()).unwrap();
    let tau = 0.7 * free.evaluation.peak_torque[0];
    let capped = optimal_spline(
        &robot,
        &model,
        0.0,
        &[limits(1e3, 1e5, tau)],
        &SplineSettings {
            enforce_torque: true,
            ..SplineSettings::default()
        },
    )
    .unwrap();
    assert!(capped.profile.duration() > free.profile.duration());
    assert!(capped.evaluation.peak_torque[0] <= tau * (1.0 + LIMIT_TOLERANCE));
    assert!(capped.evaluation.constraint[0] <= 30.0 * capped.profile.duration() * 1e-6);
}

#[test]
fn coulomb_friction_over_the_headroom_is_infeasible() {
    // a·F_s² = 1e-2·60² = 36 K > 30 K of headroom and no budget: no motion is cool enough.
    let robot = straight(vec![axis(0.05, 0.2, 60.0)], &[0.0], &[1.0]);
    let model = thermal(&[1e-2], &[0.01], 30.0);
    let err = optimal_spline(&robot, &model, 0.0, &[], &SplineSettings::default()).unwrap_err();
    assert!(matches!(err, ProfileError::Infeasible { .. }), "{err}");
    assert_eq!(err.field(), Some("budget"));
}

#[test]
fn settings_are_validated_by_name() {
    let robot = straight(vec![axis(1.0, 0.5, 2.0)], &[0.0], &[1.0]);
    let model = thermal(&[1e-3], &[0.1], 30.0);
    let err = optimal_spline(
        &robot,
        &model,
        0.0,
        &[],
        &SplineSettings {
            knots: 2,
            ..SplineSettings::default()
        },
    )
    .unwrap_err();
    assert_eq!(err.field(), Some("settings.knots"));
    // Limits are enforced by default; one per joint, or none at all.
    let err = optimal_spline(
        &robot,
        &model,
        0.0,
        &[limits(1.0, 1.0, 10.0), limits(1.0, 1.0, 10.0)],
        &SplineSettings::default(),
    )
    .unwrap_err();
    assert_eq!(err.field(), Some("limits"));
}
