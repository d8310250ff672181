from enum import StrEnum


class PredictionRequestQuadratureType1(StrEnum):
    LINEAR_INTERPOLANT = "linear_interpolant"
    SIMPSON = "simpson"
    TRAPEZOID = "trapezoid"

    def __str__(self) -> str:
        return str(self.value)
