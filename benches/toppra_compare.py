"""TOPP-RA on the Puma 560 path of benches/convex.rs, velocity and acceleration limits only,
100 grid points: the median time of one parameterization and its duration, to set beside the
criterion group "convex puma 560 velocity + acceleration limits".

Not part of the tests or CI. Run from the repository root:

    python3 -m venv target/toppra-venv
    target/toppra-venv/bin/pip install toppra
    target/toppra-venv/bin/python benches/toppra_compare.py
"""

import importlib.metadata
import statistics
import time

import numpy as np
import toppra as ta
import toppra.algorithm as algo
import toppra.constraint as constraint

# The straight joint-space path of benches/convex.rs, Q(s) = start + s (end - start), s in [0, 1].
START = [-1.0, -0.6, 0.4, -0.8, 0.5, -1.2]
END = [1.2, 0.3, -0.5, 0.9, -0.4, 1.0]
# Joint limits of the built-in Puma 560 (src/model/builtin.rs).
VELOCITY = [3.0, 3.0, 3.0, 5.0, 5.0, 5.0]
ACCELERATION = [10.0, 10.0, 10.0, 20.0, 20.0, 20.0]
GRID_POINTS = 100
RUNS = 200


def parameterize():
    path = ta.SplineInterpolator([0.0, 1.0], np.array([START, END]))
    velocity = constraint.JointVelocityConstraint(np.array([[-v, v] for v in VELOCITY]))
    acceleration = constraint.JointAccelerationConstraint(
        np.array([[-a, a] for a in ACCELERATION]),
        discretization_scheme=constraint.DiscretizationType.Interpolation,
    )
    instance = algo.TOPPRA(
        [velocity, acceleration],
        path,
        gridpoints=np.linspace(0.0, 1.0, GRID_POINTS),
        parametrizer="ParametrizeConstAccel",
    )
    return instance.compute_trajectory(0.0, 0.0)


def main():
    ta.setup_logging("WARNING")
    trajectory = parameterize()
    times = []
    for _ in range(RUNS):
        begin = time.perf_counter()
        parameterize()
        times.append(time.perf_counter() - begin)
    times.sort()
    print(f"toppra {importlib.metadata.version('toppra')}: {GRID_POINTS} grid points, {RUNS} runs")
    print(f"duration {trajectory.duration:.9f} s")
    print(
        f"time median {1e3 * statistics.median(times):.3f} ms, "
        f"min {1e3 * times[0]:.3f} ms, max {1e3 * times[-1]:.3f} ms"
    )


if __name__ == "__main__":
    main()
