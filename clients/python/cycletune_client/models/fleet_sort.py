from enum import StrEnum


class FleetSort(StrEnum):
    ALERTS = "alerts"
    GAIN = "gain"
    MARGIN = "margin"
    NAME = "name"
    STATE = "state"

    def __str__(self) -> str:
        return str(self.value)
