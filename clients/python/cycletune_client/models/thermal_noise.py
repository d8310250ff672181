from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.thermal_noise_source import ThermalNoiseSource

T = TypeVar("T", bound="ThermalNoise")


@_attrs_define
class ThermalNoise:
    """The noise of one cycle's predicted stabilized temperature, as the session knows it.

    Attributes:
        source (ThermalNoiseSource):
        degrees_of_freedom (int): Degrees of freedom of the learnt figure, Σ(n − 1) over groups of repeated cycles.
        relative (list[float]): Learnt σ per point as a fraction of the duty part of the rise, T − T_amb − γ [-]; empty
            when told.
        told_k (list[float]): Told σ per point [K]; empty when learnt.
    """

    source: ThermalNoiseSource
    degrees_of_freedom: int
    relative: list[float]
    told_k: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        source = self.source.value

        degrees_of_freedom = self.degrees_of_freedom

        relative = self.relative

        told_k = self.told_k

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "source": source,
                "degrees_of_freedom": degrees_of_freedom,
                "relative": relative,
                "told_k": told_k,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        source = ThermalNoiseSource(d.pop("source"))

        degrees_of_freedom = d.pop("degrees_of_freedom")

        relative = cast(list[float], d.pop("relative"))

        told_k = cast(list[float], d.pop("told_k"))

        thermal_noise = cls(
            source=source,
            degrees_of_freedom=degrees_of_freedom,
            relative=relative,
            told_k=told_k,
        )

        thermal_noise.additional_properties = d
        return thermal_noise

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
