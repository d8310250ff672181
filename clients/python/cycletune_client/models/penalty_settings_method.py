from enum import StrEnum


class PenaltySettingsMethod(StrEnum):
    AUGMENTED_LAGRANGIAN = "augmented_lagrangian"
    COURANT = "courant"
    EXPONENTIAL = "exponential"

    def __str__(self) -> str:
        return str(self.value)
