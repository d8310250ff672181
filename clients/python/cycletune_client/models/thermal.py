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
            a (list[float] | list[list[float]]): A, one row per point, one column per axis [K/(N·m)²]; or the per-axis
                shorthand, a
                flat list with one entry per axis: one point per axis, heated by that axis alone
                (the diagonal matrix).
            b (list[float] | list[list[float]]): B, one row per point, one column per axis [K/(rad/s)²]; or the per-axis
                shorthand,
                as for `a`.
            gamma (list[float]): Constant rise γ per point (brake coils) [K].
            ambient_temperature_c (float): Ambient temperature [°C].
            max_temperature_c (list[float]): Maximum authorized temperature per point [°C].
    """

    a: list[float] | list[list[float]]
    b: list[float] | list[list[float]]
    gamma: list[float]
    ambient_temperature_c: float
    max_temperature_c: list[float]

    def to_dict(self) -> dict[str, Any]:
        a: list[float] | list[list[float]]
        if isinstance(self.a, list):
            a = []
            for componentsschemas_thermal_matrix_item_data in self.a:
                componentsschemas_thermal_matrix_item = componentsschemas_thermal_matrix_item_data

                a.append(componentsschemas_thermal_matrix_item)

        else:
            a = self.a

        b: list[float] | list[list[float]]
        if isinstance(self.b, list):
            b = []
            for componentsschemas_thermal_matrix_item_data in self.b:
                componentsschemas_thermal_matrix_item = componentsschemas_thermal_matrix_item_data

                b.append(componentsschemas_thermal_matrix_item)

        else:
            b = self.b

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

        def _parse_a(data: object) -> list[float] | list[list[float]]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                a_type_0 = []
                _a_type_0 = data
                for componentsschemas_thermal_matrix_item_data in _a_type_0:
                    componentsschemas_thermal_matrix_item = cast(
                        list[float], componentsschemas_thermal_matrix_item_data
                    )

                    a_type_0.append(componentsschemas_thermal_matrix_item)

                return a_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            a_type_1 = cast(list[float], data)

            return a_type_1

        a = _parse_a(d.pop("a"))

        def _parse_b(data: object) -> list[float] | list[list[float]]:
            try:
                if not isinstance(data, list):
                    raise TypeError()
                b_type_0 = []
                _b_type_0 = data
                for componentsschemas_thermal_matrix_item_data in _b_type_0:
                    componentsschemas_thermal_matrix_item = cast(
                        list[float], componentsschemas_thermal_matrix_item_data
                    )

                    b_type_0.append(componentsschemas_thermal_matrix_item)

                return b_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, list):
                raise TypeError()
            b_type_1 = cast(list[float], data)

            return b_type_1

        b = _parse_b(d.pop("b"))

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
