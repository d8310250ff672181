from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="ProfileRequestMotion")


@_attrs_define
class ProfileRequestMotion:
    """`start` and `end` [rad], or `waypoints` [rad] of a C² spline path.

    Attributes:
        start (list[float] | None | Unset):
        end (list[float] | None | Unset):
        waypoints (list[list[float]] | None | Unset):
    """

    start: list[float] | None | Unset = UNSET
    end: list[float] | None | Unset = UNSET
    waypoints: list[list[float]] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        start: list[float] | None | Unset
        if isinstance(self.start, Unset):
            start = UNSET
        elif isinstance(self.start, list):
            start = self.start

        else:
            start = self.start

        end: list[float] | None | Unset
        if isinstance(self.end, Unset):
            end = UNSET
        elif isinstance(self.end, list):
            end = self.end

        else:
            end = self.end

        waypoints: list[list[float]] | None | Unset
        if isinstance(self.waypoints, Unset):
            waypoints = UNSET
        elif isinstance(self.waypoints, list):
            waypoints = []
            for waypoints_type_0_item_data in self.waypoints:
                waypoints_type_0_item = waypoints_type_0_item_data

                waypoints.append(waypoints_type_0_item)

        else:
            waypoints = self.waypoints

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if start is not UNSET:
            field_dict["start"] = start
        if end is not UNSET:
            field_dict["end"] = end
        if waypoints is not UNSET:
            field_dict["waypoints"] = waypoints

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)

        def _parse_start(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                start_type_0 = cast(list[float], data)

                return start_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        start = _parse_start(d.pop("start", UNSET))

        def _parse_end(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                end_type_0 = cast(list[float], data)

                return end_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        end = _parse_end(d.pop("end", UNSET))

        def _parse_waypoints(data: object) -> list[list[float]] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                waypoints_type_0 = []
                _waypoints_type_0 = data
                for waypoints_type_0_item_data in _waypoints_type_0:
                    waypoints_type_0_item = cast(list[float], waypoints_type_0_item_data)

                    waypoints_type_0.append(waypoints_type_0_item)

                return waypoints_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[list[float]] | None | Unset, data)

        waypoints = _parse_waypoints(d.pop("waypoints", UNSET))

        profile_request_motion = cls(
            start=start,
            end=end,
            waypoints=waypoints,
        )

        return profile_request_motion
