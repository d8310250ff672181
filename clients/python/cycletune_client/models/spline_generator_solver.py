from enum import StrEnum


class SplineGeneratorSolver(StrEnum):
    CONVEX = "convex"
    SPLINE = "spline"

    def __str__(self) -> str:
        return str(self.value)
