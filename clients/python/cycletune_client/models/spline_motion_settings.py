from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.spline_motion_settings_samples import SplineMotionSettingsSamples


T = TypeVar("T", bound="SplineMotionSettings")


@_attrs_define
class SplineMotionSettings:
    """An optimal spline motion, streamed as samples at the gateway's period.

    Attributes:
        kind (Literal['spline']):
        budget_k_s (float): Thermal budget of the motion [K·s].
        knots (list[float]):
        knot_times_s (list[float]):
        samples (SplineMotionSettingsSamples):
    """

    kind: Literal["spline"]
    budget_k_s: float
    knots: list[float]
    knot_times_s: list[float]
    samples: SplineMotionSettingsSamples
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        budget_k_s = self.budget_k_s

        knots = self.knots

        knot_times_s = self.knot_times_s

        samples = self.samples.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "budget_k_s": budget_k_s,
                "knots": knots,
                "knot_times_s": knot_times_s,
                "samples": samples,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.spline_motion_settings_samples import SplineMotionSettingsSamples  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["spline"], d.pop("kind"))
        if kind != "spline":
            raise ValueError(f"kind must match const 'spline', got '{kind}'")

        budget_k_s = d.pop("budget_k_s")

        knots = cast(list[float], d.pop("knots"))

        knot_times_s = cast(list[float], d.pop("knot_times_s"))

        samples = SplineMotionSettingsSamples.from_dict(d.pop("samples"))

        spline_motion_settings = cls(
            kind=kind,
            budget_k_s=budget_k_s,
            knots=knots,
            knot_times_s=knot_times_s,
            samples=samples,
        )

        spline_motion_settings.additional_properties = d
        return spline_motion_settings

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
