from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

if TYPE_CHECKING:
    from ..models.nominal import Nominal


T = TypeVar("T", bound="Motion")


@_attrs_define
class Motion:
    """A straight line in joint space from `start` to `end`, then a wait.

    Attributes:
        start (list[float]): Joint positions at the start, one per axis [rad].
        end (list[float]): Joint positions at the end, one per axis [rad].
        dwell_s (float): Wait at `end` before the next motion [s].
        nominal (Nominal): The controller settings used without cycletune, as percentages of the joint limits
            (the most limiting joint decides).
    """

    start: list[float]
    end: list[float]
    dwell_s: float
    nominal: Nominal

    def to_dict(self) -> dict[str, Any]:
        start = self.start

        end = self.end

        dwell_s = self.dwell_s

        nominal = self.nominal.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "start": start,
                "end": end,
                "dwell_s": dwell_s,
                "nominal": nominal,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.nominal import Nominal  # noqa: PLC0415

        d = dict(src_dict)
        start = cast(list[float], d.pop("start"))

        end = cast(list[float], d.pop("end"))

        dwell_s = d.pop("dwell_s")

        nominal = Nominal.from_dict(d.pop("nominal"))

        motion = cls(
            start=start,
            end=end,
            dwell_s=dwell_s,
            nominal=nominal,
        )

        return motion
