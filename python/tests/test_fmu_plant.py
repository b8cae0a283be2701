"""`plant.kind = "fmu"` from Python, and the FMU round trip in an independent FMI
implementation (FMPy): FMPy validates the example pendulum FMU the tests build, the shipped FMU
scenario runs from a path (its FMU path relative to the file), a sweep over the FMU's mass is
the same on one and two threads, and FMPy stepping a slidemode law FMU (`slidemode fmu`)
against the pendulum FMU equals slidemode's own run of the same loop with that FMU as a
co-simulation plant, bit for bit.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import slidemode

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "fmu_pendulum_super_twisting.toml"
TWISTING = ROOT / "scenarios" / "pendulum_twisting.toml"
CLI = os.environ.get("SLIDEMODE_CLI", str(ROOT / "target" / "debug" / "slidemode"))
SHORT = {"simulation.duration": 1.0, "metrics.final_window": 0.5}
TS = 1e-3


def test_fmpy_validates_the_example_pendulum_fmus(example_fmus):
    fmpy = pytest.importorskip("fmpy")
    from fmpy.validation import validate_fmu

    assert validate_fmu(str(example_fmus)) == []
    assert validate_fmu(str(example_fmus.with_name("pendulum3.fmu"))) == []
    md = fmpy.read_model_description(str(example_fmus))
    assert md.modelExchange is not None and md.coSimulation is not None
    # FMPy's own model-exchange solver runs it.
    result = fmpy.simulate_fmu(str(example_fmus), stop_time=0.5, fmi_type="ModelExchange", output=["theta", "omega"])
    assert np.all(np.isfinite(result["theta"]))


def test_the_shipped_fmu_scenario_runs_from_its_path_anywhere(example_fmus, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    run = slidemode.run(SCENARIO, overrides=SHORT)
    assert run.units["state.theta"] == "rad" and run.units["input.torque"] == "N.m"
    builtin = tomllib.loads(SCENARIO.read_text())
    builtin["plant"] = {"kind": "pendulum", "mass": 1.1, "length": 1.0, "gravity": 9.81, "viscous_friction": 0.18, "inertia": 1.1, "initial_state": [-1.0, 3.0]}
    same = slidemode.run(builtin, overrides=SHORT)
    gap = np.abs(run.arrays["state.theta"] - same.arrays["state.theta"]).max()
    assert gap <= 1e-9, gap  # 0 on this machine: the C library's sin and slidemode's agree here


def test_a_sweep_of_the_fmus_mass_is_the_same_on_one_and_two_threads(example_fmus):
    grid = {"plant.parameters.m": [0.8, 0.9, 1.0, 1.1, 1.2, 1.3]}
    one = slidemode.sweep(SCENARIO, grid, overrides=SHORT, threads=1)
    two = slidemode.sweep(SCENARIO, grid, overrides=SHORT, threads=2)
    assert one.equals(two)
    assert (one["status"] == "ok").all()
    assert one["output.theta.iae"].nunique() == len(one)


def test_a_missing_variable_lists_the_fmus_variables(example_fmus):
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(SCENARIO, overrides={**SHORT, "plant.inputs": ["tau"]})
    assert e.value.path == "plant.inputs[0]" and "torque, eta" in str(e.value)


def test_fmpy_stepping_the_law_fmu_against_the_plant_fmu_equals_slidemodes_loop(example_fmus, tmp_path):
    """The round trip: a slidemode law as an FMU drives the C pendulum FMU in FMPy."""
    pytest.importorskip("fmpy")
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave

    if not Path(CLI).exists():
        pytest.skip(f"no slidemode CLI at {CLI} (SLIDEMODE_CLI)")
    law_fmu = tmp_path / "law.fmu"
    done = subprocess.run([CLI, "fmu", str(TWISTING), "--out", str(law_fmu)], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    # slidemode's loop: the twisting law sampled at 1 ms, the pendulum FMU as a co-simulation
    # plant stepped every 0.1 ms with the torque held (no disturbance: the law FMU has no input
    # for it, and FMPy's loop would have to compute it).
    s = tomllib.loads(TWISTING.read_text())
    s.pop("disturbance")
    s["controller"]["sample_time"] = TS
    s["simulation"]["duration"] = 1.0
    s["metrics"]["final_window"] = 0.5
    s["output"] = {"decimation": 10}
    s["plant"] = {"kind": "fmu", "path": str(example_fmus), "interface": "co_simulation", "inputs": ["torque"], "outputs": ["theta"], "input_matrix": [1.1]}
    ours = slidemode.run(s).timeseries

    def slave(fmu: Path, name: str, parameters: dict) -> tuple[FMU2Slave, dict]:
        md = read_model_description(str(fmu))
        vr = {v.name: v.valueReference for v in md.modelVariables}
        unzip = extract(str(fmu), unzipdir=str(tmp_path / name))
        inst = FMU2Slave(guid=md.guid, unzipDirectory=unzip, modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        inst.instantiate()
        inst.setupExperiment(startTime=0.0)
        inst.enterInitializationMode()
        for key, value in parameters.items():
            inst.setReal([vr[key]], [value])
        inst.exitInitializationMode()
        return inst, vr

    law, lv = slave(law_fmu, "law", {})
    # Ten RK4 steps of 0.1 ms per 1 ms communication step: slidemode's steps.
    plant, pv = slave(example_fmus, "plant", {"substeps": 10.0})
    r = s["reference"][0]["value"]
    rows = []
    for k in range(1000 + 1):
        theta = plant.getReal([pv["theta"]])[0]
        law.setReal([lv["y"], lv["r"]], [theta, r])
        u = law.getReal([lv["u"]])[0]
        rows.append((theta, u))
        if k == 1000:
            break
        plant.setReal([pv["torque"]], [u])
        plant.doStep(currentCommunicationPoint=k * TS, communicationStepSize=TS)
        law.doStep(currentCommunicationPoint=k * TS, communicationStepSize=TS)
    for inst in (law, plant):
        inst.terminate()
        inst.freeInstance()
    fmpy_rows = np.array(rows)
    assert np.array_equal(ours["state.theta"].to_numpy(), fmpy_rows[:, 0])
    assert np.array_equal(ours["input.torque"].to_numpy(), fmpy_rows[:, 1])


def test_a_pythonfmu_co_simulation_fmu_is_a_plant(example_fmus, tmp_path):
    """A third-party co-simulation FMU: pythonfmu builds the pendulum from a Python class; run
    from this process (pythonfmu's binary needs the interpreter's symbols), it is the C FMU's
    co-simulation plant bit for bit."""
    pytest.importorskip("pythonfmu")
    done = subprocess.run(
        [sys.executable, "-m", "pythonfmu", "build", "-f", str(ROOT / "python/tests/fmus/pendulum_cs.py"), "-d", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    python_fmu = tmp_path / "pendulum_cs.fmu"
    from fmpy.validation import validate_fmu

    # FMPy finds one fault in what pythonfmu 0.7 writes (its InitialUnknowns omit the outputs
    # with initial="calculated"), which an importer that reads outputs after initialization
    # does not depend on.
    problems = validate_fmu(str(python_fmu))
    assert all("InitialUnknowns" in p for p in problems), problems
    s = tomllib.loads(TWISTING.read_text())
    s.pop("disturbance")
    s["controller"]["sample_time"] = TS
    s["simulation"].update(duration=1.0, dt=TS)
    s["metrics"]["final_window"] = 0.5
    s["output"] = {"decimation": 1}
    plant = {"kind": "fmu", "interface": "co_simulation", "inputs": ["torque"], "outputs": ["theta"], "input_matrix": [1.1]}
    s["plant"] = {**plant, "path": str(python_fmu), "parameters": {"J": 1.1}}
    ours = slidemode.run(s).arrays
    s["plant"] = {**plant, "path": str(example_fmus)}
    c = slidemode.run(s).arrays
    assert np.array_equal(ours["state.theta"], c["state.theta"])
    assert np.array_equal(ours["input.torque"], c["input.torque"])
    assert abs(ours["state.theta"][-1] - 1.5707963267948966) < 0.05


def test_the_fmus_linear_model_for_python_control_is_the_built_in_pendulums(example_fmus):
    control = pytest.importorskip("control")
    at = {"x": [0.3, -0.2], "u": [0.5], "w": [0.1]}
    fmu = slidemode.to_control(SCENARIO, part="linear", at=at)
    builtin = tomllib.loads(SCENARIO.read_text())
    builtin["plant"] = {"kind": "pendulum", "mass": 1.1, "length": 1.0, "gravity": 9.81, "viscous_friction": 0.18, "inertia": 1.1, "initial_state": [-1.0, 3.0]}
    exact = slidemode.to_control(builtin, part="linear", at=at)
    assert isinstance(fmu, control.StateSpace)
    for m in ("A", "B", "C", "D"):
        assert np.allclose(getattr(fmu, m), getattr(exact, m), rtol=0, atol=1e-8), m
