from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="MeasurementOrigin")


@_attrs_define
class MeasurementOrigin:
    """
    Attributes:
        cycle (int):
        posted_by (None | str): Name of the token that posted it (`anonymous` on loopback without one).
        received_at (datetime.datetime):
    """

    cycle: int
    posted_by: None | str
    received_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cycle = self.cycle

        posted_by: None | str
        posted_by = self.posted_by

        received_at = self.received_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cycle": cycle,
                "posted_by": posted_by,
                "received_at": received_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cycle = d.pop("cycle")

        def _parse_posted_by(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        posted_by = _parse_posted_by(d.pop("posted_by"))

        received_at = datetime.datetime.fromisoformat(d.pop("received_at"))

        measurement_origin = cls(
            cycle=cycle,
            posted_by=posted_by,
            received_at=received_at,
        )

        measurement_origin.additional_properties = d
        return measurement_origin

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
