from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="CyclePercentages")


@_attrs_define
class CyclePercentages:
    """
    Attributes:
        acceleration_pct (float):
        velocity_pct (float):
        deceleration_pct (float):
    """

    acceleration_pct: float
    velocity_pct: float
    deceleration_pct: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        acceleration_pct = self.acceleration_pct

        velocity_pct = self.velocity_pct

        deceleration_pct = self.deceleration_pct

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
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

        cycle_percentages = cls(
            acceleration_pct=acceleration_pct,
            velocity_pct=velocity_pct,
            deceleration_pct=deceleration_pct,
        )

        cycle_percentages.additional_properties = d
        return cycle_percentages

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
