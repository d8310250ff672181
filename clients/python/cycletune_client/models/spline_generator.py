from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..models.spline_generator_solver import SplineGeneratorSolver
from ..types import UNSET, Unset

T = TypeVar("T", bound="SplineGenerator")


@_attrs_define
class SplineGenerator:
    """Time-optimal motions for one thermal budget per motion, the parameters: the complete
    two-level algorithm. Each motion comes from the cubic spline of the paper's §4.2
    (`solver: spline`, the default) or from the convex generator (`solver: convex`).

        Attributes:
            kind (Literal['spline']):
            solver (SplineGeneratorSolver | Unset): Generator of each motion for its budget. `spline` (the default): the
                §4.2 cubic
                spline on `knots` knots, by SQP, as in the paper. `convex`: the convex generator of
                `POST /v1/profiles`, constant path acceleration on `grid_points` grid points, every
                joint limit enforced; as short or shorter where joint limits bind, within 0.06 %
                where the budget binds, and it still finds a motion for the smallest budgets, but
                slower where the budget binds. A new session echoes the solver it runs; a session
                stored before this setting existed has none and ran `spline`.
            grid_points (int | Unset): Grid points of each convex motion, both ends included (solver `convex`). A cycle's
                convex work is bounded: motions × grid points at most 2 000 (2 to 5 motions: 400,
                18: 111, 100: 20), about 10 s of computation per cycle at most; more is a 422 on
                `generator.grid_points` that names the most this task allows.
                 Default: 100.
            knots (int | Unset): Knots of each spline time law (solver `spline`). A cycle's spline work is bounded:
                motions × knots² at most 10 240 (2 motions: 64 knots, 10: 32, 40: 16, 100: 10), so that each cycle is
                computed well within a request's timeout; more is a 422 on `generator.knots` that
                names the most this task allows.
                 Default: 16.
            budget_span (float | Unset): Range of the budgets explored below the nominal ones, in units of the nominal
                motion's duration times the smallest thermal headroom [-].
                 Default: 1.0.
    """

    kind: Literal["spline"]
    solver: SplineGeneratorSolver | Unset = UNSET
    grid_points: int | Unset = 100
    knots: int | Unset = 16
    budget_span: float | Unset = 1.0

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        solver: str | Unset = UNSET
        if not isinstance(self.solver, Unset):
            solver = self.solver.value

        grid_points = self.grid_points

        knots = self.knots

        budget_span = self.budget_span

        field_dict: dict[str, Any] = {}

        field_dict.update(
            {
                "kind": kind,
            }
        )
        if solver is not UNSET:
            field_dict["solver"] = solver
        if grid_points is not UNSET:
            field_dict["grid_points"] = grid_points
        if knots is not UNSET:
            field_dict["knots"] = knots
        if budget_span is not UNSET:
            field_dict["budget_span"] = budget_span

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        d = dict(src_dict)
        kind = cast(Literal["spline"], d.pop("kind"))
        if kind != "spline":
            raise ValueError(f"kind must match const 'spline', got '{kind}'")

        _solver = d.pop("solver", UNSET)
        solver: SplineGeneratorSolver | Unset
        if isinstance(_solver, Unset):
            solver = UNSET
        else:
            solver = SplineGeneratorSolver(_solver)

        grid_points = d.pop("grid_points", UNSET)

        knots = d.pop("knots", UNSET)

        budget_span = d.pop("budget_span", UNSET)

        spline_generator = cls(
            kind=kind,
            solver=solver,
            grid_points=grid_points,
            knots=knots,
            budget_span=budget_span,
        )

        return spline_generator
