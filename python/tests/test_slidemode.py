"""The Python package against the CLI and against exact answers.

`SLIDEMODE_CLI` names the `slidemode` binary to compare with (scripts/test sets it); without
it the CLI-parity tests compare with the golden metrics in scenarios/golden/ at 1e-9.
"""

from __future__ import annotations

import io
import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import slidemode

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = sorted((ROOT / "scenarios").glob("*.toml"))
CLI = os.environ.get("SLIDEMODE_CLI")
SHORT = {"simulation.duration": 0.5, "metrics.final_window": 0.2}


def cli(*args: str) -> subprocess.CompletedProcess:
    assert CLI, "SLIDEMODE_CLI is not set"
    return subprocess.run([CLI, *args], capture_output=True, text=True, cwd=ROOT)


def close(a, b, path=""):
    """Numbers equal to 1e-9 relative (for golden files); everything else exactly."""
    if isinstance(a, dict):
        assert a.keys() == b.keys(), path
        for k in a:
            close(a[k], b[k], f"{path}.{k}")
    elif isinstance(a, list):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            close(x, y, f"{path}[{i}]")
    elif isinstance(a, float) and isinstance(b, (int, float)):
        assert math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12), f"{path}: {a} vs {b}"
    else:
        assert a == b, f"{path}: {a!r} vs {b!r}"


@pytest.mark.parametrize("path", SCENARIOS, ids=lambda p: p.stem)
def test_metrics_equal_the_clis(path, tmp_path):
    run = slidemode.run(path, outputs=["metrics"])
    if CLI:
        out = tmp_path / "out"
        done = cli("run", str(path), "--out", str(out), "--quiet", "--outputs", "metrics")
        assert done.returncode == 0, done.stderr
        assert run.metrics == json.loads((out / "metrics.json").read_text())
    else:
        golden = json.loads((ROOT / "scenarios/golden" / f"{path.stem}.metrics.json").read_text())
        close(run.metrics, golden)


@pytest.mark.skipif(not CLI, reason="needs SLIDEMODE_CLI")
def test_timeseries_equals_the_clis_csv(tmp_path):
    path = ROOT / "scenarios/pendulum_pd.toml"
    out = tmp_path / "out"
    sets = [a for k, v in SHORT.items() for a in ("--set", f"{k}={v}")]
    done = cli("run", str(path), "--out", str(out), "--quiet", "--outputs", "timeseries", *sets)
    assert done.returncode == 0, done.stderr
    exact = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
    csv = pd.read_csv(out / "timeseries.csv", **exact)
    run = slidemode.run(path, overrides=SHORT)
    names = [c.split("[")[0] for c in csv.columns]
    assert names == list(run.timeseries.columns)
    assert np.array_equal(csv.to_numpy(), run.timeseries.to_numpy())
    assert run.timeseries.attrs["units"]["input.torque"] == "N m"
    assert np.array_equal(run.arrays["output.theta"], run.timeseries["output.theta"].to_numpy())


def test_scenarios_as_path_text_or_dict_and_overrides_in_either_form():
    path = ROOT / "scenarios/pendulum_pd.toml"
    text = path.read_text()
    by_path = slidemode.run(str(path), overrides={**SHORT, "controller.law.kp[0]": 150.0})
    by_text = slidemode.run(text, overrides={**SHORT, "controller.law.kp": [150.0]})
    as_dict = tomllib.loads(text)
    as_dict["controller"]["law"]["kp"] = [150.0]
    by_dict = slidemode.run(as_dict, overrides=SHORT)
    assert by_path.metrics == by_text.metrics == by_dict.metrics
    assert by_path.scenario["controller"]["law"]["kp"] == [150.0]
    assert by_path.scenario["simulation"]["duration"] == 0.5
    plain = slidemode.run(path, overrides=SHORT)
    assert plain.metrics != by_path.metrics


def test_refusals_and_divergences_raise_with_their_details():
    path = ROOT / "scenarios/pendulum_pd.toml"
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(path, overrides={"plant.mass": -1.0})
    assert e.value.path == "plant.mass" and "positive" in e.value.message
    assert isinstance(e.value, ValueError)
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.run(path, overrides={"plant.masss": 1.0})
    assert "unknown field `masss`" in str(e.value)
    with pytest.raises(slidemode.DivergedError) as e:
        slidemode.run(
            ROOT / "scenarios/electropneumatic_astw.toml",
            overrides={"controller.law.error_gain": [1e308]},
        )
    assert e.value.state == "input.voltage" and e.value.step == 0
    with pytest.raises(ValueError):
        slidemode.run(path, outputs=["figures"])
    with pytest.raises(FileNotFoundError):
        slidemode.run("no/such/file.toml")


GRID = {"controller.law.kp[0]": [60.0, 110.0], "plant.mass": slidemode.relative(0.2)}


def test_sweeps_match_the_cli_row_for_row(tmp_path):
    path = ROOT / "scenarios/pendulum_pd.toml"
    table = slidemode.sweep(path, GRID, runs=3, seed=5, overrides=SHORT)
    assert len(table) == 6
    assert list(table.columns[:5]) == ["run", "controller.law.kp[0]", "plant.mass", "seed", "status"]
    assert (table["status"] == "ok").all() and (table["message"] == "").all()
    assert np.allclose(table["plant.mass"][:3].to_numpy(), table["plant.mass"][3:].to_numpy())
    if CLI:
        sweep_file = tmp_path / "sweep.toml"
        sweep_file.write_text(
            "runs = 3\nseed = 5\n[[parameter]]\nkey = \"controller.law.kp[0]\"\nvalues = [60.0, 110.0]\n"
            "[[parameter]]\nkey = \"plant.mass\"\nrelative = 0.2\n"
            "[set]\n\"simulation.duration\" = 0.5\n\"metrics.final_window\" = 0.2\n"
        )
        out = tmp_path / "out"
        done = cli("sweep", str(path), "--sweep", str(sweep_file), "--out", str(out), "--quiet")
        assert done.returncode == 0, done.stderr
        pd.testing.assert_frame_equal(table, slidemode.read_summary(out / "summary.csv"))


def test_sweep_common_draws_as_the_cli(tmp_path):
    path = ROOT / "scenarios/pendulum_pd.toml"
    fresh = slidemode.sweep(path, GRID, runs=3, seed=5, overrides=SHORT, common_draws=False)
    common = slidemode.sweep(path, GRID, runs=3, seed=5, overrides=SHORT, common_draws=True)
    # Common draws repeat the masses and the noise seeds at both grid points; fresh ones do not.
    pd.testing.assert_frame_equal(common, slidemode.sweep(path, GRID, runs=3, seed=5, overrides=SHORT))
    assert np.array_equal(common["plant.mass"][:3].to_numpy(), common["plant.mass"][3:].to_numpy())
    assert not np.any(fresh["plant.mass"][:3].to_numpy() == fresh["plant.mass"][3:].to_numpy())
    assert fresh["seed"].nunique() == 6
    with pytest.raises(TypeError, match="common_draws must be True or False"):
        slidemode.sweep(path, GRID, runs=3, overrides=SHORT, common_draws="yes")
    if CLI:
        sweep_file = tmp_path / "sweep.toml"
        sweep_file.write_text(
            "runs = 3\nseed = 5\ncommon_draws = false\n[[parameter]]\nkey = \"controller.law.kp[0]\"\n"
            "values = [60.0, 110.0]\n[[parameter]]\nkey = \"plant.mass\"\nrelative = 0.2\n"
            "[set]\n\"simulation.duration\" = 0.5\n\"metrics.final_window\" = 0.2\n"
        )
        out = tmp_path / "out"
        done = cli("sweep", str(path), "--sweep", str(sweep_file), "--out", str(out), "--quiet")
        assert done.returncode == 0, done.stderr
        pd.testing.assert_frame_equal(fresh, slidemode.read_summary(out / "summary.csv"))


def test_a_failing_variant_is_a_row():
    table = slidemode.sweep(
        ROOT / "scenarios/pendulum_pd.toml",
        {"plant.mass": [1.1, -1.0]},
        overrides=SHORT,
    )
    assert list(table["status"]) == ["ok", "refused"]
    assert "plant.mass" in table["message"][1]
    assert math.isnan(table["output.theta.rms"][1])
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.sweep(ROOT / "scenarios/pendulum_pd.toml", {"plant.mas": [1.0]})
    assert e.value.path == "sweep.parameter[0].key"


def test_a_sweep_on_dask_equals_the_local_one():
    distributed = pytest.importorskip("dask.distributed")
    path = ROOT / "scenarios/pendulum_pd.toml"
    local = slidemode.sweep(path, GRID, runs=5, seed=9, overrides=SHORT)
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        remote = slidemode.sweep(path, GRID, runs=5, seed=9, overrides=SHORT, client=client, chunk_size=3)
    pd.testing.assert_frame_equal(local, remote)


def test_differentiators_on_a_noisy_array():
    dt = 1e-3
    t = np.arange(0.0, 5.0, dt)
    noise = 1e-4 * np.random.default_rng(1).uniform(-1.0, 1.0, t.size)
    y = np.sin(t) + noise
    after = t >= 2.0
    # Levant, order 2, L = 5 ≥ |f'''| = 1: the rate within a few 1e-3 once converged (the
    # noise bound's order, L^(1/3) ε^(2/3) ≈ 4e-3), the second derivative within 0.1.
    for discretization in (None, "explicit", "taylor"):
        z = slidemode.differentiate(y, dt, method="levant", order=2, lipschitz=5.0, discretization=discretization)
        assert z.shape == (t.size, 3)
        assert np.abs(z[after, 0] - np.sin(t[after])).max() < 1e-3
        assert np.abs(z[after, 1] - np.cos(t[after])).max() < 5e-3
        assert np.abs(z[after, 2] + np.sin(t[after])).max() < 0.1
    z = slidemode.differentiate(np.sin(t), dt, method="super_twisting", lipschitz=2.0)
    assert z.shape == (t.size, 2) and np.abs(z[after, 1] - np.cos(t[after])).max() < 1e-2
    z = slidemode.differentiate(np.sin(t), dt, method="backward_difference")
    # A backward difference lags by dt/2: its error is about dt/2 · |f''|; column 0 is f.
    assert z.shape == (t.size, 2) and np.array_equal(z[:, 0], np.sin(t))
    assert np.abs(z[after, 1] - np.cos(t[after])).max() < 0.6 * dt
    with pytest.raises(slidemode.ScenarioError) as e:
        slidemode.differentiate(y, dt, method="levant", order=2)
    assert "lipschitz" in e.value.message
    with pytest.raises(ValueError):
        slidemode.differentiate(y, dt, method="magic")


def test_run_plot_draws_outputs_and_inputs():
    matplotlib = pytest.importorskip("matplotlib")
    matplotlib.use("Agg")
    fig = slidemode.run(ROOT / "scenarios/pendulum_pd.toml", overrides=SHORT).plot()
    # theta against its reference, the error, the torque.
    assert len(fig.axes) == 3
    assert fig.axes[1].get_ylabel() == "error [rad]"


def test_run_plot_without_matplotlib_says_how_to_get_it(monkeypatch):
    result = slidemode.run(ROOT / "scenarios/pendulum_pd.toml", overrides=SHORT)
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    with pytest.raises(ImportError, match=r"slidemode\[plot\]"):
        result.plot()


def test_a_run_reads_in_one_line():
    result = slidemode.run(ROOT / "scenarios/pendulum_pd.toml", overrides=SHORT)
    text = repr(result)
    assert "\n" not in text
    rms = result.metrics["errors"]["theta"]["rms"]
    assert text.startswith("Run('pendulum_pd', t = 0..0.5 s, "), text
    assert f"rms theta {rms:.4g} rad" in text, text


def pendulum_rhs(t, x, u, w):
    """seed 000's pendulum (42), written as slidemode-plants writes it (same operation order)."""
    mass, length, gravity, friction, inertia = 1.1, 1.0, 9.81, 0.18, 1.1
    g = mass * gravity * length / (2.0 * inertia)
    return [x[1], u[0] / inertia - g * math.sin(x[0]) - friction / inertia * x[1] + w[0]]


def test_a_python_plant_runs_like_the_same_plant_in_rust():
    path = ROOT / "scenarios/pendulum_pd.toml"
    plant = slidemode.CallablePlant(
        pendulum_rhs,
        states=["theta", "omega"],
        inputs=["torque"],
        outputs=[0],
        disturbances=["eta"],
        initial_state=[-1.0, 3.0],
        state_units=["rad", "rad/s"],
        input_matrix=[1.1],
    )
    ours = slidemode.run(path, overrides=SHORT, plant=plant)
    rust = slidemode.run(path, overrides=SHORT)
    # The same arithmetic in the same order: the same trajectory, to round-off.
    for c in ("state.theta", "state.omega", "input.torque"):
        assert np.allclose(ours.timeseries[c], rust.timeseries[c], rtol=1e-12, atol=1e-12), c
    close(ours.metrics["errors"], rust.metrics["errors"])
    assert ours.scenario["plant"]["kind"] == "external"
    # A callable that raises: its exception comes back as it is.
    def broken(t, x, u, w):
        raise ZeroDivisionError("inside the plant")
    with pytest.raises(ZeroDivisionError):
        slidemode.run(path, overrides=SHORT, plant=slidemode.CallablePlant(
            broken, ["theta", "omega"], ["torque"], [0], [-1.0, 3.0], ["eta"], input_matrix=[1.1]))
    # A scenario file alone cannot name an external plant.
    text = path.read_text().replace('kind = "pendulum"', 'kind = "external"')
    with pytest.raises(slidemode.ScenarioError):
        slidemode.run(text)
