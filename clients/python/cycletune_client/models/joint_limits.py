from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="JointLimits")


@_attrs_define
class JointLimits:
    """
    Attributes:
        position_min (float): Lowest joint position [rad].
        position_max (float): Highest joint position [rad]; greater than position_min.
        velocity (float): Largest joint speed [rad/s].
        acceleration (float): Largest joint acceleration while the joint speeds up or starts [rad/s²]; it also
            caps braking when `deceleration` is not given.
        torque (float): Largest joint torque [N·m].
        deceleration (float | Unset): Largest joint deceleration while the joint slows down (q̈·q̇ < 0) [rad/s²], for
            controllers that brake at another rate than they speed up; absent means
            `acceleration`. BANG-zero-BANG motions brake at it; the spline and convex generators,
            whose constraints cannot tell braking from speeding up, hold |q̈| to the smaller of
            the two; a joint that turns back along a curved path is held to the smaller at
            every instant.
    """

    position_min: float
    position_max: float
    velocity: float
    acceleration: float
    torque: float
    deceleration: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        position_min = self.position_min

        position_max = self.position_max

        velocity = self.velocity

        acceleration = self.acceleration

        torque = self.torque

        deceleration = self.deceleration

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
        if deceleration is not UNSET:
            field_dict["deceleration"] = deceleration

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        position_min = d.pop("position_min")

        position_max = d.pop("position_max")

        velocity = d.pop("velocity")

        acceleration = d.pop("acceleration")

        torque = d.pop("torque")

        deceleration = d.pop("deceleration", UNSET)

        joint_limits = cls(
            position_min=position_min,
            position_max=position_max,
            velocity=velocity,
            acceleration=acceleration,
            torque=torque,
            deceleration=deceleration,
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
