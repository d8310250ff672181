from enum import StrEnum


class SessionStrategy(StrEnum):
    DERIVATIVE_FREE = "derivative_free"
    MODEL = "model"

    def __str__(self) -> str:
        return str(self.value)
