from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.profile_joint_limits_mode import ProfileJointLimitsMode

if TYPE_CHECKING:
    from ..models.limit_excess import LimitExcess


T = TypeVar("T", bound="ProfileJointLimits")


@_attrs_define
class ProfileJointLimits:
    """
    Attributes:
        mode (ProfileJointLimitsMode):
        exceeded (list[LimitExcess]): Every joint limit the profile exceeds (empty when enforced).
    """

    mode: ProfileJointLimitsMode
    exceeded: list[LimitExcess]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        mode = self.mode.value

        exceeded = []
        for exceeded_item_data in self.exceeded:
            exceeded_item = exceeded_item_data.to_dict()
            exceeded.append(exceeded_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "mode": mode,
                "exceeded": exceeded,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.limit_excess import LimitExcess  # noqa: PLC0415

        d = dict(src_dict)
        mode = ProfileJointLimitsMode(d.pop("mode"))

        exceeded = []
        _exceeded = d.pop("exceeded")
        for exceeded_item_data in _exceeded:
            exceeded_item = LimitExcess.from_dict(exceeded_item_data)

            exceeded.append(exceeded_item)

        profile_joint_limits = cls(
            mode=mode,
            exceeded=exceeded,
        )

        profile_joint_limits.additional_properties = d
        return profile_joint_limits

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
