"""Speed of a plant compiled by numba against the built-in plant, in one process: the pendulum
PD loop (scenarios/pendulum_pd.toml, 20 s at dt = 1e-4, metrics only) with the built-in
pendulum and with the same equations as a numba cfunc passed to slidemode.CallablePlant,
interleaved, best of five; a Python callable (the slow path) for scale, on 1 s.

Run by scripts/bench with the test command's venv (target/py-venv, which has numba):
    target/py-venv/bin/python scripts/bench-compiled-plant.py
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import slidemode

try:
    from numba import cfunc, types
except ImportError:  # pragma: no cover
    sys.exit("bench-compiled-plant: numba is not installed (pip install .[numba])")

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = ROOT / "scenarios" / "pendulum_pd.toml"
POINTER = types.CPointer(types.float64)
MASS, LENGTH, GRAVITY, FRICTION, INERTIA = 1.1, 1.0, 9.81, 0.18, 1.1


@cfunc(types.void(types.float64, POINTER, POINTER, POINTER, POINTER))
def pendulum(t, x, u, w, dx):
    g = MASS * GRAVITY * LENGTH / (2.0 * INERTIA)
    dx[0] = x[1]
    dx[1] = u[0] / INERTIA - g * math.sin(x[0]) - FRICTION / INERTIA * x[1] + w[0]


def python_pendulum(t, x, u, w):
    g = MASS * GRAVITY * LENGTH / (2.0 * INERTIA)
    return [x[1], u[0] / INERTIA - g * math.sin(x[0]) - FRICTION / INERTIA * x[1] + w[0]]


def plant(rhs) -> slidemode.CallablePlant:
    return slidemode.CallablePlant(
        rhs,
        states=["theta", "omega"],
        inputs=["torque"],
        outputs=[0],
        disturbances=["eta"],
        initial_state=[-1.0, 3.0],
        state_units=["rad", "rad/s"],
        input_matrix=[1.1],
    )


def ns_per_step(duration: float, **kw) -> float:
    overrides = {"simulation.duration": duration, "metrics.final_window": min(5.0, duration / 2)}
    start = time.perf_counter()
    slidemode.run(SCENARIO, overrides=overrides, outputs=["metrics"], **kw)
    return (time.perf_counter() - start) / (duration / 1e-4) * 1e9


def main() -> None:
    duration = float(sys.argv[1]) if len(sys.argv) > 1 else 20.0
    compiled = plant(pendulum)
    ns_per_step(1.0, plant=compiled)  # warm: the first call resolves the cfunc
    best = {"built-in": math.inf, "numba": math.inf}
    for _ in range(5):
        best["built-in"] = min(best["built-in"], ns_per_step(duration))
        best["numba"] = min(best["numba"], ns_per_step(duration, plant=compiled))
    slow = min(ns_per_step(1.0, plant=plant(python_pendulum)) for _ in range(3))
    print(f"pendulum PD loop, {duration:g} s at dt = 1e-4, best of five (ns/step):")
    print(f"  built-in pendulum        {best['built-in']:8.1f}")
    print(f"  numba cfunc pendulum     {best['numba']:8.1f}")
    print(f"  Python callable (1 s)    {slow:8.1f}")
    print(f"numba pendulum / built-in pendulum (PD loop): {best['numba'] / best['built-in']:.3f}")
    print(f"Python callable / built-in pendulum (PD loop): {slow / best['built-in']:.1f}")


if __name__ == "__main__":
    main()
