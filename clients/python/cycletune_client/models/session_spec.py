from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.session_strategy import SessionStrategy
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.bang_zero_bang_generator import BangZeroBangGenerator
    from ..models.penalty_settings import PenaltySettings
    from ..models.safety_settings import SafetySettings
    from ..models.spline_generator import SplineGenerator
    from ..models.stop_rule import StopRule


T = TypeVar("T", bound="SessionSpec")


@_attrs_define
class SessionSpec:
    """The settings of a session, defaults filled in.

    Attributes:
        generator (BangZeroBangGenerator | SplineGenerator): How motions are generated and which parameters are
            optimized, tagged by `kind`.
        penalty (PenaltySettings):
        stop (StopRule):
        rho_begin (float):
        cycles_per_evaluation (int):
        sample_period_s (float):
        safety (SafetySettings): How the session stays safe under measurement noise. A cycle counts as within the limits
            only when an upper confidence bound of its stabilized temperature is under T_max; before a
            cycle becomes the result, fresh cycles of it confirm the bound (Student t on the learnt
            noise, normal on a told one). A motor temperature reading above the guard makes the session
            hand out its safest known cycle until a reading is back under it.
        strategy (None | SessionStrategy | Unset): The strategy asked for; null for the default (`derivative_free`).
    """

    generator: BangZeroBangGenerator | SplineGenerator
    penalty: PenaltySettings
    stop: StopRule
    rho_begin: float
    cycles_per_evaluation: int
    sample_period_s: float
    safety: SafetySettings
    strategy: None | SessionStrategy | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.bang_zero_bang_generator import BangZeroBangGenerator  # noqa: PLC0415

        generator: dict[str, Any]
        if isinstance(self.generator, BangZeroBangGenerator):
            generator = self.generator.to_dict()
        else:
            generator = self.generator.to_dict()

        penalty = self.penalty.to_dict()

        stop = self.stop.to_dict()

        rho_begin = self.rho_begin

        cycles_per_evaluation = self.cycles_per_evaluation

        sample_period_s = self.sample_period_s

        safety = self.safety.to_dict()

        strategy: None | str | Unset
        if isinstance(self.strategy, Unset):
            strategy = UNSET
        elif isinstance(self.strategy, SessionStrategy):
            strategy = self.strategy.value
        else:
            strategy = self.strategy

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "generator": generator,
                "penalty": penalty,
                "stop": stop,
                "rho_begin": rho_begin,
                "cycles_per_evaluation": cycles_per_evaluation,
                "sample_period_s": sample_period_s,
                "safety": safety,
            }
        )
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

        penalty = PenaltySettings.from_dict(d.pop("penalty"))

        stop = StopRule.from_dict(d.pop("stop"))

        rho_begin = d.pop("rho_begin")

        cycles_per_evaluation = d.pop("cycles_per_evaluation")

        sample_period_s = d.pop("sample_period_s")

        safety = SafetySettings.from_dict(d.pop("safety"))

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

        session_spec = cls(
            generator=generator,
            penalty=penalty,
            stop=stop,
            rho_begin=rho_begin,
            cycles_per_evaluation=cycles_per_evaluation,
            sample_period_s=sample_period_s,
            safety=safety,
            strategy=strategy,
        )

        session_spec.additional_properties = d
        return session_spec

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
