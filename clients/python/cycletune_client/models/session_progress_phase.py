from enum import StrEnum


class SessionProgressPhase(StrEnum):
    CONFIRM = "confirm"
    ENDED = "ended"
    NOMINAL = "nominal"
    OPTIMIZE = "optimize"
    RETREAT = "retreat"
    START = "start"

    def __str__(self) -> str:
        return str(self.value)
