from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.mean_squares_duty import MeanSquaresDuty
    from ..models.traces_duty import TracesDuty


T = TypeVar("T", bound="CompletedMeasurement")


@_attrs_define
class CompletedMeasurement:
    """
    Attributes:
        status (Literal['completed']):
        cycle (int): Cycle number of the request that was run.
        cycle_time_s (float): Measured cycle time, from the start of the first motion to the start of the next cycle,
            waits included [s].
        duty (MeanSquaresDuty | TracesDuty): Torques and velocities over the whole cycle, tagged by `kind`: from the
            start of the
            first motion to the start of the next cycle, dwells and PLC waits included. During a
            dwell the motors still hold the arm against gravity: the torque then is the holding
            torque (large on a shoulder axis), the velocity 0, and both belong in the means, since
            the stabilized temperature of eq. (1) is driven by the mean over the cycle period.
        motor_temperature_c (list[float] | None | Unset): Motor temperatures read with the cycle, per thermal point
            [°C]; above the session's guard the session hands out its safest known cycle.
    """

    status: Literal["completed"]
    cycle: int
    cycle_time_s: float
    duty: MeanSquaresDuty | TracesDuty
    motor_temperature_c: list[float] | None | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.traces_duty import TracesDuty  # noqa: PLC0415

        status = self.status

        cycle = self.cycle

        cycle_time_s = self.cycle_time_s

        duty: dict[str, Any]
        if isinstance(self.duty, TracesDuty):
            duty = self.duty.to_dict()
        else:
            duty = self.duty.to_dict()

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
                "cycle_time_s": cycle_time_s,
                "duty": duty,
            }
        )
        if motor_temperature_c is not UNSET:
            field_dict["motor_temperature_c"] = motor_temperature_c

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.mean_squares_duty import MeanSquaresDuty  # noqa: PLC0415
        from ..models.traces_duty import TracesDuty  # noqa: PLC0415

        d = dict(src_dict)
        status = cast(Literal["completed"], d.pop("status"))
        if status != "completed":
            raise ValueError(f"status must match const 'completed', got '{status}'")

        cycle = d.pop("cycle")

        cycle_time_s = d.pop("cycle_time_s")

        def _parse_duty(data: object) -> MeanSquaresDuty | TracesDuty:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_measured_duty_type_0 = TracesDuty.from_dict(data)

                return componentsschemas_measured_duty_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_measured_duty_type_1 = MeanSquaresDuty.from_dict(data)

            return componentsschemas_measured_duty_type_1

        duty = _parse_duty(d.pop("duty"))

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

        completed_measurement = cls(
            status=status,
            cycle=cycle,
            cycle_time_s=cycle_time_s,
            duty=duty,
            motor_temperature_c=motor_temperature_c,
        )

        return completed_measurement
