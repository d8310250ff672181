from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.fleet_cell import FleetCell
    from ..models.fleet_summary import FleetSummary


T = TypeVar("T", bound="Fleet")


@_attrs_define
class Fleet:
    """
    Example:
        {'cells': [{'cell_id': 47, 'name': 'Cell-047', 'session': None}], 'next_after':
            '5b22616c65727473222c7b22416c65727473223a5b302c302c2243656c6c2d303437225d7d2c34375d', 'summary': {'cells': 1000,
            'running': 812, 'attention': 3, 'over_limit': 1, 'failed': 1, 'stalled': 1, 'first_attention': [{'cell_id': 613,
            'name': 'Press-613', 'alerts': ['over_limit']}, {'cell_id': 212, 'name': 'Paint-212', 'alerts': ['failed']},
            {'cell_id': 88, 'name': 'Weld-088', 'alerts': ['stalled']}]}}

    Attributes:
        next_after (None | str): The `after` of the next page; null on the last one.
        summary (FleetSummary): What needs attention across the fleet: counts over every cell that passes the
            filters, on any page, with the alerts of the dashboard. A point is over its limit when
            the last evaluation left it a negative margin; a running session is stalled when its
            gateway posted nothing for 5 minutes (by the server's clock).
        cells (list[FleetCell]):
    """

    next_after: None | str
    summary: FleetSummary
    cells: list[FleetCell]
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        next_after: None | str
        next_after = self.next_after

        summary = self.summary.to_dict()

        cells = []
        for cells_item_data in self.cells:
            cells_item = cells_item_data.to_dict()
            cells.append(cells_item)

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "next_after": next_after,
                "summary": summary,
                "cells": cells,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.fleet_cell import FleetCell  # noqa: PLC0415
        from ..models.fleet_summary import FleetSummary  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_next_after(data: object) -> None | str:
            if data is None:
                return data
            return cast(None | str, data)

        next_after = _parse_next_after(d.pop("next_after"))

        summary = FleetSummary.from_dict(d.pop("summary"))

        cells = []
        _cells = d.pop("cells")
        for cells_item_data in _cells:
            cells_item = FleetCell.from_dict(cells_item_data)

            cells.append(cells_item)

        fleet = cls(
            next_after=next_after,
            summary=summary,
            cells=cells,
        )

        fleet.additional_properties = d
        return fleet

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
