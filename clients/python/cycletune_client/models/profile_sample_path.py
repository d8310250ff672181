from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ProfileSamplePath")


@_attrs_define
class ProfileSamplePath:
    """Path abscissa λ [-], speed λ̇ [1/s] and acceleration λ̈ [1/s²].

    Attributes:
        position (float):
        speed (float):
        acceleration (float):
    """

    position: float
    speed: float
    acceleration: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        position = self.position

        speed = self.speed

        acceleration = self.acceleration

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "position": position,
                "speed": speed,
                "acceleration": acceleration,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        position = d.pop("position")

        speed = d.pop("speed")

        acceleration = d.pop("acceleration")

        profile_sample_path = cls(
            position=position,
            speed=speed,
            acceleration=acceleration,
        )

        profile_sample_path.additional_properties = d
        return profile_sample_path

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
