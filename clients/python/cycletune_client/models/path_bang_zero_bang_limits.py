from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="PathBangZeroBangLimits")


@_attrs_define
class PathBangZeroBangLimits:
    """
    Attributes:
        kind (Literal['path']):
        velocity (float): Largest path speed [1/s].
        acceleration (float): Path acceleration [1/s²].
        deceleration (float): Path deceleration [1/s²].
    """

    kind: Literal["path"]
    velocity: float
    acceleration: float
    deceleration: float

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
        kind = cast(Literal["path"], d.pop("kind"))
        if kind != "path":
            raise ValueError(f"kind must match const 'path', got '{kind}'")

        velocity = d.pop("velocity")

        acceleration = d.pop("acceleration")

        deceleration = d.pop("deceleration")

        path_bang_zero_bang_limits = cls(
            kind=kind,
            velocity=velocity,
            acceleration=acceleration,
            deceleration=deceleration,
        )

        return path_bang_zero_bang_limits
