from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="Thermal")


@_attrs_define
class Thermal:
    """Thermal model: for each representative point j (a motor winding, a gearbox),
    the stabilized temperature is T_amb + Σ_k A_jk·I_k + B_jk·V_k + γ_j, with I_k the mean
    over the cycle of the squared torque of axis k and V_k the mean squared velocity.
    Each point needs a budget: T_max,j > T_amb + γ_j.

        Attributes:
            a (list[list[float]]): A, one row per point, one column per axis [K/(N·m)²].
            b (list[list[float]]): B, one row per point, one column per axis [K/(rad/s)²].
            gamma (list[float]): Constant rise γ per point (brake coils) [K].
            ambient_temperature_c (float): Ambient temperature [°C].
            max_temperature_c (list[float]): Maximum authorized temperature per point [°C].
    """

    a: list[list[float]]
    b: list[list[float]]
    gamma: list[float]
    ambient_temperature_c: float
    max_temperature_c: list[float]

    def to_dict(self) -> dict[str, Any]:
        a = []
        for a_item_data in self.a:
            a_item = a_item_data

            a.append(a_item)

        b = []
        for b_item_data in self.b:
            b_item = b_item_data

            b.append(b_item)

        gamma = self.gamma

        ambient_temperature_c = self.ambient_temperature_c

        max_temperature_c = self.max_temperature_c

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "a": a,
                "b": b,
                "gamma": gamma,
                "ambient_temperature_c": ambient_temperature_c,
                "max_temperature_c": max_temperature_c,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        a = []
        _a = d.pop("a")
        for a_item_data in _a:
            a_item = cast(list[float], a_item_data)

            a.append(a_item)

        b = []
        _b = d.pop("b")
        for b_item_data in _b:
            b_item = cast(list[float], b_item_data)

            b.append(b_item)

        gamma = cast(list[float], d.pop("gamma"))

        ambient_temperature_c = d.pop("ambient_temperature_c")

        max_temperature_c = cast(list[float], d.pop("max_temperature_c"))

        thermal = cls(
            a=a,
            b=b,
            gamma=gamma,
            ambient_temperature_c=ambient_temperature_c,
            max_temperature_c=max_temperature_c,
        )

        return thermal
