from enum import StrEnum


class ProfileJointLimitsMode(StrEnum):
    ENFORCE = "enforce"
    IGNORE = "ignore"

    def __str__(self) -> str:
        return str(self.value)
