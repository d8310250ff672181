from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING, Any, TypeVar, cast

from attrs import define as _attrs_define
from attrs import field as _attrs_field

from ..models.profile_active_limit import ProfileActiveLimit

if TYPE_CHECKING:
    from ..models.analytic_law import AnalyticLaw
    from ..models.bang_zero_bang_law import BangZeroBangLaw
    from ..models.piecewise_acceleration_law import PiecewiseAccelerationLaw
    from ..models.profile_evaluation import ProfileEvaluation
    from ..models.profile_joint_limits import ProfileJointLimits
    from ..models.profile_sample import ProfileSample
    from ..models.profile_solver import ProfileSolver
    from ..models.spline_law import SplineLaw


T = TypeVar("T", bound="Profile")


@_attrs_define
class Profile:
    """
    Attributes:
        duration (float): t_f [s].
        active_limit (ProfileActiveLimit):
        law (AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw): The time law λ(t) ∈ [0, 1] along the
            path, tagged by `kind`: BANG-zero-BANG phases, the
            analytic optimum's rate, the spline's knots and intervals, or the grid of the convex
            generator.
        evaluation (ProfileEvaluation): Thermal integrals and peaks of one profile.
        budget_margin (float): Budget minus the largest constraint row [K·s].
        samples (list[ProfileSample]):
        solver (None | ProfileSolver): What the optimizer of the spline (SQP) or convex generator (convex programs) did.
        joint_limits (ProfileJointLimits):
    """

    duration: float
    active_limit: ProfileActiveLimit
    law: AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw
    evaluation: ProfileEvaluation
    budget_margin: float
    samples: list[ProfileSample]
    solver: None | ProfileSolver
    joint_limits: ProfileJointLimits
    additional_properties: dict[str, Any] = _attrs_field(init=False, factory=dict)

    def to_dict(self) -> dict[str, Any]:
        from ..models.analytic_law import AnalyticLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_law import BangZeroBangLaw  # noqa: PLC0415
        from ..models.profile_solver import ProfileSolver  # noqa: PLC0415
        from ..models.spline_law import SplineLaw  # noqa: PLC0415

        duration = self.duration

        active_limit = self.active_limit.value

        law: dict[str, Any]
        if isinstance(self.law, BangZeroBangLaw):
            law = self.law.to_dict()
        elif isinstance(self.law, AnalyticLaw):
            law = self.law.to_dict()
        elif isinstance(self.law, SplineLaw):
            law = self.law.to_dict()
        else:
            law = self.law.to_dict()

        evaluation = self.evaluation.to_dict()

        budget_margin = self.budget_margin

        samples = []
        for samples_item_data in self.samples:
            samples_item = samples_item_data.to_dict()
            samples.append(samples_item)

        solver: dict[str, Any] | None
        if isinstance(self.solver, ProfileSolver):
            solver = self.solver.to_dict()
        else:
            solver = self.solver

        joint_limits = self.joint_limits.to_dict()

        field_dict: dict[str, Any] = {}
        field_dict.update(self.additional_properties)
        field_dict.update(
            {
                "duration": duration,
                "active_limit": active_limit,
                "law": law,
                "evaluation": evaluation,
                "budget_margin": budget_margin,
                "samples": samples,
                "solver": solver,
                "joint_limits": joint_limits,
            }
        )

        return field_dict

    @classmethod
    def from_dict(cls: type[T], src_dict: Mapping[str, Any]) -> T:
        from ..models.analytic_law import AnalyticLaw  # noqa: PLC0415
        from ..models.bang_zero_bang_law import BangZeroBangLaw  # noqa: PLC0415
        from ..models.piecewise_acceleration_law import PiecewiseAccelerationLaw  # noqa: PLC0415
        from ..models.profile_evaluation import ProfileEvaluation  # noqa: PLC0415
        from ..models.profile_joint_limits import ProfileJointLimits  # noqa: PLC0415
        from ..models.profile_sample import ProfileSample  # noqa: PLC0415
        from ..models.profile_solver import ProfileSolver  # noqa: PLC0415
        from ..models.spline_law import SplineLaw  # noqa: PLC0415

        d = dict(src_dict)
        duration = d.pop("duration")

        active_limit = ProfileActiveLimit(d.pop("active_limit"))

        def _parse_law(data: object) -> AnalyticLaw | BangZeroBangLaw | PiecewiseAccelerationLaw | SplineLaw:
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_0 = BangZeroBangLaw.from_dict(data)

                return componentsschemas_time_law_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_1 = AnalyticLaw.from_dict(data)

                return componentsschemas_time_law_type_1
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                componentsschemas_time_law_type_2 = SplineLaw.from_dict(data)

                return componentsschemas_time_law_type_2
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            if not isinstance(data, dict):
                raise TypeError()
            componentsschemas_time_law_type_3 = PiecewiseAccelerationLaw.from_dict(data)

            return componentsschemas_time_law_type_3

        law = _parse_law(d.pop("law"))

        evaluation = ProfileEvaluation.from_dict(d.pop("evaluation"))

        budget_margin = d.pop("budget_margin")

        samples = []
        _samples = d.pop("samples")
        for samples_item_data in _samples:
            samples_item = ProfileSample.from_dict(samples_item_data)

            samples.append(samples_item)

        def _parse_solver(data: object) -> None | ProfileSolver:
            if data is None:
                return data
            try:
                if not isinstance(data, dict):
                    raise TypeError()
                solver_type_0 = ProfileSolver.from_dict(data)

                return solver_type_0
            except (TypeError, ValueError, AttributeError, KeyError):
                pass
            return cast(None | ProfileSolver, data)

        solver = _parse_solver(d.pop("solver"))

        joint_limits = ProfileJointLimits.from_dict(d.pop("joint_limits"))

        profile = cls(
            duration=duration,
            active_limit=active_limit,
            law=law,
            evaluation=evaluation,
            budget_margin=budget_margin,
            samples=samples,
            solver=solver,
            joint_limits=joint_limits,
        )

        profile.additional_properties = d
        return profile

    @property
    def additional_keys(self) -> list[str]:
        return list(self.additional_properties.keys())

    def __getitem__(self, key: str) -> Any:
        return self.additional_properties[key]

    def __setitem__(self, key: str, value: Any) -> None:
        self.additional_properties[key] = value

    def __delitem__(self, key: str) -> None:
        del self.additional_properties[key]

    def __contains__(self, key: str) -> bool:
        return key in self.additional_properties
