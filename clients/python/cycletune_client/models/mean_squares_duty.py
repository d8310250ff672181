from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="MeanSquaresDuty")


@_attrs_define
class MeanSquaresDuty:
    """
    Attributes:
        kind (Literal['mean_squares']):
        mean_sq_torque (list[float]): Mean over the whole cycle (dwells and waits included, with the holding torque
            while
            at rest) of the squared torque, (1/t_c)·∫Γ_k² dt per axis [N²·m²].
        mean_sq_velocity (list[float]): Mean over the whole cycle of the squared velocity, (1/t_c)·∫q̇_k² dt per axis
            (0 while at rest) [rad²/s²].
    """

    kind: Literal["mean_squares"]
    mean_sq_torque: list[float]
    mean_sq_velocity: list[float]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        mean_sq_torque = self.mean_sq_torque

        mean_sq_velocity = self.mean_sq_velocity

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
                "mean_sq_torque": mean_sq_torque,
                "mean_sq_velocity": mean_sq_velocity,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["mean_squares"], d.pop("kind"))
        if kind != "mean_squares":
            raise ValueError(f"kind must match const 'mean_squares', got '{kind}'")

        mean_sq_torque = cast(list[float], d.pop("mean_sq_torque"))

        mean_sq_velocity = cast(list[float], d.pop("mean_sq_velocity"))

        mean_squares_duty = cls(
            kind=kind,
            mean_sq_torque=mean_sq_torque,
            mean_sq_velocity=mean_sq_velocity,
        )

        return mean_squares_duty
