from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.user_bound_binding_bound import UserBoundBindingBound

T = TypeVar("T", bound="UserBoundBinding")


@_attrs_define
class UserBoundBinding:
    """The session's scale `bound` of value `scale` is reached.

    Attributes:
        kind (Literal['user_bound']):
        bound (UserBoundBindingBound):
        scale (float): Its value, a multiple of the nominal setting [-].
    """

    kind: Literal["user_bound"]
    bound: UserBoundBindingBound
    scale: float
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        bound = self.bound.value

        scale = self.scale

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "kind": kind,
                "bound": bound,
                "scale": scale,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["user_bound"], d.pop("kind"))
        if kind != "user_bound":
            raise ValueError(f"kind must match const 'user_bound', got '{kind}'")

        bound = UserBoundBindingBound(d.pop("bound"))

        scale = d.pop("scale")

        user_bound_binding = cls(
            kind=kind,
            bound=bound,
            scale=scale,
        )

        user_bound_binding.additional_properties = d
        return user_bound_binding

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
