"""`slidemode.CallablePlant` with a compiled right-hand side: a C function through ctypes, a
numba `cfunc`, and an `@njit` function; called by address, with no interpreter in the loop, in
runs and in sweeps on every thread (and on Dask workers). The numba tests skip without numba."""

from __future__ import annotations

import ctypes
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import slidemode

ROOT = Path(__file__).resolve().parents[2]
PENDULUM = ROOT / "scenarios" / "pendulum_pd.toml"
SHORT = {"simulation.duration": 1.0, "metrics.final_window": 0.5}
SIGNALS = dict(
    states=["theta", "omega"],
    inputs=["torque"],
    outputs=[0],
    disturbances=["eta"],
    initial_state=[-1.0, 3.0],
    state_units=["rad", "rad/s"],
    input_matrix=[1.1],
)
MASS, LENGTH, GRAVITY, FRICTION, INERTIA = 1.1, 1.0, 9.81, 0.18, 1.1

# seed 000's pendulum (42) in C, in slidemode-plants' operation order; `mass` a parameter.
C_SOURCE = r"""
#include <math.h>
void pendulum(double t, const double *x, const double *u, const double *w, const double *p, double *dx) {
    double mass = p[0], length = 1.0, gravity = 9.81, friction = 0.18, inertia = 1.1;
    double g = mass * gravity * length / (2.0 * inertia);
    dx[0] = x[1];
    dx[1] = u[0] / inertia - g * sin(x[0]) - friction / inertia * x[1] + w[0];
}
"""


def same_run(ours: slidemode.Run, rust: slidemode.Run) -> None:
    """The same equations in the same order: the same trajectory to round-off (the compiled
    plant's sin is its C library's, the built-in plant's slidemode's own, both ≤ 1 ulp)."""
    for c in ("state.theta", "state.omega", "input.torque"):
        assert np.allclose(ours.timeseries[c], rust.timeseries[c], rtol=1e-12, atol=1e-12), c


@pytest.fixture(scope="module")
def c_pendulum(tmp_path_factory):
    cc = shutil.which("cc") or shutil.which("gcc")
    if cc is None:
        pytest.skip("no C compiler")
    folder = tmp_path_factory.mktemp("c_plant")
    (folder / "pendulum.c").write_text(C_SOURCE)
    library = folder / "libpendulum.so"
    subprocess.run([cc, "-O2", "-shared", "-fPIC", "-o", str(library), str(folder / "pendulum.c"), "-lm"], check=True)
    lib = ctypes.CDLL(str(library))
    f = lib.pendulum
    f.argtypes = [ctypes.c_double] + [ctypes.POINTER(ctypes.c_double)] * 5
    f.restype = None
    return f


def test_a_c_function_through_ctypes_is_a_plant(c_pendulum):
    plant = slidemode.CallablePlant(c_pendulum, **SIGNALS, parameters={"mass": MASS})
    assert plant.compiled() is not None
    same_run(slidemode.run(PENDULUM, overrides=SHORT, plant=plant), slidemode.run(PENDULUM, overrides=SHORT))


def test_a_sweep_of_a_compiled_plant_runs_on_every_thread_with_the_same_results(c_pendulum):
    plant = slidemode.CallablePlant(c_pendulum, **SIGNALS, parameters={"mass": MASS})
    masses = [0.8, 0.95, 1.1, 1.25, 1.4]
    ours = slidemode.sweep(PENDULUM, {"plant.parameters.mass": masses}, overrides=SHORT, plant=plant, threads=2)
    alone = slidemode.sweep(PENDULUM, {"plant.parameters.mass": masses}, overrides=SHORT, plant=plant, threads=1)
    pd.testing.assert_frame_equal(ours, alone)
    assert (ours["status"] == "ok").all()
    # Each run reads its own `plant.parameters.mass`: the built-in plant swept over its mass.
    rust = slidemode.sweep(PENDULUM, {"plant.mass": masses}, overrides=SHORT)
    assert np.allclose(ours["output.theta.rms"], rust["output.theta.rms"], rtol=1e-10)
    assert ours["output.theta.rms"].nunique() == len(masses)


def test_a_compiled_plant_with_a_wrong_signature_is_refused(c_pendulum):
    # Five arguments declared for a plant with parameters (it needs six).
    with pytest.raises(TypeError, match="argtypes"):
        slidemode.CallablePlant(c_pendulum, **SIGNALS).compiled()
    undeclared = ctypes.CDLL(None).cos  # no argtypes: the signature cannot be checked
    with pytest.raises(TypeError, match="must declare its C signature"):
        slidemode.run(PENDULUM, overrides=SHORT, plant=slidemode.CallablePlant(undeclared, **SIGNALS))


def test_a_parameter_the_function_does_not_know_is_refused(c_pendulum):
    plant = slidemode.CallablePlant(c_pendulum, **SIGNALS, parameters={"mass": MASS})
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(PENDULUM, overrides={**SHORT, "plant.parameters.length": 2.0}, plant=plant)
    assert "parameters.length" in str(e.value) and "mass" in str(e.value)
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(PENDULUM, overrides={**SHORT, "plant.parameters.mass": float("inf")}, plant=plant)
    assert "plant.parameters.mass" in str(e.value)


def test_a_python_callable_is_the_slow_path_and_stays_out_of_sweeps():
    def rhs(t, x, u, w, p):
        g = p[0] * GRAVITY * LENGTH / (2.0 * INERTIA)
        return [x[1], u[0] / INERTIA - g * math.sin(x[0]) - FRICTION / INERTIA * x[1] + w[0]]

    plant = slidemode.CallablePlant(rhs, **SIGNALS, parameters={"mass": MASS})
    assert plant.compiled() is None
    assert "slow path" in slidemode.CallablePlant.__doc__
    same_run(slidemode.run(PENDULUM, overrides=SHORT, plant=plant), slidemode.run(PENDULUM, overrides=SHORT))
    with pytest.raises(TypeError, match="compiled right-hand side"):
        slidemode.sweep(PENDULUM, {"plant.parameters.mass": [1.0]}, overrides=SHORT, plant=plant)


# numba: optional.


@pytest.fixture(scope="module")
def numba():
    return pytest.importorskip("numba")


def test_a_numba_cfunc_is_a_plant(numba):
    from numba import cfunc, types

    pointer = types.CPointer(types.float64)

    @cfunc(types.void(types.float64, pointer, pointer, pointer, pointer))
    def pendulum(t, x, u, w, dx):
        g = MASS * GRAVITY * LENGTH / (2.0 * INERTIA)
        dx[0] = x[1]
        dx[1] = u[0] / INERTIA - g * math.sin(x[0]) - FRICTION / INERTIA * x[1] + w[0]

    plant = slidemode.CallablePlant(pendulum, **SIGNALS)
    same_run(slidemode.run(PENDULUM, overrides=SHORT, plant=plant), slidemode.run(PENDULUM, overrides=SHORT))
    # The same cfunc for a plant with a parameter: six arguments were needed.
    with pytest.raises(TypeError, match="signature"):
        slidemode.run(PENDULUM, overrides=SHORT, plant=slidemode.CallablePlant(pendulum, **SIGNALS, parameters={"mass": 1.0}))


def njit_pendulum(numba):
    @numba.njit
    def pendulum(t, x, u, w, p, dx):
        g = p[0] * GRAVITY * LENGTH / (2.0 * INERTIA)
        dx[0] = x[1]
        dx[1] = u[0] / INERTIA - g * math.sin(x[0]) - FRICTION / INERTIA * x[1] + w[0]

    return pendulum


def test_an_njit_function_on_arrays_is_a_plant_and_sweeps(numba):
    plant = slidemode.CallablePlant(njit_pendulum(numba), **SIGNALS, parameters={"mass": MASS})
    same_run(slidemode.run(PENDULUM, overrides=SHORT, plant=plant), slidemode.run(PENDULUM, overrides=SHORT))
    rows = slidemode.sweep(PENDULUM, {"plant.parameters.mass": slidemode.relative(0.3)}, runs=16, seed=3, overrides=SHORT, plant=plant)
    assert (rows["status"] == "ok").all() and rows["plant.parameters.mass"].between(0.77, 1.43).all()


def test_an_njit_plant_sweeps_on_dask_as_locally(numba):
    distributed = pytest.importorskip("dask.distributed")
    plant = slidemode.CallablePlant(njit_pendulum(numba), **SIGNALS, parameters={"mass": MASS})
    grid = {"plant.parameters.mass": [0.9, 1.1, 1.3]}
    local = slidemode.sweep(PENDULUM, grid, overrides=SHORT, plant=plant)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = slidemode.sweep(PENDULUM, grid, overrides=SHORT, plant=plant, client=client, chunk_size=2)
    pd.testing.assert_frame_equal(local, remote)
