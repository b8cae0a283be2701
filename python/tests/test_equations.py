"""`slidemode.Plant.from_equations`: a plant written as expressions from Python, compiled by the
Rust core, the same bits as the scenario file that holds the same table."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

import slidemode

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = ROOT / "scenarios" / "mass_spring_damper_super_twisting.toml"
SHORT = {"simulation.duration": 0.5, "metrics.final_window": 0.2}


def mass_spring_damper(**changes) -> slidemode.Plant:
    spec = dict(
        states=["x", "v"],
        rhs=["v", "(u + w - k*x - c*v)/m"],
        inputs=["u"],
        parameters={"m": 1.0, "k": 20.0, "c": 0.5},
        outputs=["x"],
        disturbances=["w"],
        initial_state=[0.05, 0.0],
        state_units=["m", "m/s"],
        input_units=["N"],
        disturbance_units=["N"],
        input_matrix=["m"],
    )
    spec.update(changes)
    return slidemode.Plant.from_equations(**spec)


def test_the_table_is_the_shipped_scenarios_plant():
    shipped = tomllib.loads(SCENARIO.read_text())["plant"]
    assert mass_spring_damper().table == shipped


def test_a_plant_from_python_runs_with_the_scenario_files_bits():
    from_file = slidemode.run(SCENARIO, overrides=SHORT)
    from_python = slidemode.run(SCENARIO, overrides=SHORT, plant=mass_spring_damper(parameters={"m": 1.0, "k": 20.0, "c": 0.5}))
    assert from_python.metrics == from_file.metrics
    assert from_python.timeseries.equals(from_file.timeseries)


def test_a_sweep_over_a_parameter_of_the_python_plant():
    rows = slidemode.sweep(SCENARIO, {"plant.parameters.m": [0.7, 1.0, 1.3]}, overrides=SHORT, plant=mass_spring_damper())
    assert list(rows["plant.parameters.m"]) == [0.7, 1.0, 1.3]
    assert (rows["status"] == "ok").all()
    assert rows["output.x.ise"].nunique() == 3


def test_a_bad_expression_names_its_key_and_column():
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(SCENARIO, overrides=SHORT, plant=mass_spring_damper(rhs=["v", "(u - kk*x)/m"]))
    assert e.value.path == "plant.rhs[1]"
    assert "unknown symbol 'kk' at column 6" in str(e.value)


def test_a_callable_plant_is_not_a_sweep_plant():
    with pytest.raises(TypeError):
        slidemode.sweep(SCENARIO, {"plant.parameters.m": [1.0]}, plant=slidemode.CallablePlant(lambda t, x, u: x, ["x"], ["u"], [0], [0.0]))
