from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.role import Role

T = TypeVar("T", bound="AuditEvent")


@_attrs_define
class AuditEvent:
    """
    Attributes:
        audit_event_id (int):
        actor (str):
        token_id (int | None):
        role (Role):
        method (str):
        path (str):
        status (int):
        request_id (None | str): The `x-request-id` of the request, as in the log.
        created_at (datetime.datetime):
    """

    audit_event_id: int
    actor: str
    token_id: int | None
    role: Role
    method: str
    path: str
    status: int
    request_id: None | str
    created_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        audit_event_id = self.audit_event_id

        actor = self.actor

        token_id: int | None
        token_id = self.token_id

        role = self.role.value

        method = self.method

        path = self.path

        status = self.status

        request_id: None | str
        request_id = self.request_id

        created_at = self.created_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "audit_event_id": audit_event_id,
                "actor": actor,
                "token_id": token_id,
                "role": role,
                "method": method,
                "path": path,
                "status": status,
                "request_id": request_id,
                "created_at": created_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        audit_event_id = d.pop("audit_event_id")

        actor = d.pop("actor")

        def _parse_token_id(data: object) -> int | None:
            if data is None:
                return data
            return cast(int | None, data)

        token_id = _parse_token_id(d.pop("token_id"))

        role = Role(d.pop("role"))

        method = d.pop("method")

        path = d.pop("path")

        status = d.pop("status")

        def _parse_request_id(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        request_id = _parse_request_id(d.pop("request_id"))

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        audit_event = cls(
            audit_event_id=audit_event_id,
            actor=actor,
            token_id=token_id,
            role=role,
            method=method,
            path=path,
            status=status,
            request_id=request_id,
            created_at=created_at,
        )

        audit_event.additional_properties = d
        return audit_event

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
