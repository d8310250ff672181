from __future__ import annotations

from collections.abc import Mapping
from typing import Any, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="StopRule")


@_attrs_define
class StopRule:
    """
    Attributes:
        rho_end (float | Unset): Final trust-region radius, in units of the parameter box half-width [-]; at most
            rho_begin. Default: 0.01.
        max_cycles (int | Unset): Most measured cycles, nominal and retreat cycles included. Cycles × the task's motions
            at most 250 000 (100 motions: 2 500 cycles), which bounds the history; more is a 422
            on `stop.max_cycles` that names the most for the task.
             Default: 300.
        cycle_time_noise_s (float | Unset): Standard deviation of one measured cycle time [s]; gains below it stop the
            search. Default: 0.0.
        patience (int | None | Unset): Evaluations without improvement beyond the noise before stopping; null for
            max(2n+1, 20).
    """

    rho_end: float | Unset = 0.01
    max_cycles: int | Unset = 300
    cycle_time_noise_s: float | Unset = 0.0
    patience: int | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        rho_end = self.rho_end

        max_cycles = self.max_cycles

        cycle_time_noise_s = self.cycle_time_noise_s

        patience: int | None | Unset
        if isinstance(self.patience, Unset):
            patience = UNSET
        else:
            patience = self.patience

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if rho_end is not UNSET:
            field_dict["rho_end"] = rho_end
        if max_cycles is not UNSET:
            field_dict["max_cycles"] = max_cycles
        if cycle_time_noise_s is not UNSET:
            field_dict["cycle_time_noise_s"] = cycle_time_noise_s
        if patience is not UNSET:
            field_dict["patience"] = patience

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        rho_end = d.pop("rho_end", UNSET)

        max_cycles = d.pop("max_cycles", UNSET)

        cycle_time_noise_s = d.pop("cycle_time_noise_s", UNSET)

        def _parse_patience(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        patience = _parse_patience(d.pop("patience", UNSET))

        stop_rule = cls(
            rho_end=rho_end,
            max_cycles=max_cycles,
            cycle_time_noise_s=cycle_time_noise_s,
            patience=patience,
        )

        return stop_rule
