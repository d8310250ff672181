from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.motion import Motion


T = TypeVar("T", bound="TaskInput")


@_attrs_define
class TaskInput:
    """A task as sent by a client. The read-only members of a Task (`task_id`, `cell_id`,
    `created_at`, `updated_at`) are accepted and ignored, so that a task read with GET can be
    edited and sent back with PUT; any other unknown member is rejected.

        Attributes:
            name (str): Label as the plant knows it; not blank, no control characters.
            motions (list[Motion]): The motions of one cycle, in order; the chain closes on itself. At most 100.
            task_id (Any | Unset):
            cell_id (Any | Unset):
            created_at (Any | Unset):
            updated_at (Any | Unset):
    """

    name: str
    motions: list[Motion]
    task_id: Any | Unset = UNSET
    cell_id: Any | Unset = UNSET
    created_at: Any | Unset = UNSET
    updated_at: Any | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        name = self.name

        motions = []
        for motions_item_data in self.motions:
            motions_item = motions_item_data.to_dict()
            motions.append(motions_item)

        task_id = self.task_id

        cell_id = self.cell_id

        created_at = self.created_at

        updated_at = self.updated_at

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "name": name,
                "motions": motions,
            }
        )
        if task_id is not UNSET:
            field_dict["task_id"] = task_id
        if cell_id is not UNSET:
            field_dict["cell_id"] = cell_id
        if created_at is not UNSET:
            field_dict["created_at"] = created_at
        if updated_at is not UNSET:
            field_dict["updated_at"] = updated_at

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.motion import Motion  # noqa: PLC0415

        d = dict(src_dict)
        name = d.pop("name")

        motions = []
        _motions = d.pop("motions")
        for motions_item_data in _motions:
            motions_item = Motion.from_dict(motions_item_data)

            motions.append(motions_item)

        task_id = d.pop("task_id", UNSET)

        cell_id = d.pop("cell_id", UNSET)

        created_at = d.pop("created_at", UNSET)

        updated_at = d.pop("updated_at", UNSET)

        task_input = cls(
            name=name,
            motions=motions,
            task_id=task_id,
            cell_id=cell_id,
            created_at=created_at,
            updated_at=updated_at,
        )

        return task_input
