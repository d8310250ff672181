from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.axis import Axis


T = TypeVar("T", bound="IndependentAxesRobot")


@_attrs_define
class IndependentAxesRobot:
    """Decoupled axes without gravity, each with the single-axis dynamics
    Γ = J q̈ + F_v q̇ + F_s sign(q̇) (horizontal axes, like the first axis of an Rx90 in flat
    configuration).

        Attributes:
            kind (Literal['independent_axes']):
            axes (list[Axis]):
    """

    kind: Literal["independent_axes"]
    axes: list[Axis]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        axes = []
        for axes_item_data in self.axes:
            axes_item = axes_item_data.to_dict()
            axes.append(axes_item)

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "axes": axes,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.axis import Axis  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["independent_axes"], d.pop("kind"))
        if kind != "independent_axes":
            raise ValueError(f"kind must match const 'independent_axes', got '{kind}'")

        axes = []
        _axes = d.pop("axes")
        for axes_item_data in _axes:
            axes_item = Axis.from_dict(axes_item_data)

            axes.append(axes_item)

        independent_axes_robot = cls(
            kind=kind,
            axes=axes,
        )

        return independent_axes_robot
