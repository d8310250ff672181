"""Drives a whole cycletune session with the generated Python client, as a plant's script would.

    python clients/python-session.py --url http://127.0.0.1:PORT --token ctk_…

The token is an admin token of a fresh service. The script registers the one-axis cell and the
task of the README (the winding's limit lowered to 37 °C so that it binds, the task at half its
acceleration and 60 % velocity so that there is something to gain), makes a gateway token for
the cell, starts a model-strategy session and plays the cell under that token: for every cycle
it is handed, it computes the mean squares of torque and velocity of the BANG-zero-BANG motions
in closed form from the cell's dynamics (Γ = J·q̈ + F_v·q̇ + F_s·sign q̇, no gravity, no torque
at rest) and posts them. It then checks the result against the same physics: the session
converged, the gain over nominal is real, every thermal point's stabilized temperature is
within its limit, and the duty monitor predicts the same temperatures.
Exits non-zero, with the reason, when anything fails.
"""

from __future__ import annotations

import argparse
import math
import sys

import httpx
from cycletune_client import AuthenticatedClient
from cycletune_client.api.access import create_token
from cycletune_client.api.cells import create_cell
from cycletune_client.api.service import health
from cycletune_client.api.sessions import (
    get_session,
    next_cycle,
    post_measurement,
    session_result,
    start_session,
)
from cycletune_client.api.tasks import create_task
from cycletune_client.api.thermal import predict_temperatures
from cycletune_client.models import (
    Axis,
    BangZeroBangGenerator,
    BangZeroBangLaw,
    Cell,
    CellInput,
    CompletedMeasurement,
    CreatedToken,
    CycleMotion,
    CycleRequest,
    Health,
    IndependentAxesRobot,
    JointLimits,
    MeanSquaresDuty,
    MeasurementOutcome,
    Motion,
    Nominal,
    Prediction,
    PredictionMeanSquares,
    PredictionRequest,
    Problem,
    Role,
    Session,
    SessionResult,
    SessionStart,
    SessionState,
    SessionStrategy,
    StopRule,
    Task,
    TaskInput,
    Thermal,
    ThermalLimitBinding,
    TokenInput,
)

# The README's Stäubli Rx90 axis 1 (flat, no gravity).
INERTIA, VISCOUS, COULOMB = 6.2, 2.4, 8.5
VELOCITY_LIMIT, ACCELERATION_LIMIT = 4.1, 18.0
A = [[0.0032], [0.0006]]
B = [[0.12], [0.9]]
GAMMA = [4.0, 1.5]
AMBIENT_C = 25.0
# The winding's limit lies between the nominal cycle's 32.1 °C and the 40.7 °C of full speed.
MAX_TEMPERATURE_C = [37.0, 80.0]
# Far more than a model-strategy session on a noise-free cell takes (about ten cycles).
MAX_CYCLES = 150


class Failure(Exception):
    """What went wrong, for the exit message."""


def check(condition: bool, message: str) -> None:
    """Fails the run with `message` unless `condition` holds."""
    if not condition:
        raise Failure(message)


def expect(value: object, kind: type, what: str) -> object:
    """`value` as the model `kind`, or a failure naming the problem the service answered."""
    if isinstance(value, Problem):
        raise Failure(f"{what}: {value.status} {value.title}: {value.detail}")
    check(isinstance(value, kind), f"{what}: expected a {kind.__name__}, got {value!r}")
    return value


def squared_integral(c: float, k: float, duration: float) -> float:
    """∫₀ᵀ (c + k·t)² dt."""
    return c * c * duration + c * k * duration**2 + k * k * duration**3 / 3.0


def motion_integrals(motion: CycleMotion) -> tuple[float, float, float]:
    """∫Γ² dt and ∫q̇² dt of the cell's one axis over a BANG-zero-BANG motion, and its duration."""
    law = motion.law
    check(isinstance(law, BangZeroBangLaw), f"motion {motion.motion}: not a BANG-zero-BANG law: {law!r}")
    delta = motion.end[0] - motion.start[0]
    sign = math.copysign(1.0, delta) if delta != 0.0 else 0.0
    a, d, v = law.acceleration, law.deceleration, law.peak_speed
    ta, tc, td = law.accel_time, law.cruise_time, law.decel_time
    coulomb = COULOMB * sign
    # Path λ from 0 to 1, q = start + λ·Δ: λ̈ = a, then 0 at λ̇ = v, then −d.
    torque = (
        squared_integral(INERTIA * delta * a + coulomb, VISCOUS * delta * a, ta)
        + (VISCOUS * delta * v + coulomb) ** 2 * tc
        + squared_integral(-INERTIA * delta * d + VISCOUS * delta * v + coulomb, -VISCOUS * delta * d, td)
    )
    velocity = delta**2 * (squared_integral(0.0, a, ta) + v * v * tc + squared_integral(v, -d, td))
    return torque, velocity, ta + tc + td


def run_cycle(motions: list[CycleMotion]) -> tuple[float, float, float]:
    """Cycle time (waits included) and mean squares of torque and velocity of one cycle."""
    torque = velocity = cycle_time = 0.0
    for motion in motions:
        motion_torque, motion_velocity, duration = motion_integrals(motion)
        check(
            abs(duration - motion.duration_s) <= 1e-6 * max(1.0, duration),
            f"motion {motion.motion}: its phases last {duration} s, its duration_s says {motion.duration_s}",
        )
        torque += motion_torque
        velocity += motion_velocity
        # No torque during the dwell: no gravity, and no Coulomb friction at rest.
        cycle_time += duration + motion.dwell_s
    return cycle_time, torque / cycle_time, velocity / cycle_time


def stabilized_temperatures(mean_sq_torque: float, mean_sq_velocity: float) -> list[float]:
    """T_amb + A·I + B·V + γ per thermal point [°C]."""
    return [
        AMBIENT_C + a[0] * mean_sq_torque + b[0] * mean_sq_velocity + gamma
        for a, b, gamma in zip(A, B, GAMMA, strict=True)
    ]


def cell_input() -> CellInput:
    """The README's cell, with a winding that reaches its limit before the joint limits."""
    return CellInput(
        name="rx90-cell-3",
        robot=IndependentAxesRobot(
            kind="independent_axes",
            axes=[
                Axis(
                    inertia=INERTIA,
                    viscous=VISCOUS,
                    coulomb=COULOMB,
                    limits=JointLimits(
                        position_min=-2.79,
                        position_max=2.79,
                        velocity=VELOCITY_LIMIT,
                        acceleration=ACCELERATION_LIMIT,
                        torque=260.0,
                    ),
                )
            ],
        ),
        thermal=Thermal(
            a=A,
            b=B,
            gamma=GAMMA,
            ambient_temperature_c=AMBIENT_C,
            max_temperature_c=MAX_TEMPERATURE_C,
        ),
    )


def task_input() -> TaskInput:
    """The README's sweep of axis 1 at 50 % acceleration and 60 % velocity."""
    nominal = Nominal(acceleration_pct=50.0, velocity_pct=60.0, deceleration_pct=50.0)
    return TaskInput(
        name="axis-1-sweep",
        motions=[
            Motion(start=[-2.26], end=[2.26], dwell_s=0.5, nominal=nominal),
            Motion(start=[2.26], end=[-2.26], dwell_s=0.5, nominal=nominal),
        ],
    )


def drive(url: str, token: str) -> None:
    """Registers the cell, runs its session to the end and checks the result."""
    timeout = httpx.Timeout(30.0)
    admin = AuthenticatedClient(base_url=url, token=token, timeout=timeout, raise_on_unexpected_status=True)
    with admin:
        expect(health.sync(client=admin), Health, "health")
        cell = expect(create_cell.sync(client=admin, body=cell_input()), Cell, "create the cell")
        task = expect(create_task.sync(client=admin, cell_id=cell.cell_id, body=task_input()), Task, "create the task")
        check(task.cell_id == cell.cell_id, f"the task belongs to cell {task.cell_id}, not {cell.cell_id}")
        gateway_token = expect(
            create_token.sync(
                client=admin,
                body=TokenInput(name="rx90-cell-3-plc", role=Role.GATEWAY, cell_id=cell.cell_id),
            ),
            CreatedToken,
            "create the gateway token",
        )
        start = SessionStart(
            task_id=task.task_id,
            generator=BangZeroBangGenerator(kind="bang_zero_bang", min_scale=0.1),
            stop=StopRule(max_cycles=MAX_CYCLES, rho_end=0.01),
            strategy=SessionStrategy.MODEL,
        )
        session = expect(
            start_session.sync(client=admin, cell_id=cell.cell_id, body=start), Session, "start the session"
        )
        check(session.state == SessionState.RUNNING, f"a new session is {session.state}")
        check(session.spec.strategy == SessionStrategy.MODEL, f"the session runs {session.spec.strategy}")
        session_id = session.session_id

        gateway = AuthenticatedClient(
            base_url=url, token=gateway_token.secret, timeout=timeout, raise_on_unexpected_status=True
        )
        with gateway:
            nominal_cycle_time = play(gateway, session_id)

        session = expect(get_session.sync(client=admin, session_id=session_id), Session, "read the session")
        check(
            session.state == SessionState.CONVERGED,
            f"the session ended {session.state} ({session.stop_reason}): {session.progress.message}",
        )
        result = expect(session_result.sync(client=admin, session_id=session_id), SessionResult, "read the result")
        check_result(result, nominal_cycle_time)
        check_prediction(admin, cell.cell_id, result)
        print(f"python-session: {session.progress.cycles_used} cycles, stopped by {session.stop_reason}")


def play(gateway: AuthenticatedClient, session_id: int) -> float:
    """Runs every cycle the session hands out until it ends; the nominal cycle time [s]."""
    nominal_cycle_time = None
    for _ in range(MAX_CYCLES + 1):
        reply = next_cycle.sync_detailed(client=gateway, session_id=session_id)
        if reply.status_code == 204:
            check(nominal_cycle_time is not None, "the session ended before its first cycle")
            return nominal_cycle_time
        request = expect(reply.parsed, CycleRequest, f"next cycle ({reply.status_code})")
        cycle_time, mean_sq_torque, mean_sq_velocity = run_cycle(request.motions)
        if request.cycle == 1:
            nominal_cycle_time = cycle_time
            # A measurement of the wrong shape is refused, naming the field, and takes no cycle.
            wrong = post_measurement.sync(
                client=gateway,
                session_id=session_id,
                body=CompletedMeasurement(
                    status="completed",
                    cycle=1,
                    cycle_time_s=cycle_time,
                    duty=MeanSquaresDuty(
                        kind="mean_squares",
                        mean_sq_torque=[mean_sq_torque, mean_sq_torque],
                        mean_sq_velocity=[mean_sq_velocity, mean_sq_velocity],
                    ),
                ),
            )
            check(
                isinstance(wrong, Problem) and wrong.status == 422 and "mean_sq_torque" in str(wrong.field),
                f"a measurement of two axes for a one-axis cell: {wrong!r}",
            )
        outcome = expect(
            post_measurement.sync(
                client=gateway,
                session_id=session_id,
                body=CompletedMeasurement(
                    status="completed",
                    cycle=request.cycle,
                    cycle_time_s=cycle_time,
                    duty=MeanSquaresDuty(
                        kind="mean_squares",
                        mean_sq_torque=[mean_sq_torque],
                        mean_sq_velocity=[mean_sq_velocity],
                    ),
                ),
            ),
            MeasurementOutcome,
            f"measurement of cycle {request.cycle}",
        )
        check(outcome.cycle == request.cycle, f"cycle {request.cycle} was recorded as {outcome.cycle}")
    raise Failure(f"the session did not end within {MAX_CYCLES} cycles")


def check_result(result: SessionResult, nominal_cycle_time: float) -> None:
    """The result is final, faster than nominal and within every limit, by the cell's physics."""
    check(result.is_final, "the result of an ended session is final")
    cycle_time, mean_sq_torque, mean_sq_velocity = run_cycle(result.motions)
    temperatures = stabilized_temperatures(mean_sq_torque, mean_sq_velocity)
    gain = 1.0 - cycle_time / nominal_cycle_time
    print(
        f"python-session: nominal {nominal_cycle_time:.4f} s, result {cycle_time:.4f} s "
        f"(gain {100 * gain:.2f} %, the service says {100 * result.gain:.2f} %), "
        f"stabilized {', '.join(f'{t:.3f}' for t in temperatures)} °C "
        f"under {', '.join(f'{t:.1f}' for t in MAX_TEMPERATURE_C)} °C"
    )
    check(
        abs(result.nominal_cycle_time_s - nominal_cycle_time) <= 1e-9 * nominal_cycle_time,
        f"nominal cycle time {result.nominal_cycle_time_s} s, measured {nominal_cycle_time} s",
    )
    check(
        abs(result.cycle_time_s - cycle_time) <= 1e-9 * cycle_time,
        f"the result's cycle time {result.cycle_time_s} s, its motions run {cycle_time} s",
    )
    check(abs(result.gain - gain) <= 1e-9, f"gain {result.gain}, by the cycle times {gain}")
    # Most of the way from nominal to the thermal limit: the winding allows about 15 % here.
    check(gain >= 0.05, f"a gain of {100 * gain:.2f} % over nominal")
    check(
        len(result.predicted_temperature_c) == len(MAX_TEMPERATURE_C),
        f"temperatures of {len(result.predicted_temperature_c)} points for a cell of {len(MAX_TEMPERATURE_C)}",
    )
    for point, (temperature, limit) in enumerate(zip(temperatures, MAX_TEMPERATURE_C, strict=True)):
        check(temperature <= limit + 1e-9, f"point {point}: {temperature} °C over its {limit} °C")
        predicted = result.predicted_temperature_c[point]
        check(
            abs(predicted - temperature) <= 1e-6,
            f"point {point}: the service predicts {predicted} °C, the cell's physics {temperature} °C",
        )
    # What holds the result back is the winding, as the cell was built for.
    check(
        isinstance(result.limited_by, list) and len(result.limited_by) == len(result.motions),
        f"the result says what limits each motion: {result.limited_by!r}",
    )
    for motion, binding in enumerate(result.limited_by):
        check(
            isinstance(binding.binding, ThermalLimitBinding) and binding.binding.point == 0,
            f"motion {motion} is limited by {binding.binding!r}, not by the winding",
        )


def check_prediction(admin: AuthenticatedClient, cell_id: int, result: SessionResult) -> None:
    """The duty monitor predicts the result's temperatures as the cell's physics does."""
    cycle_time, mean_sq_torque, mean_sq_velocity = run_cycle(result.motions)
    body = PredictionRequest(
        mean_squares=PredictionMeanSquares(
            mean_sq_torque=[mean_sq_torque], mean_sq_velocity=[mean_sq_velocity], duration=cycle_time
        )
    )
    prediction = expect(
        predict_temperatures.sync(cell_id, client=admin, body=body), Prediction, "predict the result's temperatures"
    )
    check(prediction.within_limits, f"the result's prediction is over a limit: {prediction!r}")
    for point, temperature in enumerate(stabilized_temperatures(mean_sq_torque, mean_sq_velocity)):
        check(
            abs(prediction.stabilized_temperature_c[point] - temperature) <= 1e-6,
            f"point {point}: predicted {prediction.stabilized_temperature_c[point]} °C, the physics {temperature} °C",
        )
    check(
        prediction.constraint is not None and len(prediction.constraint) == len(MAX_TEMPERATURE_C),
        f"a duration gives the constraint of every point: {prediction.constraint!r}",
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", required=True, help="base URL of a fresh cycletune service")
    parser.add_argument("--token", required=True, help="an admin token of that service")
    arguments = parser.parse_args()
    try:
        drive(arguments.url, arguments.token)
    except Failure as failure:
        print(f"python-session: {failure}", file=sys.stderr)
        return 1
    print("python-session: the generated client drove a whole session")
    return 0


if __name__ == "__main__":
    sys.exit(main())
