from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.optimizer_state import OptimizerState
from ..models.session_progress_phase import SessionProgressPhase
from ..models.session_strategy import SessionStrategy
from ..models.stop_reason import StopReason
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.guard_status import GuardStatus
    from ..models.motion_binding import MotionBinding
    from ..models.thermal_noise import ThermalNoise


T = TypeVar("T", bound="SessionProgress")


@_attrs_define
class SessionProgress:
    """The optimizer's status, for dashboards. Per-point arrays follow the thermal model's points.

    Attributes:
        state (OptimizerState): The optimizer's state; unlike the session's, never paused or cancelled.
        phase (SessionProgressPhase):
        cycles_used (int): Cycles measured, aborted ones included.
        evaluations (int):
        retreats (int): Retreats to slower settings made to find a feasible start.
        constraints (list[float]): Scaled constraint per point of the last evaluation, (T_pred − T_max)/(T_max − γ −
            T_amb), ≤ 0 within the limit [-].
        predicted_temperature_c (list[float]): Predicted stabilized temperature per point of the last evaluation [°C].
        best_predicted_temperature_c (list[float]): Predicted stabilized temperature per point of the best feasible
            evaluation [°C].
        max_temperature_c (list[float]): Temperature limit per point [°C].
        multipliers (list[float]): Multipliers λ of the augmented Lagrangian (empty for the other methods).
        penalties (list[float]): Penalties σ per point.
        outer_iteration (int):
        stop_reason (None | StopReason | Unset):
        pending_cycle (int | None | Unset): Cycle number the session waits for.
        nominal_cycle_time_s (float | None | Unset): Measured cycle time of the nominal settings [s].
        nominal_feasible (bool | None | Unset): Whether the nominal settings were measured within the limits.
        current_cycle_time_s (float | None | Unset): Mean cycle time of the last completed evaluation [s].
        best_cycle_time_s (float | None | Unset): Best cycle time measured within the limits [s].
        gain (float | None | Unset): 1 − best/nominal [-].
        trust_radius (float | None | Unset): Trust-region radius of the running strategy [-]; NEWUOA's in units of the
            box half-width, the model strategy's in units of the box width.
        message (None | str | Unset): A sentence for the operator when something needs attention.
        limited_by (list[MotionBinding] | Unset): Per motion, what keeps it from running faster at the last completed
            evaluation (empty before one).
        best_limited_by (list[MotionBinding] | Unset): Per motion, what keeps it from running faster at the best
            feasible evaluation (empty before one).
        candidate_cycle_time_s (float | None | Unset): Fastest cycle time screened within the limits but not yet
            confirmed by fresh cycles [s].
        thermal_noise (ThermalNoise | Unset): The noise of one cycle's predicted stabilized temperature, as the session
            knows it.
        guard (GuardStatus | None | Unset): The live guard while a motor temperature reading holds the session on its
            safest known cycle; null otherwise.
        guard_cycles (int | Unset): Cycles handed out by the live guard so far.
        strategy (SessionStrategy | Unset): How a session picks its next cycle, as `SessionStart.strategy` describes.
        improving_cycles (int | Unset): Cycles of start, retreat and optimizer points that became the fastest cycle
            screened within the limits.
        exploring_cycles (int | Unset): Cycles of start, retreat and optimizer points that did not (the rest are the
            nominal's, confirmations and the guard's).
    """

    state: OptimizerState
    phase: SessionProgressPhase
    cycles_used: int
    evaluations: int
    retreats: int
    constraints: list[float]
    predicted_temperature_c: list[float]
    best_predicted_temperature_c: list[float]
    max_temperature_c: list[float]
    multipliers: list[float]
    penalties: list[float]
    outer_iteration: int
    stop_reason: None | StopReason | Unset = UNSET
    pending_cycle: int | None | Unset = UNSET
    nominal_cycle_time_s: float | None | Unset = UNSET
    nominal_feasible: bool | None | Unset = UNSET
    current_cycle_time_s: float | None | Unset = UNSET
    best_cycle_time_s: float | None | Unset = UNSET
    gain: float | None | Unset = UNSET
    trust_radius: float | None | Unset = UNSET
    message: None | str | Unset = UNSET
    limited_by: list[MotionBinding] | Unset = UNSET
    best_limited_by: list[MotionBinding] | Unset = UNSET
    candidate_cycle_time_s: float | None | Unset = UNSET
    thermal_noise: ThermalNoise | Unset = UNSET
    guard: GuardStatus | None | Unset = UNSET
    guard_cycles: int | Unset = UNSET
    strategy: SessionStrategy | Unset = UNSET
    improving_cycles: int | Unset = UNSET
    exploring_cycles: int | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.guard_status import GuardStatus  # noqa: PLC0415

        state = self.state.value

        phase = self.phase.value

        cycles_used = self.cycles_used

        evaluations = self.evaluations

        retreats = self.retreats

        constraints = self.constraints

        predicted_temperature_c = self.predicted_temperature_c

        best_predicted_temperature_c = self.best_predicted_temperature_c

        max_temperature_c = self.max_temperature_c

        multipliers = self.multipliers

        penalties = self.penalties

        outer_iteration = self.outer_iteration

        stop_reason: None | str | Unset
        if isinstance(self.stop_reason, Unset):
            stop_reason = UNSET
        elif isinstance(self.stop_reason, StopReason):
            stop_reason = self.stop_reason.value
        else:
            stop_reason = self.stop_reason

        pending_cycle: int | None | Unset
        if isinstance(self.pending_cycle, Unset):
            pending_cycle = UNSET
        else:
            pending_cycle = self.pending_cycle

        nominal_cycle_time_s: float | None | Unset
        if isinstance(self.nominal_cycle_time_s, Unset):
            nominal_cycle_time_s = UNSET
        else:
            nominal_cycle_time_s = self.nominal_cycle_time_s

        nominal_feasible: bool | None | Unset
        if isinstance(self.nominal_feasible, Unset):
            nominal_feasible = UNSET
        else:
            nominal_feasible = self.nominal_feasible

        current_cycle_time_s: float | None | Unset
        if isinstance(self.current_cycle_time_s, Unset):
            current_cycle_time_s = UNSET
        else:
            current_cycle_time_s = self.current_cycle_time_s

        best_cycle_time_s: float | None | Unset
        if isinstance(self.best_cycle_time_s, Unset):
            best_cycle_time_s = UNSET
        else:
            best_cycle_time_s = self.best_cycle_time_s

        gain: float | None | Unset
        if isinstance(self.gain, Unset):
            gain = UNSET
        else:
            gain = self.gain

        trust_radius: float | None | Unset
        if isinstance(self.trust_radius, Unset):
            trust_radius = UNSET
        else:
            trust_radius = self.trust_radius

        message: None | str | Unset
        if isinstance(self.message, Unset):
            message = UNSET
        else:
            message = self.message

        limited_by: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.limited_by, Unset):
            limited_by = []
            for limited_by_item_data in self.limited_by:
                limited_by_item = limited_by_item_data.to_dict()
                limited_by.append(limited_by_item)

        best_limited_by: list[dict[str, Any]] | Unset = UNSET
        if not isinstance(self.best_limited_by, Unset):
            best_limited_by = []
            for best_limited_by_item_data in self.best_limited_by:
                best_limited_by_item = best_limited_by_item_data.to_dict()
                best_limited_by.append(best_limited_by_item)

        candidate_cycle_time_s: float | None | Unset
        if isinstance(self.candidate_cycle_time_s, Unset):
            candidate_cycle_time_s = UNSET
        else:
            candidate_cycle_time_s = self.candidate_cycle_time_s

        thermal_noise: dict[str, Any] | Unset = UNSET
        if not isinstance(self.thermal_noise, Unset):
            thermal_noise = self.thermal_noise.to_dict()

        guard: dict[str, Any] | None | Unset
        if isinstance(self.guard, Unset):
            guard = UNSET
        elif isinstance(self.guard, GuardStatus):
            guard = self.guard.to_dict()
        else:
            guard = self.guard

        guard_cycles = self.guard_cycles

        strategy: str | Unset = UNSET
        if not isinstance(self.strategy, Unset):
            strategy = self.strategy.value

        improving_cycles = self.improving_cycles

        exploring_cycles = self.exploring_cycles

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "state": state,
                "phase": phase,
                "cycles_used": cycles_used,
                "evaluations": evaluations,
                "retreats": retreats,
                "constraints": constraints,
                "predicted_temperature_c": predicted_temperature_c,
                "best_predicted_temperature_c": best_predicted_temperature_c,
                "max_temperature_c": max_temperature_c,
                "multipliers": multipliers,
                "penalties": penalties,
                "outer_iteration": outer_iteration,
            }
        )
        if stop_reason is not UNSET:
            field_dict["stop_reason"] = stop_reason
        if pending_cycle is not UNSET:
            field_dict["pending_cycle"] = pending_cycle
        if nominal_cycle_time_s is not UNSET:
            field_dict["nominal_cycle_time_s"] = nominal_cycle_time_s
        if nominal_feasible is not UNSET:
            field_dict["nominal_feasible"] = nominal_feasible
        if current_cycle_time_s is not UNSET:
            field_dict["current_cycle_time_s"] = current_cycle_time_s
        if best_cycle_time_s is not UNSET:
            field_dict["best_cycle_time_s"] = best_cycle_time_s
        if gain is not UNSET:
            field_dict["gain"] = gain
        if trust_radius is not UNSET:
            field_dict["trust_radius"] = trust_radius
        if message is not UNSET:
            field_dict["message"] = message
        if limited_by is not UNSET:
            field_dict["limited_by"] = limited_by
        if best_limited_by is not UNSET:
            field_dict["best_limited_by"] = best_limited_by
        if candidate_cycle_time_s is not UNSET:
            field_dict["candidate_cycle_time_s"] = candidate_cycle_time_s
        if thermal_noise is not UNSET:
            field_dict["thermal_noise"] = thermal_noise
        if guard is not UNSET:
            field_dict["guard"] = guard
        if guard_cycles is not UNSET:
            field_dict["guard_cycles"] = guard_cycles
        if strategy is not UNSET:
            field_dict["strategy"] = strategy
        if improving_cycles is not UNSET:
            field_dict["improving_cycles"] = improving_cycles
        if exploring_cycles is not UNSET:
            field_dict["exploring_cycles"] = exploring_cycles

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.guard_status import GuardStatus  # noqa: PLC0415
        from ..models.motion_binding import MotionBinding  # noqa: PLC0415
        from ..models.thermal_noise import ThermalNoise  # noqa: PLC0415

        d = dict(src_dict)
        state = OptimizerState(d.pop("state"))

        phase = SessionProgressPhase(d.pop("phase"))

        cycles_used = d.pop("cycles_used")

        evaluations = d.pop("evaluations")

        retreats = d.pop("retreats")

        constraints = cast(list[float], d.pop("constraints"))

        predicted_temperature_c = cast(list[float], d.pop("predicted_temperature_c"))

        best_predicted_temperature_c = cast(list[float], d.pop("best_predicted_temperature_c"))

        max_temperature_c = cast(list[float], d.pop("max_temperature_c"))

        multipliers = cast(list[float], d.pop("multipliers"))

        penalties = cast(list[float], d.pop("penalties"))

        outer_iteration = d.pop("outer_iteration")

        def _parse_stop_reason(data: object) -> None | StopReason | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                stop_reason_type_0 = StopReason(data)

                return stop_reason_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | StopReason | Unset, data)

        stop_reason = _parse_stop_reason(d.pop("stop_reason", UNSET))

        def _parse_pending_cycle(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        pending_cycle = _parse_pending_cycle(d.pop("pending_cycle", UNSET))

        def _parse_nominal_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        nominal_cycle_time_s = _parse_nominal_cycle_time_s(d.pop("nominal_cycle_time_s", UNSET))

        def _parse_nominal_feasible(data: object) -> bool | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(bool | None | Unset, data)

        nominal_feasible = _parse_nominal_feasible(d.pop("nominal_feasible", UNSET))

        def _parse_current_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        current_cycle_time_s = _parse_current_cycle_time_s(d.pop("current_cycle_time_s", UNSET))

        def _parse_best_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        best_cycle_time_s = _parse_best_cycle_time_s(d.pop("best_cycle_time_s", UNSET))

        def _parse_gain(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        gain = _parse_gain(d.pop("gain", UNSET))

        def _parse_trust_radius(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        trust_radius = _parse_trust_radius(d.pop("trust_radius", UNSET))

        def _parse_message(data: object) -> None | str | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(None | str | Unset, data)

        message = _parse_message(d.pop("message", UNSET))

        _limited_by = d.pop("limited_by", UNSET)
        limited_by: list[MotionBinding] | Unset = UNSET
        if _limited_by is not UNSET:
            limited_by = []
            for limited_by_item_data in _limited_by:
                limited_by_item = MotionBinding.from_dict(limited_by_item_data)

                limited_by.append(limited_by_item)

        _best_limited_by = d.pop("best_limited_by", UNSET)
        best_limited_by: list[MotionBinding] | Unset = UNSET
        if _best_limited_by is not UNSET:
            best_limited_by = []
            for best_limited_by_item_data in _best_limited_by:
                best_limited_by_item = MotionBinding.from_dict(best_limited_by_item_data)

                best_limited_by.append(best_limited_by_item)

        def _parse_candidate_cycle_time_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        candidate_cycle_time_s = _parse_candidate_cycle_time_s(d.pop("candidate_cycle_time_s", UNSET))

        _thermal_noise = d.pop("thermal_noise", UNSET)
        thermal_noise: ThermalNoise | Unset
        if isinstance(_thermal_noise, Unset):
            thermal_noise = UNSET
        else:
            thermal_noise = ThermalNoise.from_dict(_thermal_noise)

        def _parse_guard(data: object) -> GuardStatus | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                guard_type_0 = GuardStatus.from_dict(data)

                return guard_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(GuardStatus | None | Unset, data)

        guard = _parse_guard(d.pop("guard", UNSET))

        guard_cycles = d.pop("guard_cycles", UNSET)

        _strategy = d.pop("strategy", UNSET)
        strategy: SessionStrategy | Unset
        if isinstance(_strategy, Unset):
            strategy = UNSET
        else:
            strategy = SessionStrategy(_strategy)

        improving_cycles = d.pop("improving_cycles", UNSET)

        exploring_cycles = d.pop("exploring_cycles", UNSET)

        session_progress = cls(
            state=state,
            phase=phase,
            cycles_used=cycles_used,
            evaluations=evaluations,
            retreats=retreats,
            constraints=constraints,
            predicted_temperature_c=predicted_temperature_c,
            best_predicted_temperature_c=best_predicted_temperature_c,
            max_temperature_c=max_temperature_c,
            multipliers=multipliers,
            penalties=penalties,
            outer_iteration=outer_iteration,
            stop_reason=stop_reason,
            pending_cycle=pending_cycle,
            nominal_cycle_time_s=nominal_cycle_time_s,
            nominal_feasible=nominal_feasible,
            current_cycle_time_s=current_cycle_time_s,
            best_cycle_time_s=best_cycle_time_s,
            gain=gain,
            trust_radius=trust_radius,
            message=message,
            limited_by=limited_by,
            best_limited_by=best_limited_by,
            candidate_cycle_time_s=candidate_cycle_time_s,
            thermal_noise=thermal_noise,
            guard=guard,
            guard_cycles=guard_cycles,
            strategy=strategy,
            improving_cycles=improving_cycles,
            exploring_cycles=exploring_cycles,
        )

        session_progress.additional_properties = d
        return session_progress

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
