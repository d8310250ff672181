from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="PredictionTrace")


@_attrs_define
class PredictionTrace:
    """
    Attributes:
        timestamps (list[float]): Sample times, strictly increasing, at most 200000, spanning at most 1e6 [s].
        torque (list[list[float]]): Torque per axis and sample, linear between samples [N·m].
        velocity (list[list[float]]): Velocity per axis and sample, linear between samples [rad/s].
    """

    timestamps: list[float]
    torque: list[list[float]]
    velocity: list[list[float]]

    def to_dict(self) -> dict[str, Any]:
        timestamps = self.timestamps

        torque = []
        for torque_item_data in self.torque:
            torque_item = torque_item_data

            torque.append(torque_item)

        velocity = []
        for velocity_item_data in self.velocity:
            velocity_item = velocity_item_data

            velocity.append(velocity_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "timestamps": timestamps,
                "torque": torque,
                "velocity": velocity,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        timestamps = cast(list[float], d.pop("timestamps"))

        torque = []
        _torque = d.pop("torque")
        for torque_item_data in _torque:
            torque_item = cast(list[float], torque_item_data)

            torque.append(torque_item)

        velocity = []
        _velocity = d.pop("velocity")
        for velocity_item_data in _velocity:
            velocity_item = cast(list[float], velocity_item_data)

            velocity.append(velocity_item)

        prediction_trace = cls(
            timestamps=timestamps,
            torque=torque,
            velocity=velocity,
        )

        return prediction_trace
