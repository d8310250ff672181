//! Inverse dynamics of serial arms against independent truths: the closed-form Lagrangian
//! dynamics of a two-link planar arm, the energy balance d/dt(T + V) = Σ Γ·q̇, a hand-computed
//! payload load, published forward kinematics of the Puma 560, and the path reduction of eq. (37)
//! against full inverse dynamics.

#![allow(clippy::needless_range_loop)] // index loops mirror the Jacobian formulas

use cycletune::model::{
    DhConvention, DhLink, Inertia, JointLimits, KnotSpacing, LinearPath, PathDynamics, ReducedPath,
    RigidBody, RobotDynamics, STANDARD_GRAVITY, SerialArm, SerialArmSpec, SplineEnds, SplinePath,
    UrdfOptions, puma560,
};
use nalgebra::{DMatrix, DVector, Vector3};

/// Number of random cases per test (small default for the suite).
fn cases() -> usize {
    std::env::var("CYCLETUNE_PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(20)
}

/// Base seed of the random cases.
fn seed() -> u64 {
    std::env::var("CYCLETUNE_TEST_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0x5eed_cafe)
}

/// Seeded test inputs from cycletune's own SplitMix64 (Steele, Lea, Flood 2014).
struct Rng(cycletune::sim::SplitMix64);

impl Rng {
    fn new(seed: u64) -> Self {
        Self(cycletune::sim::SplitMix64::new(seed))
    }

    fn next_u64(&mut self) -> u64 {
        self.0.next_u64()
    }

    fn uniform(&mut self, low: f64, high: f64) -> f64 {
        low + (high - low) * ((self.next_u64() >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vector(&mut self, n: usize, low: f64, high: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| self.uniform(low, high))
    }
}

fn wide_limits() -> JointLimits {
    JointLimits {
        position_min: -10.0,
        position_max: 10.0,
        velocity: 10.0,
        acceleration: 100.0,
        deceleration: None,
        torque: 1000.0,
    }
}

struct Planar {
    l1: f64,
    lc1: f64,
    lc2: f64,
    m1: f64,
    m2: f64,
    i1: f64,
    i2: f64,
}

const PLANAR: Planar = Planar {
    l1: 0.7,
    lc1: 0.3,
    lc2: 0.25,
    m1: 3.0,
    m2: 2.0,
    i1: 0.12,
    i2: 0.05,
};

/// Two-link planar arm in the vertical x–y plane (gravity along −y of the base), with the
/// link bodies described in the frames each convention attaches to the link.
fn planar_arm(convention: DhConvention) -> SerialArm {
    let p = PLANAR;
    let l2 = 0.6;
    // Out-of-plane moments do not act in planar motion; they only make the tensors physical.
    let rod = |m: f64, i: f64, com_x: f64| RigidBody {
        mass: m,
        center_of_mass: [com_x, 0.0, 0.0],
        inertia: Inertia::diagonal(0.01, i, i),
    };
    let link = |a: f64, body: RigidBody| DhLink {
        a,
        alpha: 0.0,
        d: 0.0,
        offset: 0.0,
        body,
        rotor_inertia: 0.0,
        gear_ratio: 1.0,
        viscous: 0.0,
        coulomb: 0.0,
        limits: wide_limits(),
    };
    let links = match convention {
        // Standard: frame i at the distal end of link i, x_i along the link.
        DhConvention::Standard => vec![
            link(p.l1, rod(p.m1, p.i1, p.lc1 - p.l1)),
            link(l2, rod(p.m2, p.i2, p.lc2 - l2)),
        ],
        // Modified: frame i at joint i, on the proximal end of link i.
        DhConvention::Modified => vec![
            link(0.0, rod(p.m1, p.i1, p.lc1)),
            link(p.l1, rod(p.m2, p.i2, p.lc2)),
        ],
    };
    SerialArm::new(&SerialArmSpec {
        convention,
        gravity: [0.0, -STANDARD_GRAVITY, 0.0],
        links,
        payload: None,
    })
    .unwrap()
}

/// Closed-form dynamics of the two-link planar arm (Spong, Hutchinson, Vidyasagar, *Robot
/// Modeling and Control*, 2006, §7.4.2 / eq. 7.87–7.88).
fn planar_closed_form(q: &DVector<f64>, qd: &DVector<f64>, qdd: &DVector<f64>) -> DVector<f64> {
    let p = PLANAR;
    let g = STANDARD_GRAVITY;
    let (c2, s2) = (q[1].cos(), q[1].sin());
    let d11 = p.m1 * p.lc1.powi(2)
        + p.m2 * (p.l1.powi(2) + p.lc2.powi(2) + 2.0 * p.l1 * p.lc2 * c2)
        + p.i1
        + p.i2;
    let d12 = p.m2 * (p.lc2.powi(2) + p.l1 * p.lc2 * c2) + p.i2;
    let d22 = p.m2 * p.lc2.powi(2) + p.i2;
    let h = -p.m2 * p.l1 * p.lc2 * s2;
    let phi1 =
        (p.m1 * p.lc1 + p.m2 * p.l1) * g * q[0].cos() + p.m2 * p.lc2 * g * (q[0] + q[1]).cos();
    let phi2 = p.m2 * p.lc2 * g * (q[0] + q[1]).cos();
    DVector::from_vec(vec![
        d11 * qdd[0] + d12 * qdd[1] + 2.0 * h * qd[0] * qd[1] + h * qd[1] * qd[1] + phi1,
        d12 * qdd[0] + d22 * qdd[1] - h * qd[0] * qd[0] + phi2,
    ])
}

fn relative_error(got: &DVector<f64>, expected: &DVector<f64>) -> f64 {
    (got - expected).norm() / expected.norm().max(1.0)
}

#[test]
fn two_link_planar_arm_matches_lagrangian_closed_form_in_both_dh_conventions() {
    let mut rng = Rng::new(seed());
    for convention in [DhConvention::Standard, DhConvention::Modified] {
        let arm = planar_arm(convention);
        for _ in 0..cases() {
            let q = rng.vector(2, -3.1, 3.1);
            let qd = rng.vector(2, -3.0, 3.0);
            let qdd = rng.vector(2, -10.0, 10.0);
            let got = arm.rigid_torque(&q, &qd, &qdd, true);
            let expected = planar_closed_form(&q, &qd, &qdd);
            assert!(
                relative_error(&got, &expected) < 1e-12,
                "{convention:?} q={q} qd={qd} qdd={qdd}: {got} vs {expected}"
            );
        }
    }
}

#[test]
fn payload_adds_its_weight_at_the_flange() {
    // The paper's 6 kg payload as a point mass at the tip of the planar arm, at rest: joint 1
    // carries m g (l1 cos q1 + l2 cos(q1 + q2)), joint 2 carries m g l2 cos(q1 + q2).
    let payload = RigidBody {
        mass: 6.0,
        center_of_mass: [0.0, 0.0, 0.0],
        inertia: Inertia::default(),
    };
    let bare = planar_arm(DhConvention::Standard);
    let loaded = bare.clone().with_payload(Some(payload)).unwrap();
    let q = DVector::from_vec(vec![0.4, -1.1]);
    let zero = DVector::zeros(2);
    let extra =
        loaded.rigid_torque(&q, &zero, &zero, true) - bare.rigid_torque(&q, &zero, &zero, true);
    let g = 6.0 * STANDARD_GRAVITY;
    let expected = DVector::from_vec(vec![
        g * (0.7 * 0.4f64.cos() + 0.6 * (0.4f64 - 1.1).cos()),
        g * 0.6 * (0.4f64 - 1.1).cos(),
    ]);
    assert!(
        relative_error(&extra, &expected) < 1e-12,
        "{extra} vs {expected}"
    );
    let mut arm = loaded;
    arm.set_payload(None).unwrap();
    assert_eq!(arm, bare);
}

#[test]
fn puma560_forward_kinematics_matches_the_published_zero_pose() {
    // Corke, *Robotics, Vision and Control*, 2nd ed., §7.1.2: p560.fkine(qz) puts the flange at
    // (0.4521, −0.1500, 0.4318) m with the standard-DH model.
    let arm = puma560();
    let poses = arm.link_poses(&DVector::zeros(6));
    let tip = poses[5].frame.translation.vector;
    let expected = Vector3::new(0.4521, -0.15005, 0.4318);
    assert!((tip - expected).norm() < 1e-9, "{tip}");
}

/// Kinetic energy from link velocities of the forward kinematics (geometric Jacobian columns
/// z_j and z_j × (c_i − p_j)), plus the rotors; potential energy −Σ m gᵀc.
fn energy(arm: &SerialArm, q: &DVector<f64>, qd: &DVector<f64>) -> f64 {
    let poses = arm.link_poses(q);
    let bodies = arm.bodies();
    let rotors = arm.reflected_rotor_inertia();
    let mut total = 0.0;
    for i in 0..poses.len() {
        let frame = &poses[i].frame;
        let com = frame * nalgebra::Point3::from(Vector3::from(bodies[i].center_of_mass));
        let mut omega = Vector3::zeros();
        let mut velocity = Vector3::zeros();
        for j in 0..=i {
            omega += poses[j].axis * qd[j];
            velocity += poses[j].axis.cross(&(com.coords - poses[j].axis_point)) * qd[j];
        }
        let rot = frame.rotation.to_rotation_matrix();
        let inertia = rot.matrix() * bodies[i].inertia.matrix() * rot.matrix().transpose();
        total += 0.5 * bodies[i].mass * velocity.norm_squared()
            + 0.5 * omega.dot(&(inertia * omega))
            + 0.5 * rotors[i] * qd[i] * qd[i]
            - bodies[i].mass * arm.gravity().dot(&com.coords);
    }
    total
}

/// dE/dt at t = 0 along q(t) = q0 + v t + a t²/2 + j t³/6, by Richardson extrapolation of
/// central differences (error terms in h², h⁴, …, eliminated level by level).
fn energy_rate(
    arm: &SerialArm,
    q0: &DVector<f64>,
    v: &DVector<f64>,
    a: &DVector<f64>,
    j: &DVector<f64>,
) -> f64 {
    let state = |t: f64| {
        let q = q0 + v * t + a * (t * t / 2.0) + j * (t * t * t / 6.0);
        let qd = v + a * t + j * (t * t / 2.0);
        energy(arm, &q, &qd)
    };
    const LEVELS: usize = 7;
    let mut table = [[0.0f64; LEVELS]; LEVELS];
    let mut h = 0.05;
    for k in 0..LEVELS {
        table[k][0] = (state(h) - state(-h)) / (2.0 * h);
        for l in 1..=k {
            let factor = 4f64.powi(l as i32);
            table[k][l] =
                table[k][l - 1] + (table[k][l - 1] - table[k - 1][l - 1]) / (factor - 1.0);
        }
        h /= 2.0;
    }
    table[LEVELS - 1][LEVELS - 1]
}

fn check_energy_balance(arm: &SerialArm, rng: &mut Rng, label: &str) {
    let n = arm.axes();
    for _ in 0..cases() {
        let q = rng.vector(n, -2.5, 2.5);
        let v = rng.vector(n, -2.0, 2.0);
        let a = rng.vector(n, -5.0, 5.0);
        let j = rng.vector(n, -5.0, 5.0);
        let torque = arm.rigid_torque(&q, &v, &a, true);
        let power = torque.dot(&v);
        let scale = torque.component_mul(&v).abs().sum();
        let rate = energy_rate(arm, &q, &v, &a, &j);
        assert!(
            (rate - power).abs() <= 1e-9 * scale,
            "{label}: dE/dt {rate} vs power {power} (scale {scale}) at q={q} qd={v}"
        );
    }
}

#[test]
fn energy_balance_of_the_puma560_with_payload_and_rotors() {
    let payload = RigidBody {
        mass: 6.0,
        center_of_mass: [0.02, -0.01, 0.08],
        inertia: Inertia {
            ixx: 0.03,
            iyy: 0.025,
            izz: 0.02,
            ixy: 0.002,
            ixz: -0.001,
            iyz: 0.0015,
        },
    };
    let arm = puma560().with_payload(Some(payload)).unwrap();
    let mut rng = Rng::new(seed() ^ 1);
    check_energy_balance(&arm, &mut rng, "puma560 + 6 kg");
}

#[test]
fn energy_balance_of_random_modified_dh_arms() {
    let mut rng = Rng::new(seed() ^ 2);
    for _ in 0..3 {
        let links = (0..5)
            .map(|_| {
                let (p1, p2, p3) = (
                    rng.uniform(0.01, 0.2),
                    rng.uniform(0.01, 0.2),
                    rng.uniform(0.01, 0.2),
                );
                DhLink {
                    a: rng.uniform(-0.5, 0.5),
                    alpha: rng.uniform(-3.0, 3.0),
                    d: rng.uniform(-0.4, 0.4),
                    offset: rng.uniform(-1.0, 1.0),
                    body: RigidBody {
                        mass: rng.uniform(0.5, 8.0),
                        center_of_mass: [
                            rng.uniform(-0.2, 0.2),
                            rng.uniform(-0.2, 0.2),
                            rng.uniform(-0.2, 0.2),
                        ],
                        // Sums of pairs of positive numbers always obey the triangle inequality.
                        inertia: Inertia::diagonal(p2 + p3, p1 + p3, p1 + p2),
                    },
                    rotor_inertia: rng.uniform(0.0, 1e-4),
                    gear_ratio: rng.uniform(20.0, 120.0),
                    viscous: 0.0,
                    coulomb: 0.0,
                    limits: wide_limits(),
                }
            })
            .collect();
        let arm = SerialArm::new(&SerialArmSpec {
            convention: DhConvention::Modified,
            gravity: [0.3, -1.0, -9.5],
            links,
            payload: None,
        })
        .unwrap();
        check_energy_balance(&arm, &mut rng, "modified DH");
    }
}

/// Mass matrix from the geometric Jacobians of the forward kinematics (not from RNEA):
/// M = Σ m J_vᵀJ_v + J_ωᵀ I J_ω + diag(J_m G²).
fn jacobian_mass_matrix(arm: &SerialArm, q: &DVector<f64>) -> DMatrix<f64> {
    let n = arm.axes();
    let poses = arm.link_poses(q);
    let bodies = arm.bodies();
    let mut mass = DMatrix::from_diagonal(&DVector::from_vec(arm.reflected_rotor_inertia()));
    for i in 0..n {
        let frame = &poses[i].frame;
        let com = frame * nalgebra::Point3::from(Vector3::from(bodies[i].center_of_mass));
        let mut jv = DMatrix::zeros(3, n);
        let mut jw = DMatrix::zeros(3, n);
        for j in 0..=i {
            jv.set_column(j, &poses[j].axis.cross(&(com.coords - poses[j].axis_point)));
            jw.set_column(j, &poses[j].axis);
        }
        let rot = frame.rotation.to_rotation_matrix();
        let inertia = rot.matrix() * bodies[i].inertia.matrix() * rot.matrix().transpose();
        let inertia = DMatrix::from_iterator(3, 3, inertia.iter().copied());
        mass += jv.transpose() * &jv * bodies[i].mass + jw.transpose() * inertia * jw;
    }
    mass
}

fn potential(arm: &SerialArm, q: &DVector<f64>) -> f64 {
    let poses = arm.link_poses(q);
    arm.bodies()
        .iter()
        .zip(&poses)
        .map(|(b, p)| {
            let com = p.frame * nalgebra::Point3::from(Vector3::from(b.center_of_mass));
            -b.mass * arm.gravity().dot(&com.coords)
        })
        .sum()
}

/// d/dx f(x) at 0 by Richardson extrapolation of central differences, for matrix values.
fn richardson(f: impl Fn(f64) -> DMatrix<f64>) -> DMatrix<f64> {
    const LEVELS: usize = 6;
    let mut table: Vec<Vec<DMatrix<f64>>> = Vec::new();
    let mut h = 0.05;
    for k in 0..LEVELS {
        let mut row = vec![(f(h) - f(-h)) / (2.0 * h)];
        for l in 1..=k {
            let factor = 4f64.powi(l as i32);
            let next = &row[l - 1] + (&row[l - 1] - &table[k - 1][l - 1]) / (factor - 1.0);
            row.push(next);
        }
        table.push(row);
        h /= 2.0;
    }
    table[LEVELS - 1][LEVELS - 1].clone()
}

#[test]
fn rnea_matches_lagrange_equations_from_the_jacobian_mass_matrix() {
    // Γ_i = (M q̈)_i + (Ṁ q̇)_i − ½ q̇ᵀ(∂M/∂q_i)q̇ + ∂V/∂q_i: checks every component, including
    // the workless Coriolis and gyroscopic terms that the energy balance cannot see.
    let payload = RigidBody {
        mass: 6.0,
        center_of_mass: [0.03, 0.01, 0.07],
        inertia: Inertia {
            ixx: 0.03,
            iyy: 0.025,
            izz: 0.02,
            ixy: 0.002,
            ixz: -0.001,
            iyz: 0.0015,
        },
    };
    let options = UrdfOptions {
        default_acceleration: Some(10.0),
        ..UrdfOptions::default()
    };
    let arms = [
        puma560().with_payload(Some(payload)).unwrap(),
        SerialArm::from_urdf(URDF_ARM, &options).unwrap(),
    ];
    let mut rng = Rng::new(seed() ^ 6);
    for arm in &arms {
        let n = arm.axes();
        for _ in 0..cases().div_ceil(2) {
            let q = rng.vector(n, -2.5, 2.5);
            let qd = rng.vector(n, -2.0, 2.0);
            let qdd = rng.vector(n, -5.0, 5.0);
            let mass = jacobian_mass_matrix(arm, &q);
            let mass_rate = richardson(|t| jacobian_mass_matrix(arm, &(&q + &qd * t)));
            let mut expected = &mass * &qdd + &mass_rate * &qd;
            for i in 0..n {
                let mut e = DVector::zeros(n);
                e[i] = 1.0;
                let dm = richardson(|x| jacobian_mass_matrix(arm, &(&q + &e * x)));
                let dv =
                    richardson(|x| DMatrix::from_element(1, 1, potential(arm, &(&q + &e * x))));
                expected[i] += -0.5 * qd.dot(&(&dm * &qd)) + dv[(0, 0)];
            }
            let got = arm.rigid_torque(&q, &qd, &qdd, true);
            assert!(
                relative_error(&got, &expected) < 1e-8,
                "{got} vs {expected}"
            );
        }
    }
}

/// A four-joint URDF chain with tilted axes, rotated joint origins and inertials, a fixed
/// joint in the middle and a fixed tool link at the tip.
const URDF_ARM: &str = include_str!("data/model_arm.urdf");

#[test]
fn energy_balance_of_a_urdf_chain_with_fixed_links() {
    let options = UrdfOptions {
        rotor_inertia: vec![1e-4, 1e-4, 5e-5, 2e-5],
        gear_ratio: vec![100.0, -120.0, 80.0, 50.0],
        default_acceleration: Some(10.0),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(URDF_ARM, &options).unwrap();
    assert_eq!(arm.axes(), 4);
    assert_eq!(arm.friction().viscous[0], 2.0);
    assert_eq!(arm.friction().coulomb[0], 4.0);
    let mut rng = Rng::new(seed() ^ 3);
    check_energy_balance(&arm, &mut rng, "urdf");
}

#[test]
fn urdf_planar_arm_matches_the_closed_form() {
    // The same planar arm as above, written as URDF: joint axes along z, links along x.
    let p = PLANAR;
    let urdf = format!(
        r#"<robot name="planar">
  <link name="base"/>
  <link name="upper"><inertial><origin xyz="{lc1} 0 0"/><mass value="{m1}"/>
    <inertia ixx="0.01" iyy="{i1}" izz="{i1}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="fore"><inertial><origin xyz="{lc2} 0 0"/><mass value="{m2}"/>
    <inertia ixx="0.01" iyy="{i2}" izz="{i2}" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="3"/></joint>
  <joint name="elbow" type="continuous"><parent link="upper"/><child link="fore"/>
    <origin xyz="{l1} 0 0"/><axis xyz="0 0 1"/><limit effort="100" velocity="3"/></joint>
</robot>"#,
        lc1 = p.lc1,
        m1 = p.m1,
        i1 = p.i1,
        lc2 = p.lc2,
        m2 = p.m2,
        i2 = p.i2,
        l1 = p.l1
    );
    let options = UrdfOptions {
        gravity: [0.0, -STANDARD_GRAVITY, 0.0],
        default_acceleration: Some(20.0),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(&urdf, &options).unwrap();
    let mut rng = Rng::new(seed() ^ 4);
    for _ in 0..cases() {
        let q = rng.vector(2, -3.0, 3.0);
        let qd = rng.vector(2, -3.0, 3.0);
        let qdd = rng.vector(2, -10.0, 10.0);
        let got = arm.rigid_torque(&q, &qd, &qdd, true);
        let expected = planar_closed_form(&q, &qd, &qdd);
        assert!(
            relative_error(&got, &expected) < 1e-12,
            "{got} vs {expected}"
        );
    }
}

#[test]
fn reduced_path_torque_equals_full_inverse_dynamics_on_the_puma560() {
    let mut rng = Rng::new(seed() ^ 5);
    let payload = RigidBody {
        mass: 6.0,
        center_of_mass: [0.0, 0.0, 0.1],
        inertia: Inertia::diagonal(0.02, 0.02, 0.01),
    };
    for case in 0..cases().max(4) {
        let arm = puma560().with_payload(Some(payload)).unwrap();
        let waypoints: Vec<Vec<f64>> = (0..4)
            .map(|_| rng.vector(6, -1.5, 1.5).iter().copied().collect())
            .collect();
        let check = |reduced: &dyn PathDynamics, robot: &SerialArm, rng: &mut Rng| {
            for _ in 0..5 {
                let s = rng.uniform(0.0, 1.0);
                let speed = rng.uniform(0.01, 2.0);
                let accel = rng.uniform(-5.0, 5.0);
                let path = reduced.path();
                let q = path.position(s);
                let qd = path.first_derivative(s) * speed;
                let qdd =
                    path.second_derivative(s) * (speed * speed) + path.first_derivative(s) * accel;
                let full = robot.torque(&q, &qd, &qdd);
                let got = reduced.terms(s).torque(speed, accel);
                assert!(
                    relative_error(&got, &full) < 1e-12,
                    "s={s}: {got} vs {full}"
                );
            }
        };
        if case % 2 == 0 {
            let path = SplinePath::new(&waypoints, KnotSpacing::ChordLength, &SplineEnds::Natural)
                .unwrap();
            let reduced = ReducedPath::new(arm.clone(), path).unwrap();
            check(&reduced, &arm, &mut rng);
        } else {
            let path = LinearPath::new(
                DVector::from_column_slice(&waypoints[0]),
                DVector::from_column_slice(&waypoints[3]),
            )
            .unwrap();
            let reduced = ReducedPath::new(arm.clone(), path).unwrap();
            check(&reduced, &arm, &mut rng);
        }
    }
}

#[test]
fn friction_and_rotor_inertia_enter_each_joint() {
    // At q̇ > 0, zero gravity and no link motion coupling tested: Puma joint 6 alone accelerating
    // from rest sees (J_m G² + link 6 I_zz) q̈ + F_v q̇ + F_s, all from Corke's table.
    let arm = puma560();
    let mut qd = DVector::zeros(6);
    let mut qdd = DVector::zeros(6);
    qd[5] = 1e-12;
    qdd[5] = 2.0;
    let q = DVector::zeros(6);
    let torque = arm.rigid_torque(&q, &qd, &qdd, false) + arm.friction().torque(&qd);
    let ratio: f64 = 76.686;
    let expected = (33e-6 * ratio * ratio + 0.04e-3) * 2.0
        + 36.7e-6 * ratio * ratio * 1e-12
        + ratio * 0.5 * (3.96e-3 + 10.5e-3);
    assert!(
        (torque[5] - expected).abs() < 1e-12,
        "{} vs {expected}",
        torque[5]
    );
}

#[test]
fn urdf_origins_follow_the_fixed_axis_roll_pitch_yaw_convention() {
    // URDF spec (wiki.ros.org/urdf/XML/joint): rpy are fixed-axis roll, pitch, yaw, so
    // R = Rz(yaw)·Ry(pitch)·Rx(roll). With rpy = (π/2, 0, π/2) the parent's y axis maps to
    // Rz(π/2)·Rx(π/2)·ŷ = ẑ (the other order would give −x̂): a child joint at xyz = (0, 0.5, 0)
    // in this frame sits at base (0, 0, 1) + (0, 0, 0.5).
    let urdf = r#"<robot name="rpy">
  <link name="base"/><link name="one"/><link name="two"/>
  <joint name="first" type="revolute"><parent link="base"/><child link="one"/>
    <origin xyz="0 0 1" rpy="1.5707963267948966 0 1.5707963267948966"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <joint name="second" type="revolute"><parent link="one"/><child link="two"/>
    <origin xyz="0 0.5 0"/><axis xyz="1 0 0"/>
    <limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
</robot>"#;
    let options = UrdfOptions {
        default_acceleration: Some(1.0),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(urdf, &options).unwrap();
    let poses = arm.link_poses(&DVector::zeros(2));
    assert!((poses[1].axis_point - Vector3::new(0.0, 0.0, 1.5)).norm() < 1e-12);
    // Joint 1 turns about the frame's z = Rz(π/2)·Rx(π/2)·ẑ = Rz(π/2)·(−ŷ) = x̂.
    assert!(
        (poses[0].axis - Vector3::x()).norm() < 1e-12,
        "{}",
        poses[0].axis
    );
    // Joint 2's axis is the frame's x = Rz(π/2)·x̂ = ŷ.
    assert!(
        (poses[1].axis - Vector3::y()).norm() < 1e-12,
        "{}",
        poses[1].axis
    );
}

#[test]
fn a_urdf_payload_is_attached_in_the_tip_link_frame_past_fixed_links() {
    // One vertical-plane joint about z (gravity along −y), a massless arm link, and a tool
    // flange 0.1 m beyond the joint, turned 90° about z. A 2 kg point mass 0.05 m along the
    // flange's x sits at (0.1, 0.05) in the arm link's frame, so holding it at angle q takes
    // m g (0.1 cos q − 0.05 sin q).
    let urdf = r#"<robot name="tool">
  <link name="base"/>
  <link name="arm"/>
  <link name="flange"/>
  <joint name="axis" type="revolute"><parent link="base"/><child link="arm"/>
    <axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="3"/></joint>
  <joint name="tool" type="fixed"><parent link="arm"/><child link="flange"/>
    <origin xyz="0.1 0 0" rpy="0 0 1.5707963267948966"/></joint>
</robot>"#;
    let options = UrdfOptions {
        gravity: [0.0, -STANDARD_GRAVITY, 0.0],
        default_acceleration: Some(20.0),
        payload: Some(RigidBody {
            mass: 2.0,
            center_of_mass: [0.05, 0.0, 0.0],
            inertia: Inertia::default(),
        }),
        ..UrdfOptions::default()
    };
    let arm = SerialArm::from_urdf(urdf, &options).unwrap();
    let zero = DVector::zeros(1);
    for q in [-2.5, -1.0, 0.0, 0.3, 1.2, 2.9] {
        let q = DVector::from_vec(vec![q]);
        let held = arm.rigid_torque(&q, &zero, &zero, true)[0];
        let expected = 2.0 * STANDARD_GRAVITY * (0.1 * q[0].cos() - 0.05 * q[0].sin());
        assert!(
            (held - expected).abs() < 1e-12,
            "q = {q}: {held} vs {expected}"
        );
    }
}
