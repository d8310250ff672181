from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="SafetySettings")


@_attrs_define
class SafetySettings:
    """How the session stays safe under measurement noise. A cycle counts as within the limits
    only when an upper confidence bound of its stabilized temperature is under T_max; before a
    cycle becomes the result, fresh cycles of it confirm the bound (Student t on the learnt
    noise, normal on a told one). A motor temperature reading above the guard makes the session
    hand out its safest known cycle until a reading is back under it.

        Attributes:
            confidence (float | Unset): Confidence level of the upper bounds [-]. Default: 0.99.
            confirmations (int | Unset): Fresh cycles that confirm a result, and cycles of the nominal settings at the
                start. Default: 3.
            temperature_noise_k (list[float] | None | Unset): Standard deviation of one cycle's predicted stabilized
                temperature per point [K], when known; absent, it is learnt from repeated cycles.
            guard_c (list[float] | None | Unset): Live guard per point [°C]; absent, T_max.
    """

    confidence: float | Unset = 0.99
    confirmations: int | Unset = 3
    temperature_noise_k: list[float] | None | Unset = UNSET
    guard_c: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        confidence = self.confidence

        confirmations = self.confirmations

        temperature_noise_k: list[float] | None | Unset
        if isinstance(self.temperature_noise_k, Unset):
            temperature_noise_k = UNSET
        elif isinstance(self.temperature_noise_k, list):
            temperature_noise_k = self.temperature_noise_k

        else:
            temperature_noise_k = self.temperature_noise_k

        guard_c: list[float] | None | Unset
        if isinstance(self.guard_c, Unset):
            guard_c = UNSET
        elif isinstance(self.guard_c, list):
            guard_c = self.guard_c

        else:
            guard_c = self.guard_c

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if confidence is not UNSET:
            field_dict["confidence"] = confidence
        if confirmations is not UNSET:
            field_dict["confirmations"] = confirmations
        if temperature_noise_k is not UNSET:
            field_dict["temperature_noise_k"] = temperature_noise_k
        if guard_c is not UNSET:
            field_dict["guard_c"] = guard_c

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        confidence = d.pop("confidence", UNSET)

        confirmations = d.pop("confirmations", UNSET)

        def _parse_temperature_noise_k(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                temperature_noise_k_type_0 = cast(list[float], data)

                return temperature_noise_k_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        temperature_noise_k = _parse_temperature_noise_k(d.pop("temperature_noise_k", UNSET))

        def _parse_guard_c(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                guard_c_type_0 = cast(list[float], data)

                return guard_c_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        guard_c = _parse_guard_c(d.pop("guard_c", UNSET))

        safety_settings = cls(
            confidence=confidence,
            confirmations=confirmations,
            temperature_noise_k=temperature_noise_k,
            guard_c=guard_c,
        )

        return safety_settings
