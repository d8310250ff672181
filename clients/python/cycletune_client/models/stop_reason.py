from enum import StrEnum


class StopReason(StrEnum):
    CONVERGED = "converged"
    INFEASIBLE_START = "infeasible_start"
    MAX_CYCLES = "max_cycles"
    NO_IMPROVEMENT = "no_improvement"
    OPTIMIZER_FAILED = "optimizer_failed"
    OUTER_ITERATIONS_EXHAUSTED = "outer_iterations_exhausted"
    PENALTY_TOO_WEAK = "penalty_too_weak"
    TOO_MANY_ABORTED_CYCLES = "too_many_aborted_cycles"
    TRUST_REGION_EXHAUSTED = "trust_region_exhausted"

    def __str__(self) -> str:
        return str(self.value)
