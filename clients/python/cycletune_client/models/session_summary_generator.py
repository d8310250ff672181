from enum import StrEnum


class SessionSummaryGenerator(StrEnum):
    BANG_ZERO_BANG = "bang_zero_bang"
    SPLINE = "spline"

    def __str__(self) -> str:
        return str(self.value)
