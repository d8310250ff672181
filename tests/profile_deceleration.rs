//! Separate deceleration limits: a joint that slows down (q̈·q̇ < 0) is held to its deceleration
//! limit, one that speeds up or starts to its acceleration limit, against hand-computed
//! BANG-zero-BANG phases.

mod profile_support;

use cycletune::model::{
    IndependentAxes, JointLimits, KnotSpacing, ReducedPath, SplineEnds, SplinePath,
};
use cycletune::profile::{
    BangZeroBang, BangZeroBangLimits, LIMIT_TOLERANCE, LimitKind, Profile, SplineSettings, TimeLaw,
    bang_zero_bang, optimal_spline,
};
use profile_support::{axis, straight, thermal};

fn limits(velocity: f64, acceleration: f64, deceleration: Option<f64>) -> JointLimits {
    JointLimits {
        position_min: -5.0,
        position_max: 5.0,
        velocity,
        acceleration,
        deceleration,
        torque: 1e6,
    }
}

fn profile(law: BangZeroBang) -> Profile {
    Profile {
        active_limit: law.active_limit(),
        law: TimeLaw::BangZeroBang(law),
    }
}

#[test]
fn peaks_tell_speeding_up_from_braking() {
    // Along λ: a = 4, d = 2; the joints move Δq = +1 and −2, so q̈ = Δq·λ̈. Joint 1 moves
    // backwards: its q̈ is negative while it speeds up and positive while it brakes.
    let robot = straight(
        vec![axis(1.0, 0.1, 0.2), axis(2.0, 0.0, 0.0)],
        &[0.0, 0.0],
        &[1.0, -2.0],
    );
    let law = BangZeroBang::new(1.0, 4.0, 2.0).unwrap();
    let (accel_end, decel_start) = (law.accel_time, law.accel_time + law.cruise_time);
    let peaks = profile(law).joint_peaks(&robot);
    for (k, dq) in [1.0f64, 2.0].into_iter().enumerate() {
        assert!(
            (peaks.speeding_up[k].value - 4.0 * dq).abs() < 1e-12,
            "{peaks:?}"
        );
        assert!(
            (peaks.braking[k].value - 2.0 * dq).abs() < 1e-12,
            "{peaks:?}"
        );
        assert!(
            (peaks.acceleration[k].value - 4.0 * dq).abs() < 1e-12,
            "{peaks:?}"
        );
        assert!(peaks.speeding_up[k].time <= accel_end + 1e-12);
        assert!(peaks.braking[k].time >= decel_start - 1e-12);
        assert!(!peaks.reverses[k]);
    }
}

#[test]
fn a_cell_brakes_at_its_own_deceleration_limit() {
    // One joint over Δq = 2 with v = 1, acc = 2: along λ, v = 0.5 and a = 1. The braking phase
    // takes the deceleration limit d/Δq; t_f = v/(2a) + v/(2d) + 1/v.
    let robot = straight(vec![axis(1.0, 0.0, 0.0)], &[0.0], &[2.0]);
    let expect = |d: f64| 0.5 / 2.0 + 0.5 / (2.0 * d) + 1.0 / 0.5;
    for (deceleration, path_d) in [(None, 1.0), (Some(0.5), 0.25), (Some(4.0), 2.0)] {
        let cell = [limits(1.0, 2.0, deceleration)];
        let out = bang_zero_bang(
            &robot,
            &cell,
            &BangZeroBangLimits::Percent {
                acceleration_pct: 100.0,
                velocity_pct: 100.0,
                deceleration_pct: 100.0,
            },
        )
        .unwrap();
        let t = out.duration();
        assert!((t - expect(path_d)).abs() < 1e-12, "{deceleration:?}: {t}");
        let peaks = out.joint_peaks(&robot);
        assert!((peaks.speeding_up[0].value - 2.0).abs() < 1e-12);
        assert!((peaks.braking[0].value - 2.0 * path_d).abs() < 1e-12);
        assert!(out.limit_excesses(&robot, &cell).is_empty());
    }
}

#[test]
fn braking_harder_than_the_limit_is_named_as_deceleration() {
    // Δq = 2 at λ̈ = ±1: |q̈| = 2 both ways, within the acceleration limit 2 but twice the
    // deceleration limit 1.
    let robot = straight(vec![axis(1.0, 0.0, 0.0)], &[0.0], &[2.0]);
    let law = profile(BangZeroBang::new(0.5, 1.0, 1.0).unwrap());
    let excesses = law.limit_excesses(&robot, &[limits(1.0, 2.0, Some(1.0))]);
    assert_eq!(excesses.len(), 1, "{excesses:?}");
    assert_eq!(excesses[0].quantity, LimitKind::Deceleration);
    assert!((excesses[0].peak - 2.0).abs() < 1e-12);
    assert_eq!(excesses[0].limit, 1.0);
    // Along λ: v = 0.5 at a = d = 1, ramps of 0.5 s, t_f = 2.5 s: it brakes from 2 s on.
    assert!(excesses[0].time >= 2.0 - 1e-12, "{excesses:?}");

    // The same motion against a lower acceleration limit is an acceleration excess only.
    let excesses = law.limit_excesses(&robot, &[limits(1.0, 1.0, Some(2.0))]);
    assert_eq!(excesses.len(), 1, "{excesses:?}");
    assert_eq!(excesses[0].quantity, LimitKind::Acceleration);
    assert!(excesses[0].time <= 0.5 + 1e-12, "{excesses:?}");
}

#[test]
fn joint_caps_with_a_lower_deceleration_are_met_exactly() {
    // Joint caps along Δq = (1, −2): the most limiting joint decides each phase, and the plan
    // passes its own verification against acceleration and deceleration separately.
    let robot = straight(
        vec![axis(1.0, 0.0, 0.0), axis(1.0, 0.0, 0.0)],
        &[0.0, 0.0],
        &[1.0, -2.0],
    );
    let out = bang_zero_bang(
        &robot,
        &[],
        &BangZeroBangLimits::Joint {
            velocity: vec![10.0, 10.0],
            acceleration: vec![4.0, 4.0],
            deceleration: vec![1.0, 3.0],
        },
    )
    .unwrap();
    // Along λ: a = min(4/1, 4/2) = 2, d = min(1/1, 3/2) = 1, triangular: peak √(2ad/(a+d)).
    let peak = (2.0f64 * 2.0 * 1.0 / 3.0).sqrt();
    let expected = peak / 2.0 + peak / 1.0;
    assert!(
        (out.duration() - expected).abs() < 1e-12,
        "{}",
        out.duration()
    );
    let peaks = out.joint_peaks(&robot);
    assert!((peaks.braking[0].value - 1.0).abs() < 1e-12);
    assert!(peaks.braking[1].value <= 3.0);
}

#[test]
fn the_spline_holds_the_smaller_of_the_two_either_way() {
    // The spline's constraints cannot tell braking from speeding up: it holds |q̈| ≤ min(acc,
    // dec) = 0.5 everywhere, so it is never faster than the BANG-zero-BANG at ±0.5 (along λ
    // ±0.25, v = 0.5): 1 + 1 + 2 = 4 s.
    let robot = straight(vec![axis(0.5, 0.1, 0.2)], &[0.0], &[2.0]);
    let model = thermal(&[1e-5], &[1e-5], 30.0);
    let out = optimal_spline(
        &robot,
        &model,
        1e6,
        &[limits(1.0, 2.0, Some(0.5))],
        &SplineSettings {
            knots: 16,
            enforce_velocity: true,
            enforce_acceleration: true,
            ..SplineSettings::default()
        },
    )
    .unwrap();
    let t = out.profile.duration();
    assert!(t >= 4.0 * (1.0 - 1e-9), "{t}");
    assert!(t < 4.0 * 1.25, "{t}");
    let peaks = out.profile.joint_peaks(&robot);
    let cap = 0.5 * (1.0 + LIMIT_TOLERANCE);
    assert!(peaks.speeding_up[0].value <= cap, "{peaks:?}");
    assert!(peaks.braking[0].value <= cap, "{peaks:?}");
}

#[test]
fn a_joint_that_turns_back_is_held_to_the_smaller_limit() {
    // Q(λ) through 0, 2 and 1: the joint goes out and comes back, q̇ = 0 at the turn while
    // q̈ = Q''λ̇² ≠ 0, so it brakes and speeds up at that instant. The plan must keep every
    // |q̈| within min(4, 1) = 1, checked here on a fine grid of the law's own joint states.
    let robot = IndependentAxes::new(vec![axis(1.0, 0.0, 0.0)]).unwrap();
    let path = SplinePath::new(
        &[vec![0.0], vec![2.0], vec![1.0]],
        KnotSpacing::Uniform,
        &SplineEnds::Natural,
    )
    .unwrap();
    let robot = ReducedPath::new(robot, path).unwrap();
    let out = bang_zero_bang(
        &robot,
        &[],
        &BangZeroBangLimits::Joint {
            velocity: vec![10.0],
            acceleration: vec![4.0],
            deceleration: vec![1.0],
        },
    )
    .unwrap();
    let peaks = out.joint_peaks(&robot);
    assert!(peaks.reverses[0]);
    assert!(peaks.acceleration[0].value <= 1.0 + 1e-6, "{peaks:?}");
    let samples = 20_000;
    let mut largest: f64 = 0.0;
    for i in 0..=samples {
        let t = out.duration() * i as f64 / samples as f64;
        largest = largest.max(out.joint_state(&robot, t).acceleration[0].abs());
    }
    assert!(largest <= 1.0 + 1e-6, "{largest}");
    // Against 4 both ways it may go faster.
    let fast = bang_zero_bang(
        &robot,
        &[],
        &BangZeroBangLimits::Joint {
            velocity: vec![10.0],
            acceleration: vec![4.0],
            deceleration: vec![4.0],
        },
    )
    .unwrap();
    assert!(fast.duration() < out.duration());
}
