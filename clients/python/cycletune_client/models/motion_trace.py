from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="MotionTrace")


@_attrs_define
class MotionTrace:
    """
    Attributes:
        motion (int): Index of the motion in the task.
        duration_s (float): Duration of the motion [s].
        time_s (list[float]): Sample times from the start of the motion, increasing [s].
        velocity (list[list[float]]): Joint velocities, velocity[axis][sample] [rad/s].
        torque (list[list[float]]): Joint torques of eq. (37), torque[axis][sample] [N·m].
        peak_velocity (list[float]): Peak |q̇| per axis [rad/s].
        peak_torque (list[float]): Peak |Γ| per axis [N·m].
        rms_torque (list[float]): Root mean square torque per axis, √(∫Γ²dt / duration) [N·m].
    """

    motion: int
    duration_s: float
    time_s: list[float]
    velocity: list[list[float]]
    torque: list[list[float]]
    peak_velocity: list[float]
    peak_torque: list[float]
    rms_torque: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        motion = self.motion

        duration_s = self.duration_s

        time_s = self.time_s

        velocity = []
        for velocity_item_data in self.velocity:
            velocity_item = velocity_item_data

            velocity.append(velocity_item)

        torque = []
        for torque_item_data in self.torque:
            torque_item = torque_item_data

            torque.append(torque_item)

        peak_velocity = self.peak_velocity

        peak_torque = self.peak_torque

        rms_torque = self.rms_torque

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "motion": motion,
                "duration_s": duration_s,
                "time_s": time_s,
                "velocity": velocity,
                "torque": torque,
                "peak_velocity": peak_velocity,
                "peak_torque": peak_torque,
                "rms_torque": rms_torque,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        motion = d.pop("motion")

        duration_s = d.pop("duration_s")

        time_s = cast(list[float], d.pop("time_s"))

        velocity = []
        _velocity = d.pop("velocity")
        for velocity_item_data in _velocity:
            velocity_item = cast(list[float], velocity_item_data)

            velocity.append(velocity_item)

        torque = []
        _torque = d.pop("torque")
        for torque_item_data in _torque:
            torque_item = cast(list[float], torque_item_data)

            torque.append(torque_item)

        peak_velocity = cast(list[float], d.pop("peak_velocity"))

        peak_torque = cast(list[float], d.pop("peak_torque"))

        rms_torque = cast(list[float], d.pop("rms_torque"))

        motion_trace = cls(
            motion=motion,
            duration_s=duration_s,
            time_s=time_s,
            velocity=velocity,
            torque=torque,
            peak_velocity=peak_velocity,
            peak_torque=peak_torque,
            rms_torque=rms_torque,
        )

        motion_trace.additional_properties = d
        return motion_trace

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
