from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.spline_settings import SplineSettings


T = TypeVar("T", bound="SplineProfileGenerator")


@_attrs_define
class SplineProfileGenerator:
    """
    Attributes:
        kind (Literal['spline']):
        settings (SplineSettings | Unset): Settings of the spline generator; `false` opts out of one joint limit.
    """

    kind: Literal["spline"]
    settings: SplineSettings | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        settings: dict[str, Any] | Unset = UNSET
        if not isinstance(self.settings, Unset):
            settings = self.settings.to_dict()

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
            }
        )
        if settings is not UNSET:
            field_dict["settings"] = settings

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.spline_settings import SplineSettings  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["spline"], d.pop("kind"))
        if kind != "spline":
            raise ValueError(f"kind must match const 'spline', got '{kind}'")

        _settings = d.pop("settings", UNSET)
        settings: SplineSettings | Unset
        if isinstance(_settings, Unset):
            settings = UNSET
        else:
            settings = SplineSettings.from_dict(_settings)

        spline_profile_generator = cls(
            kind=kind,
            settings=settings,
        )

        return spline_profile_generator
