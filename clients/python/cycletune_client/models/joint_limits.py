from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="JointLimits")


@_attrs_define
class JointLimits:
    """
    Attributes:
        position_min (float): Lowest joint position [rad].
        position_max (float): Highest joint position [rad]; greater than position_min.
        velocity (float): Largest joint speed [rad/s].
        acceleration (float): Largest joint acceleration [rad/s²].
        torque (float): Largest joint torque [N·m].
    """

    position_min: float
    position_max: float
    velocity: float
    acceleration: float
    torque: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        position_min = self.position_min

        position_max = self.position_max

        velocity = self.velocity

        acceleration = self.acceleration

        torque = self.torque

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "position_min": position_min,
                "position_max": position_max,
                "velocity": velocity,
                "acceleration": acceleration,
                "torque": torque,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        position_min = d.pop("position_min")

        position_max = d.pop("position_max")

        velocity = d.pop("velocity")

        acceleration = d.pop("acceleration")

        torque = d.pop("torque")

        joint_limits = cls(
            position_min=position_min,
            position_max=position_max,
            velocity=velocity,
            acceleration=acceleration,
            torque=torque,
        )

        joint_limits.additional_properties = d
        return joint_limits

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
