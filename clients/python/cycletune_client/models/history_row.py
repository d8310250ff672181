from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.cycle_purpose import CyclePurpose
from ..types import UNSET, Unset

T = TypeVar("T", bound="HistoryRow")


@_attrs_define
class HistoryRow:
    """
    Attributes:
        evaluation (int):
        purpose (CyclePurpose):
        parameters (list[float]):
        cycles (list[int]): Cycle numbers measured for this evaluation, aborted ones included.
        constraints (list[float]):
        predicted_temperature_c (list[float]):
        feasible (bool):
        failed (bool):
        cycle_time_s (float | None | Unset): Mean measured cycle time [s]; null while incomplete or failed.
        generation_error (None | str | Unset):
        outer_iteration (int | None | Unset):
        upper_bound_c (list[float] | Unset): Upper bound of the mean stabilized temperature per point the evaluation was
            judged on [°C] (the confirmation bound for nominal and confirmation rows, the screening bound otherwise).
        confirms (int | None | Unset): For a confirmation row, the evaluation it repeats.
        confirmed (bool | None | Unset): Whether fresh cycles confirmed the cycle within the limits; null when not
            tried.
    """

    evaluation: int
    purpose: CyclePurpose
    parameters: list[float]
    cycles: list[int]
    constraints: list[float]
    predicted_temperature_c: list[float]
    feasible: bool
    failed: bool
    cycle_time_s: float | None | Unset = UNSET
    generation_error: None | str | Unset = UNSET
    outer_iteration: int | None | Unset = UNSET
    upper_bound_c: list[float] | Unset = UNSET
    confirms: int | None | Unset = UNSET
    confirmed: bool | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        evaluation = self.evaluation

        purpose = self.purpose.value

        parameters = self.parameters

        cycles = self.cycles

        constraints = self.constraints

        predicted_temperature_c = self.predicted_temperature_c

        feasible = self.feasible

        failed = self.failed

        cycle_time_s: float | None | Unset
        if isinstance(self.cycle_time_s, Unset):
            cycle_time_s = UNSET
        else:
            cycle_time_s = self.cycle_time_s

        generation_error: None | str | Unset
        if isinstance(self.generation_error, Unset):
            generation_error = UNSET
        else:
            generation_error = self.generation_error

        outer_iteration: int | None | Unset
        if isinstance(self.outer_iteration, Unset):
            outer_iteration = UNSET
        else:
            outer_iteration = self.outer_iteration

        upper_bound_c: list[float] | Unset = UNSET
        if not isinstance(self.upper_bound_c, Unset):
            upper_bound_c = self.upper_bound_c

        confirms: int | None | Unset
        if isinstance(self.confirms, Unset):
            confirms = UNSET
        else:
            confirms = self.confirms

        confirmed: bool | None | Unset
        if isinstance(self.confirmed, Unset):
            confirmed = UNSET
        else:
            confirmed = self.confirmed

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "evaluation": evaluation,
                "purpose": purpose,
                "parameters": parameters,
                "cycles": cycles,
                "constraints": constraints,
                "predicted_temperature_c": predicted_temperature_c,
                "feasible": feasible,
                "failed": failed,
            }
        )
        if cycle_time_s is not UNSET:
            field_dict["cycle_time_s"] = cycle_time_s
        if generation_error is not UNSET:
            field_dict["generation_error"] = generation_error
        if outer_iteration is not UNSET:
            field_dict["outer_iteration"] = outer_iteration
        if upper_bound_c is not UNSET:
            field_dict["upper_bound_c"] = upper_bound_c
        if confirms is not UNSET:
            field_dict["confirms"] = confirms
        if confirmed is not UNSET:
            field_dict["confirmed"] = confirmed

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        evaluation = d.pop("evaluation")

        purpose = CyclePurpose(d.pop("purpose"))

        parameters = cast(list[float], d.pop("parameters"))

        cycles = cast(list[int], d.pop("cycles"))

        constraints = cast(list[float], d.pop("constraints"))

        predicted_temperature_c = cast(list[float], d.pop("predicted_temperature_c"))

        feasible = d.pop("feasible")

        failed = d.pop("failed")

        def _parse_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        cycle_time_s = _parse_cycle_time_s(d.pop("cycle_time_s", UNSET))

        def _parse_generation_error(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        generation_error = _parse_generation_error(d.pop("generation_error", UNSET))

        def _parse_outer_iteration(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        outer_iteration = _parse_outer_iteration(d.pop("outer_iteration", UNSET))

        upper_bound_c = cast(list[float], d.pop("upper_bound_c", UNSET))

        def _parse_confirms(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        confirms = _parse_confirms(d.pop("confirms", UNSET))

        def _parse_confirmed(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        confirmed = _parse_confirmed(d.pop("confirmed", UNSET))

        history_row = cls(
            evaluation=evaluation,
            purpose=purpose,
            parameters=parameters,
            cycles=cycles,
            constraints=constraints,
            predicted_temperature_c=predicted_temperature_c,
            feasible=feasible,
            failed=failed,
            cycle_time_s=cycle_time_s,
            generation_error=generation_error,
            outer_iteration=outer_iteration,
            upper_bound_c=upper_bound_c,
            confirms=confirms,
            confirmed=confirmed,
        )

        history_row.additional_properties = d
        return history_row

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
