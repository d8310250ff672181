from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.builtin_robot import BuiltinRobot
    from ..models.independent_axes_robot import IndependentAxesRobot
    from ..models.serial_arm_robot import SerialArmRobot
    from ..models.thermal import Thermal
    from ..models.urdf_robot import UrdfRobot


T = TypeVar("T", bound="CellInput")


@_attrs_define
class CellInput:
    """A cell as sent by a client. The read-only members of a Cell (`cell_id`, `created_at`,
    `updated_at`) are accepted and ignored, so that a cell read with GET can be edited and
    sent back with PUT; any other unknown member is rejected.

        Attributes:
            name (str): Label as the plant knows it; not blank, no control characters.
            robot (BuiltinRobot | IndependentAxesRobot | SerialArmRobot | UrdfRobot): The robot, tagged by `kind`:
                independent axes, a serial arm in DH parameters, a URDF
                document, or a built-in model. Unknown members are rejected at any depth.
            thermal (Thermal): Thermal model: for each representative point j (a motor winding, a gearbox),
                the stabilized temperature is T_amb + Σ_k A_jk·I_k + B_jk·V_k + γ_j, with I_k the mean
                over the cycle of the squared torque of axis k and V_k the mean squared velocity.
                Each point needs a budget: T_max,j > T_amb + γ_j.
            cell_id (Any | Unset):
            created_at (Any | Unset):
            updated_at (Any | Unset):
    """

    name: str
    robot: BuiltinRobot | IndependentAxesRobot | SerialArmRobot | UrdfRobot
    thermal: Thermal
    cell_id: Any | Unset = UNSET
    created_at: Any | Unset = UNSET
    updated_at: Any | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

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

        cell_id = self.cell_id

        created_at = self.created_at

        updated_at = self.updated_at

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "robot": robot,
                "thermal": thermal,
            }
        )
        if cell_id is not UNSET:
            field_dict["cell_id"] = cell_id
        if created_at is not UNSET:
            field_dict["created_at"] = created_at
        if updated_at is not UNSET:
            field_dict["updated_at"] = updated_at

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.builtin_robot import BuiltinRobot  # noqa: PLC0415
        from ..models.independent_axes_robot import IndependentAxesRobot  # noqa: PLC0415
        from ..models.serial_arm_robot import SerialArmRobot  # noqa: PLC0415
        from ..models.thermal import Thermal  # noqa: PLC0415
        from ..models.urdf_robot import UrdfRobot  # noqa: PLC0415

        d = dict(src_dict)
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

        cell_id = d.pop("cell_id", UNSET)

        created_at = d.pop("created_at", UNSET)

        updated_at = d.pop("updated_at", UNSET)

        cell_input = cls(
            name=name,
            robot=robot,
            thermal=thermal,
            cell_id=cell_id,
            created_at=created_at,
            updated_at=updated_at,
        )

        return cell_input
