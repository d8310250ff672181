from enum import StrEnum


class OptimizerState(StrEnum):
    CONVERGED = "converged"
    FAILED = "failed"
    RUNNING = "running"
    STOPPED = "stopped"

    def __str__(self) -> str:
        return str(self.value)
