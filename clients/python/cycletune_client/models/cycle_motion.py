from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.analytic_law import AnalyticLaw
    from ..models.bang_zero_bang_law import BangZeroBangLaw
    from ..models.bang_zero_bang_motion_settings import BangZeroBangMotionSettings
    from ..models.convex_motion_settings import ConvexMotionSettings
    from ..models.joint_samples import JointSamples
    from ..models.piecewise_acceleration_law import PiecewiseAccelerationLaw
    from ..models.spline_law import SplineLaw
    from ..models.spline_motion_settings import SplineMotionSettings


T = TypeVar("T", bound="CycleMotion")


@_attrs_define
class CycleMotion:
    """
    Attributes:
        motion (int): Index of the motion in the task.
        start (list[float]): Joint positions at the start [rad].
        end (list[float]): Joint positions at the end [rad].
        dwell_s (float): Dwell at the end, from the task [s].
        duration_s (float): Duration of the motion predicted by the model [s].
        law (AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw): The time law λ(t) ∈ [0, 1] along the
            path, tagged by `kind`: BANG-zero-BANG phases, the
            analytic optimum's rate, the spline's knots and intervals, or the grid of the convex
            generator.
        settings (BangZeroBangMotionSettings | ConvexMotionSettings | SplineMotionSettings): What the controller runs,
            tagged by `kind`.
        samples (JointSamples | Unset): Joint positions and velocities of a motion every `period_s` from its start, the
            last
            sample at its end, whatever the law: present only when `next` is asked for them with
            `sample_period_s`.
    """

    motion: int
    start: list[float]
    end: list[float]
    dwell_s: float
    duration_s: float
    law: AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw
    settings: BangZeroBangMotionSettings | ConvexMotionSettings | SplineMotionSettings
    samples: JointSamples | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.analytic_law import AnalyticLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_law import BangZeroBangLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_motion_settings import BangZeroBangMotionSettings  # noqa: PLC0415
        from ..models.spline_law import SplineLaw  # noqa: PLC0415
        from ..models.spline_motion_settings import SplineMotionSettings  # noqa: PLC0415

        motion = self.motion

        start = self.start

        end = self.end

        dwell_s = self.dwell_s

        duration_s = self.duration_s

        law: dict[str, Any]
        if isinstance(self.law, BangZeroBangLaw):
            law = self.law.to_dict()
        elif isinstance(self.law, AnalyticLaw):
            law = self.law.to_dict()
        elif isinstance(self.law, SplineLaw):
            law = self.law.to_dict()
        else:
            law = self.law.to_dict()

        settings: dict[str, Any]
        if isinstance(self.settings, BangZeroBangMotionSettings):
            settings = self.settings.to_dict()
        elif isinstance(self.settings, SplineMotionSettings):
            settings = self.settings.to_dict()
        else:
            settings = self.settings.to_dict()

        samples: dict[str, Any] | Unset = UNSET
        if not isinstance(self.samples, Unset):
            samples = self.samples.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "motion": motion,
                "start": start,
                "end": end,
                "dwell_s": dwell_s,
                "duration_s": duration_s,
                "law": law,
                "settings": settings,
            }
        )
        if samples is not UNSET:
            field_dict["samples"] = samples

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.analytic_law import AnalyticLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_law import BangZeroBangLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_motion_settings import BangZeroBangMotionSettings  # noqa: PLC0415
        from ..models.convex_motion_settings import ConvexMotionSettings  # noqa: PLC0415
        from ..models.joint_samples import JointSamples  # noqa: PLC0415
        from ..models.piecewise_acceleration_law import PiecewiseAccelerationLaw  # noqa: PLC0415
        from ..models.spline_law import SplineLaw  # noqa: PLC0415
        from ..models.spline_motion_settings import SplineMotionSettings  # noqa: PLC0415

        d = dict(src_dict)
        motion = d.pop("motion")

        start = cast(list[float], d.pop("start"))

        end = cast(list[float], d.pop("end"))

        dwell_s = d.pop("dwell_s")

        duration_s = d.pop("duration_s")

        def _parse_law(data: object) -> AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_0 = BangZeroBangLaw.from_dict(data)

                return componentsschemas_time_law_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_1 = AnalyticLaw.from_dict(data)

                return componentsschemas_time_law_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_2 = SplineLaw.from_dict(data)

                return componentsschemas_time_law_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_time_law_type_3 = PiecewiseAccelerationLaw.from_dict(data)

            return componentsschemas_time_law_type_3

        law = _parse_law(d.pop("law"))

        def _parse_settings(data: object) -> BangZeroBangMotionSettings | ConvexMotionSettings | SplineMotionSettings:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_motion_settings_type_0 = BangZeroBangMotionSettings.from_dict(data)

                return componentsschemas_motion_settings_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_motion_settings_type_1 = SplineMotionSettings.from_dict(data)

                return componentsschemas_motion_settings_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_motion_settings_type_2 = ConvexMotionSettings.from_dict(data)

            return componentsschemas_motion_settings_type_2

        settings = _parse_settings(d.pop("settings"))

        _samples = d.pop("samples", UNSET)
        samples: JointSamples | Unset
        if isinstance(_samples, Unset):
            samples = UNSET
        else:
            samples = JointSamples.from_dict(_samples)

        cycle_motion = cls(
            motion=motion,
            start=start,
            end=end,
            dwell_s=dwell_s,
            duration_s=duration_s,
            law=law,
            settings=settings,
            samples=samples,
        )

        cycle_motion.additional_properties = d
        return cycle_motion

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
