from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="ConvexSettings")


@_attrs_define
class ConvexSettings:
    """Settings of the convex generator; `false` opts out of one joint limit.

    Attributes:
        grid_points (int | Unset): Grid points N + 1, both ends included. Default: 100.
        enforce_velocity (bool | Unset):  Default: True.
        enforce_acceleration (bool | Unset):  Default: True.
        enforce_torque (bool | Unset):  Default: True.
        max_iterations (int | Unset): Most convex programs solved. Default: 60.
    """

    grid_points: int | Unset = 100
    enforce_velocity: bool | Unset = True
    enforce_acceleration: bool | Unset = True
    enforce_torque: bool | Unset = True
    max_iterations: int | Unset = 60

    def to_dict(self) -> dict[str, Any]:
        grid_points = self.grid_points

        enforce_velocity = self.enforce_velocity

        enforce_acceleration = self.enforce_acceleration

        enforce_torque = self.enforce_torque

        max_iterations = self.max_iterations

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if grid_points is not UNSET:
            field_dict["grid_points"] = grid_points
        if enforce_velocity is not UNSET:
            field_dict["enforce_velocity"] = enforce_velocity
        if enforce_acceleration is not UNSET:
            field_dict["enforce_acceleration"] = enforce_acceleration
        if enforce_torque is not UNSET:
            field_dict["enforce_torque"] = enforce_torque
        if max_iterations is not UNSET:
            field_dict["max_iterations"] = max_iterations

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        grid_points = d.pop("grid_points", UNSET)

        enforce_velocity = d.pop("enforce_velocity", UNSET)

        enforce_acceleration = d.pop("enforce_acceleration", UNSET)

        enforce_torque = d.pop("enforce_torque", UNSET)

        max_iterations = d.pop("max_iterations", UNSET)

        convex_settings = cls(
            grid_points=grid_points,
            enforce_velocity=enforce_velocity,
            enforce_acceleration=enforce_acceleration,
            enforce_torque=enforce_torque,
            max_iterations=max_iterations,
        )

        return convex_settings
