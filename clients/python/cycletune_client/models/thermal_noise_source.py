from enum import StrEnum


class ThermalNoiseSource(StrEnum):
    LEARNT = "learnt"
    TOLD = "told"
    UNKNOWN = "unknown"

    def __str__(self) -> str:
        return str(self.value)
