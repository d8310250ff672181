//! The convex time-optimal generator against independent truths: the analytic single-axis
//! optimum of §4.1.2 (grid refinement and Richardson extrapolation), the bang-bang time optimum
//! of one axis under torque and velocity limits (derived here in closed form), the analytic
//! smallest feasible budget, and the dense verification shared with every generator.

mod profile_support;

use cycletune::model::{JointLimits, LinearPath, ReducedPath, puma560, puma560_thermal};
use cycletune::profile::{
    ActiveLimit, ConvexSettings, GeneratorSettings, LIMIT_TOLERANCE, ProfileError, ProfileRequest,
    THERMAL_TOLERANCE, TimeLaw, analytic_optimum, convex_optimum, generate,
};
use nalgebra::DVector;
use profile_support::{axis, straight, thermal};

fn thermal_only(grid_points: usize) -> ConvexSettings {
    ConvexSettings {
        grid_points,
        ..ConvexSettings::default()
    }
}

/// (J [kg·m²], F_v [N·m·s/rad], F_s [N·m], a [K/(N·m)²], b [K·s²/rad²], headroom [K], budget [K·s]),
/// three of the cases of the spline's acceptance test.
const CASES: [(&str, [f64; 7]); 3] = [
    ("balanced", [1.0, 0.5, 2.0, 1e-3, 0.1, 30.0, 0.0]),
    (
        "friction dominated",
        [0.01, 5.0, 10.0, 1e-2, 0.5, 30.0, 0.0],
    ),
    ("inertia dominated", [5.0, 0.01, 0.1, 1e-3, 0.01, 30.0, 0.0]),
];

#[test]
fn single_axis_converges_to_the_analytic_optimum_from_above() {
    for (name, [j, fv, fs, a, b, headroom, budget]) in CASES {
        let robot = straight(vec![axis(j, fv, fs)], &[-2.26], &[2.26]);
        let model = thermal(&[a], &[b], headroom);
        let exact = analytic_optimum(&robot, &model, budget, &[])
            .unwrap()
            .duration();
        let mut durations = Vec::new();
        for points in [161, 321] {
            let out = convex_optimum(&robot, &model, budget, &[], &thermal_only(points)).unwrap();
            let t = out.profile.duration();
            println!(
                "{name}: {points} points t_f {t:.12} analytic {exact:.12} gap {:.3e} {:?} {} it",
                t / exact - 1.0,
                out.status,
                out.iterations
            );
            // Every law of the grid is a motion: never faster than the optimum (the thermal
            // integrals of a grid law along a straight path are exact).
            assert!(t >= exact * (1.0 - 1e-9), "{name}: {t} < {exact}");
            assert_eq!(out.safety_stretch, 1.0, "{name}");
            assert_eq!(out.profile.active_limit, ActiveLimit::Thermal);
            let row = out.evaluation.constraint[0];
            assert!(
                row <= budget + THERMAL_TOLERANCE * headroom * t,
                "{name}: {row}"
            );
            durations.push(t);
        }
        // Piecewise-constant λ̈ errs by O(N⁻²): one Richardson step removes it.
        let extrapolated = (4.0 * durations[1] - durations[0]) / 3.0;
        let error = (extrapolated / exact - 1.0).abs();
        println!("{name}: extrapolated {extrapolated:.12} error {error:.3e}");
        assert!(error <= 1e-6, "{name}: extrapolated error {error:e}");
        assert!(
            durations[1] <= durations[0],
            "{name}: refinement slowed down"
        );
    }
}

/// Time optimum of one axis Γ = Jq̈ + F_v q̇ + F_s (F_v > 0) from rest to rest over Δq > 0 under
/// |Γ| ≤ τ and |q̇| ≤ V (Pontryagin: Γ = τ, cruise at V if reached, Γ = −τ). With θ = J/F_v,
/// accelerating: q̇ = w∞(1 − e^{−t/θ}), w∞ = (τ − F_s)/F_v, distance w∞t − θq̇; braking from w:
/// q̇ + c = (w + c)e^{−t/θ}, c = (τ + F_s)/F_v, stop after θ ln((w + c)/c), distance θw − c·t.
fn bang_bang_time(j: f64, fv: f64, fs: f64, tau: f64, v_max: f64, dq: f64) -> f64 {
    let theta = j / fv;
    let w_inf = (tau - fs) / fv;
    let c = (tau + fs) / fv;
    let accel_time = |w: f64| -theta * (1.0 - w / w_inf).ln();
    let brake_time = |w: f64| theta * ((w + c) / c).ln();
    let distance = |w: f64| (w_inf * accel_time(w) - theta * w) + (theta * w - c * brake_time(w));
    assert!(v_max < w_inf);
    if distance(v_max) <= dq {
        accel_time(v_max) + (dq - distance(v_max)) / v_max + brake_time(v_max)
    } else {
        let (mut low, mut high) = (0.0, v_max);
        for _ in 0..200 {
            let mid = 0.5 * (low + high);
            if distance(mid) < dq {
                low = mid;
            } else {
                high = mid;
            }
        }
        accel_time(high) + brake_time(high)
    }
}

#[test]
fn torque_and_velocity_limits_come_within_a_tenth_of_a_percent_of_bang_bang() {
    // (J, F_v, F_s, τ, V, Δq): cruising, and triangular (V never reached).
    for (name, [j, fv, fs, tau, v_max, dq]) in [
        ("cruise", [0.5, 2.0, 3.0, 40.0, 4.0, 3.0]),
        ("triangle", [2.0, 1.0, 5.0, 60.0, 50.0, 2.0]),
    ] {
        let robot = straight(vec![axis(j, fv, fs)], &[0.0], &[dq]);
        // A thermal budget far out of reach.
        let model = thermal(&[1e-6], &[1e-6], 30.0);
        let limits = [JointLimits {
            position_min: -1.0,
            position_max: 10.0,
            velocity: v_max,
            acceleration: 1e6,
            deceleration: None,
            torque: tau,
        }];
        let exact = bang_bang_time(j, fv, fs, tau, v_max, dq);
        let out = convex_optimum(&robot, &model, 0.0, &limits, &thermal_only(200)).unwrap();
        let t = out.profile.duration();
        println!(
            "{name}: {t:.9} vs bang-bang {exact:.9} ({:.3e})",
            t / exact - 1.0
        );
        assert!(
            t >= exact * (1.0 - 1e-9),
            "{name}: {t} beats the optimum {exact}"
        );
        assert!(t <= exact * 1.001, "{name}: {t} vs {exact}");
        assert_eq!(out.profile.active_limit, ActiveLimit::Torque, "{name}");
        assert!(out.evaluation.peak_torque[0] <= tau * (1.0 + LIMIT_TOLERANCE));
        assert!(out.evaluation.peak_velocity[0] <= v_max * (1.0 + LIMIT_TOLERANCE));
    }
}

#[test]
fn an_infeasible_budget_names_the_smallest_feasible_one() {
    // Coulomb friction above the headroom (a F_s² = 36 K > 30 K): the analytic least row is
    // the smallest budget any motion meets; the grid's is a motion's, so not below it.
    let robot = straight(vec![axis(0.2, 0.3, 60.0)], &[-2.26], &[2.26]);
    let model = thermal(&[1e-2], &[0.05], 30.0);
    let Err(ProfileError::Infeasible {
        smallest_budget: Some(least),
        ..
    }) = analytic_optimum(&robot, &model, 0.0, &[])
    else {
        panic!("the analytic optimum must find budget 0 infeasible");
    };
    let err = convex_optimum(&robot, &model, 0.0, &[], &thermal_only(100)).unwrap_err();
    assert_eq!(err.field(), Some("budget"));
    let ProfileError::Infeasible {
        smallest_budget: Some(smallest),
        ..
    } = err
    else {
        panic!("{err:?}");
    };
    println!("smallest budget {smallest} vs analytic {least}");
    assert!(smallest >= least * (1.0 - 1e-9), "{smallest} < {least}");
    assert!(smallest <= least * (1.0 + 1e-3), "{smallest} vs {least}");
    // And that budget is met.
    let out = convex_optimum(&robot, &model, smallest, &[], &thermal_only(100)).unwrap();
    assert!(
        out.evaluation.constraint[0]
            <= smallest + THERMAL_TOLERANCE * 30.0 * out.profile.duration()
    );
}

#[test]
fn puma_560_with_budget_and_all_limits_is_verified_and_deterministic() {
    let arm = puma560();
    let limits = arm.limits().to_vec();
    let start = DVector::from_vec(vec![-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]);
    let end = DVector::from_vec(vec![1.2, 0.3, -0.5, 0.9, -0.4, 1.0]);
    let robot = ReducedPath::new(arm, LinearPath::new(start, end).unwrap()).unwrap();
    let model = puma560_thermal();
    let settings = ConvexSettings::default();
    let first = convex_optimum(&robot, &model, 0.0, &limits, &settings).unwrap();
    let again = convex_optimum(&robot, &model, 0.0, &limits, &settings).unwrap();
    assert_eq!(first, again, "the generator is deterministic");
    let t = first.profile.duration();
    println!(
        "puma: {t:.6} s, {:?}, {} iterations, start {:.6} s, stretch {}",
        first.profile.active_limit, first.iterations, first.start_duration, first.safety_stretch
    );
    assert!(t <= first.start_duration);
    for (k, l) in limits.iter().enumerate() {
        assert!(first.evaluation.peak_velocity[k] <= l.velocity * (1.0 + LIMIT_TOLERANCE));
        assert!(first.evaluation.peak_acceleration[k] <= l.acceleration * (1.0 + LIMIT_TOLERANCE));
        assert!(first.evaluation.peak_torque[k] <= l.torque * (1.0 + LIMIT_TOLERANCE));
    }
    let headroom = model.headroom();
    for (j, &row) in first.evaluation.constraint.iter().enumerate() {
        assert!(
            row <= THERMAL_TOLERANCE * headroom[j] * t,
            "point {j}: {row}"
        );
    }
    // Limits alone (no thermal point binds) are never slower than with the budget.
    let loose = convex_optimum(&robot, &model, 1e9, &limits, &settings).unwrap();
    assert!(loose.profile.duration() <= t * (1.0 + 1e-9));
    assert_ne!(loose.profile.active_limit, ActiveLimit::Thermal);
    // Velocity and acceleration limits alone, as benches/toppra_compare.py sets TOPP-RA.
    let kinematic = ConvexSettings {
        enforce_torque: false,
        ..ConvexSettings::default()
    };
    let free = convex_optimum(&robot, &model, 1e9, &limits, &kinematic).unwrap();
    println!(
        "puma, velocity and acceleration limits: {:.9} s",
        free.profile.duration()
    );
    assert!(free.profile.duration() <= loose.profile.duration() * (1.0 + 1e-9));
}

#[test]
fn a_request_of_kind_convex_is_served_by_generate() {
    let robot = straight(vec![axis(1.0, 0.5, 2.0)], &[-2.26], &[2.26]);
    let model = thermal(&[1e-3], &[0.1], 30.0);
    let request: ProfileRequest = serde_json::from_value(serde_json::json!({
        "generator": {"kind": "convex", "settings": {"grid_points": 60}},
        "budget": 0.0,
        "sample_period": 0.05
    }))
    .unwrap();
    assert_eq!(
        request.generator,
        GeneratorSettings::Convex {
            settings: thermal_only(60)
        }
    );
    let limits = [profile_support::wide_limits()];
    let report = generate(&robot, &limits, &model, &request).unwrap();
    let TimeLaw::PiecewiseAcceleration(law) = &report.law else {
        panic!("{:?}", report.law);
    };
    assert_eq!(law.abscissae.len(), 60);
    assert!(report.budget_margin >= -THERMAL_TOLERANCE * 30.0 * report.duration);
    assert!(report.joint_limits.exceeded.is_empty());
    assert!(report.solver.is_some());
    let last = report.samples.last().unwrap();
    assert_eq!(last.time, report.duration);
    assert!((last.position[0] - 2.26).abs() < 1e-9);
    // Out-of-range settings name their field.
    let err = convex_optimum(&robot, &model, 0.0, &[], &thermal_only(3)).unwrap_err();
    assert_eq!(err.field(), Some("settings.grid_points"));
}
