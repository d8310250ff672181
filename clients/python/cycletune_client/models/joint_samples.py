from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="JointSamples")


@_attrs_define
class JointSamples:
    """Joint positions and velocities of a motion every `period_s` from its start, the last
    sample at its end, whatever the law: present only when `next` is asked for them with
    `sample_period_s`.

        Attributes:
            period_s (float): Sample period [s].
            time_s (list[float]): Sample times from the start of the motion [s].
            position (list[list[float]]): position[axis][sample] [rad].
            velocity (list[list[float]]): velocity[axis][sample] [rad/s].
    """

    period_s: float
    time_s: list[float]
    position: list[list[float]]
    velocity: list[list[float]]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        period_s = self.period_s

        time_s = self.time_s

        position = []
        for position_item_data in self.position:
            position_item = position_item_data

            position.append(position_item)

        velocity = []
        for velocity_item_data in self.velocity:
            velocity_item = velocity_item_data

            velocity.append(velocity_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "period_s": period_s,
                "time_s": time_s,
                "position": position,
                "velocity": velocity,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        period_s = d.pop("period_s")

        time_s = cast(list[float], d.pop("time_s"))

        position = []
        _position = d.pop("position")
        for position_item_data in _position:
            position_item = cast(list[float], position_item_data)

            position.append(position_item)

        velocity = []
        _velocity = d.pop("velocity")
        for velocity_item_data in _velocity:
            velocity_item = cast(list[float], velocity_item_data)

            velocity.append(velocity_item)

        joint_samples = cls(
            period_s=period_s,
            time_s=time_s,
            position=position,
            velocity=velocity,
        )

        joint_samples.additional_properties = d
        return joint_samples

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
