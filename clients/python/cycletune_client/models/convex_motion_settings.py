from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.joint_samples import JointSamples


T = TypeVar("T", bound="ConvexMotionSettings")


@_attrs_define
class ConvexMotionSettings:
    """A time-optimal motion of the convex generator (constant path acceleration between grid
    abscissae, exact between them), streamed as samples at the gateway's period.

        Attributes:
            kind (Literal['convex']):
            budget_k_s (float): Thermal budget of the motion [K·s].
            abscissae (list[float]): Grid abscissae s_i from 0 to 1 [-].
            times_s (list[float]): Times at which the grid abscissae are reached, from the motion's start [s].
            samples (JointSamples): Joint positions and velocities of a motion every `period_s` from its start, the last
                sample at its end, whatever the law: present only when `next` is asked for them with
                `sample_period_s`.
    """

    kind: Literal["convex"]
    budget_k_s: float
    abscissae: list[float]
    times_s: list[float]
    samples: JointSamples
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        budget_k_s = self.budget_k_s

        abscissae = self.abscissae

        times_s = self.times_s

        samples = self.samples.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "budget_k_s": budget_k_s,
                "abscissae": abscissae,
                "times_s": times_s,
                "samples": samples,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_samples import JointSamples  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["convex"], d.pop("kind"))
        if kind != "convex":
            raise ValueError(f"kind must match const 'convex', got '{kind}'")

        budget_k_s = d.pop("budget_k_s")

        abscissae = cast(list[float], d.pop("abscissae"))

        times_s = cast(list[float], d.pop("times_s"))

        samples = JointSamples.from_dict(d.pop("samples"))

        convex_motion_settings = cls(
            kind=kind,
            budget_k_s=budget_k_s,
            abscissae=abscissae,
            times_s=times_s,
            samples=samples,
        )

        convex_motion_settings.additional_properties = d
        return convex_motion_settings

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
