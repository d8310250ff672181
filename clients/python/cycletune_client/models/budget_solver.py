from enum import StrEnum


class BudgetSolver(StrEnum):
    CONVEX = "convex"
    SPLINE = "spline"

    def __str__(self) -> str:
        return str(self.value)
