from enum import StrEnum


class UserBoundBindingBound(StrEnum):
    MAX_SCALE = "max_scale"
    MIN_SCALE = "min_scale"

    def __str__(self) -> str:
        return str(self.value)
