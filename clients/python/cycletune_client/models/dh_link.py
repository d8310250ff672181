from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.joint_limits import JointLimits
    from ..models.rigid_body import RigidBody


T = TypeVar("T", bound="DhLink")


@_attrs_define
class DhLink:
    """
    Attributes:
        a (float): Link length [m].
        alpha (float): Link twist [rad].
        d (float): Link offset [m].
        body (None | RigidBody):
        limits (JointLimits):
        offset (float | Unset): Joint angle offset, θ = q + offset [rad]. Default: 0.0.
        rotor_inertia (float | Unset): Rotor inertia, motor side [kg·m²]. Default: 0.0.
        gear_ratio (float | Unset): Motor speed / joint speed [-]. Default: 1.0.
        viscous (float | Unset): Viscous friction, joint side [N·m·s/rad]. Default: 0.0.
        coulomb (float | Unset): Coulomb friction, joint side [N·m]. Default: 0.0.
    """

    a: float
    alpha: float
    d: float
    body: None | RigidBody
    limits: JointLimits
    offset: float | Unset = 0.0
    rotor_inertia: float | Unset = 0.0
    gear_ratio: float | Unset = 1.0
    viscous: float | Unset = 0.0
    coulomb: float | Unset = 0.0

    def to_dict(self) -> dict[str, Any]:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        a = self.a

        alpha = self.alpha

        d = self.d

        body: dict[str, Any] | None
        if isinstance(self.body, RigidBody):
            body = self.body.to_dict()
        else:
            body = self.body

        limits = self.limits.to_dict()

        offset = self.offset

        rotor_inertia = self.rotor_inertia

        gear_ratio = self.gear_ratio

        viscous = self.viscous

        coulomb = self.coulomb

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "a": a,
                "alpha": alpha,
                "d": d,
                "body": body,
                "limits": limits,
            }
        )
        if offset is not UNSET:
            field_dict["offset"] = offset
        if rotor_inertia is not UNSET:
            field_dict["rotor_inertia"] = rotor_inertia
        if gear_ratio is not UNSET:
            field_dict["gear_ratio"] = gear_ratio
        if viscous is not UNSET:
            field_dict["viscous"] = viscous
        if coulomb is not UNSET:
            field_dict["coulomb"] = coulomb

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_limits import JointLimits  # noqa: PLC0415
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        d = dict(src_dict)
        a = d.pop("a")

        alpha = d.pop("alpha")

        d = d.pop("d")

        def _parse_body(data: object) -> None | RigidBody:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_rigid_body_type_0 = RigidBody.from_dict(data)

                return componentsschemas_rigid_body_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RigidBody, data)

        body = _parse_body(d.pop("body"))

        limits = JointLimits.from_dict(d.pop("limits"))

        offset = d.pop("offset", UNSET)

        rotor_inertia = d.pop("rotor_inertia", UNSET)

        gear_ratio = d.pop("gear_ratio", UNSET)

        viscous = d.pop("viscous", UNSET)

        coulomb = d.pop("coulomb", UNSET)

        dh_link = cls(
            a=a,
            alpha=alpha,
            d=d,
            body=body,
            limits=limits,
            offset=offset,
            rotor_inertia=rotor_inertia,
            gear_ratio=gear_ratio,
            viscous=viscous,
            coulomb=coulomb,
        )

        return dh_link
