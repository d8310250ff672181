from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="JointBangZeroBangLimits")


@_attrs_define
class JointBangZeroBangLimits:
    """
    Attributes:
        kind (Literal['joint']):
        velocity (list[float]): Joint speed limits, one per axis [rad/s].
        acceleration (list[float]): Joint acceleration limits, one per axis [rad/s²].
        deceleration (list[float]): Joint deceleration limits, one per axis [rad/s²].
    """

    kind: Literal["joint"]
    velocity: list[float]
    acceleration: list[float]
    deceleration: list[float]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        velocity = self.velocity

        acceleration = self.acceleration

        deceleration = self.deceleration

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "velocity": velocity,
                "acceleration": acceleration,
                "deceleration": deceleration,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["joint"], d.pop("kind"))
        if kind != "joint":
            raise ValueError(f"kind must match const 'joint', got '{kind}'")

        velocity = cast(list[float], d.pop("velocity"))

        acceleration = cast(list[float], d.pop("acceleration"))

        deceleration = cast(list[float], d.pop("deceleration"))

        joint_bang_zero_bang_limits = cls(
            kind=kind,
            velocity=velocity,
            acceleration=acceleration,
            deceleration=deceleration,
        )

        return joint_bang_zero_bang_limits
