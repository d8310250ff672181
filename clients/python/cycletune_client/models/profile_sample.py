from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.profile_sample_path import ProfileSamplePath


T = TypeVar("T", bound="ProfileSample")


@_attrs_define
class ProfileSample:
    """
    Attributes:
        time (float):
        path (ProfileSamplePath): Path abscissa λ [-], speed λ̇ [1/s] and acceleration λ̈ [1/s²].
        position (list[float]):
        velocity (list[float]):
        acceleration (list[float]):
        torque (list[float]):
    """

    time: float
    path: ProfileSamplePath
    position: list[float]
    velocity: list[float]
    acceleration: list[float]
    torque: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        time = self.time

        path = self.path.to_dict()

        position = self.position

        velocity = self.velocity

        acceleration = self.acceleration

        torque = self.torque

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "time": time,
                "path": path,
                "position": position,
                "velocity": velocity,
                "acceleration": acceleration,
                "torque": torque,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.profile_sample_path import ProfileSamplePath  # noqa: PLC0415

        d = dict(src_dict)
        time = d.pop("time")

        path = ProfileSamplePath.from_dict(d.pop("path"))

        position = cast(list[float], d.pop("position"))

        velocity = cast(list[float], d.pop("velocity"))

        acceleration = cast(list[float], d.pop("acceleration"))

        torque = cast(list[float], d.pop("torque"))

        profile_sample = cls(
            time=time,
            path=path,
            position=position,
            velocity=velocity,
            acceleration=acceleration,
            torque=torque,
        )

        profile_sample.additional_properties = d
        return profile_sample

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
