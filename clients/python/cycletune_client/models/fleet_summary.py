from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.fleet_summary_first_attention_item import FleetSummaryFirstAttentionItem


T = TypeVar("T", bound="FleetSummary")


@_attrs_define
class FleetSummary:
    """What needs attention across the fleet: counts over every cell that passes the
    filters, on any page, with the alerts of the dashboard. A point is over its limit when
    the last evaluation left it a negative margin; a running session is stalled when its
    gateway posted nothing for 5 minutes (by the server's clock).

        Attributes:
            cells (int): Cells.
            running (int): Cells whose latest session is running.
            attention (int): Cells with at least one alert.
            over_limit (int): Cells whose last evaluation put a thermal point over its limit.
            failed (int): Cells whose latest session failed.
            stalled (int): Cells whose running session got no measurement for 5 minutes.
            first_attention (list[FleetSummaryFirstAttentionItem]): The first 5 cells with an alert, in the order of
                `sort=alerts`.
    """

    cells: int
    running: int
    attention: int
    over_limit: int
    failed: int
    stalled: int
    first_attention: list[FleetSummaryFirstAttentionItem]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        cells = self.cells

        running = self.running

        attention = self.attention

        over_limit = self.over_limit

        failed = self.failed

        stalled = self.stalled

        first_attention = []
        for first_attention_item_data in self.first_attention:
            first_attention_item = first_attention_item_data.to_dict()
            first_attention.append(first_attention_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cells": cells,
                "running": running,
                "attention": attention,
                "over_limit": over_limit,
                "failed": failed,
                "stalled": stalled,
                "first_attention": first_attention,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.fleet_summary_first_attention_item import FleetSummaryFirstAttentionItem  # noqa: PLC0415

        d = dict(src_dict)
        cells = d.pop("cells")

        running = d.pop("running")

        attention = d.pop("attention")

        over_limit = d.pop("over_limit")

        failed = d.pop("failed")

        stalled = d.pop("stalled")

        first_attention = []
        _first_attention = d.pop("first_attention")
        for first_attention_item_data in _first_attention:
            first_attention_item = FleetSummaryFirstAttentionItem.from_dict(first_attention_item_data)

            first_attention.append(first_attention_item)

        fleet_summary = cls(
            cells=cells,
            running=running,
            attention=attention,
            over_limit=over_limit,
            failed=failed,
            stalled=stalled,
            first_attention=first_attention,
        )

        fleet_summary.additional_properties = d
        return fleet_summary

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
