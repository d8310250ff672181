"""Contains all the data models used in inputs/outputs"""

from .aborted_measurement import AbortedMeasurement
from .analytic_law import AnalyticLaw
from .analytic_profile_generator import AnalyticProfileGenerator
from .audit_event import AuditEvent
from .audit_list import AuditList
from .axis import Axis
from .bang_zero_bang_generator import BangZeroBangGenerator
from .bang_zero_bang_law import BangZeroBangLaw
from .bang_zero_bang_motion_settings import BangZeroBangMotionSettings
from .bang_zero_bang_motion_settings_joint import BangZeroBangMotionSettingsJoint
from .bang_zero_bang_motion_settings_path import BangZeroBangMotionSettingsPath
from .bang_zero_bang_profile_generator import BangZeroBangProfileGenerator
from .budget_solver import BudgetSolver
from .builtin_robot import BuiltinRobot
from .builtin_robot_model import BuiltinRobotModel
from .calibration_run import CalibrationRun
from .cell import Cell
from .cell_input import CellInput
from .cell_list import CellList
from .completed_measurement import CompletedMeasurement
from .convex_motion_settings import ConvexMotionSettings
from .convex_profile_generator import ConvexProfileGenerator
from .convex_settings import ConvexSettings
from .created_token import CreatedToken
from .cycle_evaluation import CycleEvaluation
from .cycle_motion import CycleMotion
from .cycle_percentages import CyclePercentages
from .cycle_purpose import CyclePurpose
from .cycle_request import CycleRequest
from .cycle_trace import CycleTrace
from .dh_link import DhLink
from .estimate import Estimate
from .fleet import Fleet
from .fleet_cell import FleetCell
from .fleet_sort import FleetSort
from .fleet_summary import FleetSummary
from .fleet_summary_first_attention_item import FleetSummaryFirstAttentionItem
from .fleet_summary_first_attention_item_alerts_item import FleetSummaryFirstAttentionItemAlertsItem
from .guard_status import GuardStatus
from .health import Health
from .history_row import HistoryRow
from .identification import Identification
from .identification_request import IdentificationRequest
from .identification_warning import IdentificationWarning
from .independent_axes_robot import IndependentAxesRobot
from .inertia import Inertia
from .joint_bang_zero_bang_limits import JointBangZeroBangLimits
from .joint_limit_binding import JointLimitBinding
from .joint_limit_binding_quantity import JointLimitBindingQuantity
from .joint_limits import JointLimits
from .joint_samples import JointSamples
from .limit_excess import LimitExcess
from .limit_excess_quantity import LimitExcessQuantity
from .login_input import LoginInput
from .me import Me
from .mean_squares_duty import MeanSquaresDuty
from .measurement_origin import MeasurementOrigin
from .measurement_outcome import MeasurementOutcome
from .motion import Motion
from .motion_binding import MotionBinding
from .motion_binding_settings import MotionBindingSettings
from .motion_trace import MotionTrace
from .no_binding import NoBinding
from .nominal import Nominal
from .optimizer_state import OptimizerState
from .path_bang_zero_bang_limits import PathBangZeroBangLimits
from .penalty_settings import PenaltySettings
from .penalty_settings_method import PenaltySettingsMethod
from .percent_bang_zero_bang_limits import PercentBangZeroBangLimits
from .piecewise_acceleration_law import PiecewiseAccelerationLaw
from .prediction import Prediction
from .prediction_mean_squares import PredictionMeanSquares
from .prediction_request import PredictionRequest
from .prediction_request_quadrature_type_1 import PredictionRequestQuadratureType1
from .prediction_request_quadrature_type_2_type_1 import PredictionRequestQuadratureType2Type1
from .prediction_request_quadrature_type_3_type_1 import PredictionRequestQuadratureType3Type1
from .prediction_trace import PredictionTrace
from .problem import Problem
from .profile import Profile
from .profile_active_limit import ProfileActiveLimit
from .profile_evaluation import ProfileEvaluation
from .profile_joint_limits import ProfileJointLimits
from .profile_joint_limits_mode import ProfileJointLimitsMode
from .profile_request import ProfileRequest
from .profile_request_joint_limits import ProfileRequestJointLimits
from .profile_request_motion import ProfileRequestMotion
from .profile_sample import ProfileSample
from .profile_sample_path import ProfileSamplePath
from .profile_solver import ProfileSolver
from .readiness import Readiness
from .rigid_body import RigidBody
from .role import Role
from .safety_settings import SafetySettings
from .serial_arm_robot import SerialArmRobot
from .serial_arm_robot_convention import SerialArmRobotConvention
from .session import Session
from .session_history import SessionHistory
from .session_list import SessionList
from .session_profiles import SessionProfiles
from .session_progress import SessionProgress
from .session_progress_phase import SessionProgressPhase
from .session_result import SessionResult
from .session_spec import SessionSpec
from .session_start import SessionStart
from .session_state import SessionState
from .session_strategy import SessionStrategy
from .session_summary import SessionSummary
from .session_summary_generator import SessionSummaryGenerator
from .spline_generator import SplineGenerator
from .spline_law import SplineLaw
from .spline_motion_settings import SplineMotionSettings
from .spline_motion_settings_samples import SplineMotionSettingsSamples
from .spline_profile_generator import SplineProfileGenerator
from .spline_settings import SplineSettings
from .stop_reason import StopReason
from .stop_rule import StopRule
from .task import Task
from .task_input import TaskInput
from .task_list import TaskList
from .thermal import Thermal
from .thermal_limit_binding import ThermalLimitBinding
from .thermal_noise import ThermalNoise
from .thermal_noise_source import ThermalNoiseSource
from .token import Token
from .token_input import TokenInput
from .token_list import TokenList
from .traces_duty import TracesDuty
from .urdf_robot import UrdfRobot
from .urdf_robot_options import UrdfRobotOptions
from .user_bound_binding import UserBoundBinding
from .user_bound_binding_bound import UserBoundBindingBound

__all__ = (
    "AbortedMeasurement",
    "AnalyticLaw",
    "AnalyticProfileGenerator",
    "AuditEvent",
    "AuditList",
    "Axis",
    "BangZeroBangGenerator",
    "BangZeroBangLaw",
    "BangZeroBangMotionSettings",
    "BangZeroBangMotionSettingsJoint",
    "BangZeroBangMotionSettingsPath",
    "BangZeroBangProfileGenerator",
    "BudgetSolver",
    "BuiltinRobot",
    "BuiltinRobotModel",
    "CalibrationRun",
    "Cell",
    "CellInput",
    "CellList",
    "CompletedMeasurement",
    "ConvexMotionSettings",
    "ConvexProfileGenerator",
    "ConvexSettings",
    "CreatedToken",
    "CycleEvaluation",
    "CycleMotion",
    "CyclePercentages",
    "CyclePurpose",
    "CycleRequest",
    "CycleTrace",
    "DhLink",
    "Estimate",
    "Fleet",
    "FleetCell",
    "FleetSort",
    "FleetSummary",
    "FleetSummaryFirstAttentionItem",
    "FleetSummaryFirstAttentionItemAlertsItem",
    "GuardStatus",
    "Health",
    "HistoryRow",
    "Identification",
    "IdentificationRequest",
    "IdentificationWarning",
    "IndependentAxesRobot",
    "Inertia",
    "JointBangZeroBangLimits",
    "JointLimitBinding",
    "JointLimitBindingQuantity",
    "JointLimits",
    "JointSamples",
    "LimitExcess",
    "LimitExcessQuantity",
    "LoginInput",
    "Me",
    "MeanSquaresDuty",
    "MeasurementOrigin",
    "MeasurementOutcome",
    "Motion",
    "MotionBinding",
    "MotionBindingSettings",
    "MotionTrace",
    "NoBinding",
    "Nominal",
    "OptimizerState",
    "PathBangZeroBangLimits",
    "PenaltySettings",
    "PenaltySettingsMethod",
    "PercentBangZeroBangLimits",
    "PiecewiseAccelerationLaw",
    "Prediction",
    "PredictionMeanSquares",
    "PredictionRequest",
    "PredictionRequestQuadratureType1",
    "PredictionRequestQuadratureType2Type1",
    "PredictionRequestQuadratureType3Type1",
    "PredictionTrace",
    "Problem",
    "Profile",
    "ProfileActiveLimit",
    "ProfileEvaluation",
    "ProfileJointLimits",
    "ProfileJointLimitsMode",
    "ProfileRequest",
    "ProfileRequestJointLimits",
    "ProfileRequestMotion",
    "ProfileSample",
    "ProfileSamplePath",
    "ProfileSolver",
    "Readiness",
    "RigidBody",
    "Role",
    "SafetySettings",
    "SerialArmRobot",
    "SerialArmRobotConvention",
    "Session",
    "SessionHistory",
    "SessionList",
    "SessionProfiles",
    "SessionProgress",
    "SessionProgressPhase",
    "SessionResult",
    "SessionSpec",
    "SessionStart",
    "SessionState",
    "SessionStrategy",
    "SessionSummary",
    "SessionSummaryGenerator",
    "SplineGenerator",
    "SplineLaw",
    "SplineMotionSettings",
    "SplineMotionSettingsSamples",
    "SplineProfileGenerator",
    "SplineSettings",
    "StopReason",
    "StopRule",
    "Task",
    "TaskInput",
    "TaskList",
    "Thermal",
    "ThermalLimitBinding",
    "ThermalNoise",
    "ThermalNoiseSource",
    "Token",
    "TokenInput",
    "TokenList",
    "TracesDuty",
    "UrdfRobot",
    "UrdfRobotOptions",
    "UserBoundBinding",
    "UserBoundBindingBound",
)
