from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.convex_settings import ConvexSettings


T = TypeVar("T", bound="ConvexProfileGenerator")


@_attrs_define
class ConvexProfileGenerator:
    """The fastest motion along the path under the budget and the enforced joint limits, with
    constant path acceleration between grid abscissae s_i = (1 − cos(πi/N))/2: sequential
    second-order cone programs in the path speeds (Verscheure et al. 2009; Debrouwere et al.
    2013), the law verified densely like every other. The law is `piecewise_acceleration`.

        Example:
            {'kind': 'convex', 'settings': {'grid_points': 100}}

        Attributes:
            kind (Literal['convex']):
            settings (ConvexSettings | Unset): Settings of the convex generator; `false` opts out of one joint limit.
    """

    kind: Literal["convex"]
    settings: ConvexSettings | Unset = UNSET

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
        from ..models.convex_settings import ConvexSettings  # noqa: PLC0415

        d = dict(src_dict)
        kind = cast(Literal["convex"], d.pop("kind"))
        if kind != "convex":
            raise ValueError(f"kind must match const 'convex', got '{kind}'")

        _settings = d.pop("settings", UNSET)
        settings: ConvexSettings | Unset
        if isinstance(_settings, Unset):
            settings = UNSET
        else:
            settings = ConvexSettings.from_dict(_settings)

        convex_profile_generator = cls(
            kind=kind,
            settings=settings,
        )

        return convex_profile_generator
