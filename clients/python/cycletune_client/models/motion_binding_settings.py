from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.joint_limit_binding import JointLimitBinding
    from ..models.no_binding import NoBinding
    from ..models.thermal_limit_binding import ThermalLimitBinding
    from ..models.user_bound_binding import UserBoundBinding


T = TypeVar("T", bound="MotionBindingSettings")


@_attrs_define
class MotionBindingSettings:
    """
    Attributes:
        acceleration (JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding): What keeps a motion, or
            one of its settings, from running faster, tagged by `kind`
            (a velocity setting the motion never reaches binds nothing).
        velocity (JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding): What keeps a motion, or one
            of its settings, from running faster, tagged by `kind`
            (a velocity setting the motion never reaches binds nothing).
        deceleration (JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding): What keeps a motion, or
            one of its settings, from running faster, tagged by `kind`
            (a velocity setting the motion never reaches binds nothing).
    """

    acceleration: JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding
    velocity: JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding
    deceleration: JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.joint_limit_binding import JointLimitBinding  # noqa: PLC0415
        from ..models.thermal_limit_binding import ThermalLimitBinding  # noqa: PLC0415
        from ..models.user_bound_binding import UserBoundBinding  # noqa: PLC0415

        acceleration: dict[str, Any]
        if isinstance(self.acceleration, ThermalLimitBinding):
            acceleration = self.acceleration.to_dict()
        elif isinstance(self.acceleration, JointLimitBinding):
            acceleration = self.acceleration.to_dict()
        elif isinstance(self.acceleration, UserBoundBinding):
            acceleration = self.acceleration.to_dict()
        else:
            acceleration = self.acceleration.to_dict()

        velocity: dict[str, Any]
        if isinstance(self.velocity, ThermalLimitBinding):
            velocity = self.velocity.to_dict()
        elif isinstance(self.velocity, JointLimitBinding):
            velocity = self.velocity.to_dict()
        elif isinstance(self.velocity, UserBoundBinding):
            velocity = self.velocity.to_dict()
        else:
            velocity = self.velocity.to_dict()

        deceleration: dict[str, Any]
        if isinstance(self.deceleration, ThermalLimitBinding):
            deceleration = self.deceleration.to_dict()
        elif isinstance(self.deceleration, JointLimitBinding):
            deceleration = self.deceleration.to_dict()
        elif isinstance(self.deceleration, UserBoundBinding):
            deceleration = self.deceleration.to_dict()
        else:
            deceleration = self.deceleration.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "acceleration": acceleration,
                "velocity": velocity,
                "deceleration": deceleration,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_limit_binding import JointLimitBinding  # noqa: PLC0415
        from ..models.no_binding import NoBinding  # noqa: PLC0415
        from ..models.thermal_limit_binding import ThermalLimitBinding  # noqa: PLC0415
        from ..models.user_bound_binding import UserBoundBinding  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_acceleration(data: object) -> JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_0 = ThermalLimitBinding.from_dict(data)

                return componentsschemas_binding_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_1 = JointLimitBinding.from_dict(data)

                return componentsschemas_binding_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_2 = UserBoundBinding.from_dict(data)

                return componentsschemas_binding_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_binding_type_3 = NoBinding.from_dict(data)

            return componentsschemas_binding_type_3

        acceleration = _parse_acceleration(d.pop("acceleration"))

        def _parse_velocity(data: object) -> JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_0 = ThermalLimitBinding.from_dict(data)

                return componentsschemas_binding_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_1 = JointLimitBinding.from_dict(data)

                return componentsschemas_binding_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_2 = UserBoundBinding.from_dict(data)

                return componentsschemas_binding_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_binding_type_3 = NoBinding.from_dict(data)

            return componentsschemas_binding_type_3

        velocity = _parse_velocity(d.pop("velocity"))

        def _parse_deceleration(data: object) -> JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_0 = ThermalLimitBinding.from_dict(data)

                return componentsschemas_binding_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_1 = JointLimitBinding.from_dict(data)

                return componentsschemas_binding_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_2 = UserBoundBinding.from_dict(data)

                return componentsschemas_binding_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_binding_type_3 = NoBinding.from_dict(data)

            return componentsschemas_binding_type_3

        deceleration = _parse_deceleration(d.pop("deceleration"))

        motion_binding_settings = cls(
            acceleration=acceleration,
            velocity=velocity,
            deceleration=deceleration,
        )

        motion_binding_settings.additional_properties = d
        return motion_binding_settings

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
