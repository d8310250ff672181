from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.builtin_robot import BuiltinRobot
    from ..models.independent_axes_robot import IndependentAxesRobot
    from ..models.serial_arm_robot import SerialArmRobot
    from ..models.thermal import Thermal
    from ..models.urdf_robot import UrdfRobot


T = TypeVar("T", bound="Cell")


@_attrs_define
class Cell:
    """
    Attributes:
        cell_id (int):
        name (str): Label as the plant knows it; not blank, no control characters.
        robot (BuiltinRobot | IndependentAxesRobot | SerialArmRobot | UrdfRobot): The robot, tagged by `kind`:
            independent axes, a serial arm in DH parameters, a URDF
            document, or a built-in model. Unknown members are rejected at any depth.
        thermal (Thermal): Thermal model: for each representative point j (a motor winding, a gearbox),
            the stabilized temperature is T_amb + Σ_k A_jk·I_k + B_jk·V_k + γ_j, with I_k the mean
            over the cycle of the squared torque of axis k and V_k the mean squared velocity.
            Each point needs a budget: T_max,j > T_amb + γ_j.
        created_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
        updated_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
    """

    cell_id: int
    name: str
    robot: BuiltinRobot | IndependentAxesRobot | SerialArmRobot | UrdfRobot
    thermal: Thermal
    created_at: datetime.datetime
    updated_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

        cell_id = self.cell_id

        name = self.name

        robot: dict[str, Any]
        if isinstance(self.robot, IndependentAxesRobot):
            robot = self.robot.to_dict()
        elif isinstance(self.robot, SerialArmRobot):
            robot = self.robot.to_dict()
        elif isinstance(self.robot, UrdfRobot):
            robot = self.robot.to_dict()
        else:
            robot = self.robot.to_dict()

        thermal = self.thermal.to_dict()

        created_at = self.created_at.isoformat()

        updated_at = self.updated_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cell_id": cell_id,
                "name": name,
                "robot": robot,
                "thermal": thermal,
                "created_at": created_at,
                "updated_at": updated_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.builtin_robot import BuiltinRobot  # noqa: PLC0415
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.thermal import Thermal  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

        d = dict(src_dict)
        cell_id = d.pop("cell_id")

        name = d.pop("name")

        def _parse_robot(data: object) -> BuiltinRobot | IndependentAxesRobot | SerialArmRobot | UrdfRobot:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_0 = IndependentAxesRobot.from_dict(data)

                return componentsschemas_robot_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_1 = SerialArmRobot.from_dict(data)

                return componentsschemas_robot_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_robot_type_2 = UrdfRobot.from_dict(data)

                return componentsschemas_robot_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_robot_type_3 = BuiltinRobot.from_dict(data)

            return componentsschemas_robot_type_3

        robot = _parse_robot(d.pop("robot"))

        thermal = Thermal.from_dict(d.pop("thermal"))

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))

        cell = cls(
            cell_id=cell_id,
            name=name,
            robot=robot,
            thermal=thermal,
            created_at=created_at,
            updated_at=updated_at,
        )

        cell.additional_properties = d
        return cell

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
