from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="BangZeroBangLaw")


@_attrs_define
class BangZeroBangLaw:
    """
    Attributes:
        kind (Literal['bang_zero_bang']):
        acceleration (float): Path acceleration [1/s²].
        deceleration (float): Path deceleration [1/s²].
        peak_speed (float): Path speed reached [1/s].
        accel_time (float): Duration of the acceleration phase [s].
        cruise_time (float): Duration of the cruise phase [s].
        decel_time (float): Duration of the deceleration phase [s].
    """

    kind: Literal["bang_zero_bang"]
    acceleration: float
    deceleration: float
    peak_speed: float
    accel_time: float
    cruise_time: float
    decel_time: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        acceleration = self.acceleration

        deceleration = self.deceleration

        peak_speed = self.peak_speed

        accel_time = self.accel_time

        cruise_time = self.cruise_time

        decel_time = self.decel_time

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "acceleration": acceleration,
                "deceleration": deceleration,
                "peak_speed": peak_speed,
                "accel_time": accel_time,
                "cruise_time": cruise_time,
                "decel_time": decel_time,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["bang_zero_bang"], d.pop("kind"))
        if kind != "bang_zero_bang":
            raise ValueError(f"kind must match const 'bang_zero_bang', got '{kind}'")

        acceleration = d.pop("acceleration")

        deceleration = d.pop("deceleration")

        peak_speed = d.pop("peak_speed")

        accel_time = d.pop("accel_time")

        cruise_time = d.pop("cruise_time")

        decel_time = d.pop("decel_time")

        bang_zero_bang_law = cls(
            kind=kind,
            acceleration=acceleration,
            deceleration=deceleration,
            peak_speed=peak_speed,
            accel_time=accel_time,
            cruise_time=cruise_time,
            decel_time=decel_time,
        )

        bang_zero_bang_law.additional_properties = d
        return bang_zero_bang_law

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
