from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ProfileEvaluation")


@_attrs_define
class ProfileEvaluation:
    """Thermal integrals and peaks of one profile.

    Attributes:
        duration (float): t_f [s].
        int_sq_torque (list[float]): ∫Γ_k² dt per axis [N²·m²·s].
        int_sq_velocity (list[float]): ∫q̇_k² dt per axis [rad²/s].
        constraint (list[float]): Row of problem (6) per thermal point [K·s].
        stabilized_temperature_c (list[float]): Stabilized temperature per point of the motion repeated alone [°C].
        peak_torque (list[float]): Peak |Γ_k| per axis [N·m].
        peak_velocity (list[float]): Peak |q̇_k| per axis [rad/s].
        peak_acceleration (list[float]): Peak |q̈_k| per axis [rad/s²].
    """

    duration: float
    int_sq_torque: list[float]
    int_sq_velocity: list[float]
    constraint: list[float]
    stabilized_temperature_c: list[float]
    peak_torque: list[float]
    peak_velocity: list[float]
    peak_acceleration: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        duration = self.duration

        int_sq_torque = self.int_sq_torque

        int_sq_velocity = self.int_sq_velocity

        constraint = self.constraint

        stabilized_temperature_c = self.stabilized_temperature_c

        peak_torque = self.peak_torque

        peak_velocity = self.peak_velocity

        peak_acceleration = self.peak_acceleration

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "duration": duration,
                "int_sq_torque": int_sq_torque,
                "int_sq_velocity": int_sq_velocity,
                "constraint": constraint,
                "stabilized_temperature_c": stabilized_temperature_c,
                "peak_torque": peak_torque,
                "peak_velocity": peak_velocity,
                "peak_acceleration": peak_acceleration,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        duration = d.pop("duration")

        int_sq_torque = cast(list[float], d.pop("int_sq_torque"))

        int_sq_velocity = cast(list[float], d.pop("int_sq_velocity"))

        constraint = cast(list[float], d.pop("constraint"))

        stabilized_temperature_c = cast(list[float], d.pop("stabilized_temperature_c"))

        peak_torque = cast(list[float], d.pop("peak_torque"))

        peak_velocity = cast(list[float], d.pop("peak_velocity"))

        peak_acceleration = cast(list[float], d.pop("peak_acceleration"))

        profile_evaluation = cls(
            duration=duration,
            int_sq_torque=int_sq_torque,
            int_sq_velocity=int_sq_velocity,
            constraint=constraint,
            stabilized_temperature_c=stabilized_temperature_c,
            peak_torque=peak_torque,
            peak_velocity=peak_velocity,
            peak_acceleration=peak_acceleration,
        )

        profile_evaluation.additional_properties = d
        return profile_evaluation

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
