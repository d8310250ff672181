//! Default BANG-zero-BANG bounds reach the joint limits, and status and result say per motion
//! which constraint binds (issue 12, item 5). The truths are computed here, independently of
//! the engine: along a straight path a BANG-zero-BANG law of path speed v and path
//! accelerations a, d moves joint k at |Δq_k|·v, |Δq_k|·a and |Δq_k|·d, so the joint that
//! reaches a limit first is the k of min_k limit_k/|Δq_k|, and the largest scale a setting can
//! take is 100/nominal_pct.

mod session_support;

use cycletune::cell::TaskSpec;
use cycletune::profile::{BangZeroBang, TimeLaw};
use cycletune::session::{
    Binding, CellModel, CycleRequest, Engine, IMPROVEMENT_FLOOR, JointQuantity,
    LIMIT_BINDING_TOLERANCE, MotionBinding, SCALE_BINDING_TOLERANCE, ScaleBound, SessionKind,
    SessionSpec, SessionState, THERMAL_BINDING_TOLERANCE,
};
use session_support::*;

/// Relative rounding allowed on a joint limit [-].
const LIMIT_ROUNDING: f64 = 1e-9;

/// Drives a BANG-zero-BANG session on `cell` noise-free to its end, checking every cycle handed
/// out against the joint limits, and that a replay of its log says the same; returns the engine.
fn run(cell: &CellModel, task: &TaskSpec, spec: SessionSpec) -> Engine {
    let mut engine = Engine::new(cell.clone(), task, spec.clone()).unwrap();
    let mut sim = exact_sim(cell);
    let mut log = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        assert_within_joint_limits(cell, &request);
        let m = sim.run(&request).unwrap();
        engine.record(&m).unwrap();
        log.push(m);
        assert!(log.len() <= 400, "the session does not end");
    }
    let replayed = Engine::replay(cell.clone(), task, spec, &log).unwrap();
    assert_eq!(replayed.status(), engine.status());
    assert_eq!(replayed.result(), engine.result());
    engine
}

/// Joint speed and accelerations of every motion of `request`, from the law's own numbers,
/// never above the cell's limits.
fn assert_within_joint_limits(cell: &CellModel, request: &CycleRequest) {
    for m in &request.motions {
        let TimeLaw::BangZeroBang(law) = &m.law else {
            panic!("a BANG-zero-BANG session hands out BANG-zero-BANG laws");
        };
        for (k, limit) in cell.limits().iter().enumerate() {
            let dq = (m.end[k] - m.start[k]).abs();
            let ceiling = 1.0 + LIMIT_ROUNDING;
            assert!(
                dq * law.peak_speed <= limit.velocity * ceiling,
                "cycle {} motion {} joint {k}: {} rad/s over {}",
                request.cycle,
                m.motion,
                dq * law.peak_speed,
                limit.velocity
            );
            for a in [law.acceleration, law.deceleration] {
                assert!(
                    dq * a <= limit.acceleration * ceiling,
                    "cycle {} motion {} joint {k}: {} rad/s² over {}",
                    request.cycle,
                    m.motion,
                    dq * a,
                    limit.acceleration
                );
            }
        }
    }
}

/// The joint that reaches `cap` first along the straight path of motion `i` of `task`.
fn first_joint(task: &TaskSpec, i: usize, cap: impl Fn(usize) -> f64) -> usize {
    let m = &task.motions[i];
    (0..m.start.len())
        .filter(|k| m.end[*k] != m.start[*k])
        .min_by(|a, b| {
            let ratio = |k: usize| cap(k) / (m.end[k] - m.start[k]).abs();
            ratio(*a).total_cmp(&ratio(*b))
        })
        .unwrap()
}

/// The nominal percentages (a, v, d) of motion `i`.
fn nominal_pct(task: &TaskSpec, i: usize) -> [f64; 3] {
    let n = &task.motions[i].nominal;
    [n.acceleration_pct, n.velocity_pct, n.deceleration_pct]
}

fn settings(binding: &MotionBinding) -> [Binding; 3] {
    let s = binding.settings.as_ref().expect("BANG-zero-BANG settings");
    [s.acceleration, s.velocity, s.deceleration]
}

/// Cycle time of `task` with every motion at 100 % of the joint limits, from the closed form of
/// a BANG-zero-BANG law with a = d (triangular when v²/a ≥ 1: t = 2/√a; else 2v/a + (1 − v²/a)/v).
fn joint_limit_cycle_time(cell: &CellModel, task: &TaskSpec) -> f64 {
    let limits = cell.limits();
    task.motions
        .iter()
        .map(|m| {
            let path = |cap: &dyn Fn(usize) -> f64| {
                (0..m.start.len())
                    .filter(|k| m.end[*k] != m.start[*k])
                    .map(|k| cap(k) / (m.end[k] - m.start[k]).abs())
                    .fold(f64::INFINITY, f64::min)
            };
            let v = path(&|k| limits[k].velocity);
            let a = path(&|k| limits[k].acceleration);
            let motion = if v * v / a >= 1.0 {
                2.0 / a.sqrt()
            } else {
                2.0 * v / a + (1.0 - v * v / a) / v
            };
            motion + m.dwell_s
        })
        .sum()
}

#[test]
fn far_thermal_limit_ends_at_the_joint_limits_and_says_which() {
    // At 500 °C the thermal limit is far away: only the joint limits stop the session.
    let cell = hot_cell(500.0);
    let task = pick_and_place();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.max_cycles = 400;
    let engine = run(&cell, &task, spec);
    let result = engine.result().expect("a feasible result");
    assert!(engine.is_finished());
    // Never faster than the joint limits allow, and within the resolution of the stop rule
    // (a gain under IMPROVEMENT_FLOOR does not count as progress) of that cycle.
    let fastest = joint_limit_cycle_time(&cell, &task);
    assert!(
        result.cycle_time_s >= fastest * (1.0 - 1e-9),
        "{} s is faster than the joint limits allow, {fastest} s",
        result.cycle_time_s
    );
    assert!(
        result.cycle_time_s <= fastest * (1.0 + 2.0 * IMPROVEMENT_FLOOR),
        "{} s, at the joint limits {fastest} s",
        result.cycle_time_s
    );
    let limits = cell.limits();
    let velocity = |k: usize| limits[k].velocity;
    let acceleration = |k: usize| limits[k].acceleration;
    assert_eq!(result.limited_by.len(), task.motions.len());
    for (i, b) in result.limited_by.iter().enumerate() {
        assert_eq!(b.motion, i);
        let pct = nominal_pct(&task, i);
        let joint_a = first_joint(&task, i, acceleration);
        let expected = [
            Binding::JointLimit {
                quantity: JointQuantity::Acceleration,
                joint: joint_a,
            },
            Binding::JointLimit {
                quantity: JointQuantity::Velocity,
                joint: first_joint(&task, i, velocity),
            },
            Binding::JointLimit {
                quantity: JointQuantity::Deceleration,
                joint: joint_a,
            },
        ];
        for (s, binding) in settings(b).iter().enumerate() {
            let scale = result.parameters[3 * i + s];
            let joint_limit = 100.0 / pct[s];
            assert!(
                scale <= joint_limit,
                "motion {i} setting {s}: {scale} above {joint_limit}"
            );
            let at_limit = scale >= joint_limit * (1.0 - SCALE_BINDING_TOLERANCE);
            // Acceleration and deceleration always count; a velocity may be left short of its
            // limit when the gain is under the stop rule's resolution, and then binds nothing.
            assert!(
                at_limit || s == 1,
                "motion {i} setting {s}: {scale} of {joint_limit}"
            );
            let want = if at_limit { expected[s] } else { Binding::None };
            assert_eq!(*binding, want, "motion {i} setting {s} at {scale}");
        }
        assert!(
            matches!(b.binding, Binding::JointLimit { .. }),
            "motion {i}: {b:?}"
        );
    }
    // The status says the same of its best point.
    assert_eq!(engine.status().best_limited_by, result.limited_by);
}

#[test]
fn a_binding_thermal_limit_is_reported_with_its_point() {
    // The default cell's limits bind between the nominal settings and the joint limits.
    let cell = cell();
    let task = pick_and_place();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.cycle_time_noise_s = 1e-3;
    spec.stop.max_cycles = 300;
    let engine = run(&cell, &task, spec);
    let result = engine.result().expect("a feasible result");
    // The hottest point relative to its headroom, from the measured temperatures.
    let thermal = cell.thermal();
    let headroom = thermal.headroom();
    let (hottest, excess) = result
        .predicted_temperature_c
        .iter()
        .zip(&result.max_temperature_c)
        .enumerate()
        .map(|(j, (t, max))| (j, (t - max) / headroom[j]))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap();
    assert!(
        (-THERMAL_BINDING_TOLERANCE..=0.0).contains(&excess),
        "the thermal limit does not bind: {excess}"
    );
    let thermal_motions = result
        .limited_by
        .iter()
        .filter(|b| b.binding == Binding::ThermalLimit { point: hottest })
        .count();
    assert!(thermal_motions >= 1, "{:#?}", result.limited_by);
    for b in &result.limited_by {
        assert_ne!(b.binding, Binding::None, "motion {}: {b:?}", b.motion);
        // Nothing binds on a point that is not the hottest.
        for s in settings(b) {
            if let Binding::ThermalLimit { point } = s {
                assert_eq!(point, hottest);
            }
        }
    }
}

#[test]
fn a_user_max_scale_is_reported_as_a_user_bound() {
    let cell = hot_cell(500.0);
    let task = pick_and_place();
    let mut spec = SessionSpec::bang_zero_bang();
    // Below every 100/nominal_pct of the task (at least 100/60).
    spec.generator = SessionKind::BangZeroBang {
        min_scale: 0.1,
        max_scale: Some(1.2),
    };
    let engine = run(&cell, &task, spec);
    let (_, upper) = engine.bounds();
    assert!(upper.iter().all(|u| *u == 1.2), "{upper:?}");
    let result = engine.result().expect("a feasible result");
    let user = Binding::UserBound {
        bound: ScaleBound::MaxScale,
        scale: 1.2,
    };
    for (i, b) in result.limited_by.iter().enumerate() {
        assert!(
            result.parameters[3 * i..3 * i + 3]
                .iter()
                .all(|x| *x <= 1.2)
        );
        assert_eq!(b.binding, user, "motion {i}");
        assert_eq!(settings(b), [user; 3], "motion {i}");
    }
}

#[test]
fn default_bounds_are_the_joint_limits_and_a_user_bound_above_them_is_capped() {
    let cell = cell();
    let task = pick_and_place();
    let engine = Engine::new(cell.clone(), &task, SessionSpec::bang_zero_bang()).unwrap();
    let expected: Vec<f64> = (0..task.motions.len())
        .flat_map(|i| nominal_pct(&task, i).map(|p| 100.0 / p))
        .collect();
    assert_eq!(engine.bounds().1, expected.as_slice());
    let mut spec = SessionSpec::bang_zero_bang();
    spec.generator = SessionKind::BangZeroBang {
        min_scale: 0.1,
        max_scale: Some(2.2),
    };
    let engine = Engine::new(cell, &task, spec).unwrap();
    let capped: Vec<f64> = expected.iter().map(|u| u.min(2.2)).collect();
    assert_eq!(engine.bounds().1, capped.as_slice());
}

#[test]
fn bindings_and_the_default_bound_have_a_snake_case_wire_format() {
    let binding = MotionBinding {
        motion: 2,
        binding: Binding::JointLimit {
            quantity: JointQuantity::Deceleration,
            joint: 1,
        },
        settings: None,
    };
    assert_eq!(
        serde_json::to_value(&binding).unwrap(),
        serde_json::json!({"motion": 2,
                           "binding": {"kind": "joint_limit", "quantity": "deceleration", "joint": 1}})
    );
    for (b, text) in [
        (
            Binding::ThermalLimit { point: 0 },
            r#"{"kind":"thermal_limit","point":0}"#,
        ),
        (
            Binding::UserBound {
                bound: ScaleBound::MaxScale,
                scale: 1.5,
            },
            r#"{"kind":"user_bound","bound":"max_scale","scale":1.5}"#,
        ),
        (Binding::None, r#"{"kind":"none"}"#),
    ] {
        assert_eq!(serde_json::to_string(&b).unwrap(), text);
    }
    // Without max_scale the session goes up to the joint limits, and says nothing of a bound.
    let spec: SessionSpec =
        serde_json::from_str(r#"{"generator": {"kind": "bang_zero_bang"}}"#).unwrap();
    assert_eq!(
        spec.generator,
        SessionKind::BangZeroBang {
            min_scale: 0.1,
            max_scale: None
        }
    );
    assert_eq!(
        serde_json::to_value(&spec.generator).unwrap(),
        serde_json::json!({"kind": "bang_zero_bang", "min_scale": 0.1})
    );
    let spec: SessionSpec =
        serde_json::from_str(r#"{"generator": {"kind": "bang_zero_bang", "max_scale": 1.5}}"#)
            .unwrap();
    assert_eq!(
        serde_json::to_value(&spec.generator).unwrap()["max_scale"],
        1.5
    );
}

#[test]
fn the_demo_pick_and_place_ends_on_a_thermal_or_joint_limit() {
    // The Puma 560 of `cycletune demo` and its pick-and-place, default bounds (issue 12: with
    // the old 1.5 × nominal bound it stopped with every scale at 1.45–1.50 and 8 K unused).
    let cell = cycletune::demo::puma560_cell();
    let task = cycletune::demo::pick_and_place();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.max_cycles = 400;
    let engine = run(&cell, &task, spec);
    let result = engine.result().expect("a feasible result");
    // Never faster than the joint limits allow.
    let fastest = joint_limit_cycle_time(&cell, &task);
    assert!(result.cycle_time_s >= fastest * (1.0 - 1e-9));
    let hottest = result
        .constraints
        .iter()
        .fold(f64::NEG_INFINITY, |a, c| a.max(*c));
    for b in &result.limited_by {
        assert!(
            matches!(
                b.binding,
                Binding::ThermalLimit { .. } | Binding::JointLimit { .. }
            ),
            "motion {}: {b:?}",
            b.motion
        );
    }
    // Where no thermal point binds, the joint limits do: the cycle is the one at the joint
    // limits within the stop rule's resolution.
    if hottest < -THERMAL_BINDING_TOLERANCE {
        assert!(
            result.cycle_time_s <= fastest * (1.0 + 2.0 * IMPROVEMENT_FLOOR),
            "{} s, at the joint limits {fastest} s",
            result.cycle_time_s
        );
    }
}

/// Peak |Γ_k| of a BANG-zero-BANG law on independent axes (eq. 8, Γ = Jq̈ + F_v q̇ + F_s sign q̇)
/// along a straight path moving joint k by `dq`: Γ is affine in t on each phase, so the peak is
/// at a phase end: J·dq·a + F_v·dq·v + F_s at the end of the acceleration, F_v·dq·v + F_s while
/// cruising, |F_v·dq·v + F_s − J·dq·d| and |F_s − J·dq·d| at the ends of the deceleration.
fn torque_peak(axis: &cycletune::model::AxisModel, dq: f64, law: &BangZeroBang) -> f64 {
    let (j, fv, fs) = (axis.inertia, axis.viscous, axis.coulomb);
    let (a, v, d) = (law.acceleration, law.peak_speed, law.deceleration);
    [
        j * dq * a + fv * dq * v + fs,
        fv * dq * v + fs,
        (fv * dq * v + fs - j * dq * d).abs(),
        (fs - j * dq * d).abs(),
    ]
    .into_iter()
    .fold(0.0, f64::max)
}

#[test]
fn a_torque_limit_inside_the_box_caps_the_motions_and_is_reported() {
    // Base torque at 90 N·m: the nominal settings hold it, 100 % of the acceleration limit does
    // not (8 kg·m² × 12 rad/s² alone is 96 N·m), and the thermal limit is far away.
    let base = hot_cell(500.0);
    let mut limits = base.limits().to_vec();
    limits[0].torque = 90.0;
    let cell = CellModel::new(base.robot().clone(), limits, base.thermal().clone()).unwrap();
    let task = pick_and_place();
    let mut spec = SessionSpec::bang_zero_bang();
    spec.stop.max_cycles = 400;
    let mut engine = Engine::new(cell.clone(), &task, spec.clone()).unwrap();
    let mut sim = exact_sim(&cell);
    let axes = axes();
    let mut log = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        assert_within_joint_limits(&cell, &request);
        for m in &request.motions {
            let TimeLaw::BangZeroBang(law) = &m.law else {
                panic!("BANG-zero-BANG laws");
            };
            for (k, axis) in axes.iter().enumerate() {
                let dq = (m.end[k] - m.start[k]).abs();
                let peak = torque_peak(axis, dq, law);
                assert!(
                    peak <= axis.limits.torque.min(cell.limits()[k].torque)
                        * (1.0 + LIMIT_ROUNDING),
                    "cycle {} motion {} joint {k}: {peak} N·m",
                    request.cycle,
                    m.motion
                );
            }
        }
        let measurement = sim.run(&request).unwrap();
        engine.record(&measurement).unwrap();
        log.push(measurement);
        assert!(engine.cycles_used() <= 400);
    }
    // The stretched motions replay bit for bit.
    let replayed = Engine::replay(cell.clone(), &task, spec, &log).unwrap();
    assert_eq!(replayed.result(), engine.result());
    assert_eq!(replayed.history(), engine.history());
    // No point was lost to the limit: beyond it the motions run at the limit.
    assert!(engine.history().iter().all(|row| !row.failed));
    assert_ne!(engine.status().state, SessionState::Failed);
    let result = engine.result().expect("a feasible result");
    // No faster than the velocity and acceleration limits allow.
    assert!(result.cycle_time_s >= joint_limit_cycle_time(&cell, &task));
    let torque = Binding::JointLimit {
        quantity: JointQuantity::Torque,
        joint: 0,
    };
    let capped = result
        .limited_by
        .iter()
        .filter(|b| b.binding == torque)
        .count();
    assert!(capped >= 2, "{:#?}", result.limited_by);
    for (b, m) in result.limited_by.iter().zip(&result.motions) {
        let TimeLaw::BangZeroBang(law) = &m.law else {
            unreachable!()
        };
        let dq = (m.end[0] - m.start[0]).abs();
        let peak = torque_peak(&axes[0], dq, law);
        if b.binding == torque {
            // Reported only within tolerance of the limit, from the independent peak.
            assert!(
                peak >= 90.0 * (1.0 - LIMIT_BINDING_TOLERANCE),
                "motion {}: {peak}",
                b.motion
            );
        }
    }
}
