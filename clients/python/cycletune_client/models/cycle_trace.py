from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.motion_trace import MotionTrace


T = TypeVar("T", bound="CycleTrace")


@_attrs_define
class CycleTrace:
    """
    Attributes:
        evaluation (int): Evaluation (history row) the cycle belongs to.
        cycle (int | None): Cycle number of the pending cycle; null for the best cycle.
        motions (list[MotionTrace]):
    """

    evaluation: int
    cycle: int | None
    motions: list[MotionTrace]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        evaluation = self.evaluation

        cycle: int | None
        cycle = self.cycle

        motions = []
        for motions_item_data in self.motions:
            motions_item = motions_item_data.to_dict()
            motions.append(motions_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "evaluation": evaluation,
                "cycle": cycle,
                "motions": motions,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.motion_trace import MotionTrace  # noqa: PLC0415

        d = dict(src_dict)
        evaluation = d.pop("evaluation")

        def _parse_cycle(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        cycle = _parse_cycle(d.pop("cycle"))

        motions = []
        _motions = d.pop("motions")
        for motions_item_data in _motions:
            motions_item = MotionTrace.from_dict(motions_item_data)

            motions.append(motions_item)

        cycle_trace = cls(
            evaluation=evaluation,
            cycle=cycle,
            motions=motions,
        )

        cycle_trace.additional_properties = d
        return cycle_trace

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
