from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="GuardStatus")


@_attrs_define
class GuardStatus:
    """
    Attributes:
        since_cycle (int): Cycle whose reading went above the guard.
        readings_c (list[float] | None): Last readings per point [°C]; null when the last measurement carried none.
        guard_c (list[float]):
        safe_evaluation (int): Evaluation whose cycle is handed out meanwhile.
    """

    since_cycle: int
    readings_c: list[float] | None
    guard_c: list[float]
    safe_evaluation: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        since_cycle = self.since_cycle

        readings_c: list[float] | None
        if isinstance(self.readings_c, list):
            readings_c = self.readings_c

        else:
            readings_c = self.readings_c

        guard_c = self.guard_c

        safe_evaluation = self.safe_evaluation

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "since_cycle": since_cycle,
                "readings_c": readings_c,
                "guard_c": guard_c,
                "safe_evaluation": safe_evaluation,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        since_cycle = d.pop("since_cycle")

        def _parse_readings_c(data: object) -> list[float] | None:
            if data is None:
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                readings_c_type_0 = cast(list[float], data)

                return readings_c_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None, data)

        readings_c = _parse_readings_c(d.pop("readings_c"))

        guard_c = cast(list[float], d.pop("guard_c"))

        safe_evaluation = d.pop("safe_evaluation")

        guard_status = cls(
            since_cycle=since_cycle,
            readings_c=readings_c,
            guard_c=guard_c,
            safe_evaluation=safe_evaluation,
        )

        guard_status.additional_properties = d
        return guard_status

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
