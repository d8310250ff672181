from enum import StrEnum


class SessionState(StrEnum):
    CANCELLED = "cancelled"
    CONVERGED = "converged"
    FAILED = "failed"
    PAUSED = "paused"
    RUNNING = "running"
    STOPPED = "stopped"

    def __str__(self) -> str:
        return str(self.value)
