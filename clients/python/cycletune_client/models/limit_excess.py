from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.limit_excess_quantity import LimitExcessQuantity

T = TypeVar("T", bound="LimitExcess")


@_attrs_define
class LimitExcess:
    """
    Attributes:
        joint (int):
        quantity (LimitExcessQuantity):
        peak (float): Maximum over the motion of |q̇|, |q̈| (while the joint speeds up for acceleration, while it slows
            down for deceleration) or |Γ| [rad/s, rad/s², N·m].
        limit (float): The joint's limit [same unit].
        time (float): When the peak is reached [s].
    """

    joint: int
    quantity: LimitExcessQuantity
    peak: float
    limit: float
    time: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        joint = self.joint

        quantity = self.quantity.value

        peak = self.peak

        limit = self.limit

        time = self.time

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "joint": joint,
                "quantity": quantity,
                "peak": peak,
                "limit": limit,
                "time": time,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        joint = d.pop("joint")

        quantity = LimitExcessQuantity(d.pop("quantity"))

        peak = d.pop("peak")

        limit = d.pop("limit")

        time = d.pop("time")

        limit_excess = cls(
            joint=joint,
            quantity=quantity,
            peak=peak,
            limit=limit,
            time=time,
        )

        limit_excess.additional_properties = d
        return limit_excess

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
