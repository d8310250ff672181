from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.history_row import HistoryRow
    from ..models.measurement_origin import MeasurementOrigin


T = TypeVar("T", bound="SessionHistory")


@_attrs_define
class SessionHistory:
    """
    Attributes:
        session_id (int):
        history (list[HistoryRow]):
        measurements (list[MeasurementOrigin]): Who posted each measured cycle, and when, in cycle order.
    """

    session_id: int
    history: list[HistoryRow]
    measurements: list[MeasurementOrigin]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        session_id = self.session_id

        history = []
        for history_item_data in self.history:
            history_item = history_item_data.to_dict()
            history.append(history_item)

        measurements = []
        for measurements_item_data in self.measurements:
            measurements_item = measurements_item_data.to_dict()
            measurements.append(measurements_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "session_id": session_id,
                "history": history,
                "measurements": measurements,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.history_row import HistoryRow  # noqa: PLC0415
        from ..models.measurement_origin import MeasurementOrigin  # noqa: PLC0415

        d = dict(src_dict)
        session_id = d.pop("session_id")

        history = []
        _history = d.pop("history")
        for history_item_data in _history:
            history_item = HistoryRow.from_dict(history_item_data)

            history.append(history_item)

        measurements = []
        _measurements = d.pop("measurements")
        for measurements_item_data in _measurements:
            measurements_item = MeasurementOrigin.from_dict(measurements_item_data)

            measurements.append(measurements_item)

        session_history = cls(
            session_id=session_id,
            history=history,
            measurements=measurements,
        )

        session_history.additional_properties = d
        return session_history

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
