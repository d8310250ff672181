from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

T = TypeVar("T", bound="Problem")


@_attrs_define
class Problem:
    """RFC 9457 problem details. Extension members carry the values of the detail that a
    client acts on.

        Attributes:
            type_ (str): Kind of problem, e.g. `urn:cycletune:problem:validation`.
            title (str):
            status (int):
            detail (str):
            field (str | Unset): Path of the offending value in the request body.
            pending_cycle (int | Unset): 409 on a measurement: the cycle the session waits for (absent once nothing is
                pending, e.g. after a cancel).
            state (str | Unset): 409 from `next` while the session is paused - `paused`.
            limit_bytes (int | Unset): 413, when the limit is known where the body was refused - the body limit [bytes].
            smallest_budget (float | Unset): 422 on an infeasible budget, when one exists - the smallest feasible budget
                [K·s].
    """

    type_: str
    title: str
    status: int
    detail: str
    field: str | Unset = UNSET
    pending_cycle: int | Unset = UNSET
    state: str | Unset = UNSET
    limit_bytes: int | Unset = UNSET
    smallest_budget: float | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        type_ = self.type_

        title = self.title

        status = self.status

        detail = self.detail

        field = self.field

        pending_cycle = self.pending_cycle

        state = self.state

        limit_bytes = self.limit_bytes

        smallest_budget = self.smallest_budget

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "type": type_,
                "title": title,
                "status": status,
                "detail": detail,
            }
        )
        if field is not UNSET:
            field_dict["field"] = field
        if pending_cycle is not UNSET:
            field_dict["pending_cycle"] = pending_cycle
        if state is not UNSET:
            field_dict["state"] = state
        if limit_bytes is not UNSET:
            field_dict["limit_bytes"] = limit_bytes
        if smallest_budget is not UNSET:
            field_dict["smallest_budget"] = smallest_budget

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        type_ = d.pop("type")

        title = d.pop("title")

        status = d.pop("status")

        detail = d.pop("detail")

        field = d.pop("field", UNSET)

        pending_cycle = d.pop("pending_cycle", UNSET)

        state = d.pop("state", UNSET)

        limit_bytes = d.pop("limit_bytes", UNSET)

        smallest_budget = d.pop("smallest_budget", UNSET)

        problem = cls(
            type_=type_,
            title=title,
            status=status,
            detail=detail,
            field=field,
            pending_cycle=pending_cycle,
            state=state,
            limit_bytes=limit_bytes,
            smallest_budget=smallest_budget,
        )

        problem.additional_properties = d
        return problem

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
