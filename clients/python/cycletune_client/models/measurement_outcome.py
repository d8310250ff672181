from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.optimizer_state import OptimizerState

if TYPE_CHECKING:
    from ..models.cycle_evaluation import CycleEvaluation


T = TypeVar("T", bound="MeasurementOutcome")


@_attrs_define
class MeasurementOutcome:
    """
    Attributes:
        cycle (int):
        evaluation (int):
        measured (CycleEvaluation | None): The thermal evaluation of the cycle; null for an aborted cycle.
        evaluation_complete (bool): Whether this cycle completed its evaluation.
        state (OptimizerState): The optimizer's state; unlike the session's, never paused or cancelled.
        next_cycle (int | None): The next cycle to run; null once the session has ended.
    """

    cycle: int
    evaluation: int
    measured: CycleEvaluation | None
    evaluation_complete: bool
    state: OptimizerState
    next_cycle: int | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.cycle_evaluation import CycleEvaluation  # noqa: PLC0415

        cycle = self.cycle

        evaluation = self.evaluation

        measured: dict[str, Any] | None
        if isinstance(self.measured, CycleEvaluation):
            measured = self.measured.to_dict()
        else:
            measured = self.measured

        evaluation_complete = self.evaluation_complete

        state = self.state.value

        next_cycle: int | None
        next_cycle = self.next_cycle

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cycle": cycle,
                "evaluation": evaluation,
                "measured": measured,
                "evaluation_complete": evaluation_complete,
                "state": state,
                "next_cycle": next_cycle,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cycle_evaluation import CycleEvaluation  # noqa: PLC0415

        d = dict(src_dict)
        cycle = d.pop("cycle")

        evaluation = d.pop("evaluation")

        def _parse_measured(data: object) -> CycleEvaluation | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                measured_type_0 = CycleEvaluation.from_dict(data)

                return measured_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CycleEvaluation | None, data)

        measured = _parse_measured(d.pop("measured"))

        evaluation_complete = d.pop("evaluation_complete")

        state = OptimizerState(d.pop("state"))

        def _parse_next_cycle(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        next_cycle = _parse_next_cycle(d.pop("next_cycle"))

        measurement_outcome = cls(
            cycle=cycle,
            evaluation=evaluation,
            measured=measured,
            evaluation_complete=evaluation_complete,
            state=state,
            next_cycle=next_cycle,
        )

        measurement_outcome.additional_properties = d
        return measurement_outcome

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
