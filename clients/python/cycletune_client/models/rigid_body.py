from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.inertia import Inertia


T = TypeVar("T", bound="RigidBody")


@_attrs_define
class RigidBody:
    """
    Attributes:
        mass (float): Mass [kg].
        center_of_mass (list[float]): Centre of mass in the link (or flange) frame [m].
        inertia (Inertia): Inertia tensor about the centre of mass, in the link frame [kg·m²].
    """

    mass: float
    center_of_mass: list[float]
    inertia: Inertia

    def to_dict(self) -> dict[str, Any]:
        mass = self.mass

        center_of_mass = self.center_of_mass

        inertia = self.inertia.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "mass": mass,
                "center_of_mass": center_of_mass,
                "inertia": inertia,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.inertia import Inertia  # noqa: PLC0415

        d = dict(src_dict)
        mass = d.pop("mass")

        center_of_mass = cast(list[float], d.pop("center_of_mass"))

        inertia = Inertia.from_dict(d.pop("inertia"))

        rigid_body = cls(
            mass=mass,
            center_of_mass=center_of_mass,
            inertia=inertia,
        )

        return rigid_body
