//! A plausible horizontal three-axis pick-and-place cell for the session tests and benches:
//! independent axes (eq. 8, no gravity), a thermal model of eq. (1) with two representative
//! points whose limits bind well below the joint limits.

#![allow(dead_code)]

use std::sync::Arc;

use cycletune::cell::{Motion, NominalSettings, TaskSpec};
use cycletune::model::{AxisModel, IndependentAxes, JointLimits, ThermalModel};
use cycletune::session::{CellModel, Engine, Measurement, SessionSpec};
use cycletune::sim::{Perturbation, SimOutput, SimulatedCell};
use nalgebra::{DMatrix, DVector};

fn axis(inertia: f64, viscous: f64, coulomb: f64, velocity: f64, acceleration: f64) -> AxisModel {
    AxisModel {
        inertia,
        viscous,
        coulomb,
        limits: JointLimits {
            position_min: -3.0,
            position_max: 3.0,
            velocity,
            acceleration,
            deceleration: None,
            torque: 1000.0,
        },
    }
}

/// The axes of [`cell`].
pub fn axes() -> Vec<AxisModel> {
    vec![
        axis(8.0, 3.0, 6.0, 3.5, 12.0),
        axis(5.0, 2.0, 4.0, 3.5, 14.0),
        axis(2.0, 1.0, 2.0, 5.0, 20.0),
    ]
}

/// [`cell`] with both limits at `max_temperature_c` [°C].
pub fn hot_cell(max_temperature_c: f64) -> CellModel {
    let base = cell();
    let t = base.thermal();
    let thermal = ThermalModel::new(
        t.torque_resistance().clone(),
        t.velocity_resistance().clone(),
        t.constant_rise().clone(),
        t.ambient_c(),
        DVector::from_element(2, max_temperature_c),
        3,
    )
    .unwrap();
    CellModel::new(base.robot().clone(), base.limits().to_vec(), thermal).unwrap()
}

/// Three horizontal axes (an Rx90-like base, shoulder and elbow in a flat configuration) and a
/// thermal model with two points (base casing, shoulder/elbow casing), limits at 38 °C that bind between the nominal settings and the joint limits.
pub fn cell() -> CellModel {
    let robot = IndependentAxes::new(axes()).unwrap();
    let limits = robot
        .axis_models()
        .iter()
        .map(|a| a.limits.clone())
        .collect();
    let thermal = ThermalModel::new(
        DMatrix::from_row_slice(2, 3, &[4.0e-3, 5.0e-4, 0.0, 1.5e-3, 1.2e-2, 1.5e-2]),
        DMatrix::from_row_slice(2, 3, &[1.0, 0.1, 0.0, 0.3, 2.4, 1.2]),
        DVector::from_vec(vec![3.0, 3.0]),
        25.0,
        DVector::from_vec(vec![38.0, 38.0]),
        3,
    )
    .unwrap();
    CellModel::new(Arc::new(robot), limits, thermal).unwrap()
}

fn motion(start: [f64; 3], end: [f64; 3], dwell_s: f64, pct: [f64; 3]) -> Motion {
    Motion {
        start: start.to_vec(),
        end: end.to_vec(),
        dwell_s,
        nominal: NominalSettings {
            acceleration_pct: pct[0],
            velocity_pct: pct[1],
            deceleration_pct: pct[2],
        },
    }
}

/// Pick on a conveyor, place on two pallet positions and come back: 4 motions, 12 parameters.
pub fn pick_and_place() -> TaskSpec {
    let conveyor = [-1.6, 0.4, -0.6];
    let approach = [0.2, -0.4, 0.9];
    let pallet = [1.5, 0.6, -0.2];
    let clear = [0.4, 1.0, 0.5];
    TaskSpec {
        name: "pick-and-place".into(),
        motions: vec![
            motion(conveyor, approach, 0.1, [50.0, 60.0, 50.0]),
            motion(approach, pallet, 0.4, [40.0, 60.0, 40.0]),
            motion(pallet, clear, 0.1, [50.0, 60.0, 50.0]),
            motion(clear, conveyor, 0.4, [40.0, 50.0, 40.0]),
        ],
    }
}

/// Drives `engine` with `sim` until it ends or `max_cycles` cycles ran; returns the log.
pub fn drive(engine: &mut Engine, sim: &mut SimulatedCell, max_cycles: usize) -> Vec<Measurement> {
    let mut log = Vec::new();
    while let Some(request) = engine.pending().cloned() {
        if log.len() >= max_cycles {
            break;
        }
        let m = sim.run(&request).unwrap();
        engine.record(&m).unwrap();
        log.push(m);
    }
    log
}

/// A noise-free simulated cell posting mean squares.
pub fn exact_sim(cell: &CellModel) -> SimulatedCell {
    SimulatedCell::new(
        cell,
        Perturbation::default(),
        SimOutput::MeanSquares {
            sample_period_s: 0.004,
        },
        1,
    )
    .unwrap()
}

/// A session spec of the given kind with default settings.
pub fn spec(spline: bool) -> SessionSpec {
    if spline {
        SessionSpec::spline()
    } else {
        SessionSpec::bang_zero_bang()
    }
}
