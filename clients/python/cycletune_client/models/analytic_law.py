from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="AnalyticLaw")


@_attrs_define
class AnalyticLaw:
    """
    Attributes:
        kind (Literal['analytic']):
        duration (float): t_f [s].
        rate (float): Rate u = √r of eq. (20–21) [1/s].
    """

    kind: Literal["analytic"]
    duration: float
    rate: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        duration = self.duration

        rate = self.rate

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "duration": duration,
                "rate": rate,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["analytic"], d.pop("kind"))
        if kind != "analytic":
            raise ValueError(f"kind must match const 'analytic', got '{kind}'")

        duration = d.pop("duration")

        rate = d.pop("rate")

        analytic_law = cls(
            kind=kind,
            duration=duration,
            rate=rate,
        )

        analytic_law.additional_properties = d
        return analytic_law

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
