from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.joint_limits import JointLimits


T = TypeVar("T", bound="Axis")


@_attrs_define
class Axis:
    """
    Attributes:
        inertia (float): Inertia J seen at the joint, rotor through the gear included [kg·m²].
        viscous (float): Viscous friction F_v [N·m·s/rad].
        coulomb (float): Coulomb friction F_s [N·m].
        limits (JointLimits):
    """

    inertia: float
    viscous: float
    coulomb: float
    limits: JointLimits
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        inertia = self.inertia

        viscous = self.viscous

        coulomb = self.coulomb

        limits = self.limits.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "inertia": inertia,
                "viscous": viscous,
                "coulomb": coulomb,
                "limits": limits,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_limits import JointLimits  # noqa: PLC0415

        d = dict(src_dict)
        inertia = d.pop("inertia")

        viscous = d.pop("viscous")

        coulomb = d.pop("coulomb")

        limits = JointLimits.from_dict(d.pop("limits"))

        axis = cls(
            inertia=inertia,
            viscous=viscous,
            coulomb=coulomb,
            limits=limits,
        )

        axis.additional_properties = d
        return axis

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
