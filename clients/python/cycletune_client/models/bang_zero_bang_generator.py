from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="BangZeroBangGenerator")


@_attrs_define
class BangZeroBangGenerator:
    """BANG-zero-BANG motions from the controller's own generator; 3 parameters per motion,
    acceleration, velocity and deceleration as multiples of their nominal values, never
    above 100 % of the joint limits.

        Attributes:
            kind (Literal['bang_zero_bang']):
            min_scale (float | Unset): Lowest multiple of the nominal settings [-]. Default: 0.1.
            max_scale (float | None | Unset): Highest multiple of the nominal settings set by the user [-]. Absent (the
                default):
                each setting may go up to 100 % of the joint limits, 100/nominal_pct; never above
                them whatever this says. Absent from the echoed settings when not given.
    """

    kind: Literal["bang_zero_bang"]
    min_scale: float | Unset = 0.1
    max_scale: float | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        min_scale = self.min_scale

        max_scale: float | None | Unset
        if isinstance(self.max_scale, Unset):
            max_scale = UNSET
        else:
            max_scale = self.max_scale

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
            }
        )
        if min_scale is not UNSET:
            field_dict["min_scale"] = min_scale
        if max_scale is not UNSET:
            field_dict["max_scale"] = max_scale

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["bang_zero_bang"], d.pop("kind"))
        if kind != "bang_zero_bang":
            raise ValueError(f"kind must match const 'bang_zero_bang', got '{kind}'")

        min_scale = d.pop("min_scale", UNSET)

        def _parse_max_scale(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        max_scale = _parse_max_scale(d.pop("max_scale", UNSET))

        bang_zero_bang_generator = cls(
            kind=kind,
            min_scale=min_scale,
            max_scale=max_scale,
        )

        return bang_zero_bang_generator
