"""python-control both ways: `slidemode.from_control` and `slidemode.to_control`.

The round trip closes one loop in both libraries: the mass–spring–damper equations plant under
the sampled super-twisting law of `scenarios/mass_spring_damper_super_twisting.toml` (a
constant reference, the measured rate, no noise, no disturbance), once by `slidemode.run` and
once by `control.interconnect` + `control.input_output_response` of the plant and the law
`to_control` returns. Conventions: python-control's loop is sampled too (an interconnection has
one time base): the plant's update advances one 1 ms hold with slidemode's RK4 at dt = 1e-4 s,
the law steps slidemode's block, and the error is `y − r`. The same operations in the same
order: the trajectories agree to the last bit.
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

import numpy as np
import pytest

import slidemode

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ct = pytest.importorskip("control")

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = ROOT / "scenarios" / "mass_spring_damper_super_twisting.toml"
TS = 1e-3
REFERENCE = 0.02


def scenario(duration: float = 2.0) -> dict:
    s = tomllib.loads(SHIPPED.read_text())
    s["simulation"]["duration"] = duration
    s["metrics"]["final_window"] = duration / 2
    s["reference"] = [{"kind": "constant", "value": REFERENCE}]
    s.pop("disturbance")
    s.pop("sensor")
    s["derivative"] = {"kind": "measured"}
    s["output"] = {"decimation": 1}
    return s


@pytest.mark.filterwarnings("ignore:Unused output")  # the law's diagnostics, not wired
def test_a_loop_closed_in_python_control_is_slidemodes_loop_bit_for_bit():
    s = scenario()
    ours = slidemode.run(s)
    plant = slidemode.to_control(s, dt=TS, outputs="states", name="plant")
    law = slidemode.to_control(s, part="law", name="law")
    assert plant.dt == law.dt == TS and law.input_labels[:2] == ["error", "error_rate"]
    # error = y - r, error_rate = y' - r' (r constant), as slidemode's loop forms them.
    errors = ct.nlsys(
        None,
        lambda t, x, u, p: np.array([u[0] - u[2], u[1] - 0.0, 0.0, 0.0]),
        inputs=["x", "v", "r"],
        outputs=["error", "error_rate", "reference_rate", "reference_acceleration"],
        dt=TS,
        name="errors",
    )
    loop = ct.interconnect(
        [plant, law, errors],
        connections=[
            ["errors.x", "plant.x"],
            ["errors.v", "plant.v"],
            ["law.error", "errors.error"],
            ["law.error_rate", "errors.error_rate"],
            ["law.reference_rate", "errors.reference_rate"],
            ["law.reference_acceleration", "errors.reference_acceleration"],
            # input_gain = plant: u = m·ν with m = 1.
            ["plant.u", "law.u"],
        ],
        inplist=["errors.r", "plant.w"],
        outlist=["plant.x", "plant.v", "law.u"],
        dt=TS,
    )
    steps = round(s["simulation"]["duration"] / TS)
    t = np.arange(steps) * TS
    u = np.vstack([np.full(steps, REFERENCE), np.zeros(steps)])
    response = ct.input_output_response(loop, t, u, X0=s["plant"]["initial_state"] + [0.0])
    x, v, command = response.outputs
    # slidemode records every dt = 1e-4 s: its sample instants are every tenth row.
    rows = ours.timeseries.iloc[:: round(TS / s["simulation"]["dt"])].iloc[:steps]
    assert np.allclose(rows["time"].to_numpy(), t, rtol=0, atol=1e-15)  # k·1e-4 against k·1e-3
    assert np.array_equal(rows["state.x"].to_numpy(), x)
    assert np.array_equal(rows["state.v"].to_numpy(), v)
    assert np.array_equal(rows["input.u"].to_numpy(), command)
    # The loop does something: it reaches the reference.
    assert abs(x[-1] - REFERENCE) < 1e-3 and abs(x[0] - REFERENCE) > 0.02


def test_a_continuous_plant_under_solve_ivp_matches_the_sampled_one_to_the_solvers_tolerance():
    s = scenario()
    continuous = slidemode.to_control(s)
    sampled = slidemode.to_control(s, dt=TS)
    assert continuous.isctime() and continuous.input_labels == ["u", "w"] and continuous.output_labels == ["x"]
    t = np.arange(501) * TS
    u = np.vstack([np.full(t.size, 3.0), np.zeros(t.size)])
    x0 = s["plant"]["initial_state"]
    exact = ct.input_output_response(continuous, t, u, X0=x0, solve_ivp_kwargs={"rtol": 1e-11, "atol": 1e-13})
    held = ct.input_output_response(sampled, t, u, X0=x0)
    # RK4 at 1e-4 s on a 4.5 rad/s mode: a global error far below 1e-9.
    assert np.abs(exact.outputs - held.outputs).max() < 1e-9


def test_the_linear_model_of_a_state_space_plant_from_python_control_is_the_system_itself():
    a = [[0.0, 1.0], [-20.0, -0.5]]
    b = [[0.0], [1.0]]
    sys = ct.ss(a, b, [[1.0, 0.0]], [[0.0]])
    plant = slidemode.from_control(sys, initial_state=[0.05, 0.0])
    assert plant.table["kind"] == "state_space" and plant.table["a"] == a
    s = scenario()
    s["plant"] = plant.table
    s["controller"].pop("input_gain")
    back = slidemode.to_control(s, part="linear")
    assert np.array_equal(back.A, sys.A) and np.array_equal(back.C, sys.C)
    # Inputs u then the (matched, E = B) disturbance.
    assert np.array_equal(back.B, np.hstack([sys.B, sys.B])) and np.array_equal(back.D, np.zeros((1, 2)))
    # It also runs as slidemode's plant, the same loop as the equations plant of the same model.
    equations = scenario()
    equations["controller"].pop("input_gain")
    assert np.allclose(
        slidemode.run(s).timeseries["output.y1"], slidemode.run(equations).timeseries["output.x"], rtol=0, atol=1e-12
    )


def test_a_labelled_state_space_system_keeps_its_names():
    a, b = [[0.0, 1.0], [-20.0, -0.5]], [[0.0], [1.0]]
    named = ct.ss(a, b, [[1.0, 0.0]], [[0.0]], states=["x", "v"], inputs=["F"], outputs=["position"])
    plant = slidemode.from_control(named, initial_state=[0.05, 0.0])
    assert plant.table["states"] == ["x", "v"] and plant.table["outputs"] == ["position"]
    assert plant.table["inputs"] == ["F"]
    s = scenario()
    s["plant"] = plant.table
    s["controller"].pop("input_gain")
    labelled = slidemode.run(s).timeseries
    assert "output.position" in labelled and "state.v" in labelled and "input.F" in labelled
    # python-control's default labels (x[0], ...) are not names: x1 ..., y1 ... then.
    s["plant"] = slidemode.from_control(ct.ss(a, b, [[1.0, 0.0]], [[0.0]]), initial_state=[0.05, 0.0]).table
    assert "states" not in s["plant"]
    plain = slidemode.run(s).timeseries
    assert np.array_equal(labelled["output.position"].to_numpy(), plain["output.y1"].to_numpy())


def mass_spring_damper_nlsys(**kw):
    def updfcn(t, x, u, params):
        return [x[1], (u[0] + u[1] - params["k"] * x[0] - params["c"] * x[1]) / params["m"]]

    return ct.nlsys(
        updfcn,
        None,
        states=["x", "v"],
        inputs=["u", "w"],
        outputs=["x", "v"],
        params={"m": 1.0, "k": 20.0, "c": 0.5},
        **kw,
    )


def test_a_nonlinear_system_from_python_control_runs_as_the_equations_plant():
    sys = mass_spring_damper_nlsys()
    plant = slidemode.from_control(sys, initial_state=[0.05, 0.0], disturbances=["w"], outputs=["x"], input_matrix=[1.0])
    assert plant.inputs == ["u"] and plant.disturbances == ["w"] and plant.outputs == [0]
    assert plant.parameters == {"m": 1.0, "k": 20.0, "c": 0.5}
    short = {"simulation.duration": 0.3, "metrics.final_window": 0.1}
    # (m stays 1: the shipped plant's input_matrix is m, this one's the number 1.)
    for k in (20.0, 26.0):
        over = {**short, "plant.parameters.k": k}
        ours = slidemode.run(SHIPPED, overrides=over, plant=plant)
        reference = slidemode.run(SHIPPED, overrides=over)
        assert np.allclose(ours.timeseries["state.x"], reference.timeseries["state.x"], rtol=0, atol=1e-12), k


def test_what_python_control_gives_that_slidemode_cannot_take_is_refused_clearly():
    with pytest.raises(ValueError, match="continuous-time"):
        slidemode.from_control(ct.ss([[0.5]], [[1.0]], [[1.0]], [[0.0]], dt=0.1))
    with pytest.raises(ValueError, match="not inputs"):
        slidemode.from_control(mass_spring_damper_nlsys(), disturbances=["F"])
    energy = ct.nlsys(
        lambda t, x, u, p: [x[1], u[0] - x[0]],
        lambda t, x, u, p: [x[0] ** 2 + x[1] ** 2],
        states=["x", "v"],
        inputs=["u"],
        outputs=["energy"],
    )
    with pytest.raises(ValueError, match="not a selection of its states"):
        slidemode.from_control(energy)
    # An outfcn that picks states is read as that selection.
    picked = ct.nlsys(lambda t, x, u, p: [x[1], u[0] - x[0]], lambda t, x, u, p: [x[1]], states=["x", "v"], inputs=["u"], outputs=["v"])
    assert slidemode.from_control(picked).outputs == [1]
    with pytest.raises(ValueError, match="multiple of"):
        slidemode.to_control(scenario(), dt=1.5e-4)
    with pytest.raises(ValueError, match="part"):
        slidemode.to_control(scenario(), part="observer")


def test_a_block_as_a_discrete_system_steps_like_the_block():
    levant = slidemode.blocks.Levant(order=1, lipschitz=2.0, sample_time=TS)
    sys = slidemode.to_control(levant)
    assert sys.dt == TS and sys.input_labels == ["signal"]
    t = np.arange(2000) * TS
    y = np.sin(t)
    response = ct.input_output_response(sys, t, y, X0=[0.0])
    # The block given stays as it was (the system steps copies).
    assert levant.copy().step(0.3) == slidemode.blocks.Levant(order=1, lipschitz=2.0, sample_time=TS).step(0.3)
    direct = levant.run(y)
    for i, f in enumerate(levant.fields):
        assert np.array_equal(response.outputs[i], direct[f]), f
    assert math.isclose(direct["z1"][-1], math.cos(t[-1]), abs_tol=5e-3)
