"""Inputs the native layer refuses with the CLI's messages: overlapping and non-finite sweep
keys, non-finite overrides, and scenario files that are binary or endless."""

import math
import os

import pytest

import slidemode

PENDULUM = os.path.join(os.path.dirname(__file__), "..", "..", "scenarios", "pendulum_pd.toml")
SHORT = {"simulation.duration": 0.2, "metrics.final_window": 0.1}


@pytest.mark.parametrize(
    "parameters, words",
    [
        ({"controller.law.kp[0]": [10.0, 20.0], "controller.law.kp": [[300.0]]}, "overlaps parameter[0]"),
        ({"controller.law.kp[0]": [10.0], "controller.law.kp[00]": [20.0]}, "swept twice"),
        ({"plant.mass": [1.0, math.nan]}, "not a finite number"),
        ({"plant.mass": [math.inf]}, "not a finite number"),
    ],
)
def test_sweep_keys_that_overlap_or_are_not_finite_are_refused(parameters, words):
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.sweep(PENDULUM, parameters, overrides=SHORT)
    assert words in str(e.value)


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf, [1.0, math.nan]])
def test_non_finite_overrides_are_refused_with_their_key(value):
    key = "controller.law.kp" if isinstance(value, list) else "plant.mass"
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(PENDULUM, overrides={key: value, **SHORT})
    assert e.value.path == key
    assert "non-finite" in e.value.message


def test_a_binary_or_endless_scenario_file_is_refused_at_once(tmp_path):
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run("/dev/zero")
    assert "byte offset 0" in str(e.value)
    big = tmp_path / "big.toml"
    big.write_bytes(b"#" * (17 << 20))
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(str(big))
    assert "larger than 16 MiB" in str(e.value)
