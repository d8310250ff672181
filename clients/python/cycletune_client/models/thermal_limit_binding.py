from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="ThermalLimitBinding")


@_attrs_define
class ThermalLimitBinding:
    """The predicted stabilized temperature of thermal `point` is at its limit.

    Attributes:
        kind (Literal['thermal_limit']):
        point (int): Thermal point, from 0.
    """

    kind: Literal["thermal_limit"]
    point: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        point = self.point

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "point": point,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["thermal_limit"], d.pop("kind"))
        if kind != "thermal_limit":
            raise ValueError(f"kind must match const 'thermal_limit', got '{kind}'")

        point = d.pop("point")

        thermal_limit_binding = cls(
            kind=kind,
            point=point,
        )

        thermal_limit_binding.additional_properties = d
        return thermal_limit_binding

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
