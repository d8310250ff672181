from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="BangZeroBangMotionSettingsJoint")


@_attrs_define
class BangZeroBangMotionSettingsJoint:
    """The same limits per joint [rad/s, rad/s²].

    Attributes:
        velocity (list[float]):
        acceleration (list[float]):
        deceleration (list[float]):
    """

    velocity: list[float]
    acceleration: list[float]
    deceleration: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        velocity = self.velocity

        acceleration = self.acceleration

        deceleration = self.deceleration

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "velocity": velocity,
                "acceleration": acceleration,
                "deceleration": deceleration,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        velocity = cast(list[float], d.pop("velocity"))

        acceleration = cast(list[float], d.pop("acceleration"))

        deceleration = cast(list[float], d.pop("deceleration"))

        bang_zero_bang_motion_settings_joint = cls(
            velocity=velocity,
            acceleration=acceleration,
            deceleration=deceleration,
        )

        bang_zero_bang_motion_settings_joint.additional_properties = d
        return bang_zero_bang_motion_settings_joint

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
