from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

T = TypeVar("T", bound="AnalyticProfileGenerator")


@_attrs_define
class AnalyticProfileGenerator:
    """
    Attributes:
        kind (Literal['analytic']):
    """

    kind: Literal["analytic"]

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["analytic"], d.pop("kind"))
        if kind != "analytic":
            raise ValueError(f"kind must match const 'analytic', got '{kind}'")

        analytic_profile_generator = cls(
            kind=kind,
        )

        return analytic_profile_generator
