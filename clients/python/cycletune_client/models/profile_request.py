from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.profile_request_joint_limits import ProfileRequestJointLimits
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.analytic_profile_generator import AnalyticProfileGenerator
    from ..models.bang_zero_bang_profile_generator import BangZeroBangProfileGenerator
    from ..models.builtin_robot import BuiltinRobot
    from ..models.convex_profile_generator import ConvexProfileGenerator
    from ..models.independent_axes_robot import IndependentAxesRobot
    from ..models.profile_request_motion import ProfileRequestMotion
    from ..models.serial_arm_robot import SerialArmRobot
    from ..models.spline_profile_generator import SplineProfileGenerator
    from ..models.thermal import Thermal
    from ..models.urdf_robot import UrdfRobot


T = TypeVar("T", bound="ProfileRequest")


@_attrs_define
class ProfileRequest:
    """A member that is null counts as absent.

    Attributes:
        motion (ProfileRequestMotion): `start` and `end` [rad], or `waypoints` [rad] of a C² spline path.
        generator (AnalyticProfileGenerator | BangZeroBangProfileGenerator | ConvexProfileGenerator |
            SplineProfileGenerator): The generator of one profile and its settings, tagged by `kind`: BANG-zero-BANG from
            given limits (the budget is only reported against), the analytic thermal optimum of a
            single axis (§4.1.2), the optimal cubic-spline time law (§4.2), or the convex
            time-optimal generator (piecewise-constant path acceleration on a grid).
        cell_id (int | None | Unset): A stored cell (instead of robot and thermal).
        robot (BuiltinRobot | IndependentAxesRobot | None | SerialArmRobot | Unset | UrdfRobot):
        thermal (None | Thermal | Unset):
        budget (float | Unset): Budget p of problem (6) [K·s]. Default: 0.0.
        sample_period (float | None | Unset): Period of the samples [s].
        joint_limits (ProfileRequestJointLimits | Unset): Whether the cell's joint velocity, acceleration and torque
            limits hold. Default: ProfileRequestJointLimits.ENFORCE.
    """

    motion: ProfileRequestMotion
    generator: AnalyticProfileGenerator | BangZeroBangProfileGenerator | ConvexProfileGenerator | SplineProfileGenerator
    cell_id: int | None | Unset = UNSET
    robot: BuiltinRobot | IndependentAxesRobot | None | SerialArmRobot | Unset | UrdfRobot = UNSET
    thermal: None | Thermal | Unset = UNSET
    budget: float | Unset = 0.0
    sample_period: float | None | Unset = UNSET
    joint_limits: ProfileRequestJointLimits | Unset = ProfileRequestJointLimits.ENFORCE

    def to_dict(self) -> dict[str, Any]:
        from ..models.analytic_profile_generator import AnalyticProfileGenerator  # noqa: PLC0415
        from ..models.bang_zero_bang_profile_generator import BangZeroBangProfileGenerator  # noqa: PLC0415
        from ..models.builtin_robot import BuiltinRobot  # noqa: PLC0415
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.spline_profile_generator import SplineProfileGenerator  # noqa: PLC0415
        from ..models.thermal import Thermal  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

        motion = self.motion.to_dict()

        generator: dict[str, Any]
        if isinstance(self.generator, BangZeroBangProfileGenerator):
            generator = self.generator.to_dict()
        elif isinstance(self.generator, AnalyticProfileGenerator):
            generator = self.generator.to_dict()
        elif isinstance(self.generator, SplineProfileGenerator):
            generator = self.generator.to_dict()
        else:
            generator = self.generator.to_dict()

        cell_id: int | None | Unset
        if isinstance(self.cell_id, Unset):
            cell_id = UNSET
        else:
            cell_id = self.cell_id

        robot: dict[str, Any] | None | Unset
        if isinstance(self.robot, Unset):
            robot = UNSET
        elif isinstance(self.robot, IndependentAxesRobot):
            robot = self.robot.to_dict()
        elif isinstance(self.robot, SerialArmRobot):
            robot = self.robot.to_dict()
        elif isinstance(self.robot, UrdfRobot):
            robot = self.robot.to_dict()
        elif isinstance(self.robot, BuiltinRobot):
            robot = self.robot.to_dict()
        else:
            robot = self.robot

        thermal: dict[str, Any] | None | Unset
        if isinstance(self.thermal, Unset):
            thermal = UNSET
        elif isinstance(self.thermal, Thermal):
            thermal = self.thermal.to_dict()
        else:
            thermal = self.thermal

        budget = self.budget

        sample_period: float | None | Unset
        if isinstance(self.sample_period, Unset):
            sample_period = UNSET
        else:
            sample_period = self.sample_period

        joint_limits: str | Unset = UNSET
        if not isinstance(self.joint_limits, Unset):
            joint_limits = self.joint_limits.value

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "motion": motion,
                "generator": generator,
            }
        )
        if cell_id is not UNSET:
            field_dict["cell_id"] = cell_id
        if robot is not UNSET:
            field_dict["robot"] = robot
        if thermal is not UNSET:
            field_dict["thermal"] = thermal
        if budget is not UNSET:
            field_dict["budget"] = budget
        if sample_period is not UNSET:
            field_dict["sample_period"] = sample_period
        if joint_limits is not UNSET:
            field_dict["joint_limits"] = joint_limits

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.analytic_profile_generator import AnalyticProfileGenerator  # noqa: PLC0415
        from ..models.bang_zero_bang_profile_generator import BangZeroBangProfileGenerator  # noqa: PLC0415
        from ..models.builtin_robot import BuiltinRobot  # noqa: PLC0415
        from ..models.convex_profile_generator import ConvexProfileGenerator  # noqa: PLC0415
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.profile_request_motion import ProfileRequestMotion  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.spline_profile_generator import SplineProfileGenerator  # noqa: PLC0415
        from ..models.thermal import Thermal  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

        d = dict(src_dict)
        motion = ProfileRequestMotion.from_dict(d.pop("motion"))

        def _parse_generator(
            data: object,
        ) -> AnalyticProfileGenerator | BangZeroBangProfileGenerator | ConvexProfileGenerator | SplineProfileGenerator:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_profile_generator_type_0 = BangZeroBangProfileGenerator.from_dict(data)

                return componentsschemas_profile_generator_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_profile_generator_type_1 = AnalyticProfileGenerator.from_dict(data)

                return componentsschemas_profile_generator_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_profile_generator_type_2 = SplineProfileGenerator.from_dict(data)

                return componentsschemas_profile_generator_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_profile_generator_type_3 = ConvexProfileGenerator.from_dict(data)

            return componentsschemas_profile_generator_type_3

        generator = _parse_generator(d.pop("generator"))

        def _parse_cell_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        cell_id = _parse_cell_id(d.pop("cell_id", UNSET))

        def _parse_robot(
            data: object,
        ) -> BuiltinRobot | IndependentAxesRobot | None | SerialArmRobot | Unset | UrdfRobot:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_0 = IndependentAxesRobot.from_dict(data)

                return componentsschemas_robot_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_1 = SerialArmRobot.from_dict(data)

                return componentsschemas_robot_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_2 = UrdfRobot.from_dict(data)

                return componentsschemas_robot_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_3 = BuiltinRobot.from_dict(data)

                return componentsschemas_robot_type_3
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BuiltinRobot | IndependentAxesRobot | None | SerialArmRobot | Unset | UrdfRobot, data)

        robot = _parse_robot(d.pop("robot", UNSET))

        def _parse_thermal(data: object) -> None | Thermal | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                thermal_type_0 = Thermal.from_dict(data)

                return thermal_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Thermal | Unset, data)

        thermal = _parse_thermal(d.pop("thermal", UNSET))

        budget = d.pop("budget", UNSET)

        def _parse_sample_period(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        sample_period = _parse_sample_period(d.pop("sample_period", UNSET))

        _joint_limits = d.pop("joint_limits", UNSET)
        joint_limits: ProfileRequestJointLimits | Unset
        if isinstance(_joint_limits, Unset):
            joint_limits = UNSET
        else:
            joint_limits = ProfileRequestJointLimits(_joint_limits)

        profile_request = cls(
            motion=motion,
            generator=generator,
            cell_id=cell_id,
            robot=robot,
            thermal=thermal,
            budget=budget,
            sample_period=sample_period,
            joint_limits=joint_limits,
        )

        return profile_request
