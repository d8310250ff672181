from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="CycleEvaluation")


@_attrs_define
class CycleEvaluation:
    """
    Attributes:
        cycle_time_s (float):
        mean_sq_torque (list[float]):
        mean_sq_velocity (list[float]):
        predicted_temperature_c (list[float]): Predicted stabilized temperature per point [°C].
        constraint_k_s (list[float]): Thermal constraint per point, ∫(AΓ² + Bq̇²)dt − (T_max − γ − T_amb)·t_c [K·s].
        constraints (list[float]): The same scaled, (T_pred − T_max)/(T_max − γ − T_amb) [-].
    """

    cycle_time_s: float
    mean_sq_torque: list[float]
    mean_sq_velocity: list[float]
    predicted_temperature_c: list[float]
    constraint_k_s: list[float]
    constraints: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cycle_time_s = self.cycle_time_s

        mean_sq_torque = self.mean_sq_torque

        mean_sq_velocity = self.mean_sq_velocity

        predicted_temperature_c = self.predicted_temperature_c

        constraint_k_s = self.constraint_k_s

        constraints = self.constraints

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cycle_time_s": cycle_time_s,
                "mean_sq_torque": mean_sq_torque,
                "mean_sq_velocity": mean_sq_velocity,
                "predicted_temperature_c": predicted_temperature_c,
                "constraint_k_s": constraint_k_s,
                "constraints": constraints,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cycle_time_s = d.pop("cycle_time_s")

        mean_sq_torque = cast(list[float], d.pop("mean_sq_torque"))

        mean_sq_velocity = cast(list[float], d.pop("mean_sq_velocity"))

        predicted_temperature_c = cast(list[float], d.pop("predicted_temperature_c"))

        constraint_k_s = cast(list[float], d.pop("constraint_k_s"))

        constraints = cast(list[float], d.pop("constraints"))

        cycle_evaluation = cls(
            cycle_time_s=cycle_time_s,
            mean_sq_torque=mean_sq_torque,
            mean_sq_velocity=mean_sq_velocity,
            predicted_temperature_c=predicted_temperature_c,
            constraint_k_s=constraint_k_s,
            constraints=constraints,
        )

        cycle_evaluation.additional_properties = d
        return cycle_evaluation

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
