from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.fleet_summary_first_attention_item_alerts_item import FleetSummaryFirstAttentionItemAlertsItem

T = TypeVar("T", bound="FleetSummaryFirstAttentionItem")


@_attrs_define
class FleetSummaryFirstAttentionItem:
    """
    Attributes:
        cell_id (int):
        name (str):
        alerts (list[FleetSummaryFirstAttentionItemAlertsItem]): Its alerts, most urgent first.
    """

    cell_id: int
    name: str
    alerts: list[FleetSummaryFirstAttentionItemAlertsItem]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cell_id = self.cell_id

        name = self.name

        alerts = []
        for alerts_item_data in self.alerts:
            alerts_item = alerts_item_data.value
            alerts.append(alerts_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cell_id": cell_id,
                "name": name,
                "alerts": alerts,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        cell_id = d.pop("cell_id")

        name = d.pop("name")

        alerts = []
        _alerts = d.pop("alerts")
        for alerts_item_data in _alerts:
            alerts_item = FleetSummaryFirstAttentionItemAlertsItem(alerts_item_data)

            alerts.append(alerts_item)

        fleet_summary_first_attention_item = cls(
            cell_id=cell_id,
            name=name,
            alerts=alerts,
        )

        fleet_summary_first_attention_item.additional_properties = d
        return fleet_summary_first_attention_item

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
