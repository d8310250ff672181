from enum import StrEnum


class FleetSummaryFirstAttentionItemAlertsItem(StrEnum):
    FAILED = "failed"
    OVER_LIMIT = "over_limit"
    STALLED = "stalled"

    def __str__(self) -> str:
        return str(self.value)
