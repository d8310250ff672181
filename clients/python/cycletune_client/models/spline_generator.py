from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="SplineGenerator")


@_attrs_define
class SplineGenerator:
    """Optimal cubic-spline motions for one thermal budget per motion, the parameters: the
    complete two-level algorithm.

        Attributes:
            kind (Literal['spline']):
            knots (int | Unset): Knots of each spline time law. A cycle's spline work is bounded: motions × knots² at
                most 10 240 (2 motions: 64 knots, 10: 32, 40: 16, 100: 10), so that each cycle is
                computed well within a request's timeout; more is a 422 on `generator.knots` that
                names the most this task allows.
                 Default: 16.
            budget_span (float | Unset): Range of the budgets explored below the nominal ones, in units of the nominal
                motion's duration times the smallest thermal headroom [-].
                 Default: 1.0.
    """

    kind: Literal["spline"]
    knots: int | Unset = 16
    budget_span: float | Unset = 1.0

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        knots = self.knots

        budget_span = self.budget_span

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
            }
        )
        if knots is not UNSET:
            field_dict["knots"] = knots
        if budget_span is not UNSET:
            field_dict["budget_span"] = budget_span

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["spline"], d.pop("kind"))
        if kind != "spline":
            raise ValueError(f"kind must match const 'spline', got '{kind}'")

        knots = d.pop("knots", UNSET)

        budget_span = d.pop("budget_span", UNSET)

        spline_generator = cls(
            kind=kind,
            knots=knots,
            budget_span=budget_span,
        )

        return spline_generator
