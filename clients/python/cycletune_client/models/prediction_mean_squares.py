from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="PredictionMeanSquares")


@_attrs_define
class PredictionMeanSquares:
    """
    Attributes:
        mean_sq_torque (list[float]): I_k per axis [N²·m²].
        mean_sq_velocity (list[float]): V_k per axis [rad²/s²].
        duration (float | None | Unset): Cycle time [s].
    """

    mean_sq_torque: list[float]
    mean_sq_velocity: list[float]
    duration: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        mean_sq_torque = self.mean_sq_torque

        mean_sq_velocity = self.mean_sq_velocity

        duration: float | None | Unset
        if isinstance(self.duration, Unset):
            duration = UNSET
        else:
            duration = self.duration

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mean_sq_torque": mean_sq_torque,
                "mean_sq_velocity": mean_sq_velocity,
            }
        )
        if duration is not UNSET:
            field_dict["duration"] = duration

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        mean_sq_torque = cast(list[float], d.pop("mean_sq_torque"))

        mean_sq_velocity = cast(list[float], d.pop("mean_sq_velocity"))

        def _parse_duration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        duration = _parse_duration(d.pop("duration", UNSET))

        prediction_mean_squares = cls(
            mean_sq_torque=mean_sq_torque,
            mean_sq_velocity=mean_sq_velocity,
            duration=duration,
        )

        return prediction_mean_squares
