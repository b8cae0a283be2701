"""The public API: runs, sweeps (local or on Dask) and differentiators on recorded data."""

from __future__ import annotations

import io
import json
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np
import pandas as pd

from . import _native
from . import _toml
from ._compiled_rhs import CompiledRhs, compiled as compiled_rhs

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

ScenarioLike = Union[str, "os.PathLike[str]", Mapping[str, Any]]


class ScenarioError(ValueError):
    """A scenario, override or sweep the simulator refuses.

    ``path`` is the key path (e.g. ``controller.law.kp[0]``; ``sweep.parameter[0].key`` for the
    sweep's own keys), ``message`` says why and what would be valid, as the CLI prints them.
    """

    def __init__(self, path: str, message: str, text: Optional[str] = None):
        super().__init__(text or (f"`{path}`: {message}" if path else message))
        self.path = path
        self.message = message


class DivergedError(RuntimeError):
    """A run that diverged: ``time`` [s], ``step`` and ``state`` (a state or a column name).

    Also a non-finite result where the CLI would diverge: :func:`differentiate`'s estimates
    (``step`` the sample, ``state`` e.g. ``estimate.d2``) and a block's outputs
    (:mod:`slidemode.blocks`: ``step`` the sample since reset, ``state`` the field).
    """

    def __init__(self, time: float, step: int, state: str, text: str):
        super().__init__(text)
        self.time = time
        self.step = step
        self.state = state


def _call(f, *args):
    """Calls the native function, turning its exceptions into the public ones."""
    try:
        return f(*args)
    except _native.ScenarioError as e:
        path, message, text = e.args
        raise ScenarioError(path, message, text) from None
    except _native.DivergedError as e:
        time, step, state, text = e.args
        raise DivergedError(time, step, state, text) from None


#: The largest scenario or sweep file read (16 MiB), as the CLI's.
MAX_INPUT_BYTES = 16 * 1024 * 1024


def _read_text(path: Path) -> str:
    """A scenario file's text: at most :data:`MAX_INPUT_BYTES`, no binary data, UTF-8."""
    with open(path, "rb") as f:
        data = f.read(MAX_INPUT_BYTES + 1)
    nul = data.find(b"\0")
    if nul >= 0:
        raise ScenarioError("", f"{path}: binary data (a NUL byte at byte offset {nul}); a scenario is a TOML text")
    if len(data) > MAX_INPUT_BYTES:
        raise ScenarioError(
            "", f"{path}: larger than 16 MiB ({MAX_INPUT_BYTES} bytes), the most a scenario or sweep file may hold"
        )
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        raise ScenarioError("", f"{path}: not UTF-8 text (an invalid byte at byte offset {e.start})") from None


def _anchored(text: str, folder: Path) -> str:
    """The scenario file's text with a relative FMU ``plant.path`` made relative to the file's
    folder, as the CLI reads it (a TOML string or a dict is relative to the working folder)."""
    if "fmu" not in text:
        return text
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError:
        return text  # the native parser reports it with its line
    plant = table.get("plant")
    if not (isinstance(plant, dict) and plant.get("kind") == "fmu" and isinstance(plant.get("path"), str)):
        return text
    if Path(plant["path"]).is_absolute():
        return text
    plant["path"] = str(folder.resolve() / plant["path"])
    return _toml.dumps(table)


def _scenario_text(scenario: ScenarioLike) -> str:
    """TOML text from a path, a TOML string or a dict."""
    if isinstance(scenario, Mapping):
        return _toml.dumps(dict(scenario))
    if isinstance(scenario, os.PathLike):
        return _anchored(_read_text(Path(scenario)), Path(scenario).parent)
    if isinstance(scenario, str):
        if "\n" not in scenario and "=" not in scenario:
            path = Path(scenario)
            if not path.exists() or path.is_dir():
                raise FileNotFoundError(f"no scenario file {scenario!r} (a TOML string holds '=')")
            return _anchored(_read_text(path), path.parent)
        return scenario
    raise TypeError(f"scenario must be a path, a TOML string or a dict, not {type(scenario).__name__}")


def _assignments(overrides: Optional[Mapping[str, Any]]) -> list[str]:
    """``key.path=VALUE`` lines, as ``slidemode run --set`` takes them."""
    return [f"{k}={_toml.value(v)}" for k, v in (overrides or {}).items()]


@dataclass
class Run:
    """The result of :func:`run`."""

    #: The record, one column per CLI column (``time``, ``state.*``, ``output.*``, ...); units in
    #: ``timeseries.attrs["units"]``. Empty when ``outputs`` left out ``"timeseries"``.
    timeseries: pd.DataFrame
    #: The same columns as numpy arrays.
    arrays: dict[str, np.ndarray]
    #: ``metrics.json`` as a dict (the CLI's numbers, bit for bit).
    metrics: dict[str, Any]
    #: The resolved scenario (overrides applied).
    scenario: dict[str, Any]
    units: dict[str, str] = field(default_factory=dict)

    def __repr__(self) -> str:
        """One line: the scenario, its horizon, the record's size and each output's RMS error."""
        name = self.metrics.get("scenario", "?")
        window = self.metrics.get("window") or [0.0, 0.0]
        columns = len(self.timeseries.columns)
        errors = self.metrics.get("errors") or {}
        shown = ", ".join(
            f"rms {k} {v['rms']:.4g} {(self.metrics.get('units') or {}).get(f'output.{k}.rms', '')}".rstrip()
            for k, v in list(errors.items())[:3]
            if isinstance(v, dict) and isinstance(v.get("rms"), (int, float))
        )
        more = f" (+{len(errors) - 3} more)" if len(errors) > 3 else ""
        return (
            f"Run({name!r}, t = {window[0]:g}..{window[1]:g} s, {len(self.timeseries)} rows x {columns} columns"
            + (f"; {shown}{more}" if shown else "")
            + ")"
        )

    def plot(self):
        """A matplotlib figure: outputs against references, their errors, and the applied inputs.

        Needs matplotlib (``pip install .[plot]``)."""
        try:
            import matplotlib.pyplot as plt
        except ImportError:
            raise ImportError(
                "Run.plot() draws with matplotlib, which is not installed: pip install 'slidemode[plot]' "
                "(or pip install matplotlib)"
            ) from None

        df = self.timeseries
        if df.empty:
            raise ValueError("this run kept no time series (outputs left out \"timeseries\"): nothing to plot")
        outputs = [c for c in df.columns if c.startswith("output.")]
        errors = [c for c in df.columns if c.startswith("error.")]
        inputs = [c for c in df.columns if c.startswith("input.")]
        panels = len(outputs) + (1 if errors else 0) + (1 if inputs else 0)
        fig, axes = plt.subplots(max(panels, 1), 1, sharex=True, figsize=(8, 2.6 * max(panels, 1)))
        axes = np.atleast_1d(axes)
        for ax, c in zip(axes, outputs):
            name = c.split(".", 1)[1]
            ax.plot(df["time"], df[c], label=name)
            ref = f"reference.{name}"
            if ref in df:
                ax.plot(df["time"], df[ref], "--", color="0.3", label="reference")
            ax.set_ylabel(f"{name} [{self.units.get(c, '')}]")
            ax.legend(loc="best", framealpha=0.6)
        if errors:
            ax = axes[len(outputs)]
            for c in errors:
                ax.plot(df["time"], df[c], label=c.split(".", 1)[1])
            ax.axhline(0.0, color="0.6", linewidth=0.8)
            ax.set_ylabel(f"error [{self.units.get(errors[0], '')}]")
            ax.legend(loc="best", framealpha=0.6)
        if inputs:
            ax = axes[len(outputs) + (1 if errors else 0)]
            for c in inputs:
                ax.plot(df["time"], df[c], label=c.split(".", 1)[1])
            ax.set_ylabel(f"input [{self.units.get(inputs[0], '')}]")
            ax.legend(loc="best", framealpha=0.6)
        axes[-1].set_xlabel("time [s]")
        fig.suptitle(self.metrics.get("scenario", ""))
        fig.tight_layout()
        return fig


@dataclass(frozen=True)
class Plant:
    """A scenario's ``[plant]`` table, built in Python: pass it as ``plant=`` to :func:`run` or
    :func:`sweep` to replace the scenario's plant. :meth:`from_equations` writes a plant as
    expressions (``kind = "equations"``), compiled by the Rust core: it runs at the speed of the
    built-in plants, in SIMD lanes in sweeps, and ``plant.parameters.NAME`` is a key path for
    overrides and sweeps. ``slidemode list plant.equations`` documents the grammar.
    """

    #: The ``[plant]`` table.
    table: dict[str, Any]

    @classmethod
    def from_equations(
        cls,
        states: Sequence[str],
        rhs: Sequence[str],
        inputs: Sequence[str] = ("u",),
        parameters: Optional[Mapping[str, float]] = None,
        outputs: Optional[Sequence[str]] = None,
        disturbances: Sequence[str] = (),
        initial_state: Optional[Sequence[float]] = None,
        state_units: Optional[Sequence[str]] = None,
        input_units: Optional[Sequence[str]] = None,
        disturbance_units: Optional[Sequence[str]] = None,
        output_units: Optional[Sequence[str]] = None,
        input_matrix: Optional[Sequence[str]] = None,
    ) -> "Plant":
        """``x' = rhs(t, x, u, w)`` with one expression per state, e.g.
        ``Plant.from_equations(["x", "v"], ["v", "(u - k*x - c*v)/m"],
        parameters={"m": 1.0, "k": 20.0, "c": 0.5})``. ``outputs`` are expressions of ``t``,
        the states and the inputs (default the first state); ``input_matrix`` the nominal gain
        ``B(y)`` (``u = B a``, row-major inputs × outputs) as expressions of the parameters and
        the output states; ``initial_state`` defaults to zeros. The expressions are checked
        when the scenario is built: errors name the key (``plant.rhs[1]``) and the column."""
        table: dict[str, Any] = {
            "kind": "equations",
            "states": [str(n) for n in states],
            "inputs": [str(n) for n in inputs],
            "rhs": [str(e) for e in rhs],
            "initial_state": [float(v) for v in (initial_state if initial_state is not None else [0.0] * len(states))],
        }
        if parameters:
            table["parameters"] = {str(k): float(v) for k, v in parameters.items()}
        if disturbances:
            table["disturbances"] = [str(n) for n in disturbances]
        optional = {
            "outputs": outputs,
            "state_units": state_units,
            "input_units": input_units,
            "disturbance_units": disturbance_units,
            "output_units": output_units,
            "input_matrix": input_matrix,
        }
        for k, v in optional.items():
            if v is not None:
                table[k] = [str(x) for x in v]
        return cls(table)


def _with_plant(text: str, plant: "Plant") -> str:
    """The scenario text with its ``[plant]`` table replaced."""
    table = tomllib.loads(text)
    table["plant"] = dict(plant.table)
    return _toml.dumps(table)


@dataclass
class CallablePlant:
    """A plant whose right-hand side a program supplies, compiled or in Python.

    ``rhs`` is one of:

    - **a compiled function** (no interpreter in the loop: the speed of the built-in plants,
      sweeps on every core without the GIL): a numba ``cfunc`` of the C signature
      ``void(double t, const double *x, const double *u, const double *w, double *dx)``
      (with ``const double *p`` before ``dx`` when ``parameters`` are given); an ``@njit``
      function ``rhs(t, x, u, w, dx)`` (``rhs(t, x, u, w, p, dx)``) on float64 arrays that
      writes ``dx`` in place, which slidemode wraps in such a ``cfunc``; or a ctypes function
      pointer with that signature declared (``argtypes``, ``restype = None``). The function
      must not raise and must not keep the pointers; ``w`` holds zeros when the plant has no
      disturbance channel. numba is an optional extra (``pip install slidemode[numba]``).
    - **a Python callable** (the slow path: one Python call per integrator stage, four per RK4
      step, about a microsecond each on top of the model's own cost, one run at a time under
      the interpreter's lock): ``rhs(t, x, u) -> dx``, ``rhs(t, x, u, w)`` when the plant has
      disturbance channels, ``rhs(t, x, u, w, p)`` when it has parameters, with lists of
      floats in and ``len(states)`` floats out.

    For a model written as formulas, :meth:`Plant.from_equations` is compiled by the Rust core
    and also runs in SIMD lanes.

    ``outputs`` are indices of measured states (``y_i = x[outputs[i]]``); ``input_matrix``
    (outputs × inputs, row-major) is the nominal input gain that ``controller.input_gain =
    { kind = "plant" }`` premultiplies by. ``parameters`` (name → value, passed as ``p`` in
    this order) are key paths ``plant.parameters.NAME`` for overrides and sweeps. The
    scenario's other tables (references, sensor, derivative source, controller, actuator,
    disturbances) are used as they are.
    """

    rhs: Any
    states: Sequence[str]
    inputs: Sequence[str]
    outputs: Sequence[int]
    initial_state: Sequence[float]
    disturbances: Sequence[str] = ()
    state_units: Optional[Sequence[str]] = None
    input_matrix: Optional[Sequence[float]] = None
    parameters: Optional[Mapping[str, float]] = None

    def spec(self) -> dict[str, Any]:
        """The scenario's ``[plant]`` table for this plant (``kind = "external"``)."""
        table: dict[str, Any] = {
            "kind": "external",
            "states": list(self.states),
            "inputs": list(self.inputs),
            "outputs": [int(i) for i in self.outputs],
            "disturbances": list(self.disturbances),
            "initial_state": [float(v) for v in self.initial_state],
        }
        if self.state_units is not None:
            table["state_units"] = list(self.state_units)
        if self.input_matrix is not None:
            table["input_matrix"] = [float(v) for v in np.asarray(self.input_matrix).ravel()]
        if self.parameters:
            table["parameters"] = {str(k): float(v) for k, v in self.parameters.items()}
        return table

    def parameter_order(self) -> list[str]:
        """The parameters' names in the order the right-hand side receives them."""
        return [str(k) for k in (self.parameters or {})]

    def compiled(self) -> Optional[CompiledRhs]:
        """The compiled right-hand side, or ``None`` for a Python callable (the slow path)."""
        sizes = (len(self.states), len(self.inputs), len(self.disturbances), len(self.parameters or {}))
        return compiled_rhs(self.rhs, sizes)

    def _native(self) -> Optional[tuple[tuple[int, int, list[str]], CompiledRhs]]:
        """What the native functions take for a compiled plant, and the owner to keep alive."""
        c = self.compiled()
        if c is None:
            return None
        return (c.address, c.arguments, self.parameter_order()), c


def run(
    scenario: ScenarioLike,
    overrides: Optional[Mapping[str, Any]] = None,
    outputs: Optional[Sequence[str]] = None,
    plant: Optional[Union[CallablePlant, "Plant"]] = None,
) -> Run:
    """Runs a scenario (a path, a TOML string or a dict) with key-path ``overrides``.

    ``overrides`` maps key paths to values, as ``slidemode run --set`` and sweeps name them:
    ``{"controller.law.kp[0]": 55.0}`` or ``{"controller.law.kp": [55.0]}``. ``outputs`` picks
    ``"timeseries"`` and/or ``"metrics"`` (default both; metrics only skips the record).
    ``plant`` (a :class:`Plant` or a :class:`CallablePlant`) replaces the scenario's ``[plant]``
    table. Raises
    :class:`ScenarioError` for a refused scenario and :class:`DivergedError` for a diverged
    run; an exception raised by a callable plant is re-raised as it is. Ctrl-C stops the run
    within about 50 ms (``KeyboardInterrupt``).
    """
    wanted = set(outputs or ("timeseries", "metrics"))
    unknown = wanted - {"timeseries", "metrics"}
    if unknown:
        raise ValueError(f"outputs: unknown {sorted(unknown)}; valid: 'timeseries', 'metrics'")
    text = _scenario_text(scenario)
    series = "timeseries" in wanted
    if isinstance(plant, Plant):
        text, plant = _with_plant(text, plant), None
    if plant is None:
        names, units, data, metrics, resolved = _call(_native.run, text, _assignments(overrides), series)
    else:
        table = tomllib.loads(text)
        table["plant"] = plant.spec()
        native = plant._native()
        if native is not None:
            # `owner` keeps the compiled code alive for the call.
            args, owner = native
            names, units, data, metrics, resolved = _call(
                _native.run_with_native_plant, _toml.dumps(table), _assignments(overrides), args, series
            )
            del owner
        else:
            names, units, data, metrics, resolved = _call(
                _native.run_with_plant,
                _toml.dumps(table),
                _assignments(overrides),
                plant.rhs,
                plant.parameter_order(),
                series,
            )
    arrays = {n: np.ascontiguousarray(data[:, i]) for i, n in enumerate(names)} if len(data) else {}
    df = pd.DataFrame(arrays, columns=names)
    unit_map = dict(zip(names, units))
    df.attrs["units"] = unit_map
    return Run(
        timeseries=df,
        arrays=arrays,
        metrics=json.loads(metrics),
        scenario=tomllib.loads(resolved),
        units=unit_map,
    )


@dataclass(frozen=True)
class Distribution:
    """A random sweep parameter; see :func:`uniform`, :func:`normal`, :func:`relative`."""

    kind: str
    args: tuple

    def toml(self) -> str:
        if self.kind == "uniform":
            return f"uniform = [{_toml.value(float(self.args[0]))}, {_toml.value(float(self.args[1]))}]"
        if self.kind == "normal":
            return f"normal = {{ mean = {_toml.value(float(self.args[0]))}, sd = {_toml.value(float(self.args[1]))} }}"
        return f"relative = {_toml.value(float(self.args[0]))}"


def uniform(lo: float, hi: float) -> Distribution:
    """Uniform in ``[lo, hi)``."""
    return Distribution("uniform", (lo, hi))


def normal(mean: float, sd: float) -> Distribution:
    """Normal with this mean and standard deviation."""
    return Distribution("normal", (mean, sd))


def relative(fraction: float) -> Distribution:
    """Uniform within ``±fraction`` of the scenario's value (0.2 is ±20 %)."""
    return Distribution("relative", (fraction,))


def _sweep_text(
    parameters: Mapping[str, Any], runs: Optional[int], seed: int, common_draws: Optional[bool] = None
) -> str:
    lines = []
    if runs is not None:
        lines.append(f"runs = {int(runs)}")
    lines.append(f"seed = {int(seed)}")
    if common_draws is not None:
        if not isinstance(common_draws, bool):
            raise TypeError(f"common_draws must be True or False, not {common_draws!r}")
        lines.append(f"common_draws = {'true' if common_draws else 'false'}")
    for key, spec in parameters.items():
        lines.append("")
        lines.append("[[parameter]]")
        lines.append(f"key = {_toml.value(key)}")
        if isinstance(spec, Distribution):
            lines.append(spec.toml())
        else:
            lines.append(f"values = {_toml.value(list(spec))}")
    return "\n".join(lines) + "\n"


def _chunk(scenario: str, sets: list[str], sweep_text: str, start: int, stop: int, plant: Any = None) -> str:
    """One Dask task: runs ``start..stop`` of the sweep on the worker's cores (a compiled
    plant's function compiled on the worker: an address is local to its process)."""
    from . import _native as native

    compiled = plant._native() if plant is not None else None
    args = compiled[0] if compiled is not None else None
    return native.sweep_chunk(scenario, sets, sweep_text, start, stop, 0, args)


def _sweep_plant(text: str, plant: Any, client: Any) -> tuple[str, Any]:
    """The scenario text with the sweep's plant, and the compiled plant's native arguments
    (with their owner) or ``None``."""
    if isinstance(plant, Plant):
        return _with_plant(text, plant), None
    if not isinstance(plant, CallablePlant):
        raise TypeError(f"sweep(plant=...) takes a slidemode.Plant or a compiled CallablePlant, not {type(plant).__name__}")
    native = plant._native()
    if native is None:
        raise TypeError(
            "sweep(plant=...) needs a compiled right-hand side (a numba cfunc or @njit function, or a ctypes "
            "function): a Python callable runs one run at a time through slidemode.run"
        )
    if client is not None and not _is_njit(plant.rhs):
        raise TypeError(
            "a sweep on Dask compiles the plant on each worker: pass the @njit function (a cfunc's or a "
            "ctypes function's address is local to this process)"
        )
    table = tomllib.loads(text)
    table["plant"] = plant.spec()
    return _toml.dumps(table), native


def _is_njit(f: Any) -> bool:
    numba = sys.modules.get("numba")
    if numba is None:
        return False
    from numba.core.dispatcher import Dispatcher

    return isinstance(f, Dispatcher)


def sweep(
    scenario: ScenarioLike,
    parameters: Mapping[str, Any],
    runs: Optional[int] = None,
    seed: int = 0,
    client: Any = None,
    overrides: Optional[Mapping[str, Any]] = None,
    chunk_size: Optional[int] = None,
    threads: int = 0,
    plant: Optional[Union["Plant", CallablePlant]] = None,
    common_draws: Optional[bool] = None,
) -> pd.DataFrame:
    """Runs a sweep and returns the rows of ``summary.csv`` as a DataFrame.

    ``parameters`` maps key paths to a list (a grid axis) or a distribution
    (:func:`uniform`, :func:`normal`, :func:`relative`); ``runs`` random draws per grid point
    (omit for a pure grid); ``seed`` the master seed. Locally the Rust batch runs on every core
    (or ``threads``) with the GIL released. With ``client`` (a ``dask.distributed.Client``) the
    runs are split into chunks of ``chunk_size`` (default: eight per worker), one task each; the
    result is identical to the local one (the same per-run seeds; rows in run order).
    ``overrides`` apply to every run (as ``[set]`` in a sweep file). Ctrl-C stops a local sweep
    within about 50 ms (``KeyboardInterrupt``; no run is started after it). ``plant`` (a
    :class:`Plant`, or a :class:`CallablePlant` with a compiled right-hand side) replaces the
    scenario's ``[plant]`` table; its parameters are key paths (``"plant.parameters.m"``). On
    Dask, a compiled plant must be an ``@njit`` function: each worker compiles its own.
    ``common_draws`` is the sweep file's key: ``True`` (the default with ``runs``) gives every
    grid point the same draws and noise seeds (common random numbers), ``False`` draws afresh
    for every run.
    """
    text = _scenario_text(scenario)
    native = None
    if plant is not None:
        text, native = _sweep_plant(text, plant, client)
    args = native[0] if native is not None else None
    sets = _assignments(overrides)
    sweep_text = _sweep_text(parameters, runs, seed, common_draws)
    if client is None:
        csv = _call(_native.sweep, text, sets, sweep_text, int(threads), args)
    else:
        remote = plant if native is not None else None
        total = _call(_native.sweep_count, text, sets, sweep_text, args)
        workers = max(len(client.scheduler_info().get("workers", {})), 1)
        size = chunk_size or max(1, -(-total // (8 * workers)))
        bounds = [(a, min(a + size, total)) for a in range(0, total, size)]
        futures = [client.submit(_chunk, text, sets, sweep_text, a, b, remote, pure=False) for a, b in bounds]
        chunks = client.gather(futures)
        csv = _call(_native.sweep_assemble, text, sets, sweep_text, chunks, args)
    del native  # the compiled code's owner lived through the calls
    return read_summary(io.StringIO(csv))


def read_summary(source: Any) -> pd.DataFrame:
    """A ``summary.csv`` (from :func:`sweep` or ``slidemode sweep``) as a DataFrame, numbers
    parsed exactly, empty metric cells as NaN and an empty message as ``""``."""
    exact = {"float_precision": "round_trip"} if int(pd.__version__.split(".")[0]) < 3 else {}
    df = pd.read_csv(source, keep_default_na=False, na_values=[""], **exact)
    df["message"] = pd.Series(
        ["" if isinstance(m, float) and m != m else str(m) for m in df["message"]],
        index=df.index,
        dtype=object,
    )
    return df


_METHODS = {
    "levant",
    "super_twisting",
    "backward_difference",
    "filtered_derivative",
    "homogeneous",
    "savitzky_golay",
    "kalman",
}
# Kinds without a continuous form: always sampled at ``dt``.
_SAMPLED_ONLY = {"backward_difference", "savitzky_golay", "kalman"}


def differentiate(
    y: Any,
    dt: float,
    method: str = "levant",
    order: Optional[int] = None,
    lipschitz: Optional[float] = None,
    discretization: Optional[str] = None,
    **params: Any,
) -> np.ndarray:
    """Differentiates recorded samples ``y`` (step ``dt``) with one of slidemode's blocks.

    Returns an ``(n, order + 1)`` array: column ``i`` the estimate of the ``i``-th derivative at
    each sample (``order`` is 1 for ``super_twisting``, ``backward_difference`` and
    ``filtered_derivative``; the last two estimate the rate only, so their column 0 is the
    sample itself). ``discretization``
    (``"explicit"``, ``"implicit"``, ``"taylor"`` or ``"exact"``) runs the block sampled at
    ``dt``; ``savitzky_golay`` and ``kalman`` are always sampled at ``dt``; without
    it the continuous block is integrated (RK4) on the held samples. Other parameters pass
    through by name (``k1``, ``k2``, ``time_constant``, ``initial_state``, ...).

    A non-finite sample raises :class:`ScenarioError` (path ``y[k]``); an estimate that is not
    finite (an overflow, e.g. ``lipschitz=1e308``) raises :class:`DivergedError` at its sample
    (``step = k``, ``time = k · dt``, ``state`` e.g. ``estimate.d2``), as the CLI's study
    diverges: no NaN or inf is returned. Ctrl-C stops it (``KeyboardInterrupt``).
    """
    if method not in _METHODS:
        raise ValueError(f"method {method!r}; valid: {', '.join(sorted(_METHODS))}")
    spec: dict[str, Any] = {"kind": method}
    if order is not None:
        spec["order"] = int(order)
    if lipschitz is not None:
        spec["lipschitz"] = float(lipschitz)
    names = {
        "explicit": "explicit_euler",
        "implicit": "implicit_euler",
        "taylor": "taylor_augmented",
        "exact": "exact",
    }
    if method in _SAMPLED_ONLY:
        spec["sample_time"] = float(dt)
    elif discretization is not None:
        spec["sample_time"] = float(dt)
        spec["discretization"] = names.get(discretization, discretization)
    spec.update(params)
    samples = np.ascontiguousarray(np.asarray(y, dtype=np.float64).ravel())
    orders, estimates = _call(_native.differentiate, samples, float(dt), _toml.dumps(spec))
    estimates = np.asarray(estimates)
    if orders and orders[0] != 0:
        estimates = np.column_stack([samples, estimates])
    return estimates
