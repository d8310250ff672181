from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.cycle_motion import CycleMotion
    from ..models.motion_binding import MotionBinding


T = TypeVar("T", bound="SessionResult")


@_attrs_define
class SessionResult:
    """
    Attributes:
        is_final (bool): Whether the session has ended; else the best so far.
        evaluation (int):
        parameters (list[float]):
        cycle_time_s (float): Mean measured cycle time [s].
        nominal_cycle_time_s (float): Measured cycle time of the nominal settings [s].
        gain (float): 1 − cycle_time_s/nominal_cycle_time_s [-].
        predicted_temperature_c (list[float]):
        max_temperature_c (list[float]):
        constraints (list[float]):
        motions (list[CycleMotion]):
        limited_by (list[MotionBinding] | Unset): Per motion, what keeps it from running faster.
        measurements (int | Unset): Fresh cycles the result was confirmed on (the nominal's own cycles for the nominal).
        temperature_std_k (list[float] | Unset): Standard deviation of one cycle's predicted temperature per point at
            the result [K].
        upper_bound_c (list[float] | Unset): Upper confidence bound of the mean stabilized temperature per point [°C],
            at most T_max.
        confidence (float | Unset): Confidence level of the bound [-].
    """

    is_final: bool
    evaluation: int
    parameters: list[float]
    cycle_time_s: float
    nominal_cycle_time_s: float
    gain: float
    predicted_temperature_c: list[float]
    max_temperature_c: list[float]
    constraints: list[float]
    motions: list[CycleMotion]
    limited_by: list[MotionBinding] | Unset = UNSET
    measurements: int | Unset = UNSET
    temperature_std_k: list[float] | Unset = UNSET
    upper_bound_c: list[float] | Unset = UNSET
    confidence: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        is_final = self.is_final

        evaluation = self.evaluation

        parameters = self.parameters

        cycle_time_s = self.cycle_time_s

        nominal_cycle_time_s = self.nominal_cycle_time_s

        gain = self.gain

        predicted_temperature_c = self.predicted_temperature_c

        max_temperature_c = self.max_temperature_c

        constraints = self.constraints

        motions = []
        for motions_item_data in self.motions:
            motions_item = motions_item_data.to_dict()
            motions.append(motions_item)

        limited_by: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.limited_by, Unset):
            limited_by = []
            for limited_by_item_data in self.limited_by:
                limited_by_item = limited_by_item_data.to_dict()
                limited_by.append(limited_by_item)

        measurements = self.measurements

        temperature_std_k: list[float] | Unset = UNSET
        if not isinstance(self.temperature_std_k, Unset):
            temperature_std_k = self.temperature_std_k

        upper_bound_c: list[float] | Unset = UNSET
        if not isinstance(self.upper_bound_c, Unset):
            upper_bound_c = self.upper_bound_c

        confidence = self.confidence

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "is_final": is_final,
                "evaluation": evaluation,
                "parameters": parameters,
                "cycle_time_s": cycle_time_s,
                "nominal_cycle_time_s": nominal_cycle_time_s,
                "gain": gain,
                "predicted_temperature_c": predicted_temperature_c,
                "max_temperature_c": max_temperature_c,
                "constraints": constraints,
                "motions": motions,
            }
        )
        if limited_by is not UNSET:
            field_dict["limited_by"] = limited_by
        if measurements is not UNSET:
            field_dict["measurements"] = measurements
        if temperature_std_k is not UNSET:
            field_dict["temperature_std_k"] = temperature_std_k
        if upper_bound_c is not UNSET:
            field_dict["upper_bound_c"] = upper_bound_c
        if confidence is not UNSET:
            field_dict["confidence"] = confidence

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cycle_motion import CycleMotion  # noqa: PLC0415
        from ..models.motion_binding import MotionBinding  # noqa: PLC0415

        d = dict(src_dict)
        is_final = d.pop("is_final")

        evaluation = d.pop("evaluation")

        parameters = cast(list[float], d.pop("parameters"))

        cycle_time_s = d.pop("cycle_time_s")

        nominal_cycle_time_s = d.pop("nominal_cycle_time_s")

        gain = d.pop("gain")

        predicted_temperature_c = cast(list[float], d.pop("predicted_temperature_c"))

        max_temperature_c = cast(list[float], d.pop("max_temperature_c"))

        constraints = cast(list[float], d.pop("constraints"))

        motions = []
        _motions = d.pop("motions")
        for motions_item_data in _motions:
            motions_item = CycleMotion.from_dict(motions_item_data)

            motions.append(motions_item)

        _limited_by = d.pop("limited_by", UNSET)
        limited_by: list[MotionBinding] | Unset = UNSET
        if _limited_by is not UNSET:
            limited_by = []
            for limited_by_item_data in _limited_by:
                limited_by_item = MotionBinding.from_dict(limited_by_item_data)

                limited_by.append(limited_by_item)

        measurements = d.pop("measurements", UNSET)

        temperature_std_k = cast(list[float], d.pop("temperature_std_k", UNSET))

        upper_bound_c = cast(list[float], d.pop("upper_bound_c", UNSET))

        confidence = d.pop("confidence", UNSET)

        session_result = cls(
            is_final=is_final,
            evaluation=evaluation,
            parameters=parameters,
            cycle_time_s=cycle_time_s,
            nominal_cycle_time_s=nominal_cycle_time_s,
            gain=gain,
            predicted_temperature_c=predicted_temperature_c,
            max_temperature_c=max_temperature_c,
            constraints=constraints,
            motions=motions,
            limited_by=limited_by,
            measurements=measurements,
            temperature_std_k=temperature_std_k,
            upper_bound_c=upper_bound_c,
            confidence=confidence,
        )

        session_result.additional_properties = d
        return session_result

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
