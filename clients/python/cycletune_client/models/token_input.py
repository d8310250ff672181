from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.role import Role
from ..types import UNSET, Unset

T = TypeVar("T", bound="TokenInput")


@_attrs_define
class TokenInput:
    """
    Attributes:
        name (str):
        role (Role):
        cell_id (int | None | Unset): Required for a gateway token, refused for the other roles.
        expires_in_s (int | None | Unset): Lifetime from now [s]; a token without one never expires.
    """

    name: str
    role: Role
    cell_id: int | None | Unset = UNSET
    expires_in_s: int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        role = self.role.value

        cell_id: int | None | Unset
        if isinstance(self.cell_id, Unset):
            cell_id = UNSET
        else:
            cell_id = self.cell_id

        expires_in_s: int | None | Unset
        if isinstance(self.expires_in_s, Unset):
            expires_in_s = UNSET
        else:
            expires_in_s = self.expires_in_s

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "role": role,
            }
        )
        if cell_id is not UNSET:
            field_dict["cell_id"] = cell_id
        if expires_in_s is not UNSET:
            field_dict["expires_in_s"] = expires_in_s

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        name = d.pop("name")

        role = Role(d.pop("role"))

        def _parse_cell_id(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        cell_id = _parse_cell_id(d.pop("cell_id", UNSET))

        def _parse_expires_in_s(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        expires_in_s = _parse_expires_in_s(d.pop("expires_in_s", UNSET))

        token_input = cls(
            name=name,
            role=role,
            cell_id=cell_id,
            expires_in_s=expires_in_s,
        )

        return token_input
