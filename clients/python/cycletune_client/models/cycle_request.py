from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.cycle_purpose import CyclePurpose

if TYPE_CHECKING:
    from ..models.cycle_motion import CycleMotion


T = TypeVar("T", bound="CycleRequest")


@_attrs_define
class CycleRequest:
    """The cycle the cell must run; its measurement must carry `cycle`.

    Attributes:
        cycle (int): Cycle number k.
        evaluation (int): Evaluation (history row) this cycle belongs to.
        sample (int): Which of the evaluation's repeated cycles this is, from 0.
        purpose (CyclePurpose):
        parameters (list[float]): Multiples of nominal (a, v, d per motion) or scaled thermal budgets (one per motion)
            [-].
        motions (list[CycleMotion]):
        predicted_cycle_time_s (float): Model-predicted cycle time, without unmodelled waits [s].
    """

    cycle: int
    evaluation: int
    sample: int
    purpose: CyclePurpose
    parameters: list[float]
    motions: list[CycleMotion]
    predicted_cycle_time_s: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cycle = self.cycle

        evaluation = self.evaluation

        sample = self.sample

        purpose = self.purpose.value

        parameters = self.parameters

        motions = []
        for motions_item_data in self.motions:
            motions_item = motions_item_data.to_dict()
            motions.append(motions_item)

        predicted_cycle_time_s = self.predicted_cycle_time_s

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cycle": cycle,
                "evaluation": evaluation,
                "sample": sample,
                "purpose": purpose,
                "parameters": parameters,
                "motions": motions,
                "predicted_cycle_time_s": predicted_cycle_time_s,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cycle_motion import CycleMotion  # noqa: PLC0415

        d = dict(src_dict)
        cycle = d.pop("cycle")

        evaluation = d.pop("evaluation")

        sample = d.pop("sample")

        purpose = CyclePurpose(d.pop("purpose"))

        parameters = cast(list[float], d.pop("parameters"))

        motions = []
        _motions = d.pop("motions")
        for motions_item_data in _motions:
            motions_item = CycleMotion.from_dict(motions_item_data)

            motions.append(motions_item)

        predicted_cycle_time_s = d.pop("predicted_cycle_time_s")

        cycle_request = cls(
            cycle=cycle,
            evaluation=evaluation,
            sample=sample,
            purpose=purpose,
            parameters=parameters,
            motions=motions,
            predicted_cycle_time_s=predicted_cycle_time_s,
        )

        cycle_request.additional_properties = d
        return cycle_request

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
