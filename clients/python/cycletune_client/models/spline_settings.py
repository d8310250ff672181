from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="SplineSettings")


@_attrs_define
class SplineSettings:
    """Settings of the spline generator; `false` opts out of one joint limit.

    Attributes:
        knots (int | Unset): Knots n of the time law. Default: 32.
        enforce_velocity (bool | Unset):  Default: True.
        enforce_acceleration (bool | Unset):  Default: True.
        enforce_torque (bool | Unset):  Default: True.
        max_iterations (int | Unset): Most SQP iterations. Default: 200.
    """

    knots: int | Unset = 32
    enforce_velocity: bool | Unset = True
    enforce_acceleration: bool | Unset = True
    enforce_torque: bool | Unset = True
    max_iterations: int | Unset = 200

    def to_dict(self) -> dict[str, Any]:
        knots = self.knots

        enforce_velocity = self.enforce_velocity

        enforce_acceleration = self.enforce_acceleration

        enforce_torque = self.enforce_torque

        max_iterations = self.max_iterations

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if knots is not UNSET:
            field_dict["knots"] = knots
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
        knots = d.pop("knots", UNSET)

        enforce_velocity = d.pop("enforce_velocity", UNSET)

        enforce_acceleration = d.pop("enforce_acceleration", UNSET)

        enforce_torque = d.pop("enforce_torque", UNSET)

        max_iterations = d.pop("max_iterations", UNSET)

        spline_settings = cls(
            knots=knots,
            enforce_velocity=enforce_velocity,
            enforce_acceleration=enforce_acceleration,
            enforce_torque=enforce_torque,
            max_iterations=max_iterations,
        )

        return spline_settings
