from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

T = TypeVar("T", bound="SplineLaw")


@_attrs_define
class SplineLaw:
    """
    Attributes:
        kind (Literal['spline']):
        knots (list[float]): Abscissae Λ_i, from 0 to 1 [-].
        intervals (list[float]): Interval lengths h_j [s].
        start_speed (float): Path speed at the start [1/s].
        end_speed (float): Path speed at the end [1/s].
        knot_accelerations (list[float]): λ̈ at the knots [1/s²].
        times (list[float]): Knot times t_i [s].
    """

    kind: Literal["spline"]
    knots: list[float]
    intervals: list[float]
    start_speed: float
    end_speed: float
    knot_accelerations: list[float]
    times: list[float]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        knots = self.knots

        intervals = self.intervals

        start_speed = self.start_speed

        end_speed = self.end_speed

        knot_accelerations = self.knot_accelerations

        times = self.times

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "knots": knots,
                "intervals": intervals,
                "start_speed": start_speed,
                "end_speed": end_speed,
                "knot_accelerations": knot_accelerations,
                "times": times,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["spline"], d.pop("kind"))
        if kind != "spline":
            raise ValueError(f"kind must match const 'spline', got '{kind}'")

        knots = cast(list[float], d.pop("knots"))

        intervals = cast(list[float], d.pop("intervals"))

        start_speed = d.pop("start_speed")

        end_speed = d.pop("end_speed")

        knot_accelerations = cast(list[float], d.pop("knot_accelerations"))

        times = cast(list[float], d.pop("times"))

        spline_law = cls(
            kind=kind,
            knots=knots,
            intervals=intervals,
            start_speed=start_speed,
            end_speed=end_speed,
            knot_accelerations=knot_accelerations,
            times=times,
        )

        spline_law.additional_properties = d
        return spline_law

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
