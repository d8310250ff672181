from enum import StrEnum


class LimitExcessQuantity(StrEnum):
    ACCELERATION = "acceleration"
    TORQUE = "torque"
    VELOCITY = "velocity"

    def __str__(self) -> str:
        return str(self.value)
