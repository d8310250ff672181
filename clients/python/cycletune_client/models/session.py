from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.session_state import SessionState
from ..models.stop_reason import StopReason

if TYPE_CHECKING:
    from ..models.session_progress import SessionProgress
    from ..models.session_spec import SessionSpec


T = TypeVar("T", bound="Session")


@_attrs_define
class Session:
    """
    Attributes:
        session_id (int):
        cell_id (int):
        task_id (int):
        state (SessionState): running: waiting for the pending cycle's measurement; paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        stop_reason (None | StopReason):
        spec (SessionSpec): The settings of a session, defaults filled in.
        progress (SessionProgress): The optimizer's status, for dashboards. Per-point arrays follow the thermal model's
            points.
        created_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
        updated_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
    """

    session_id: int
    cell_id: int
    task_id: int
    state: SessionState
    stop_reason: None | StopReason
    spec: SessionSpec
    progress: SessionProgress
    created_at: datetime.datetime
    updated_at: datetime.datetime
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        session_id = self.session_id

        cell_id = self.cell_id

        task_id = self.task_id

        state = self.state.value

        stop_reason: None | str
        if isinstance(self.stop_reason, StopReason):
            stop_reason = self.stop_reason.value
        else:
            stop_reason = self.stop_reason

        spec = self.spec.to_dict()

        progress = self.progress.to_dict()

        created_at = self.created_at.isoformat()

        updated_at = self.updated_at.isoformat()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "session_id": session_id,
                "cell_id": cell_id,
                "task_id": task_id,
                "state": state,
                "stop_reason": stop_reason,
                "spec": spec,
                "progress": progress,
                "created_at": created_at,
                "updated_at": updated_at,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.session_progress import SessionProgress  # noqa: PLC0415
        from ..models.session_spec import SessionSpec  # noqa: PLC0415

        d = dict(src_dict)
        session_id = d.pop("session_id")

        cell_id = d.pop("cell_id")

        task_id = d.pop("task_id")

        state = SessionState(d.pop("state"))

        def _parse_stop_reason(data: object) -> None | StopReason:
            if data is None:
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                stop_reason_type_0 = StopReason(data)

                return stop_reason_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StopReason, data)

        stop_reason = _parse_stop_reason(d.pop("stop_reason"))

        spec = SessionSpec.from_dict(d.pop("spec"))

        progress = SessionProgress.from_dict(d.pop("progress"))

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))

        session = cls(
            session_id=session_id,
            cell_id=cell_id,
            task_id=task_id,
            state=state,
            stop_reason=stop_reason,
            spec=spec,
            progress=progress,
            created_at=created_at,
            updated_at=updated_at,
        )

        session.additional_properties = d
        return session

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
