from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

T = TypeVar("T", bound="AbortedMeasurement")


@_attrs_define
class AbortedMeasurement:
    """The cycle did not run to its end (safety stop, operator); it counts as a failed evaluation.

    Attributes:
        status (Literal['aborted']):
        cycle (int):
        reason (str): Why, in the operator's words; at most 1000 characters.
        motor_temperature_c (list[float] | None | Unset): Motor temperatures read with the cycle, per thermal point
            [°C]; above the session's guard the session hands out its safest known cycle.
    """

    status: Literal["aborted"]
    cycle: int
    reason: str
    motor_temperature_c: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        status = self.status

        cycle = self.cycle

        reason = self.reason

        motor_temperature_c: list[float] | None | Unset
        if isinstance(self.motor_temperature_c, Unset):
            motor_temperature_c = UNSET
        elif isinstance(self.motor_temperature_c, list):
            motor_temperature_c = self.motor_temperature_c

        else:
            motor_temperature_c = self.motor_temperature_c

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "status": status,
                "cycle": cycle,
                "reason": reason,
            }
        )
        if motor_temperature_c is not UNSET:
            field_dict["motor_temperature_c"] = motor_temperature_c

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        status = cast(Literal["aborted"], d.pop("status"))
        if status != "aborted":
            raise ValueError(f"status must match const 'aborted', got '{status}'")

        cycle = d.pop("cycle")

        reason = d.pop("reason")

        def _parse_motor_temperature_c(data: object) -> list[float] | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, list):
                    raise TypeError()
                motor_temperature_c_type_0 = cast(list[float], data)

                return motor_temperature_c_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(list[float] | None | Unset, data)

        motor_temperature_c = _parse_motor_temperature_c(d.pop("motor_temperature_c", UNSET))

        aborted_measurement = cls(
            status=status,
            cycle=cycle,
            reason=reason,
            motor_temperature_c=motor_temperature_c,
        )

        return aborted_measurement
