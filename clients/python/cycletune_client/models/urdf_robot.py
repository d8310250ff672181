from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.urdf_robot_options import UrdfRobotOptions


T = TypeVar("T", bound="UrdfRobot")


@_attrs_define
class UrdfRobot:
    """Serial arm from a URDF document: one unbranched chain of revolute or continuous joints
    (fixed joints weld links). Loops, branches, missing links and other joint types are
    rejected with `field` = `robot.urdf` and the joint or link named in `detail`.

        Attributes:
            kind (Literal['urdf']):
            urdf (str): The URDF XML text.
            options (UrdfRobotOptions | Unset):
    """

    kind: Literal["urdf"]
    urdf: str
    options: UrdfRobotOptions | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        urdf = self.urdf

        options: dict[str, Any] | Unset = UNSET
        if not isinstance(self.options, Unset):
            options = self.options.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "urdf": urdf,
            }
        )
        if options is not UNSET:
            field_dict["options"] = options

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.urdf_robot_options import UrdfRobotOptions  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["urdf"], d.pop("kind"))
        if kind != "urdf":
            raise ValueError(f"kind must match const 'urdf', got '{kind}'")

        urdf = d.pop("urdf")

        _options = d.pop("options", UNSET)
        options: UrdfRobotOptions | Unset
        if isinstance(_options, Unset):
            options = UNSET
        else:
            options = UrdfRobotOptions.from_dict(_options)

        urdf_robot = cls(
            kind=kind,
            urdf=urdf,
            options=options,
        )

        return urdf_robot
