from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar

from attrs import define as _attrs_define

from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.calibration_run import CalibrationRun


T = TypeVar("T", bound="IdentificationRequest")


@_attrs_define
class IdentificationRequest:
    """
    Attributes:
        runs (list[CalibrationRun]):
        confidence (float | Unset): Confidence level of the intervals; closer to 1 the Student quantile grows without
            bound. Default: 0.95.
        non_negative_resistances (bool | Unset): Fit A >= 0 and B >= 0 (constrained least squares). Default: False.
    """

    runs: list[CalibrationRun]
    confidence: float | Unset = 0.95
    non_negative_resistances: bool | Unset = False

    def to_dict(self) -> dict[str, Any]:
        runs = []
        for runs_item_data in self.runs:
            runs_item = runs_item_data.to_dict()
            runs.append(runs_item)

        confidence = self.confidence

        non_negative_resistances = self.non_negative_resistances

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "runs": runs,
            }
        )
        if confidence is not UNSET:
            field_dict["confidence"] = confidence
        if non_negative_resistances is not UNSET:
            field_dict["non_negative_resistances"] = non_negative_resistances

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.calibration_run import CalibrationRun  # noqa: PLC0415

        d = dict(src_dict)
        runs = []
        _runs = d.pop("runs")
        for runs_item_data in _runs:
            runs_item = CalibrationRun.from_dict(runs_item_data)

            runs.append(runs_item)

        confidence = d.pop("confidence", UNSET)

        non_negative_resistances = d.pop("non_negative_resistances", UNSET)

        identification_request = cls(
            runs=runs,
            confidence=confidence,
            non_negative_resistances=non_negative_resistances,
        )

        return identification_request
