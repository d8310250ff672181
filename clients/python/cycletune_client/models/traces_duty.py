from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="TracesDuty")


@_attrs_define
class TracesDuty:
    """Raw traces covering the cycle (span within 2 % of cycle_time_s).

    Attributes:
        kind (Literal['traces']):
        timestamps (list[float]): Sample times, strictly increasing [s].
        torque (list[list[float]]): torque[axis][sample], one row per axis, as long as timestamps [N·m].
        velocity (list[list[float]]): velocity[axis][sample] [rad/s].
    """

    kind: Literal["traces"]
    timestamps: list[float]
    torque: list[list[float]]
    velocity: list[list[float]]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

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
                "kind": kind,
                "timestamps": timestamps,
                "torque": torque,
                "velocity": velocity,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["traces"], d.pop("kind"))
        if kind != "traces":
            raise ValueError(f"kind must match const 'traces', got '{kind}'")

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

        traces_duty = cls(
            kind=kind,
            timestamps=timestamps,
            torque=torque,
            velocity=velocity,
        )

        return traces_duty
