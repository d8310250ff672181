from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.session_strategy import SessionStrategy
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bang_zero_bang_generator import BangZeroBangGenerator
    from ..models.penalty_settings import PenaltySettings
    from ..models.safety_settings import SafetySettings
    from ..models.spline_generator import SplineGenerator
    from ..models.stop_rule import StopRule


T = TypeVar("T", bound="SessionStart")


@_attrs_define
class SessionStart:
    """The task to optimize and the session's settings; every setting but `generator` has a
    default. Unknown members are rejected; a setting that is null takes its default.

        Attributes:
            task_id (int): The task of the cell to optimize.
            generator (BangZeroBangGenerator | SplineGenerator): How motions are generated and which parameters are
                optimized, tagged by `kind`.
            penalty (PenaltySettings | Unset):
            stop (StopRule | Unset):
            rho_begin (float | None | Unset): Initial trust-region radius of NEWUOA, in units of the parameter box half-
                width [-]. Default: 0.15.
            cycles_per_evaluation (int | None | Unset): Cycles measured and averaged per evaluation. Default: 1.
            sample_period_s (float | None | Unset): Sample period of the gateway, for the samples of spline motions [s].
                Default: 0.004.
            safety (SafetySettings | Unset): How the session stays safe under measurement noise. A cycle counts as within
                the limits
                only when an upper confidence bound of its stabilized temperature is under T_max; before a
                cycle becomes the result, fresh cycles of it confirm the bound (Student t on the learnt
                noise, normal on a told one). A motor temperature reading above the guard makes the session
                hand out its safest known cycle until a reading is back under it.
            strategy (None | SessionStrategy | Unset): How the next cycle is picked. `model`: the cell's model, corrected by
                what was
                measured (modifier adaptation), proposes each cycle, and NEWUOA takes over when the
                model proves too wrong (BANG-zero-BANG sessions only). `derivative_free`: NEWUOA inside
                the penalty method, the paper's upper level. Absent or null: `derivative_free`.
                On a noise-free simulated cell the model strategy ends within 0.03 % of the best
                BANG-zero-BANG cycle in 7 cycles where `derivative_free` takes 65 or more; under
                measurement noise it stays within the limits but may end without a confirmed gain.
    """

    task_id: int
    generator: BangZeroBangGenerator | SplineGenerator
    penalty: PenaltySettings | Unset = UNSET
    stop: StopRule | Unset = UNSET
    rho_begin: float | None | Unset = 0.15
    cycles_per_evaluation: int | None | Unset = 1
    sample_period_s: float | None | Unset = 0.004
    safety: SafetySettings | Unset = UNSET
    strategy: None | SessionStrategy | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.bang_zero_bang_generator import BangZeroBangGenerator  # noqa: PLC0415

        task_id = self.task_id

        generator: dict[str, Any]
        if isinstance(self.generator, BangZeroBangGenerator):
            generator = self.generator.to_dict()
        else:
            generator = self.generator.to_dict()

        penalty: dict[str, Any] | Unset = UNSET
        if not isinstance(self.penalty, Unset):
            penalty = self.penalty.to_dict()

        stop: dict[str, Any] | Unset = UNSET
        if not isinstance(self.stop, Unset):
            stop = self.stop.to_dict()

        rho_begin: float | None | Unset
        if isinstance(self.rho_begin, Unset):
            rho_begin = UNSET
        else:
            rho_begin = self.rho_begin

        cycles_per_evaluation: int | None | Unset
        if isinstance(self.cycles_per_evaluation, Unset):
            cycles_per_evaluation = UNSET
        else:
            cycles_per_evaluation = self.cycles_per_evaluation

        sample_period_s: float | None | Unset
        if isinstance(self.sample_period_s, Unset):
            sample_period_s = UNSET
        else:
            sample_period_s = self.sample_period_s

        safety: dict[str, Any] | Unset = UNSET
        if not isinstance(self.safety, Unset):
            safety = self.safety.to_dict()

        strategy: None | str | Unset
        if isinstance(self.strategy, Unset):
            strategy = UNSET
        elif isinstance(self.strategy, SessionStrategy):
            strategy = self.strategy.value
        else:
            strategy = self.strategy

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "task_id": task_id,
                "generator": generator,
            }
        )
        if penalty is not UNSET:
            field_dict["penalty"] = penalty
        if stop is not UNSET:
            field_dict["stop"] = stop
        if rho_begin is not UNSET:
            field_dict["rho_begin"] = rho_begin
        if cycles_per_evaluation is not UNSET:
            field_dict["cycles_per_evaluation"] = cycles_per_evaluation
        if sample_period_s is not UNSET:
            field_dict["sample_period_s"] = sample_period_s
        if safety is not UNSET:
            field_dict["safety"] = safety
        if strategy is not UNSET:
            field_dict["strategy"] = strategy

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.bang_zero_bang_generator import BangZeroBangGenerator  # noqa: PLC0415
        from ..models.penalty_settings import PenaltySettings  # noqa: PLC0415
        from ..models.safety_settings import SafetySettings  # noqa: PLC0415
        from ..models.spline_generator import SplineGenerator  # noqa: PLC0415
        from ..models.stop_rule import StopRule  # noqa: PLC0415

        d = dict(src_dict)
        task_id = d.pop("task_id")

        def _parse_generator(data: object) -> BangZeroBangGenerator | SplineGenerator:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_session_generator_type_0 = BangZeroBangGenerator.from_dict(data)

                return componentsschemas_session_generator_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_session_generator_type_1 = SplineGenerator.from_dict(data)

            return componentsschemas_session_generator_type_1

        generator = _parse_generator(d.pop("generator"))

        _penalty = d.pop("penalty", UNSET)
        penalty: PenaltySettings | Unset
        if isinstance(_penalty, Unset):
            penalty = UNSET
        else:
            penalty = PenaltySettings.from_dict(_penalty)

        _stop = d.pop("stop", UNSET)
        stop: StopRule | Unset
        if isinstance(_stop, Unset):
            stop = UNSET
        else:
            stop = StopRule.from_dict(_stop)

        def _parse_rho_begin(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        rho_begin = _parse_rho_begin(d.pop("rho_begin", UNSET))

        def _parse_cycles_per_evaluation(data: object) -> int | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(int | None | Unset, data)

        cycles_per_evaluation = _parse_cycles_per_evaluation(d.pop("cycles_per_evaluation", UNSET))

        def _parse_sample_period_s(data: object) -> float | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            return cast(float | None | Unset, data)

        sample_period_s = _parse_sample_period_s(d.pop("sample_period_s", UNSET))

        _safety = d.pop("safety", UNSET)
        safety: SafetySettings | Unset
        if isinstance(_safety, Unset):
            safety = UNSET
        else:
            safety = SafetySettings.from_dict(_safety)

        def _parse_strategy(data: object) -> None | SessionStrategy | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                strategy_type_0 = SessionStrategy(data)

                return strategy_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | SessionStrategy | Unset, data)

        strategy = _parse_strategy(d.pop("strategy", UNSET))

        session_start = cls(
            task_id=task_id,
            generator=generator,
            penalty=penalty,
            stop=stop,
            rho_begin=rho_begin,
            cycles_per_evaluation=cycles_per_evaluation,
            sample_period_s=sample_period_s,
            safety=safety,
            strategy=strategy,
        )

        return session_start
