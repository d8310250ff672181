from enum import StrEnum


class LimitExcessQuantity(StrEnum):
    ACCELERATION = "acceleration"
    DECELERATION = "deceleration"
    TORQUE = "torque"
    VELOCITY = "velocity"

    def __str__(self) -> str:
        return str(self.value)
