from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.estimate import Estimate
    from ..models.identification_warning import IdentificationWarning
    from ..models.thermal import Thermal


T = TypeVar("T", bound="Identification")


@_attrs_define
class Identification:
    """
    Attributes:
        cell_id (int):
        applied (bool): True when the fitted model was stored on the cell.
        a (list[list[Estimate]]): A, points × axes [K/(N·m)²].
        b (list[list[Estimate]]): B, points × axes [K/(rad/s)²].
        gamma (list[Estimate]): γ per point [K].
        residual_std_k (list[float]): Residual standard deviation per point [K].
        degrees_of_freedom (int):
        confidence (float):
        t_quantile (float): Student quantile of the intervals.
        mean_relative_error (float): Mean |ΔT predicted − measured| / ΔT measured [-].
        max_relative_error (float):
        warnings (list[IdentificationWarning]): Parameters whose interval contains zero.
        at_bound (list[str]): Parameters held at zero by non_negative_resistances.
        thermal (None | Thermal): The fitted model with the cell's ambient and maximum temperatures (what apply=true
            stores); null when it leaves no budget.
        thermal_error (str | Unset):
    """

    cell_id: int
    applied: bool
    a: list[list[Estimate]]
    b: list[list[Estimate]]
    gamma: list[Estimate]
    residual_std_k: list[float]
    degrees_of_freedom: int
    confidence: float
    t_quantile: float
    mean_relative_error: float
    max_relative_error: float
    warnings: list[IdentificationWarning]
    at_bound: list[str]
    thermal: None | Thermal
    thermal_error: str | Unset = UNSET
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.thermal import Thermal  # noqa: PLC0415

        cell_id = self.cell_id

        applied = self.applied

        a = []
        for a_item_data in self.a:
            a_item = []
            for a_item_item_data in a_item_data:
                a_item_item = a_item_item_data.to_dict()
                a_item.append(a_item_item)

            a.append(a_item)

        b = []
        for b_item_data in self.b:
            b_item = []
            for b_item_item_data in b_item_data:
                b_item_item = b_item_item_data.to_dict()
                b_item.append(b_item_item)

            b.append(b_item)

        gamma = []
        for gamma_item_data in self.gamma:
            gamma_item = gamma_item_data.to_dict()
            gamma.append(gamma_item)

        residual_std_k = self.residual_std_k

        degrees_of_freedom = self.degrees_of_freedom

        confidence = self.confidence

        t_quantile = self.t_quantile

        mean_relative_error = self.mean_relative_error

        max_relative_error = self.max_relative_error

        warnings = []
        for warnings_item_data in self.warnings:
            warnings_item = warnings_item_data.to_dict()
            warnings.append(warnings_item)

        at_bound = self.at_bound

        thermal: dict[str, Any] | None
        if isinstance(self.thermal, Thermal):
            thermal = self.thermal.to_dict()
        else:
            thermal = self.thermal

        thermal_error = self.thermal_error

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "cell_id": cell_id,
                "applied": applied,
                "a": a,
                "b": b,
                "gamma": gamma,
                "residual_std_k": residual_std_k,
                "degrees_of_freedom": degrees_of_freedom,
                "confidence": confidence,
                "t_quantile": t_quantile,
                "mean_relative_error": mean_relative_error,
                "max_relative_error": max_relative_error,
                "warnings": warnings,
                "at_bound": at_bound,
                "thermal": thermal,
            }
        )
        if thermal_error is not UNSET:
            field_dict["thermal_error"] = thermal_error

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.estimate import Estimate  # noqa: PLC0415
        from ..models.identification_warning import IdentificationWarning  # noqa: PLC0415
        from ..models.thermal import Thermal  # noqa: PLC0415

        d = dict(src_dict)
        cell_id = d.pop("cell_id")

        applied = d.pop("applied")

        a = []
        _a = d.pop("a")
        for a_item_data in _a:
            a_item = []
            _a_item = a_item_data
            for a_item_item_data in _a_item:
                a_item_item = Estimate.from_dict(a_item_item_data)

                a_item.append(a_item_item)

            a.append(a_item)

        b = []
        _b = d.pop("b")
        for b_item_data in _b:
            b_item = []
            _b_item = b_item_data
            for b_item_item_data in _b_item:
                b_item_item = Estimate.from_dict(b_item_item_data)

                b_item.append(b_item_item)

            b.append(b_item)

        gamma = []
        _gamma = d.pop("gamma")
        for gamma_item_data in _gamma:
            gamma_item = Estimate.from_dict(gamma_item_data)

            gamma.append(gamma_item)

        residual_std_k = cast(list[float], d.pop("residual_std_k"))

        degrees_of_freedom = d.pop("degrees_of_freedom")

        confidence = d.pop("confidence")

        t_quantile = d.pop("t_quantile")

        mean_relative_error = d.pop("mean_relative_error")

        max_relative_error = d.pop("max_relative_error")

        warnings = []
        _warnings = d.pop("warnings")
        for warnings_item_data in _warnings:
            warnings_item = IdentificationWarning.from_dict(warnings_item_data)

            warnings.append(warnings_item)

        at_bound = cast(list[str], d.pop("at_bound"))

        def _parse_thermal(data: object) -> None | Thermal:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                thermal_type_0 = Thermal.from_dict(data)

                return thermal_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | Thermal, data)

        thermal = _parse_thermal(d.pop("thermal"))

        thermal_error = d.pop("thermal_error", UNSET)

        identification = cls(
            cell_id=cell_id,
            applied=applied,
            a=a,
            b=b,
            gamma=gamma,
            residual_std_k=residual_std_k,
            degrees_of_freedom=degrees_of_freedom,
            confidence=confidence,
            t_quantile=t_quantile,
            mean_relative_error=mean_relative_error,
            max_relative_error=max_relative_error,
            warnings=warnings,
            at_bound=at_bound,
            thermal=thermal,
            thermal_error=thermal_error,
        )

        identification.additional_properties = d
        return identification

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
