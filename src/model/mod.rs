//! Physics of a robot cell: the thermal model of §2 (eq. 1), its identification (§2.2), robot
//! dynamics (eq. 8 and 23), and geometric paths Q(λ) with the path reduction of eq. (37).
//!
//! Units are SI throughout: rad, rad/s, rad/s², N·m, s, K for temperature differences and °C for
//! absolute temperatures.

mod builtin;
mod dynamics;
mod error;
mod identification;
mod path;
mod robot;
mod serial_arm;
mod spline_path;
mod thermal;
mod trace;
mod urdf;

pub use builtin::{
    BuiltinRobot, puma560, puma560_spec, puma560_thermal, rx90_axis1, rx90_axis1_thermal,
};
pub use dynamics::{
    AxisModel, Friction, IndependentAxes, JointLimits, PathDynamics, PathTerms, ReducedPath,
    RobotDynamics,
};
pub use error::ModelError;
pub use identification::{
    CONFIDENCE_RANGE, CalibrationRun, Estimate, FitWarning, IdentificationOptions,
    TEMPERATURE_RANGE_C, ThermalFit, identify_thermal_model, student_t_quantile,
};
pub use path::{GeometricPath, LinearPath};
pub use robot::{PathSpec, Robot, RobotSpec, SpecPath};
pub use serial_arm::{
    DhConvention, DhLink, Inertia, LinkPose, RigidBody, STANDARD_GRAVITY, SerialArm, SerialArmSpec,
};
pub use spline_path::{KnotSpacing, SplineEnds, SplinePath};
pub use thermal::{ThermalModel, ThermalModelSpec};
pub use trace::{
    CycleDuty, CycleIntegrals, EVEN_STEP_TOLERANCE, MAX_DURATION, MAX_MEAN_SQUARE,
    MAX_SAMPLE_MAGNITUDE, Quadrature, SampledTrace, ThermalPrediction,
};
pub use urdf::{CONTINUOUS_JOINT_RANGE, UrdfOptions};
