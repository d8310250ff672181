from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

if TYPE_CHECKING:
    from ..models.cycle_trace import CycleTrace


T = TypeVar("T", bound="SessionProfiles")


@_attrs_define
class SessionProfiles:
    """
    Attributes:
        session_id (int):
        samples (int): Evenly spread samples per motion (breakpoints come on top).
        velocity_limit (list[float]): Joint speed limit per axis [rad/s].
        torque_limit (list[float]): Joint torque limit per axis [N·m].
        current (CycleTrace | None): The pending cycle; null once the session has ended.
        best (CycleTrace | None): The best cycle measured within the temperature limits; null before any.
    """

    session_id: int
    samples: int
    velocity_limit: list[float]
    torque_limit: list[float]
    current: CycleTrace | None
    best: CycleTrace | None
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.cycle_trace import CycleTrace  # noqa: PLC0415

        session_id = self.session_id

        samples = self.samples

        velocity_limit = self.velocity_limit

        torque_limit = self.torque_limit

        current: dict[str, Any] | None
        if isinstance(self.current, CycleTrace):
            current = self.current.to_dict()
        else:
            current = self.current

        best: dict[str, Any] | None
        if isinstance(self.best, CycleTrace):
            best = self.best.to_dict()
        else:
            best = self.best

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "session_id": session_id,
                "samples": samples,
                "velocity_limit": velocity_limit,
                "torque_limit": torque_limit,
                "current": current,
                "best": best,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.cycle_trace import CycleTrace  # noqa: PLC0415

        d = dict(src_dict)
        session_id = d.pop("session_id")

        samples = d.pop("samples")

        velocity_limit = cast(list[float], d.pop("velocity_limit"))

        torque_limit = cast(list[float], d.pop("torque_limit"))

        def _parse_current(data: object) -> CycleTrace | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                current_type_0 = CycleTrace.from_dict(data)

                return current_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CycleTrace | None, data)

        current = _parse_current(d.pop("current"))

        def _parse_best(data: object) -> CycleTrace | None:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                best_type_0 = CycleTrace.from_dict(data)

                return best_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(CycleTrace | None, data)

        best = _parse_best(d.pop("best"))

        session_profiles = cls(
            session_id=session_id,
            samples=samples,
            velocity_limit=velocity_limit,
            torque_limit=torque_limit,
            current=current,
            best=best,
        )

        session_profiles.additional_properties = d
        return session_profiles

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
