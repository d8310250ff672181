from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="CalibrationRun")


@_attrs_define
class CalibrationRun:
    """
    Attributes:
        mean_sq_torque (list[float]): I_k, mean over the cycle of the squared torque, per axis [N²·m²].
        mean_sq_velocity (list[float]): V_k, mean squared velocity, per axis [rad²/s²].
        ambient_temperature_c (float): Ambient temperature during the run [°C].
        stabilized_temperature_c (list[float]): Stabilized temperature measured at each point [°C].
    """

    mean_sq_torque: list[float]
    mean_sq_velocity: list[float]
    ambient_temperature_c: float
    stabilized_temperature_c: list[float]

    def to_dict(self) -> dict[str, Any]:
        mean_sq_torque = self.mean_sq_torque

        mean_sq_velocity = self.mean_sq_velocity

        ambient_temperature_c = self.ambient_temperature_c

        stabilized_temperature_c = self.stabilized_temperature_c

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mean_sq_torque": mean_sq_torque,
                "mean_sq_velocity": mean_sq_velocity,
                "ambient_temperature_c": ambient_temperature_c,
                "stabilized_temperature_c": stabilized_temperature_c,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        mean_sq_torque = cast(list[float], d.pop("mean_sq_torque"))

        mean_sq_velocity = cast(list[float], d.pop("mean_sq_velocity"))

        ambient_temperature_c = d.pop("ambient_temperature_c")

        stabilized_temperature_c = cast(list[float], d.pop("stabilized_temperature_c"))

        calibration_run = cls(
            mean_sq_torque=mean_sq_torque,
            mean_sq_velocity=mean_sq_velocity,
            ambient_temperature_c=ambient_temperature_c,
            stabilized_temperature_c=stabilized_temperature_c,
        )

        return calibration_run
