from enum import StrEnum


class BuiltinRobotModel(StrEnum):
    PUMA560 = "puma560"
    RX90_AXIS1 = "rx90_axis1"

    def __str__(self) -> str:
        return str(self.value)
