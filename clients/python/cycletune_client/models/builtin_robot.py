from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..models.builtin_robot_model import BuiltinRobotModel
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.rigid_body import RigidBody


T = TypeVar("T", bound="BuiltinRobot")


@_attrs_define
class BuiltinRobot:
    """A built-in model: `rx90_axis1` (one horizontal axis like the Rx90's axis 1) or
    `puma560` (Corke's Puma 560 parameters); a payload on the flange for the arm.

        Attributes:
            kind (Literal['builtin']):
            model (BuiltinRobotModel):
            payload (None | RigidBody | Unset):
    """

    kind: Literal["builtin"]
    model: BuiltinRobotModel
    payload: None | RigidBody | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        kind = self.kind

        model = self.model.value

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
                "model": model,
            }
        )
        if payload is not UNSET:
            field_dict["payload"] = payload

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.rigid_body import RigidBody  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["builtin"], d.pop("kind"))
        if kind != "builtin":
            raise ValueError(f"kind must match const 'builtin', got '{kind}'")

        model = BuiltinRobotModel(d.pop("model"))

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

        builtin_robot = cls(
            kind=kind,
            model=model,
            payload=payload,
        )

        return builtin_robot
