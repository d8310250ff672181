from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.penalty_settings_method import PenaltySettingsMethod
from ..types import UNSET, Unset

T = TypeVar("T", bound="PenaltySettings")


@_attrs_define
class PenaltySettings:
    """
    Attributes:
        method (PenaltySettingsMethod | Unset): Penalty method of the upper level. Default:
            PenaltySettingsMethod.AUGMENTED_LAGRANGIAN.
        initial_penalty (float | None | Unset): Initial σ of every constraint; null for the defaults (100, 50, 1 by
            method).
        initial_multiplier (float | Unset): Initial multiplier λ of every constraint (augmented Lagrangian). Default:
            0.0.
    """

    method: PenaltySettingsMethod | Unset = PenaltySettingsMethod.AUGMENTED_LAGRANGIAN
    initial_penalty: float | None | Unset = UNSET
    initial_multiplier: float | Unset = 0.0

    def to_dict(self) -> dict[str, Any]:
        method: str | Unset = UNSET
        if not isinstance(self.method, Unset):
            method = self.method.value

        initial_penalty: float | None | Unset
        if isinstance(self.initial_penalty, Unset):
            initial_penalty = UNSET
        else:
            initial_penalty = self.initial_penalty

        initial_multiplier = self.initial_multiplier

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if method is not UNSET:
            field_dict["method"] = method
        if initial_penalty is not UNSET:
            field_dict["initial_penalty"] = initial_penalty
        if initial_multiplier is not UNSET:
            field_dict["initial_multiplier"] = initial_multiplier

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        _method = d.pop("method", UNSET)
        method: PenaltySettingsMethod | Unset
        if isinstance(_method, Unset):
            method = UNSET
        else:
            method = PenaltySettingsMethod(_method)

        def _parse_initial_penalty(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        initial_penalty = _parse_initial_penalty(d.pop("initial_penalty", UNSET))

        initial_multiplier = d.pop("initial_multiplier", UNSET)

        penalty_settings = cls(
            method=method,
            initial_penalty=initial_penalty,
            initial_multiplier=initial_multiplier,
        )

        return penalty_settings
