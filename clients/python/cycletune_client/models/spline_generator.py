from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal, TypeVar, cast

from attrs import define as _attrs_define

from ..models.budget_solver import BudgetSolver
from ..types import UNSET, Unset

T = TypeVar("T", bound="SplineGenerator")


@_attrs_define
class SplineGenerator:
    """Time-optimal motions for one thermal budget per motion, the parameters: the complete
    two-level algorithm. Each motion comes from the cubic spline of the paper's §4.2
    (`solver: spline`, the default) or from the convex generator (`solver: convex`).

        Attributes:
            kind (Literal['spline']):
            solver (BudgetSolver | None | Unset): Generator of each motion for its budget. `spline` (the default, also when
                absent
                or null): the §4.2 cubic
                spline on `knots` knots, by SQP, as in the paper. `convex`: the convex generator of
                `POST /v1/profiles`, constant path acceleration on `grid_points` grid points, every
                joint limit enforced; as short or shorter where joint limits bind, within 0.06 %
                where the budget binds, and it still finds a motion for the smallest budgets, but
                slower where the budget binds. A new session echoes the solver it runs; a session
                stored before this setting existed has none and ran `spline`.
            grid_points (int | Unset): Grid points of each convex motion, both ends included (solver `convex`). A cycle's
                convex work is bounded: motions × grid points at most 500 (2 motions: 250, 4: 125,
                10: 50, 18: 27, 62: 8), about 10 s of computation per cycle at most; more is a 422
                on `generator.grid_points` that names the most this task allows, and a task of more
                than 62 motions is a 422 on `generator.solver`.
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
    solver: BudgetSolver | None | Unset = UNSET
    grid_points: int | Unset = 100
    knots: int | Unset = 16
    budget_span: float | Unset = 1.0

    def to_dict(self) -> dict[str, Any]:
        kind = self.kind

        solver: None | str | Unset
        if isinstance(self.solver, Unset):
            solver = UNSET
        elif isinstance(self.solver, BudgetSolver):
            solver = self.solver.value
        else:
            solver = self.solver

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

        def _parse_solver(data: object) -> BudgetSolver | None | Unset:
            if data is None:
                return data
            if isinstance(data, Unset):
                return data
            try:
                if not isinstance(data, str):
                    raise TypeError()
                solver_type_0 = BudgetSolver(data)

                return solver_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(BudgetSolver | None | Unset, data)

        solver = _parse_solver(d.pop("solver", UNSET))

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
