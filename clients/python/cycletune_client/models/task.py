from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.motion import Motion


T = TypeVar("T", bound="Task")


@_attrs_define
class Task:
    """
    Attributes:
        task_id (int):
        cell_id (int):
        name (str): Label as the plant knows it; not blank, no control characters.
        motions (list[Motion]):
        created_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
        updated_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
    """

    task_id: int
    cell_id: int
    name: str
    motions: list[Motion]
    created_at: datetime.datetime
    updated_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        task_id = self.task_id

        cell_id = self.cell_id

        name = self.name

        motions = []
        for motions_item_data in self.motions:
            motions_item = motions_item_data.to_dict()
            motions.append(motions_item)

        created_at = self.created_at.isoformat()

        updated_at = self.updated_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "task_id": task_id,
                "cell_id": cell_id,
                "name": name,
                "motions": motions,
                "created_at": created_at,
                "updated_at": updated_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.motion import Motion  # noqa: PLC0415

        d = dict(src_dict)
        task_id = d.pop("task_id")

        cell_id = d.pop("cell_id")

        name = d.pop("name")

        motions = []
        _motions = d.pop("motions")
        for motions_item_data in _motions:
            motions_item = Motion.from_dict(motions_item_data)

            motions.append(motions_item)

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))

        task = cls(
            task_id=task_id,
            cell_id=cell_id,
            name=name,
            motions=motions,
            created_at=created_at,
            updated_at=updated_at,
        )

        task.additional_properties = d
        return task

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
