from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

T = TypeVar("T", bound="Nominal")


@_attrs_define
class Nominal:
    """The controller settings used without cycletune, as percentages of the joint limits
    (the most limiting joint decides).

        Attributes:
            acceleration_pct (float): Acceleration [% of the joint acceleration limits].
            velocity_pct (float): Cruise velocity [% of the joint velocity limits].
            deceleration_pct (float): Deceleration [% of the joint deceleration limits, which are the acceleration limits
                unless the cell gives its own].
    """

    acceleration_pct: float
    velocity_pct: float
    deceleration_pct: float

    def to_dict(self) -> dict[str, Any]:
        acceleration_pct = self.acceleration_pct

        velocity_pct = self.velocity_pct

        deceleration_pct = self.deceleration_pct

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "acceleration_pct": acceleration_pct,
                "velocity_pct": velocity_pct,
                "deceleration_pct": deceleration_pct,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        acceleration_pct = d.pop("acceleration_pct")

        velocity_pct = d.pop("velocity_pct")

        deceleration_pct = d.pop("deceleration_pct")

        nominal = cls(
            acceleration_pct=acceleration_pct,
            velocity_pct=velocity_pct,
            deceleration_pct=deceleration_pct,
        )

        return nominal
