from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.joint_limit_binding import JointLimitBinding
    from ..models.motion_binding_settings import MotionBindingSettings
    from ..models.no_binding import NoBinding
    from ..models.thermal_limit_binding import ThermalLimitBinding
    from ..models.user_bound_binding import UserBoundBinding


T = TypeVar("T", bound="MotionBinding")


@_attrs_define
class MotionBinding:
    """What keeps one motion from running faster. `binding` is the first of its settings'
    bindings in the order thermal point, joint limit, user bound; `settings` gives each
    BANG-zero-BANG setting's own (absent for spline motions). A thermal point binds within
    2 % of its headroom of its limit, a scale within 1 % of its bound, a joint torque within
    1 % of its limit.

        Attributes:
            motion (int): Index of the motion in the task.
            binding (JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding): What keeps a motion, or one of
                its settings, from running faster, tagged by `kind`
                (a velocity setting the motion never reaches binds nothing).
            settings (MotionBindingSettings | Unset):
    """

    motion: int
    binding: JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding
    settings: MotionBindingSettings | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.joint_limit_binding import JointLimitBinding  # noqa: PLC0415
        from ..models.thermal_limit_binding import ThermalLimitBinding  # noqa: PLC0415
        from ..models.user_bound_binding import UserBoundBinding  # noqa: PLC0415

        motion = self.motion

        binding: dict[str, Any]
        if isinstance(self.binding, ThermalLimitBinding):
            binding = self.binding.to_dict()
        elif isinstance(self.binding, JointLimitBinding):
            binding = self.binding.to_dict()
        elif isinstance(self.binding, UserBoundBinding):
            binding = self.binding.to_dict()
        else:
            binding = self.binding.to_dict()

        settings: dict[str, Any] | Unset = UNSET
        if not isinstance(self.settings, Unset):
            settings = self.settings.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "motion": motion,
                "binding": binding,
            }
        )
        if settings is not UNSET:
            field_dict["settings"] = settings

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_limit_binding import JointLimitBinding  # noqa: PLC0415
        from ..models.motion_binding_settings import MotionBindingSettings  # noqa: PLC0415
        from ..models.no_binding import NoBinding  # noqa: PLC0415
        from ..models.thermal_limit_binding import ThermalLimitBinding  # noqa: PLC0415
        from ..models.user_bound_binding import UserBoundBinding  # noqa: PLC0415

        d = dict(src_dict)
        motion = d.pop("motion")

        def _parse_binding(data: object) -> JointLimitBinding | NoBinding | ThermalLimitBinding | UserBoundBinding:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_0 = ThermalLimitBinding.from_dict(data)

                return componentsschemas_binding_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_1 = JointLimitBinding.from_dict(data)

                return componentsschemas_binding_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_binding_type_2 = UserBoundBinding.from_dict(data)

                return componentsschemas_binding_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_binding_type_3 = NoBinding.from_dict(data)

            return componentsschemas_binding_type_3

        binding = _parse_binding(d.pop("binding"))

        _settings = d.pop("settings", UNSET)
        settings: MotionBindingSettings | Unset
        if isinstance(_settings, Unset):
            settings = UNSET
        else:
            settings = MotionBindingSettings.from_dict(_settings)

        motion_binding = cls(
            motion=motion,
            binding=binding,
            settings=settings,
        )

        motion_binding.additional_properties = d
        return motion_binding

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
