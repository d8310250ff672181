from enum import StrEnum


class ProfileRequestJointLimits(StrEnum):
    ENFORCE = "enforce"
    IGNORE = "ignore"

    def __str__(self) -> str:
        return str(self.value)
