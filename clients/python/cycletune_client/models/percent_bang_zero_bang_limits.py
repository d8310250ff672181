from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="PercentBangZeroBangLimits")


@_attrs_define
class PercentBangZeroBangLimits:
    """
    Attributes:
        kind (Literal['percent']):
        acceleration_pct (float): Acceleration [% of the joint acceleration limits].
        velocity_pct (float): Velocity [% of the joint velocity limits].
        deceleration_pct (float): Deceleration [% of the joint acceleration limits].
    """

    kind: Literal["percent"]
    acceleration_pct: float
    velocity_pct: float
    deceleration_pct: float

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        acceleration_pct = self.acceleration_pct

        velocity_pct = self.velocity_pct

        deceleration_pct = self.deceleration_pct

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "acceleration_pct": acceleration_pct,
                "velocity_pct": velocity_pct,
                "deceleration_pct": deceleration_pct,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["percent"], d.pop("kind"))
        if kind != "percent":
            raise ValueError(f"kind must match const 'percent', got '{kind}'")

        acceleration_pct = d.pop("acceleration_pct")

        velocity_pct = d.pop("velocity_pct")

        deceleration_pct = d.pop("deceleration_pct")

        percent_bang_zero_bang_limits = cls(
            kind=kind,
            acceleration_pct=acceleration_pct,
            velocity_pct=velocity_pct,
            deceleration_pct=deceleration_pct,
        )

        return percent_bang_zero_bang_limits
