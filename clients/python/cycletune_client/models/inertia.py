from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="Inertia")


@_attrs_define
class Inertia:
    """Inertia tensor about the centre of mass, in the link frame [kg·m²].

    Attributes:
        ixx (float):
        iyy (float):
        izz (float):
        ixy (float | Unset):  Default: 0.0.
        ixz (float | Unset):  Default: 0.0.
        iyz (float | Unset):  Default: 0.0.
    """

    ixx: float
    iyy: float
    izz: float
    ixy: float | Unset = 0.0
    ixz: float | Unset = 0.0
    iyz: float | Unset = 0.0

    def to_dict(self) -> dict[str, Any]:
        ixx = self.ixx

        iyy = self.iyy

        izz = self.izz

        ixy = self.ixy

        ixz = self.ixz

        iyz = self.iyz

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "ixx": ixx,
                "iyy": iyy,
                "izz": izz,
            }
        )
        if ixy is not UNSET:
            field_dict["ixy"] = ixy
        if ixz is not UNSET:
            field_dict["ixz"] = ixz
        if iyz is not UNSET:
            field_dict["iyz"] = iyz

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        ixx = d.pop("ixx")

        iyy = d.pop("iyy")

        izz = d.pop("izz")

        ixy = d.pop("ixy", UNSET)

        ixz = d.pop("ixz", UNSET)

        iyz = d.pop("iyz", UNSET)

        inertia = cls(
            ixx=ixx,
            iyy=iyy,
            izz=izz,
            ixy=ixy,
            ixz=ixz,
            iyz=iyz,
        )

        return inertia
