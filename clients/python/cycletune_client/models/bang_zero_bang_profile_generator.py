from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.joint_bang_zero_bang_limits import JointBangZeroBangLimits
    from ..models.path_bang_zero_bang_limits import PathBangZeroBangLimits
    from ..models.percent_bang_zero_bang_limits import PercentBangZeroBangLimits


T = TypeVar("T", bound="BangZeroBangProfileGenerator")


@_attrs_define
class BangZeroBangProfileGenerator:
    """
    Attributes:
        kind (Literal['bang_zero_bang']):
        limits (JointBangZeroBangLimits | PathBangZeroBangLimits | PercentBangZeroBangLimits): The limits of a BANG-
            zero-BANG profile, tagged by `kind`: along the path abscissa λ, per
            joint (the most limiting joint decides), or as percentages of the cell's joint limits.
    """

    kind: Literal["bang_zero_bang"]
    limits: JointBangZeroBangLimits | PathBangZeroBangLimits | PercentBangZeroBangLimits

    def to_dict(self) -> dict[str, Any]:
        from ..models.joint_bang_zero_bang_limits import JointBangZeroBangLimits  # noqa: PLC0415
        from ..models.path_bang_zero_bang_limits import PathBangZeroBangLimits  # noqa: PLC0415

        kind = self.kind

        limits: dict[str, Any]
        if isinstance(self.limits, PathBangZeroBangLimits):
            limits = self.limits.to_dict()
        elif isinstance(self.limits, JointBangZeroBangLimits):
            limits = self.limits.to_dict()
        else:
            limits = self.limits.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "limits": limits,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.joint_bang_zero_bang_limits import JointBangZeroBangLimits  # noqa: PLC0415
        from ..models.path_bang_zero_bang_limits import PathBangZeroBangLimits  # noqa: PLC0415
        from ..models.percent_bang_zero_bang_limits import PercentBangZeroBangLimits  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["bang_zero_bang"], d.pop("kind"))
        if kind != "bang_zero_bang":
            raise ValueError(f"kind must match const 'bang_zero_bang', got '{kind}'")

        def _parse_limits(data: object) -> JointBangZeroBangLimits | PathBangZeroBangLimits | PercentBangZeroBangLimits:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_bang_zero_bang_limits_type_0 = PathBangZeroBangLimits.from_dict(data)

                return componentsschemas_bang_zero_bang_limits_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_bang_zero_bang_limits_type_1 = JointBangZeroBangLimits.from_dict(data)

                return componentsschemas_bang_zero_bang_limits_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_bang_zero_bang_limits_type_2 = PercentBangZeroBangLimits.from_dict(data)

            return componentsschemas_bang_zero_bang_limits_type_2

        limits = _parse_limits(d.pop("limits"))

        bang_zero_bang_profile_generator = cls(
            kind=kind,
            limits=limits,
        )

        return bang_zero_bang_profile_generator
