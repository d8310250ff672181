from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.joint_limit_binding_quantity import JointLimitBindingQuantity

T = TypeVar("T", bound="JointLimitBinding")


@_attrs_define
class JointLimitBinding:
    """The controller's `quantity` limit of `joint` is reached.

    Attributes:
        kind (Literal['joint_limit']):
        quantity (JointLimitBindingQuantity):
        joint (int): Joint, from 0.
    """

    kind: Literal["joint_limit"]
    quantity: JointLimitBindingQuantity
    joint: int
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        quantity = self.quantity.value

        joint = self.joint

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "quantity": quantity,
                "joint": joint,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["joint_limit"], d.pop("kind"))
        if kind != "joint_limit":
            raise ValueError(f"kind must match const 'joint_limit', got '{kind}'")

        quantity = JointLimitBindingQuantity(d.pop("quantity"))

        joint = d.pop("joint")

        joint_limit_binding = cls(
            kind=kind,
            quantity=quantity,
            joint=joint,
        )

        joint_limit_binding.additional_properties = d
        return joint_limit_binding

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
