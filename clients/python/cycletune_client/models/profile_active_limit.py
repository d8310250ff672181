from enum import StrEnum


class ProfileActiveLimit(StrEnum):
    ACCELERATION = "acceleration"
    NONE = "none"
    THERMAL = "thermal"
    TORQUE = "torque"
    VELOCITY = "velocity"

    def __str__(self) -> str:
        return str(self.value)
