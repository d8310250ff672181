//! Invalid models are rejected with an error naming the offending field: DH arms with negative
//! masses or unphysical inertia tensors, URDF documents with loops, missing links, branches or
//! unsupported joints, and mismatched shapes. Also the serde form of the robot and path kinds.

use cycletune::model::{
    BuiltinRobot, DhLink, Inertia, LinearPath, ModelError, PathSpec, ReducedPath, RigidBody,
    RobotDynamics, RobotSpec, SerialArm, SerialArmSpec, UrdfOptions, puma560, puma560_spec,
};
use nalgebra::DVector;

fn field_of<T: std::fmt::Debug>(result: Result<T, ModelError>) -> String {
    result.unwrap_err().field().to_string()
}

fn with_link(edit: impl Fn(&mut DhLink)) -> SerialArmSpec {
    let mut spec = puma560_spec();
    edit(&mut spec.links[2]);
    spec
}

#[test]
fn dh_arms_with_unphysical_links_are_rejected() {
    assert!(SerialArm::new(&puma560_spec()).is_ok());
    let cases: Vec<(SerialArmSpec, &str)> = vec![
        (with_link(|l| l.body.mass = -1.0), "links[2].body.mass"),
        (with_link(|l| l.body.mass = f64::NAN), "links[2].body.mass"),
        // Negative principal moment: not positive definite.
        (
            with_link(|l| l.body.inertia.izz = -0.01),
            "links[2].body.inertia",
        ),
        // Products of inertia too large: eigenvalue ≤ 0 although the diagonal is positive.
        (
            with_link(|l| {
                l.body.inertia = Inertia {
                    ixx: 0.1,
                    iyy: 0.1,
                    izz: 0.1,
                    ixy: 0.2,
                    ixz: 0.0,
                    iyz: 0.0,
                }
            }),
            "links[2].body.inertia",
        ),
        // Positive definite but 0.3 > 0.1 + 0.1: no real body.
        (
            with_link(|l| l.body.inertia = Inertia::diagonal(0.1, 0.1, 0.3)),
            "links[2].body.inertia",
        ),
        (
            with_link(|l| l.body.center_of_mass[1] = f64::INFINITY),
            "links[2].body.center_of_mass[1]",
        ),
        (with_link(|l| l.gear_ratio = 0.0), "links[2].gear_ratio"),
        (
            with_link(|l| l.rotor_inertia = -1e-6),
            "links[2].rotor_inertia",
        ),
        (with_link(|l| l.viscous = -0.1), "links[2].viscous"),
        (
            with_link(|l| l.limits.velocity = 0.0),
            "links[2].limits.velocity",
        ),
        (with_link(|l| l.alpha = f64::NAN), "links[2].alpha"),
    ];
    for (spec, field) in cases {
        assert_eq!(field_of(SerialArm::new(&spec)), field);
    }
    let mut spec = puma560_spec();
    spec.links.clear();
    assert_eq!(field_of(SerialArm::new(&spec)), "links");
    let mut spec = puma560_spec();
    spec.gravity[2] = f64::NAN;
    assert_eq!(field_of(SerialArm::new(&spec)), "gravity[2]");
}

#[test]
fn invalid_payloads_are_rejected_and_leave_the_arm_unchanged() {
    let mut arm = puma560();
    let before = arm.clone();
    let bad = RigidBody {
        mass: 6.0,
        center_of_mass: [0.0; 3],
        inertia: Inertia::diagonal(0.01, 0.01, 0.05),
    };
    assert_eq!(field_of(arm.set_payload(Some(bad))), "payload.inertia");
    assert_eq!(arm, before);
    let negative = RigidBody {
        mass: -6.0,
        ..RigidBody::default()
    };
    assert_eq!(field_of(arm.set_payload(Some(negative))), "payload.mass");
}

fn urdf(joints: &str, links: &[&str]) -> String {
    let links: String = links
        .iter()
        .map(|name| {
            format!(
                r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>"#
            )
        })
        .collect();
    format!(r#"<robot name="t">{links}{joints}</robot>"#)
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>"#
    )
}

fn urdf_error(xml: &str) -> ModelError {
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        ..UrdfOptions::default()
    };
    SerialArm::from_urdf(xml, &options).unwrap_err()
}

#[test]
fn urdf_chains_that_are_not_serial_are_rejected() {
    let ok = urdf(
        &(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "b", "c")),
        &["a", "b", "c"],
    );
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        ..UrdfOptions::default()
    };
    assert_eq!(SerialArm::from_urdf(&ok, &options).unwrap().axes(), 2);

    // Closed loop a → b → c → a: every link has a parent.
    let looped = urdf(
        &(joint("j1", "revolute", "a", "b")
            + &joint("j2", "revolute", "b", "c")
            + &joint("j3", "revolute", "c", "a")),
        &["a", "b", "c"],
    );
    let err = urdf_error(&looped);
    assert_eq!(err.field(), "joints");
    assert!(err.to_string().contains("closed loop"), "{err}");

    // Loop closing onto an inner link: c has two parents.
    let two_parents = urdf(
        &(joint("j1", "revolute", "a", "b")
            + &joint("j2", "revolute", "b", "c")
            + &joint("j3", "revolute", "a", "c")),
        &["a", "b", "c"],
    );
    let err = urdf_error(&two_parents);
    assert_eq!(err.field(), "joints[j3].child");
    assert!(err.to_string().contains("closed loop"), "{err}");

    let missing = urdf(&joint("j1", "revolute", "a", "ghost"), &["a"]);
    let err = urdf_error(&missing);
    assert_eq!(err.field(), "joints[j1].child");
    assert!(err.to_string().contains("ghost"), "{err}");

    let branching = urdf(
        &(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "a", "c")),
        &["a", "b", "c"],
    );
    assert_eq!(urdf_error(&branching).field(), "links[a]");

    let prismatic = urdf(&joint("slide", "prismatic", "a", "b"), &["a", "b"]);
    assert_eq!(urdf_error(&prismatic).field(), "joints[slide].type");

    let disconnected = urdf(&joint("j1", "revolute", "a", "b"), &["a", "b", "c"]);
    assert_eq!(urdf_error(&disconnected).field(), "links[c]");

    let no_acceleration = SerialArm::from_urdf(&ok, &UrdfOptions::default()).unwrap_err();
    assert_eq!(no_acceleration.field(), "joints[j1].limit.acceleration");

    let bad_mass = ok.replacen(r#"<mass value="1"/>"#, r#"<mass value="-2"/>"#, 2);
    assert_eq!(urdf_error(&bad_mass).field(), "links[b].inertial.mass");

    assert_eq!(urdf_error("<robot").field(), "urdf");
}

#[test]
fn mismatched_shapes_are_rejected() {
    let path = LinearPath::new(DVector::zeros(5), DVector::from_element(5, 1.0)).unwrap();
    assert_eq!(field_of(ReducedPath::new(puma560(), path)), "path");
    let spec = PathSpec::Spline {
        waypoints: vec![vec![0.0; 6], vec![1.0; 6], vec![2.0; 5]],
        knots: Default::default(),
        ends: Default::default(),
    };
    assert_eq!(field_of(spec.build()), "waypoints[2]");
    let repeated = PathSpec::Spline {
        waypoints: vec![vec![0.0; 2], vec![0.0; 2]],
        knots: Default::default(),
        ends: Default::default(),
    };
    assert_eq!(field_of(repeated.build()), "waypoints[1]");
}

#[test]
fn robot_and_path_kinds_round_trip_through_json() {
    let json = serde_json::json!({
        "kind": "builtin",
        "model": "puma560",
        "payload": {
            "mass": 6.0,
            "center_of_mass": [0.0, 0.0, 0.1],
            "inertia": {"ixx": 0.02, "iyy": 0.02, "izz": 0.01}
        }
    });
    let spec: RobotSpec = serde_json::from_value(json).unwrap();
    assert_eq!(
        spec,
        RobotSpec::Builtin {
            model: BuiltinRobot::Puma560,
            payload: Some(RigidBody {
                mass: 6.0,
                center_of_mass: [0.0, 0.0, 0.1],
                inertia: Inertia::diagonal(0.02, 0.02, 0.01),
            }),
        }
    );
    let robot = spec.build().unwrap();
    assert_eq!(robot.axes(), 6);

    let arm = RobotSpec::SerialArm(puma560_spec());
    let text = serde_json::to_string(&arm).unwrap();
    assert!(text.contains(r#""kind":"serial_arm""#));
    let back: RobotSpec = serde_json::from_str(&text).unwrap();
    assert_eq!(back, arm);
    let mut spec = puma560_spec();
    spec.links[4].body.mass = -0.3;
    assert_eq!(
        field_of(RobotSpec::SerialArm(spec).build()),
        "links[4].body.mass"
    );

    let single = RobotSpec::Builtin {
        model: BuiltinRobot::Rx90Axis1,
        payload: Some(RigidBody::default()),
    };
    assert_eq!(field_of(single.build()), "payload");

    let path: PathSpec = serde_json::from_value(serde_json::json!({
        "kind": "spline",
        "waypoints": [[0.0, 0.0], [0.5, 1.0], [1.0, 0.0]],
        "knots": "uniform",
        "ends": {"kind": "clamped", "start_tangent": [1.0, 0.0], "end_tangent": [1.0, 0.0]}
    }))
    .unwrap();
    assert!(path.build().is_ok());
}

#[test]
fn urdf_per_joint_accelerations_win_and_must_match_the_chain() {
    let two = urdf(
        &(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "b", "c")),
        &["a", "b", "c"],
    );
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        acceleration: vec![3.0, 7.5],
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(&two, &options).unwrap();
    let accelerations: Vec<f64> = arm.limits().iter().map(|l| l.acceleration).collect();
    assert_eq!(accelerations, vec![3.0, 7.5]);

    // Without the per-joint list every joint takes the default.
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(&two, &options).unwrap();
    assert!(arm.limits().iter().all(|l| l.acceleration == 5.0));

    // One entry for a two-joint chain, or a non-positive entry, names the option.
    for (list, field) in [
        (vec![3.0], "options.acceleration"),
        (vec![3.0, 0.0], "options.acceleration[1]"),
        (vec![f64::NAN, 2.0], "options.acceleration[0]"),
    ] {
        let options = UrdfOptions {
            acceleration: list,
            ..UrdfOptions::default()
        };
        let err = SerialArm::from_urdf(&two, &options).unwrap_err();
        assert_eq!(err.field(), field, "{err}");
    }
}

#[test]
fn urdf_per_joint_decelerations_cap_braking_and_must_match_the_chain() {
    let two = urdf(
        &(joint("j1", "revolute", "a", "b") + &joint("j2", "revolute", "b", "c")),
        &["a", "b", "c"],
    );
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        deceleration: vec![2.0, 9.0],
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(&two, &options).unwrap();
    let braking: Vec<f64> = arm.limits().iter().map(|l| l.braking()).collect();
    assert_eq!(braking, vec![2.0, 9.0]);
    let either: Vec<f64> = arm.limits().iter().map(|l| l.either_way()).collect();
    assert_eq!(either, vec![2.0, 5.0]);

    // Without the list the acceleration limit caps braking.
    let options = UrdfOptions {
        default_acceleration: Some(5.0),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(&two, &options).unwrap();
    assert!(
        arm.limits()
            .iter()
            .all(|l| l.deceleration.is_none() && l.braking() == 5.0)
    );

    for (list, field) in [
        (vec![3.0], "options.deceleration"),
        (vec![3.0, -1.0], "options.deceleration[1]"),
        (vec![f64::INFINITY, 2.0], "options.deceleration[0]"),
    ] {
        let options = UrdfOptions {
            default_acceleration: Some(5.0),
            deceleration: list,
            ..UrdfOptions::default()
        };
        let err = SerialArm::from_urdf(&two, &options).unwrap_err();
        assert_eq!(err.field(), field, "{err}");
    }
}
