from enum import StrEnum


class SerialArmRobotConvention(StrEnum):
    MODIFIED = "modified"
    STANDARD = "standard"

    def __str__(self) -> str:
        return str(self.value)
