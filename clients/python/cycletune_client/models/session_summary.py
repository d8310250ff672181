from __future__ import annotations

import datetime
from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.session_state import SessionState
from ..models.session_summary_generator import SessionSummaryGenerator
from ..models.stop_reason import StopReason
from ..types import UNSET, Unset

T = TypeVar("T", bound="SessionSummary")


@_attrs_define
class SessionSummary:
    """
    Attributes:
        session_id (int):
        cell_id (int):
        task_id (int):
        generator (SessionSummaryGenerator):
        state (SessionState): running: waiting for the pending cycle's measurement; paused: held by an operator;
            converged, stopped (stop rule), failed (no feasible start, aborted cycles): ended by the
            optimizer; cancelled: ended by an operator.
        stop_reason (None | StopReason):
        cycles_used (int):
        created_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
        updated_at (datetime.datetime): UTC, RFC 3339, millisecond resolution.
        nominal_cycle_time_s (float | None | Unset):
        best_cycle_time_s (float | None | Unset):
        gain (float | None | Unset):
    """

    session_id: int
    cell_id: int
    task_id: int
    generator: SessionSummaryGenerator
    state: SessionState
    stop_reason: None | StopReason
    cycles_used: int
    created_at: datetime.datetime
    updated_at: datetime.datetime
    nominal_cycle_time_s: float | None | Unset = UNSET
    best_cycle_time_s: float | None | Unset = UNSET
    gain: float | None | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        session_id = self.session_id

        cell_id = self.cell_id

        task_id = self.task_id

        generator = self.generator.value

        state = self.state.value

        stop_reason: None | str
        if isinstance(self.stop_reason, StopReason):
            stop_reason = self.stop_reason.value
        else:
            stop_reason = self.stop_reason

        cycles_used = self.cycles_used

        created_at = self.created_at.isoformat()

        updated_at = self.updated_at.isoformat()

        nominal_cycle_time_s: float | None | Unset
        if isinstance(self.nominal_cycle_time_s, Unset):
            nominal_cycle_time_s = UNSET
        else:
            nominal_cycle_time_s = self.nominal_cycle_time_s

        best_cycle_time_s: float | None | Unset
        if isinstance(self.best_cycle_time_s, Unset):
            best_cycle_time_s = UNSET
        else:
            best_cycle_time_s = self.best_cycle_time_s

        gain: float | None | Unset
        if isinstance(self.gain, Unset):
            gain = UNSET
        else:
            gain = self.gain

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "session_id": session_id,
                "cell_id": cell_id,
                "task_id": task_id,
                "generator": generator,
                "state": state,
                "stop_reason": stop_reason,
                "cycles_used": cycles_used,
                "created_at": created_at,
                "updated_at": updated_at,
            }
        )
        if nominal_cycle_time_s is not UNSET:
            field_dict["nominal_cycle_time_s"] = nominal_cycle_time_s
        if best_cycle_time_s is not UNSET:
            field_dict["best_cycle_time_s"] = best_cycle_time_s
        if gain is not UNSET:
            field_dict["gain"] = gain

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        session_id = d.pop("session_id")

        cell_id = d.pop("cell_id")

        task_id = d.pop("task_id")

        generator = SessionSummaryGenerator(d.pop("generator"))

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

        cycles_used = d.pop("cycles_used")

        created_at = datetime.datetime.fromisoformat(d.pop("created_at"))

        updated_at = datetime.datetime.fromisoformat(d.pop("updated_at"))

        def _parse_nominal_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        nominal_cycle_time_s = _parse_nominal_cycle_time_s(d.pop("nominal_cycle_time_s", UNSET))

        def _parse_best_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        best_cycle_time_s = _parse_best_cycle_time_s(d.pop("best_cycle_time_s", UNSET))

        def _parse_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        gain = _parse_gain(d.pop("gain", UNSET))

        session_summary = cls(
            session_id=session_id,
            cell_id=cell_id,
            task_id=task_id,
            generator=generator,
            state=state,
            stop_reason=stop_reason,
            cycles_used=cycles_used,
            created_at=created_at,
            updated_at=updated_at,
            nominal_cycle_time_s=nominal_cycle_time_s,
            best_cycle_time_s=best_cycle_time_s,
            gain=gain,
        )

        session_summary.additional_properties = d
        return session_summary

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
