from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define

from ..models.prediction_request_quadrature_type_1 import PredictionRequestQuadratureType1
from ..models.prediction_request_quadrature_type_2_type_1 import PredictionRequestQuadratureType2Type1
from ..models.prediction_request_quadrature_type_3_type_1 import PredictionRequestQuadratureType3Type1
from ..types import UNSET, Unset

if TYPE_CHECKING:
    from ..models.prediction_mean_squares import PredictionMeanSquares
    from ..models.prediction_trace import PredictionTrace


T = TypeVar("T", bound="PredictionRequest")


@_attrs_define
class PredictionRequest:
    """The cycle's `trace`, or its `mean_squares`; a member that is null counts as absent.

    Attributes:
        trace (None | PredictionTrace | Unset):
        quadrature (None | PredictionRequestQuadratureType1 | PredictionRequestQuadratureType2Type1 |
            PredictionRequestQuadratureType3Type1 | Unset): `linear_interpolant`: exact ∫x² of the signal linear between
            samples, Σ h(a² + ab +
            b²)/3. `trapezoid`: eq. (36), Σ h(a² + b²)/2. `simpson`: composite Simpson on x²,
            evenly spaced timestamps only (steps within 1e-6 of the mean step), else a 422.
            With a trace only (a 422 with `mean_squares`); absent or null: `linear_interpolant`.
        mean_squares (None | PredictionMeanSquares | Unset):
    """

    trace: None | PredictionTrace | Unset = UNSET
    quadrature: (
        None
        | PredictionRequestQuadratureType1
        | PredictionRequestQuadratureType2Type1
        | PredictionRequestQuadratureType3Type1
        | Unset
    ) = UNSET
    mean_squares: None | PredictionMeanSquares | Unset = UNSET

    def to_dict(self) -> dict[str, Any]:
        from ..models.prediction_mean_squares import PredictionMeanSquares  # noqa: PLC0415
        from ..models.prediction_trace import PredictionTrace  # noqa: PLC0415

        trace: dict[str, Any] | None | Unset
        if isinstance(self.trace, Unset):
            trace = UNSET
        elif isinstance(self.trace, PredictionTrace):
            trace = self.trace.to_dict()
        else:
            trace = self.trace

        quadrature: None | str | Unset
        if isinstance(self.quadrature, Unset):
            quadrature = UNSET
        elif isinstance(self.quadrature, PredictionRequestQuadratureType1):
            quadrature = self.quadrature.value
        elif isinstance(self.quadrature, PredictionRequestQuadratureType2Type1):
            quadrature = self.quadrature.value
        elif isinstance(self.quadrature, PredictionRequestQuadratureType3Type1):
            quadrature = self.quadrature.value
        else:
            quadrature = self.quadrature

        mean_squares: dict[str, Any] | None | Unset
        if isinstance(self.mean_squares, Unset):
            mean_squares = UNSET
        elif isinstance(self.mean_squares, PredictionMeanSquares):
            mean_squares = self.mean_squares.to_dict()
        else:
            mean_squares = self.mean_squares

        field_dict: dict[str, Any] = {}

        field_dict.update({})
        if trace is not UNSET:
            field_dict["trace"] = trace
        if quadrature is not UNSET:
            field_dict["quadrature"] = quadrature
        if mean_squares is not UNSET:
            field_dict["mean_squares"] = mean_squares

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.prediction_mean_squares import PredictionMeanSquares  # noqa: PLC0415
        from ..models.prediction_trace import PredictionTrace  # noqa: PLC0415

        d = dict(src_dict)

        def _parse_trace(data: object) -> None | PredictionTrace | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                trace_type_0 = PredictionTrace.from_dict(data)

                return trace_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PredictionTrace | Unset, data)

        trace = _parse_trace(d.pop("trace", UNSET))

        def _parse_quadrature(
            data: object,
        ) -> (
            None
            | PredictionRequestQuadratureType1
            | PredictionRequestQuadratureType2Type1
            | PredictionRequestQuadratureType3Type1
            | Unset
        ):
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                quadrature_type_1 = PredictionRequestQuadratureType1(data)

                return quadrature_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, str):
                    raise TypeError()
                quadrature_type_2_type_1 = PredictionRequestQuadratureType2Type1(data)

                return quadrature_type_2_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, str):
                    raise TypeError()
                quadrature_type_3_type_1 = PredictionRequestQuadratureType3Type1(data)

                return quadrature_type_3_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(
                None
                | PredictionRequestQuadratureType1
                | PredictionRequestQuadratureType2Type1
                | PredictionRequestQuadratureType3Type1
                | Unset,
                data,
            )

        quadrature = _parse_quadrature(d.pop("quadrature", UNSET))

        def _parse_mean_squares(data: object) -> None | PredictionMeanSquares | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                mean_squares_type_0 = PredictionMeanSquares.from_dict(data)

                return mean_squares_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | PredictionMeanSquares | Unset, data)

        mean_squares = _parse_mean_squares(d.pop("mean_squares", UNSET))

        prediction_request = cls(
            trace=trace,
            quadrature=quadrature,
            mean_squares=mean_squares,
        )

        return prediction_request
