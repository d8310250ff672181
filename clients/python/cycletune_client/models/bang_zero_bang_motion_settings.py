from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.bang_zero_bang_motion_settings_joint import BangZeroBangMotionSettingsJoint
    from ..models.bang_zero_bang_motion_settings_path import BangZeroBangMotionSettingsPath
    from ..models.cycle_percentages import CyclePercentages


T = TypeVar("T", bound="BangZeroBangMotionSettings")


@_attrs_define
class BangZeroBangMotionSettings:
    """A BANG-zero-BANG motion from the controller's own generator.

    Attributes:
        kind (Literal['bang_zero_bang']):
        percent_of_limits (CyclePercentages):
        percent_of_nominal (CyclePercentages):
        path (BangZeroBangMotionSettingsPath): The same limits along the path abscissa [1/s, 1/s²].
        joint (BangZeroBangMotionSettingsJoint): The same limits per joint [rad/s, rad/s²].
    """

    kind: Literal["bang_zero_bang"]
    percent_of_limits: CyclePercentages
    percent_of_nominal: CyclePercentages
    path: BangZeroBangMotionSettingsPath
    joint: BangZeroBangMotionSettingsJoint
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        percent_of_limits = self.percent_of_limits.to_dict()

        percent_of_nominal = self.percent_of_nominal.to_dict()

        path = self.path.to_dict()

        joint = self.joint.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "percent_of_limits": percent_of_limits,
                "percent_of_nominal": percent_of_nominal,
                "path": path,
                "joint": joint,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bang_zero_bang_motion_settings_joint import BangZeroBangMotionSettingsJoint  # noqa: PLC0415
        from ..models.bang_zero_bang_motion_settings_path import BangZeroBangMotionSettingsPath  # noqa: PLC0415
        from ..models.cycle_percentages import CyclePercentages  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["bang_zero_bang"], d.pop("kind"))
        if kind != "bang_zero_bang":
            raise ValueError(f"kind must match const 'bang_zero_bang', got '{kind}'")

        percent_of_limits = CyclePercentages.from_dict(d.pop("percent_of_limits"))

        percent_of_nominal = CyclePercentages.from_dict(d.pop("percent_of_nominal"))

        path = BangZeroBangMotionSettingsPath.from_dict(d.pop("path"))

        joint = BangZeroBangMotionSettingsJoint.from_dict(d.pop("joint"))

        bang_zero_bang_motion_settings = cls(
            kind=kind,
            percent_of_limits=percent_of_limits,
            percent_of_nominal=percent_of_nominal,
            path=path,
            joint=joint,
        )

        bang_zero_bang_motion_settings.additional_properties = d
        return bang_zero_bang_motion_settings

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
