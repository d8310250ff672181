//! Built-in robot and thermal models, with their sources.
//!
//! - [`rx90_axis1`]: one horizontal axis like axis 1 of the paper's Stäubli Rx90 (§4.1, eq. 8,
//!   the −2.26 → +2.26 rad motion of Fig. 5). The paper does not publish J, F_v, F_s nor the
//!   thermal constants; the values here are plausible choices made for cycletune, tuned so
//!   that the fastest thermally admissible repetition of that motion lasts about the paper's
//!   1.38 s (rough estimate with a parabolic velocity profile: I ≈ 940 N²·m², V ≈ 18 rad²/s²).
//! - [`puma560`]: the Unimation Puma 560 in standard DH, kinematics and dynamics of Corke's
//!   Robotics Toolbox `mdl_puma560` (Corke & Armstrong-Hélouvry, "A search for consensus among
//!   model parameters reported for the PUMA 560 robot", ICRA 1994, from Armstrong, Khatib &
//!   Burdick 1986), parameters of 8/95. Its geometry is close to the Rx90's. Corrections made
//!   so that every inertia tensor is physically consistent, neither affecting the published
//!   torques much: link 1 has no mass and only I_yy = 0.35 in the source (the only moment that
//!   acts, since link 1 turns about its fixed y axis); I_xx = I_zz = 0.2 are added, which change
//!   no joint torque. Link 3's moments (0.066, 0.086, 0.0125) violate the triangle inequality;
//!   I_zz is raised to 0.020. Motor-side friction is moved to the joint side (F_v = B·G²,
//!   F_s = |G|·mean(|T_c⁺|, |T_c⁻|), symmetric). Velocity, acceleration limits and the thermal
//!   model are plausible choices, not published; the torque limits (97.6, 186.4, 89.4, 24.2,
//!   20.1, 21.3 N·m) are those commonly used with this model in the time-optimal path
//!   literature.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use super::dynamics::{AxisModel, IndependentAxes, JointLimits};
use super::serial_arm::STANDARD_GRAVITY;
use super::serial_arm::{DhConvention, DhLink, Inertia, RigidBody, SerialArm, SerialArmSpec};
use super::thermal::ThermalModel;

/// Names of the built-in robots.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BuiltinRobot {
    /// One horizontal axis like the Rx90's axis 1 (§4.1).
    Rx90Axis1,
    /// Six-axis Unimation Puma 560.
    Puma560,
}

/// The Rx90-like horizontal axis of §4.1 (eq. 8); plausible values, see the module notes.
pub fn rx90_axis1() -> IndependentAxes {
    IndependentAxes::new(vec![AxisModel {
        inertia: 3.5,
        viscous: 1.2,
        coulomb: 6.0,
        limits: JointLimits {
            position_min: -160f64.to_radians(),
            position_max: 160f64.to_radians(),
            velocity: 6.0,
            acceleration: 30.0,
            deceleration: None,
            torque: 300.0,
        },
    }])
    .expect("built-in axis is valid")
}

/// Thermal model of [`rx90_axis1`]: one point, T_amb 25 °C, T_max 70 °C (plausible values).
pub fn rx90_axis1_thermal() -> ThermalModel {
    ThermalModel::new(
        DMatrix::from_element(1, 1, 0.04),
        DMatrix::from_element(1, 1, 0.3),
        DVector::from_element(1, 2.0),
        25.0,
        DVector::from_element(1, 70.0),
        1,
    )
    .expect("built-in thermal model is valid")
}

/// One row of the DH table: a, α, d, mass, centre of mass, principal moments.
type DhRow = (f64, f64, f64, f64, [f64; 3], [f64; 3]);

/// Corke's `mdl_puma560` as DH links (standard convention), corrected as the module says.
pub fn puma560_spec() -> SerialArmSpec {
    use std::f64::consts::FRAC_PI_2;
    // (a, alpha, d, mass, centre of mass, (Ixx, Iyy, Izz)) per link, SI units.
    let geometry: [DhRow; 6] = [
        (0.0, FRAC_PI_2, 0.0, 0.0, [0.0, 0.0, 0.0], [0.2, 0.35, 0.2]),
        (
            0.4318,
            0.0,
            0.0,
            17.4,
            [-0.3638, 0.006, 0.2275],
            [0.13, 0.524, 0.539],
        ),
        (
            0.0203,
            -FRAC_PI_2,
            0.15005,
            4.8,
            [-0.0203, -0.0141, 0.070],
            [0.066, 0.086, 0.020],
        ),
        (
            0.0,
            FRAC_PI_2,
            0.4318,
            0.82,
            [0.0, 0.019, 0.0],
            [1.8e-3, 1.3e-3, 1.8e-3],
        ),
        (
            0.0,
            -FRAC_PI_2,
            0.0,
            0.34,
            [0.0, 0.0, 0.0],
            [0.3e-3, 0.4e-3, 0.3e-3],
        ),
        (
            0.0,
            0.0,
            0.0,
            0.09,
            [0.0, 0.0, 0.032],
            [0.15e-3, 0.15e-3, 0.04e-3],
        ),
    ];
    // Motor side: rotor inertia Jm [kg·m²], gear ratio G, viscous B [N·m·s/rad], Coulomb
    // (T_c⁺, T_c⁻) [N·m].
    let motors: [(f64, f64, f64, (f64, f64)); 6] = [
        (200e-6, -62.6111, 1.48e-3, (0.395, -0.435)),
        (200e-6, 107.815, 0.817e-3, (0.126, -0.071)),
        (200e-6, -53.7063, 1.38e-3, (0.132, -0.105)),
        (33e-6, 76.0364, 71.2e-6, (11.2e-3, -16.9e-3)),
        (33e-6, 71.923, 82.6e-6, (9.26e-3, -14.5e-3)),
        (33e-6, 76.686, 36.7e-6, (3.96e-3, -10.5e-3)),
    ];
    let position_deg = [
        (-160.0, 160.0),
        (-45.0, 225.0),
        (-225.0, 45.0),
        (-110.0, 170.0),
        (-100.0, 100.0),
        (-266.0, 266.0),
    ];
    let velocity = [3.0, 3.0, 3.0, 5.0, 5.0, 5.0];
    let acceleration = [10.0, 10.0, 10.0, 20.0, 20.0, 20.0];
    let torque = [97.6, 186.4, 89.4, 24.2, 20.1, 21.3];
    let links = (0..6)
        .map(|i| {
            let (a, alpha, d, mass, com, moments) = geometry[i];
            let (jm, ratio, viscous, (tc_plus, tc_minus)) = motors[i];
            DhLink {
                a,
                alpha,
                d,
                offset: 0.0,
                body: RigidBody {
                    mass,
                    center_of_mass: com,
                    inertia: Inertia::diagonal(moments[0], moments[1], moments[2]),
                },
                rotor_inertia: jm,
                gear_ratio: ratio,
                viscous: viscous * ratio * ratio,
                coulomb: ratio.abs() * 0.5 * (tc_plus.abs() + tc_minus.abs()),
                limits: JointLimits {
                    position_min: f64::to_radians(position_deg[i].0),
                    position_max: f64::to_radians(position_deg[i].1),
                    velocity: velocity[i],
                    acceleration: acceleration[i],
                    deceleration: None,
                    torque: torque[i],
                },
            }
        })
        .collect();
    SerialArmSpec {
        convention: DhConvention::Standard,
        gravity: [0.0, 0.0, -STANDARD_GRAVITY],
        links,
        payload: None,
    }
}

/// The six-axis Puma 560 (Corke's `mdl_puma560`), no payload.
pub fn puma560() -> SerialArm {
    SerialArm::new(&puma560_spec()).expect("built-in Puma 560 is valid")
}

/// Plausible thermal model of the Puma 560: three points, the motor pairs (1, 2), (3, 4),
/// (5, 6) as in the Rx90's paired casings (§2.1); T_amb 25 °C, T_max 80 °C.
pub fn puma560_thermal() -> ThermalModel {
    #[rustfmt::skip]
    let a = [
        4e-3, 8e-3, 5e-4, 0.0, 0.0, 0.0,
        0.0, 1e-3, 2e-2, 0.6, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.1, 1.0, 1.0,
    ];
    #[rustfmt::skip]
    let b = [
        0.3, 0.3, 0.0, 0.0, 0.0, 0.0,
        0.0, 0.0, 0.4, 0.2, 0.0, 0.0,
        0.0, 0.0, 0.0, 0.0, 0.2, 0.2,
    ];
    ThermalModel::new(
        DMatrix::from_row_slice(3, 6, &a),
        DMatrix::from_row_slice(3, 6, &b),
        DVector::from_vec(vec![2.0, 1.5, 1.0]),
        25.0,
        DVector::from_element(3, 80.0),
        6,
    )
    .expect("built-in thermal model is valid")
}
