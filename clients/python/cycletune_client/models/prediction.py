from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="Prediction")


@_attrs_define
class Prediction:
    """
    Attributes:
        cell_id (int):
        mean_sq_torque (list[float]):
        mean_sq_velocity (list[float]):
        duration (float | None): Cycle time [s].
        stabilized_temperature_c (list[float]):
        max_temperature_c (list[float]):
        margin_k (list[float]): T_max − stabilized temperature per point [K].
        constraint (list[float] | None): Eq. (7) per point, −margin·t_c [K·s].
        limiting_point (int):
        within_limits (bool):
    """

    cell_id: int
    mean_sq_torque: list[float]
    mean_sq_velocity: list[float]
    duration: float | None
    stabilized_temperature_c: list[float]
    max_temperature_c: list[float]
    margin_k: list[float]
    constraint: list[float] | None
    limiting_point: int
    within_limits: bool
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cell_id = self.cell_id

        mean_sq_torque = self.mean_sq_torque

        mean_sq_velocity = self.mean_sq_velocity

        duration: float | None
        duration = self.duration

        stabilized_temperature_c = self.stabilized_temperature_c

        max_temperature_c = self.max_temperature_c

        margin_k = self.margin_k

        constraint: list[float] | None
        if isinstance(self.constraint, list):
            constraint = self.constraint

        else:
            constraint = self.constraint

        limiting_point = self.limiting_point

        within_limits = self.within_limits

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cell_id": cell_id,
                "mean_sq_torque": mean_sq_torque,
                "mean_sq_velocity": mean_sq_velocity,
                "duration": duration,
                "stabilized_temperature_c": stabilized_temperature_c,
                "max_temperature_c": max_temperature_c,
                "margin_k": margin_k,
                "constraint": constraint,
                "limiting_point": limiting_point,
                "within_limits": within_limits,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cell_id = d.pop("cell_id")

        mean_sq_torque = cast(list[float], d.pop("mean_sq_torque"))

        mean_sq_velocity = cast(list[float], d.pop("mean_sq_velocity"))

        def _parse_duration(data: object) -> float | None:
            if data is None:
                return data
            return cast(float | None, data)

        duration = _parse_duration(d.pop("duration"))

        stabilized_temperature_c = cast(list[float], d.pop("stabilized_temperature_c"))

        max_temperature_c = cast(list[float], d.pop("max_temperature_c"))

        margin_k = cast(list[float], d.pop("margin_k"))

        def _parse_constraint(data: object) -> list[float] | None:
            if data is None:
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                constraint_type_0 = cast(list[float], data)

                return constraint_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None, data)

        constraint = _parse_constraint(d.pop("constraint"))

        limiting_point = d.pop("limiting_point")

        within_limits = d.pop("within_limits")

        prediction = cls(
            cell_id=cell_id,
            mean_sq_torque=mean_sq_torque,
            mean_sq_velocity=mean_sq_velocity,
            duration=duration,
            stabilized_temperature_c=stabilized_temperature_c,
            max_temperature_c=max_temperature_c,
            margin_k=margin_k,
            constraint=constraint,
            limiting_point=limiting_point,
            within_limits=within_limits,
        )

        prediction.additional_properties = d
        return prediction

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
