//! The tasks and cells of the demo (§6.1). The paper shows the pick-and-place and the
//! load/unload only as figures; the joint-space paths below are plausible ones for a six-axis
//! arm of the Rx90's size (the Puma 560 model), and the nominal settings are constructor-like
//! percentages of the joint limits, slower than the thermal optimum so that there is a gain.

use std::sync::Arc;

use crate::cell::{CellSpec, Motion, NominalSettings, RobotSpec, TaskSpec, ThermalSpec};
use crate::model::{
    Inertia, RigidBody, ThermalModel, puma560, puma560_thermal, rx90_axis1, rx90_axis1_thermal,
};
use crate::session::CellModel;
use nalgebra::DVector;

/// The pause of the simple task [s] (§6.1); the true cell waits it for its PLC.
pub const SIMPLE_TASK_PAUSE_S: f64 = 0.5;
/// Payload the service is not told about in the pick-and-place [kg].
pub const PAYLOAD_KG: f64 = 6.0;
/// Amplitude of the simple task: axis 1 from −2.26 to +2.26 rad and back (§6.1, Fig. 5).
const SIMPLE_TASK_AMPLITUDE_RAD: f64 = 2.26;

fn nominal(acceleration_pct: f64, velocity_pct: f64, deceleration_pct: f64) -> NominalSettings {
    NominalSettings {
        acceleration_pct,
        velocity_pct,
        deceleration_pct,
    }
}

/// The Rx90-like axis 1 and its thermal model.
pub fn rx90_cell() -> CellModel {
    let robot = rx90_axis1();
    let limits = robot
        .axis_models()
        .iter()
        .map(|a| a.limits.clone())
        .collect();
    CellModel::new(Arc::new(robot), limits, rx90_axis1_thermal()).expect("built-in cell is valid")
}

/// [`rx90_cell`] as users register it with `POST /v1/cells`.
pub fn rx90_cell_spec() -> CellSpec {
    let thermal = rx90_axis1_thermal();
    let rows = |m: &nalgebra::DMatrix<f64>| {
        (0..m.nrows())
            .map(|j| m.row(j).iter().copied().collect())
            .collect()
    };
    CellSpec {
        name: "rx90-axis-1".into(),
        robot: RobotSpec(crate::model::RobotSpec::IndependentAxes {
            axes: rx90_axis1().axis_models().to_vec(),
        }),
        thermal: ThermalSpec {
            a: rows(thermal.torque_resistance()),
            b: rows(thermal.velocity_resistance()),
            gamma: thermal.constant_rise().iter().copied().collect(),
            ambient_temperature_c: thermal.ambient_c(),
            max_temperature_c: thermal.max_c().iter().copied().collect(),
        },
    }
}

/// [`puma560_cell`] as users register it with `POST /v1/cells` (the built-in robot).
pub fn puma560_cell_spec() -> CellSpec {
    CellSpec {
        name: "puma-560".into(),
        robot: RobotSpec(crate::model::RobotSpec::Builtin {
            model: crate::model::BuiltinRobot::Puma560,
            payload: None,
        }),
        thermal: thermal_spec(&puma560_demo_thermal()),
    }
}

fn thermal_spec(thermal: &ThermalModel) -> ThermalSpec {
    let rows = |m: &nalgebra::DMatrix<f64>| {
        (0..m.nrows())
            .map(|j| m.row(j).iter().copied().collect())
            .collect()
    };
    ThermalSpec {
        a: rows(thermal.torque_resistance()),
        b: rows(thermal.velocity_resistance()),
        gamma: thermal.constant_rise().iter().copied().collect(),
        ambient_temperature_c: thermal.ambient_c(),
        max_temperature_c: thermal.max_c().iter().copied().collect(),
    }
}

/// The simple task: −2.26 → +2.26 rad and back, at 50 % acceleration and 60 % velocity, with
/// `dwell_s` after the return (0 when the pause is left to the cell's PLC).
pub fn simple_task(dwell_s: f64) -> TaskSpec {
    let a = SIMPLE_TASK_AMPLITUDE_RAD;
    TaskSpec {
        name: "simple task".into(),
        motions: vec![
            Motion {
                start: vec![-a],
                end: vec![a],
                dwell_s: 0.0,
                nominal: nominal(50.0, 60.0, 50.0),
            },
            Motion {
                start: vec![a],
                end: vec![-a],
                dwell_s,
                nominal: nominal(50.0, 60.0, 50.0),
            },
        ],
    }
}

/// Limit of every thermal point of the demo's Puma 560 cell [°C].
pub const PUMA_DEMO_MAX_TEMPERATURE_C: f64 = 60.0;

/// The thermal model of the demo's Puma 560 cell: the built-in model with a smaller motor on
/// axis 1 (point 1: A = 1.2e-2 K/(N·m)² on axis 1, 1.5e-3 on axis 2; B = 1.0 K/(rad/s)² on
/// axis 1, 0.3 on axis 2) and every limit at 60 °C, so that the base axis, which carries the
/// long swings of both tasks, heats up well above its nominal temperature. With the built-in
/// model the limits do not bind on these tasks (joint limits first); with this one the
/// pick-and-place still reaches the joint limits first (about 57.8 °C there) and binds
/// thermally with the undeclared payload.
pub fn puma560_demo_thermal() -> ThermalModel {
    let builtin = puma560_thermal();
    let mut torque = builtin.torque_resistance().clone();
    let mut velocity = builtin.velocity_resistance().clone();
    torque[(0, 0)] = 1.2e-2;
    torque[(0, 1)] = 1.5e-3;
    velocity[(0, 0)] = 1.0;
    velocity[(0, 1)] = 0.3;
    let points = torque.nrows();
    ThermalModel::new(
        torque,
        velocity,
        builtin.constant_rise().clone(),
        builtin.ambient_c(),
        DVector::from_element(points, PUMA_DEMO_MAX_TEMPERATURE_C),
        builtin.axes(),
    )
    .expect("demo thermal model is valid")
}

/// The Puma 560 and the demo's thermal model, as the service knows them (no payload).
pub fn puma560_cell() -> CellModel {
    let robot = puma560();
    let limits = robot.limits().to_vec();
    CellModel::new(Arc::new(robot), limits, puma560_demo_thermal()).expect("built-in cell is valid")
}

/// The Puma 560 carrying a gripped part of `mass_kg` 5 cm beyond the flange (a 0.1 m cube's
/// inertia about its centre): the true cell of the payload run.
pub fn puma560_cell_with_payload(mass_kg: f64) -> CellModel {
    let moment = mass_kg * 0.1 * 0.1 / 6.0;
    let payload = RigidBody {
        mass: mass_kg,
        center_of_mass: [0.0, 0.0, 0.05],
        inertia: Inertia::diagonal(moment, moment, moment),
    };
    let robot = puma560()
        .with_payload(Some(payload))
        .expect("payload is valid");
    let limits = robot.limits().to_vec();
    CellModel::new(Arc::new(robot), limits, puma560_demo_thermal()).expect("built-in cell is valid")
}

/// A chain of motions through `poses` and back to the first, with dwells and nominal settings.
fn closed_chain(
    name: &str,
    poses: &[[f64; 6]],
    dwell_s: &[f64],
    settings: &[[f64; 3]],
) -> TaskSpec {
    let motions = (0..poses.len())
        .map(|i| Motion {
            start: poses[i].to_vec(),
            end: poses[(i + 1) % poses.len()].to_vec(),
            dwell_s: dwell_s[i % dwell_s.len()],
            nominal: {
                let [a, v, d] = settings[i % settings.len()];
                nominal(a, v, d)
            },
        })
        .collect();
    TaskSpec {
        name: name.into(),
        motions,
    }
}

/// Pick on a conveyor at the robot's right, place alternately on two pallet positions at its
/// left, 0.2 s gripper dwell at each end: 4 motions, 12 parameters. Nominal 40–60 % of limits.
pub fn pick_and_place() -> TaskSpec {
    let conveyor = [-1.0, 0.8, -2.9, 0.0, 0.5, 0.3];
    let pallet_a = [1.2, 0.5, -2.6, 0.4, 0.7, -0.5];
    let pallet_b = [0.9, 0.9, -3.1, -0.3, 0.4, 0.6];
    let poses = [conveyor, pallet_a, conveyor, pallet_b];
    closed_chain(
        "pick-and-place",
        &poses,
        &[0.2],
        &[[40.0, 60.0, 40.0], [50.0, 60.0, 50.0]],
    )
}

/// Machine tending: take a raw part from the infeed, unload the finished part of machine 1,
/// load the raw part, carry the finished part to the outfeed, and the same for machine 2,
/// each station entered through an approach pose: 18 motions, 54 parameters.
/// Dwells: 0.3 s at grip/release poses, none at approach poses. Nominal 35–60 % of limits.
pub fn load_unload() -> TaskSpec {
    let infeed_above = [-1.4, 0.6, -2.5, 0.0, 0.6, 0.0];
    let infeed = [-1.4, 0.8, -2.8, 0.0, 0.7, 0.0];
    let machine1_door = [0.2, 0.4, -2.3, 0.2, 0.4, 0.5];
    let machine1_chuck = [0.3, 0.6, -2.0, 0.3, 0.2, 0.8];
    let machine1_table = [0.4, 0.7, -2.4, 0.1, 0.5, 0.4];
    let outfeed_above = [1.5, 0.5, -2.6, -0.2, 0.6, -0.3];
    let outfeed = [1.5, 0.7, -2.9, -0.2, 0.8, -0.3];
    let machine2_door = [-0.4, 0.3, -2.2, -0.3, 0.3, -0.6];
    let machine2_chuck = [-0.5, 0.5, -1.9, -0.4, 0.1, -0.9];
    let poses = [
        infeed_above,
        infeed,
        infeed_above,
        machine1_door,
        machine1_chuck,
        machine1_door,
        machine1_table,
        machine1_door,
        outfeed_above,
        outfeed,
        outfeed_above,
        infeed,
        infeed_above,
        machine2_door,
        machine2_chuck,
        machine2_door,
        outfeed_above,
        outfeed,
    ];
    // Dwell after each motion: 0.3 s where the gripper acts (the motion ends at a grip pose).
    let grip = [
        0.3, 0.0, 0.0, 0.3, 0.0, 0.3, 0.0, 0.0, 0.3, 0.0, 0.3, 0.0, 0.0, 0.3, 0.0, 0.0, 0.3, 0.0,
    ];
    closed_chain(
        "load/unload",
        &poses,
        &grip,
        &[[40.0, 50.0, 40.0], [35.0, 60.0, 35.0], [45.0, 55.0, 45.0]],
    )
}
