//! BANG-zero-BANG profiles (§4.1, Fig. 4) against hand-computed phase durations and invariants.

mod profile_support;

use cycletune::model::{JointLimits, PathDynamics};
use cycletune::profile::{
    ActiveLimit, BangZeroBang, BangZeroBangLimits, ProfileError, TimeLaw, bang_zero_bang,
};
use cycletune::profile::{Profile, ProfileEvaluation};
use profile_support::{Rng, axis, cases, straight, thermal};

#[test]
fn trapezoid_phases_match_hand_computation() {
    // v = 1, a = 4, d = 2: ramps cover 1/8 + 1/4 of the path, cruise 0.625 s; t_f = 1.375 s.
    let law = BangZeroBang::new(1.0, 4.0, 2.0).unwrap();
    assert!((law.accel_time - 0.25).abs() < 1e-15);
    assert!((law.cruise_time - 0.625).abs() < 1e-15);
    assert!((law.decel_time - 0.5).abs() < 1e-15);
    assert!((law.duration() - 1.375).abs() < 1e-15);
    assert_eq!(law.active_limit(), ActiveLimit::Velocity);
    let s = law.state(0.25);
    assert!((s.position - 0.125).abs() < 1e-15 && (s.speed - 1.0).abs() < 1e-15);
    let s = law.state(0.875);
    assert!((s.position - 0.75).abs() < 1e-15 && (s.speed - 1.0).abs() < 1e-15);
    let s = law.state(1.375);
    assert!((s.position - 1.0).abs() < 1e-15 && s.speed.abs() < 1e-15);
    // Inverse of λ(t) at points of all three phases.
    for t in [0.1, 0.6, 1.2] {
        assert!((law.time_at(law.state(t).position) - t).abs() < 1e-12);
    }
}

#[test]
fn triangular_profile_when_the_speed_limit_is_out_of_reach() {
    // a = d = 4: peak √(2·4·4/8) = 2, t_f = 1, λ(0.5) = 1/2.
    let law = BangZeroBang::new(10.0, 4.0, 4.0).unwrap();
    assert!((law.peak_speed - 2.0).abs() < 1e-15);
    assert_eq!(law.cruise_time, 0.0);
    assert!((law.duration() - 1.0).abs() < 1e-15);
    assert!((law.state(0.5).position - 0.5).abs() < 1e-15);
    assert_eq!(law.active_limit(), ActiveLimit::Acceleration);
}

#[test]
fn the_most_limiting_joint_decides_on_a_straight_path() {
    let robot = straight(
        vec![
            axis(1.0, 0.1, 0.2),
            axis(2.0, 0.1, 0.2),
            axis(0.5, 0.0, 0.0),
        ],
        &[0.0, 0.0, 0.0],
        &[1.0, -2.0, 0.5],
    );
    let limits = BangZeroBangLimits::Joint {
        velocity: vec![2.0, 2.0, 2.0],
        acceleration: vec![10.0, 30.0, 1.0],
        deceleration: vec![10.0, 30.0, 1.0],
    };
    let profile = bang_zero_bang(&robot, &[], &limits).unwrap();
    let TimeLaw::BangZeroBang(law) = &profile.law else {
        panic!("not a BANG-zero-BANG law")
    };
    // λ-limits: velocity min(2/1, 2/2, 2/0.5) = 1, acceleration min(10, 15, 2) = 2.
    assert!((law.peak_speed - 1.0).abs() < 1e-12);
    assert!((law.acceleration - 2.0).abs() < 1e-12);
    let samples = profile.sample(&robot, 1e-3).unwrap();
    let peak_v1 = samples
        .iter()
        .map(|s| s.velocity[1].abs())
        .fold(0.0, f64::max);
    let peak_a2 = samples
        .iter()
        .map(|s| s.acceleration[2].abs())
        .fold(0.0, f64::max);
    assert!((peak_v1 - 2.0).abs() < 1e-9, "{peak_v1}");
    assert!((peak_a2 - 1.0).abs() < 1e-9, "{peak_a2}");
    let last = samples.last().unwrap();
    assert!((last.position[1] + 2.0).abs() < 1e-12);
}

/// Peaks of a BANG-zero-BANG motion of one axis with friction, by hand: the torque
/// J·a + F_v·v + F_s is largest at the end of the acceleration phase, where the speed peaks,
/// and the braking torque −J·d + F_v·v + F_s largest in magnitude at the start of braking.
#[test]
fn peaks_are_found_at_the_ends_of_the_phases() {
    let (inertia, viscous, coulomb) = (2.0, 3.0, 1.5);
    let robot = straight(vec![axis(inertia, viscous, coulomb)], &[0.0], &[1.0]);
    let law = BangZeroBang::new(1.0, 4.0, 2.0).unwrap();
    let profile = Profile {
        active_limit: law.active_limit(),
        law: TimeLaw::BangZeroBang(law),
    };
    let ProfileEvaluation {
        peak_torque,
        peak_velocity,
        peak_acceleration,
        ..
    } = profile.evaluate(&robot, &thermal(&[1e-3], &[1e-3], 50.0));
    let accel_end = inertia * 4.0 + viscous * 1.0 + coulomb;
    let brake_start = (-inertia * 2.0 + viscous * 1.0 + coulomb).abs();
    assert!(
        (peak_torque[0] - accel_end.max(brake_start)).abs() < 1e-6,
        "{peak_torque:?}"
    );
    assert!((peak_velocity[0] - 1.0).abs() < 1e-6, "{peak_velocity:?}");
    assert!(
        (peak_acceleration[0] - 4.0).abs() < 1e-12,
        "{peak_acceleration:?}"
    );
}

fn nominal(velocity: f64, acceleration: f64) -> JointLimits {
    JointLimits {
        position_min: -5.0,
        position_max: 5.0,
        velocity,
        acceleration,
        deceleration: None,
        torque: 100.0,
    }
}

#[test]
fn percentages_scale_the_nominal_limits() {
    let robot = straight(vec![axis(1.0, 0.0, 0.0)], &[0.0], &[2.0]);
    let cell = [nominal(1.0, 2.0)];
    let run = |a: f64, v: f64, d: f64| {
        bang_zero_bang(
            &robot,
            &cell,
            &BangZeroBangLimits::Percent {
                acceleration_pct: a,
                velocity_pct: v,
                deceleration_pct: d,
            },
        )
        .unwrap()
        .duration()
    };
    // Along λ: v = 0.5·pv, a = 1·pa, d = 1·pd; t_f = v/(2a) + v/(2d) + 1/v.
    let expect = |pa: f64, pv: f64, pd: f64| {
        let (v, a, d) = (0.5 * pv, pa, pd);
        v / (2.0 * a) + v / (2.0 * d) + 1.0 / v
    };
    assert!((run(100.0, 100.0, 100.0) - expect(1.0, 1.0, 1.0)).abs() < 1e-12);
    assert!((run(50.0, 80.0, 25.0) - expect(0.5, 0.8, 0.25)).abs() < 1e-12);
    for (a, v, d, field) in [
        (0.0, 50.0, 50.0, "limits.acceleration_pct"),
        (50.0, 150.0, 50.0, "limits.velocity_pct"),
        (50.0, 50.0, f64::NAN, "limits.deceleration_pct"),
    ] {
        let err = bang_zero_bang(
            &robot,
            &cell,
            &BangZeroBangLimits::Percent {
                acceleration_pct: a,
                velocity_pct: v,
                deceleration_pct: d,
            },
        )
        .unwrap_err();
        assert_eq!(err.field(), Some(field), "{err}");
    }
}

#[test]
fn wrong_joint_count_is_rejected_by_name() {
    let robot = straight(vec![axis(1.0, 0.0, 0.0)], &[0.0], &[2.0]);
    let err = bang_zero_bang(
        &robot,
        &[],
        &BangZeroBangLimits::Percent {
            acceleration_pct: 50.0,
            velocity_pct: 50.0,
            deceleration_pct: 50.0,
        },
    )
    .unwrap_err();
    assert!(matches!(err, ProfileError::Invalid { ref field, .. } if field == "nominal_limits"));
}

#[test]
fn random_profiles_meet_boundaries_and_limits() {
    let mut rng = Rng::from_env(7);
    for case in 0..cases(64) {
        let n = 1 + (rng.next_u64() % 6) as usize;
        let start: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let end: Vec<f64> = (0..n).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let robot = straight((0..n).map(|_| axis(1.0, 0.1, 0.1)).collect(), &start, &end);
        let velocity: Vec<f64> = (0..n).map(|_| rng.log_uniform(0.1, 5.0)).collect();
        let acceleration: Vec<f64> = (0..n).map(|_| rng.log_uniform(0.1, 50.0)).collect();
        let deceleration: Vec<f64> = (0..n).map(|_| rng.log_uniform(0.1, 50.0)).collect();
        let profile = bang_zero_bang(
            &robot,
            &[],
            &BangZeroBangLimits::Joint {
                velocity: velocity.clone(),
                acceleration: acceleration.clone(),
                deceleration: deceleration.clone(),
            },
        )
        .unwrap();
        let samples = profile.sample(&robot, profile.duration() / 997.0).unwrap();
        let first = samples.first().unwrap();
        let last = samples.last().unwrap();
        let mut binds = false;
        for k in 0..n {
            assert!((first.position[k] - start[k]).abs() < 1e-12, "case {case}");
            assert!((last.position[k] - end[k]).abs() < 1e-9, "case {case}");
            let acc_cap = acceleration[k].max(deceleration[k]) * (1.0 + 1e-9);
            for s in &samples {
                assert!(
                    s.velocity[k].abs() <= velocity[k] * (1.0 + 1e-9),
                    "case {case}"
                );
                assert!(s.acceleration[k].abs() <= acc_cap, "case {case}");
            }
            let peak = samples
                .iter()
                .map(|s| s.velocity[k].abs())
                .fold(0.0, f64::max);
            binds |= peak >= velocity[k] * (1.0 - 1e-9);
        }
        // Fastest under its limits: either a velocity limit is reached or no cruise exists.
        let TimeLaw::BangZeroBang(law) = &profile.law else {
            panic!()
        };
        assert!(binds || law.cruise_time == 0.0, "case {case}");
        assert!(
            samples
                .windows(2)
                .all(|w| w[1].path.position >= w[0].path.position)
        );
        assert_eq!(robot.axes(), n);
    }
}
