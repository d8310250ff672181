from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..models.serial_arm_robot_convention import SerialArmRobotConvention
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.dh_link import DhLink
    from ..models.rigid_body import RigidBody


T = TypeVar("T", bound="SerialArmRobot")


@_attrs_define
class SerialArmRobot:
    """Serial arm from Denavit–Hartenberg parameters (eq. 23, inverse dynamics by recursive
    Newton–Euler). Every inertia tensor must be physically consistent (positive definite,
    principal moments obeying the triangle inequality); masses >= 0.

        Attributes:
            kind (Literal['serial_arm']):
            links (list[DhLink]):
            convention (SerialArmRobotConvention | Unset): `standard` (distal, Paul/Corke) or `modified` (proximal, Craig).
                Default: SerialArmRobotConvention.STANDARD.
            gravity (list[float] | Unset): Gravity in the base frame [m/s²]; (0, 0, −9.80665) by default.
            payload (None | RigidBody | Unset):
    """

    kind: Literal["serial_arm"]
    links: list[DhLink]
    convention: SerialArmRobotConvention | Unset = SerialArmRobotConvention.STANDARD
    gravity: list[float] | Unset = UNSET
    payload: None | RigidBody | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        kind = self.kind

        links = []
        for links_item_data in self.links:
            links_item = links_item_data.to_dict()
            links.append(links_item)

        convention: str | Unset = UNSET
        if not isinstance(self.convention, Unset):
            convention = self.convention.value

        gravity: list[float] | Unset = UNSET
        if not isinstance(self.gravity, Unset):
            gravity = self.gravity

        payload: dict[str, Any] | None | Unset
        if isinstance(self.payload, Unset):
            payload = UNSET
        elif isinstance(self.payload, RigidBody):
            payload = self.payload.to_dict()
        else:
            payload = self.payload

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "links": links,
            }
        )
        if convention is not UNSET:
            field_dict["convention"] = convention
        if gravity is not UNSET:
            field_dict["gravity"] = gravity
        if payload is not UNSET:
            field_dict["payload"] = payload

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.dh_link import DhLink  # noqa: PLC0415
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["serial_arm"], d.pop("kind"))
        if kind != "serial_arm":
            raise ValueError(f"kind must match const 'serial_arm', got '{kind}'")

        links = []
        _links = d.pop("links")
        for links_item_data in _links:
            links_item = DhLink.from_dict(links_item_data)

            links.append(links_item)

        _convention = d.pop("convention", UNSET)
        convention: SerialArmRobotConvention | Unset
        if isinstance(_convention, Unset):
            convention = UNSET
        else:
            convention = SerialArmRobotConvention(_convention)

        gravity = cast(list[float], d.pop("gravity", UNSET))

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

        serial_arm_robot = cls(
            kind=kind,
            links=links,
            convention=convention,
            gravity=gravity,
            payload=payload,
        )

        return serial_arm_robot
