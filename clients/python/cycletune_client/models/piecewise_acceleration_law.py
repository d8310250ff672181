from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="PiecewiseAccelerationLaw")


@_attrs_define
class PiecewiseAccelerationLaw:
    """Constant path acceleration a_i between grid abscissae s_i: on [t_i, t_{i+1}],
    τ = t − t_i, λ = s_i + v_iτ + a_iτ²/2, λ̇ = v_i + a_iτ, λ̈ = a_i.

        Attributes:
            kind (Literal['piecewise_acceleration']):
            abscissae (list[float]): Grid abscissae s_i, from 0 to 1 [-].
            speeds (list[float]): Path speeds v_i at the abscissae, 0 at both ends [1/s].
            accelerations (list[float]): Path acceleration a_i of each interval [1/s²].
            times (list[float]): Times t_i at the abscissae [s].
    """

    kind: Literal["piecewise_acceleration"]
    abscissae: list[float]
    speeds: list[float]
    accelerations: list[float]
    times: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        abscissae = self.abscissae

        speeds = self.speeds

        accelerations = self.accelerations

        times = self.times

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "abscissae": abscissae,
                "speeds": speeds,
                "accelerations": accelerations,
                "times": times,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["piecewise_acceleration"], d.pop("kind"))
        if kind != "piecewise_acceleration":
            raise ValueError(f"kind must match const 'piecewise_acceleration', got '{kind}'")

        abscissae = cast(list[float], d.pop("abscissae"))

        speeds = cast(list[float], d.pop("speeds"))

        accelerations = cast(list[float], d.pop("accelerations"))

        times = cast(list[float], d.pop("times"))

        piecewise_acceleration_law = cls(
            kind=kind,
            abscissae=abscissae,
            speeds=speeds,
            accelerations=accelerations,
            times=times,
        )

        piecewise_acceleration_law.additional_properties = d
        return piecewise_acceleration_law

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
