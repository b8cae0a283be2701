"""`slidemode fmu`: a law exported as an FMI 2.0 co-simulation FMU, checked by an independent
FMI implementation (FMPy): its validation, and a loop FMPy steps against the scenario's plant.

The loop: at each 1 ms communication point FMPy sets the FMU's inputs (the measured angle and
the reference), reads its command, the plant advances one hold with slidemode's own RK4
(`PlantModel.advance`, the scenario's disturbance at each stage) and FMPy calls `doStep`. That
is slidemode's sampled loop, so it equals the CLI's run of the scenario with the law sampled at
1 ms bit for bit; against the shipped scenario, whose twisting law is continuous (it acts at
every RK4 stage), it differs by the sampling (the test says how much).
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

fmpy = pytest.importorskip("fmpy")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
CLI = os.environ.get("SLIDEMODE_CLI", str(ROOT / "target" / "debug" / "slidemode"))
TWISTING = ROOT / "scenarios" / "pendulum_twisting.toml"
TS = 1e-3


def export(tmp_path: Path, scenario: Path, *args: str) -> Path:
    if not Path(CLI).exists():
        pytest.skip(f"no slidemode CLI at {CLI} (SLIDEMODE_CLI)")
    out = tmp_path / "law.fmu"
    done = subprocess.run([CLI, "fmu", str(scenario), "--out", str(out), *args], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return out


@pytest.fixture(scope="module")
def twisting_fmu(tmp_path_factory) -> Path:
    return export(tmp_path_factory.mktemp("fmu"), TWISTING)


def sampled(duration: float = 2.0, **law) -> dict:
    s = tomllib.loads(TWISTING.read_text())
    s["controller"]["sample_time"] = TS
    s["controller"]["law"].update(law)
    s["simulation"]["duration"] = duration
    s["metrics"]["final_window"] = duration / 2
    s["output"] = {"decimation": round(TS / s["simulation"]["dt"])}
    return s


def unzipped(fmu: Path, folder: Path) -> str:
    """The FMU extracted into `folder` (a test's own: pytest removes it)."""
    folder.mkdir(parents=True, exist_ok=True)
    return extract(str(fmu), unzipdir=str(folder))


def fmpy_loop(fmu: Path, scenario: dict, folder: Path, parameters: dict | None = None) -> np.ndarray:
    """(θ, ω, u) at every communication point of a loop FMPy steps."""
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    law = FMU2Slave(guid=md.guid, unzipDirectory=unzipped(fmu, folder), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="law")
    law.instantiate()
    law.setupExperiment(startTime=0.0)
    law.enterInitializationMode()
    for name, value in (parameters or {}).items():
        law.setReal([vr[name]], [value])
    law.exitInitializationMode()
    plant = slidemode._native.PlantModel(slidemode._toml.dumps(scenario), [])
    x = np.array(plant.initial_state)
    r = scenario["reference"][0]["value"]
    hold = round(TS / scenario["simulation"]["dt"])
    steps = round(scenario["simulation"]["duration"] / TS)
    rows = []
    for k in range(steps + 1):
        law.setReal([vr["y"], vr["r"]], [x[0], r])
        u = law.getReal([vr["u"]])[0]
        rows.append((x[0], x[1], u))
        if k == steps:
            break
        x = plant.advance(k * hold, np.ascontiguousarray(x), np.array([u]), hold)
        law.doStep(currentCommunicationPoint=k * TS, communicationStepSize=TS)
    law.terminate()
    law.freeInstance()
    return np.array(rows)


def test_the_exported_fmu_passes_fmpys_validation(twisting_fmu):
    assert validate_fmu(str(twisting_fmu)) == []
    md = read_model_description(str(twisting_fmu))
    names = {v.name: v for v in md.modelVariables}
    assert md.fmiVersion == "2.0" and md.coSimulation is not None
    assert names["y"].causality == "input" and names["u"].causality == "output"
    assert names["law.r1"].causality == "parameter" and float(names["law.r1"].start) == 90.0
    assert names["u"].unit == "N m" and names["y"].unit == "rad"
    # FMPy's own driver runs it (inputs at their start values).
    result = fmpy.simulate_fmu(str(twisting_fmu), stop_time=0.05, output_interval=TS)
    assert len(result) >= 50


def test_a_loop_fmpy_steps_equals_the_clis_sampled_run_bit_for_bit(twisting_fmu, tmp_path):
    s = sampled()
    ours = fmpy_loop(twisting_fmu, s, tmp_path / "law")
    cli = slidemode.run(s).timeseries
    assert np.array_equal(cli["state.theta"].to_numpy(), ours[:, 0])
    assert np.array_equal(cli["state.omega"].to_numpy(), ours[:, 1])
    assert np.array_equal(cli["input.torque"].to_numpy(), ours[:, 2])
    # Against the shipped scenario's continuous law (recorded every 2 ms): the sampling's effect.
    shipped = tomllib.loads(TWISTING.read_text())
    shipped["simulation"]["duration"] = 2.0
    shipped["metrics"]["final_window"] = 1.0
    continuous = slidemode.run(shipped).timeseries
    theta = ours[:: round(shipped["output"]["decimation"] * shipped["simulation"]["dt"] / TS), 0]
    gap = np.abs(continuous["state.theta"].to_numpy() - theta[: len(continuous)]).max()
    assert gap < 0.02, gap  # 6.8e-3 rad measured 2026-12-18: the law held for 1 ms instead of acting at every stage
    print(f"max |theta(FMU loop) - theta(continuous law)| over 2 s = {gap:.3g} rad")


def test_parameters_are_the_laws_gains(twisting_fmu, tmp_path):
    ours = fmpy_loop(twisting_fmu, sampled(duration=0.5), tmp_path / "law", {"law.r1": 60.0, "law.r2": 50.0})
    cli = slidemode.run(sampled(duration=0.5, r1=[60.0], r2=[50.0])).timeseries
    assert np.array_equal(cli["input.torque"].to_numpy(), ours[:, 2])


def test_bad_calls_are_errors_not_crashes(twisting_fmu, tmp_path):
    md = read_model_description(str(twisting_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = unzipped(twisting_fmu, tmp_path / "law")
    wrong = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=folder, modelIdentifier="slidemode_law", instanceName="wrong")
    with pytest.raises(Exception):
        wrong.instantiate()
    law = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="slidemode_law", instanceName="law")
    law.instantiate()
    law.setupExperiment(startTime=0.0)
    law.enterInitializationMode()
    with pytest.raises(FMICallException):
        law.setReal([vr["law.r1"]], [float("nan")])
    law.exitInitializationMode()
    with pytest.raises(FMICallException):
        law.setReal([vr["law.r1"]], [10.0])  # fixed after initialization
    with pytest.raises(FMICallException):
        law.setReal([vr["y"]], [float("inf")])
    with pytest.raises(FMICallException):
        law.doStep(currentCommunicationPoint=0.5, communicationStepSize=TS)  # not where it is
    with pytest.raises(FMICallException):
        law.doStep(currentCommunicationPoint=0.0, communicationStepSize=-1.0)
    # e = y - r overflows to inf: the first sample's rate is 0 (the backward difference starts
    # on its first sample), the next one's (inf - inf)/h is not finite: an error, and the FMU
    # refuses every further call until it is reset.
    law.setReal([vr["y"], vr["r"]], [1e308, -1e308])
    assert law.getReal([vr["u"]])[0] == 1.1 * -90.0  # 1.1 * -(90 sign(inf) + 75 sign(0))
    law.doStep(currentCommunicationPoint=0.0, communicationStepSize=TS)
    with pytest.raises(FMICallException):
        law.getReal([vr["u"]])
    with pytest.raises(FMICallException):
        law.doStep(currentCommunicationPoint=TS, communicationStepSize=TS)
    law.freeInstance()
    # A law of a multi-output plant or an unknown binary path: the CLI says why.
    done = subprocess.run([CLI, "fmu", str(ROOT / "scenarios" / "two_link_arm_pd.toml"), "--out", str(tmp_path / "c.fmu")], capture_output=True, text=True)
    assert done.returncode != 0 and "one channel" in done.stderr, done.stderr
    done = subprocess.run([CLI, "fmu", str(TWISTING), "--out", str(tmp_path / "b.fmu"), "--binary", "/nonexistent.so"], capture_output=True, text=True)
    assert done.returncode != 0 and "nonexistent" in done.stderr, done.stderr
