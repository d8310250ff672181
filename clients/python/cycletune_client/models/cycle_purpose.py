from enum import StrEnum


class CyclePurpose(StrEnum):
    CONFIRM = "confirm"
    GUARD = "guard"
    NOMINAL = "nominal"
    OPTIMIZE = "optimize"
    RETREAT = "retreat"
    START = "start"

    def __str__(self) -> str:
        return str(self.value)
