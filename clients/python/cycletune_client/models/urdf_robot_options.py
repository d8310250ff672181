from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.rigid_body import RigidBody


T = TypeVar("T", bound="UrdfRobotOptions")


@_attrs_define
class UrdfRobotOptions:
    """
    Attributes:
        gravity (list[float] | Unset): Gravity in the root link frame [m/s²].
        rotor_inertia (list[float] | Unset): Rotor inertia per moving joint, motor side [kg·m²].
        gear_ratio (list[float] | Unset): Gear ratio per moving joint [-].
        default_acceleration (float | None | Unset): Acceleration limit for joints whose URDF gives none [rad/s²].
        acceleration (list[float] | Unset): Acceleration limit per moving joint, as the controller's data sheet gives
            them
            [rad/s²]: one per moving joint, in chain order; it wins over the URDF and
            `default_acceleration`. It also caps braking unless `deceleration` is given.
        deceleration (list[float] | Unset): Deceleration limit per moving joint [rad/s²]: one per moving joint, in chain
            order, for controllers that brake at another rate than they speed up (see
            JointLimits.deceleration). Absent or empty: the acceleration limits cap braking.
        payload (None | RigidBody | Unset):
    """

    gravity: list[float] | Unset = UNSET
    rotor_inertia: list[float] | Unset = UNSET
    gear_ratio: list[float] | Unset = UNSET
    default_acceleration: float | None | Unset = UNSET
    acceleration: list[float] | Unset = UNSET
    deceleration: list[float] | Unset = UNSET
    payload: None | RigidBody | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        gravity: list[float] | Unset = UNSET
        if not isinstance(self.gravity, Unset):
            gravity = self.gravity

        rotor_inertia: list[float] | Unset = UNSET
        if not isinstance(self.rotor_inertia, Unset):
            rotor_inertia = self.rotor_inertia

        gear_ratio: list[float] | Unset = UNSET
        if not isinstance(self.gear_ratio, Unset):
            gear_ratio = self.gear_ratio

        default_acceleration: float | None | Unset
        if isinstance(self.default_acceleration, Unset):
            default_acceleration = UNSET
        else:
            default_acceleration = self.default_acceleration

        acceleration: list[float] | Unset = UNSET
        if not isinstance(self.acceleration, Unset):
            acceleration = self.acceleration

        deceleration: list[float] | Unset = UNSET
        if not isinstance(self.deceleration, Unset):
            deceleration = self.deceleration

        payload: dict[str, Any] | None | Unset
        if isinstance(self.payload, Unset):
            payload = UNSET
        elif isinstance(self.payload, RigidBody):
            payload = self.payload.to_dict()
        else:
            payload = self.payload

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if gravity is not UNSET:
            field_dict["gravity"] = gravity
        if rotor_inertia is not UNSET:
            field_dict["rotor_inertia"] = rotor_inertia
        if gear_ratio is not UNSET:
            field_dict["gear_ratio"] = gear_ratio
        if default_acceleration is not UNSET:
            field_dict["default_acceleration"] = default_acceleration
        if acceleration is not UNSET:
            field_dict["acceleration"] = acceleration
        if deceleration is not UNSET:
            field_dict["deceleration"] = deceleration
        if payload is not UNSET:
            field_dict["payload"] = payload

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        d = dict(src_dict)
        gravity = cast(list[float], d.pop("gravity", UNSET))

        rotor_inertia = cast(list[float], d.pop("rotor_inertia", UNSET))

        gear_ratio = cast(list[float], d.pop("gear_ratio", UNSET))

        def _parse_default_acceleration(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        default_acceleration = _parse_default_acceleration(d.pop("default_acceleration", UNSET))

        acceleration = cast(list[float], d.pop("acceleration", UNSET))

        deceleration = cast(list[float], d.pop("deceleration", UNSET))

        def _parse_payload(data: object) -> None | RigidBody | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_rigid_body_type_0 = RigidBody.from_dict(data)

                return componentsschemas_rigid_body_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | RigidBody | Unset, data)

        payload = _parse_payload(d.pop("payload", UNSET))

        urdf_robot_options = cls(
            gravity=gravity,
            rotor_inertia=rotor_inertia,
            gear_ratio=gear_ratio,
            default_acceleration=default_acceleration,
            acceleration=acceleration,
            deceleration=deceleration,
            payload=payload,
        )

        return urdf_robot_options
