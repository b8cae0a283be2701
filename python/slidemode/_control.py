"""python-control both ways (PyPI ``control``, imported only when these are called).

:func:`from_control` takes a python-control system as a slidemode plant; :func:`to_control`
returns a scenario's plant, its linearization, or a sampled law as a python-control system, so
``control.interconnect`` and ``control.input_output_response`` run it.

Conventions. python-control integrates a continuous system with ``scipy.integrate.solve_ivp``
(adaptive, to its tolerances); slidemode with a fixed-step integrator at ``simulation.dt``
(RK4 by default) and laws sampled with a zero-order hold. A plant returned with ``dt`` (a
multiple of ``simulation.dt``) is the sampled plant: its update advances the state over one
hold interval with the scenario's own integrator, so a loop closed in python-control from it
and a law of :func:`to_control` performs slidemode's operations in slidemode's order. python-control
asks every system of an interconnection for one time base, which is why the plant is sampled
there too. A law's signs are slidemode's: ``error = y − r``.
"""

from __future__ import annotations

import json
import math
import re
import sys
from typing import Any, Mapping, Optional, Sequence, Union

import numpy as np

from . import _native
from . import blocks as _blocks
from ._api import CallablePlant, Plant, ScenarioLike, _assignments, _call, _scenario_text

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def _control():
    try:
        import control
    except ImportError:  # pragma: no cover - depends on the environment
        raise ImportError("python-control is needed for this: pip install slidemode[control] (or pip install control)") from None
    return control


# python-control → slidemode


def from_control(
    sys: Any,
    initial_state: Optional[Sequence[float]] = None,
    disturbances: Sequence[str] = (),
    outputs: Optional[Sequence[Union[int, str]]] = None,
    input_matrix: Optional[Sequence[float]] = None,
) -> Union[Plant, CallablePlant]:
    """A python-control system as a slidemode plant (pass it as ``plant=`` to :func:`run`).

    - A continuous ``control.StateSpace`` becomes the built-in ``state_space`` plant (compiled,
      SIMD lanes in sweeps; its signals take the system's state, input and output labels when
      they are names, ``states=["x", "v"]``, else ``x1…``, ``u1…``, ``y1…``, ``d1…``): ``A``,
      ``B``, ``C``, ``D`` as they are; the inputs named in ``disturbances`` become its
      disturbance channels (``E``: their columns of ``B``), else ``E = B``.
    - A continuous ``control.NonlinearIOSystem`` (``nlsys``) becomes a
      :class:`CallablePlant` calling its ``updfcn(t, x, u, params)`` (the Python slow path, as
      in python-control itself): its state and input labels name the signals, the inputs named
      in ``disturbances`` become disturbance channels, and its numeric ``params`` become
      ``plant.parameters.NAME`` key paths (overrides; a sweep needs a compiled rhs). slidemode
      measures states: ``outputs`` (state names or indices) picks them; by default the states
      its ``outfcn`` returns (no ``outfcn``: every state), found by evaluating it; an
      ``outfcn`` that is not a selection of states is refused.

    ``initial_state`` defaults to zeros; ``input_matrix`` (outputs × inputs) is the nominal gain
    ``controller.input_gain = { kind = "plant" }`` uses.
    """
    ct = _control()
    if not isinstance(sys, ct.NonlinearIOSystem):
        raise TypeError(f"from_control takes a control.StateSpace or control.NonlinearIOSystem, not {type(sys).__name__}")
    if not sys.isctime():
        raise ValueError(f"from_control takes a continuous-time system (dt = 0); this one has dt = {sys.dt}")
    inputs = list(sys.input_labels)
    unknown = [d for d in disturbances if d not in inputs]
    if unknown:
        raise ValueError(f"disturbances: {unknown} are not inputs of the system; its inputs: {inputs}")
    n = sys.nstates
    x0 = [float(v) for v in (initial_state if initial_state is not None else [0.0] * n)]
    if len(x0) != n:
        raise ValueError(f"initial_state: needs {n} values ({', '.join(sys.state_labels)}), got {len(x0)}")
    controls = [i for i, name in enumerate(inputs) if name not in disturbances]
    channels = [inputs.index(d) for d in disturbances]
    if isinstance(sys, ct.StateSpace):
        return _state_space(sys, x0, controls, channels)
    return _nonlinear(sys, x0, controls, channels, outputs, input_matrix)


def _rows(m: Any) -> list[list[float]]:
    return [[float(v) for v in row] for row in np.atleast_2d(np.asarray(m, dtype=float))]


def _state_space(sys: Any, x0: list[float], controls: list[int], channels: list[int]) -> Plant:
    a, b, c, d = (np.asarray(m, dtype=float) for m in (sys.A, sys.B, sys.C, sys.D))
    table: dict[str, Any] = {
        "kind": "state_space",
        "a": _rows(a),
        "b": _rows(b[:, controls]),
        "c": _rows(c),
        "d": _rows(d[:, controls]),
        "initial_state": x0,
    }
    if channels:
        if np.any(d[:, channels] != 0.0):
            raise ValueError("disturbances: slidemode's state_space plant has no feedthrough of a disturbance (D of those inputs must be 0)")
        table["e"] = _rows(b[:, channels])
    inputs = list(sys.input_labels)
    for key, labels in (
        ("states", list(sys.state_labels)),
        ("inputs", [inputs[i] for i in controls]),
        ("outputs", list(sys.output_labels)),
        ("disturbances", [inputs[i] for i in channels]),
    ):
        names = _names(labels)
        if names:
            table[key] = names
    return Plant(table)


def _names(labels: list[str]) -> Optional[list[str]]:
    """The labels when every one is a slidemode name (python-control's defaults ``x[0]`` are not:
    the plant keeps ``x1 …`` then)."""
    valid = all(re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", label) for label in labels)
    return labels if valid and len(set(labels)) == len(labels) else None


def _state_outputs(sys: Any, outputs: Optional[Sequence[Union[int, str]]]) -> list[int]:
    states = list(sys.state_labels)
    if outputs is not None:
        picked = []
        for o in outputs:
            if isinstance(o, str):
                if o not in states:
                    raise ValueError(f"outputs: {o!r} is not a state; states: {states}")
                picked.append(states.index(o))
            elif 0 <= int(o) < len(states):
                picked.append(int(o))
            else:
                raise ValueError(f"outputs: state index {o} out of range (0..{len(states)})")
        return picked
    if sys.outfcn is None:
        return list(range(len(states)))
    # Which state each output is: the outfcn evaluated at three points of distinct values.
    rng = np.random.default_rng(0)
    picks: Optional[list[int]] = None
    for _ in range(3):
        x = rng.uniform(1.0, 2.0, len(states)) * (1 + np.arange(len(states)))
        u = rng.uniform(1.0, 2.0, sys.ninputs)
        y = np.atleast_1d(np.asarray(sys.outfcn(0.0, x, u, dict(sys.params)), dtype=float))
        found = [int(np.flatnonzero(x == v)[0]) if np.count_nonzero(x == v) == 1 else -1 for v in y]
        if -1 in found or (picks is not None and picks != found):
            raise ValueError(
                "the system's outfcn is not a selection of its states, and slidemode's plants from Python "
                "measure states: pass outputs=[state names] and compute the rest in the loop, or write the "
                "plant with slidemode.Plant.from_equations (its outputs are expressions)"
            )
        picks = found
    return picks or []


def _nonlinear(
    sys: Any,
    x0: list[float],
    controls: list[int],
    channels: list[int],
    outputs: Optional[Sequence[Union[int, str]]],
    input_matrix: Optional[Sequence[float]],
) -> CallablePlant:
    updfcn = sys.updfcn
    numeric = {k: float(v) for k, v in sys.params.items() if isinstance(v, (int, float)) and not isinstance(v, bool)}
    fixed = {k: v for k, v in sys.params.items() if k not in numeric}
    m = sys.ninputs

    def evaluate(t, x, u, w, p):
        v = np.empty(m)
        v[controls] = u
        v[channels] = w
        params = dict(fixed, **dict(zip(numeric, p)))
        return np.asarray(updfcn(t, np.asarray(x), v, params), dtype=float).ravel().tolist()

    # CallablePlant's calling convention: p with parameters, w with disturbance channels.
    if numeric:
        rhs = evaluate
    elif channels:
        rhs = lambda t, x, u, w: evaluate(t, x, u, w, ())  # noqa: E731
    else:
        rhs = lambda t, x, u: evaluate(t, x, u, (), ())  # noqa: E731
    return CallablePlant(
        rhs,
        states=list(sys.state_labels),
        inputs=[sys.input_labels[i] for i in controls],
        outputs=_state_outputs(sys, outputs),
        initial_state=x0,
        disturbances=[sys.input_labels[i] for i in channels],
        input_matrix=input_matrix,
        parameters=numeric or None,
    )


# slidemode → python-control


def to_control(
    source: Union[ScenarioLike, "_blocks.Block"],
    part: str = "plant",
    overrides: Optional[Mapping[str, Any]] = None,
    dt: Optional[float] = None,
    outputs: str = "outputs",
    at: Optional[Mapping[str, Sequence[float]]] = None,
    name: Optional[str] = None,
) -> Any:
    """A slidemode plant or law as a python-control system.

    ``source`` is a scenario (path, TOML text or dict; ``overrides`` as :func:`run` takes them)
    or a :mod:`slidemode.blocks` block. ``part``:

    - ``"plant"`` (default): an ``nlsys`` with ``f`` and ``h`` of the scenario's plant, inputs
      its inputs then its disturbances, outputs its outputs (``outputs="states"``: its states).
      Continuous; with ``dt`` (a multiple of ``simulation.dt``) the sampled plant, whose update
      advances one hold interval with the scenario's integrator (module doc).
    - ``"linear"``: ``control.ss(A, [B E], C, [D 0])`` at ``at = {"x": .., "u": .., "w": ..}``
      (each defaulting to the scenario's point), by automatic differentiation (as ``slidemode
      linearize``).
    - ``"law"``: the scenario's ``[controller.law]`` on one channel, sampled at
      ``controller.sample_time``: the block of :class:`slidemode.blocks.Law`, as below.

    A block (or ``part="law"``) is a discrete ``nlsys`` with ``dt`` its sample time, inputs the
    block's (``error``, ``error_rate``, ... with ``error = y − r``), outputs its fields (``u``
    first for a law). slidemode's blocks keep their state opaque, so the system's one state is
    a handle to a copy of it: start it at 0 (python-control's default) and do not linearize it.
    """
    ct = _control()
    if isinstance(source, _blocks.Block):
        return _block_system(ct, source, name)
    if outputs not in ("outputs", "states"):
        raise ValueError(f"outputs: {outputs!r}; valid: 'outputs', 'states'")
    text = _scenario_text(source)
    sets = _assignments(overrides)
    if part == "law":
        return _block_system(ct, _scenario_law(text, sets), name)
    model = _call(_native.PlantModel, text, sets)
    if part == "plant":
        return _plant_system(ct, model, dt, outputs, name)
    if part == "linear":
        return _linear_system(ct, model, at or {}, name)
    raise ValueError(f"part: {part!r}; valid: 'plant', 'linear', 'law'")


def _scenario_law(text: str, sets: list[str]) -> "_blocks.Block":
    resolved = tomllib.loads(_call(_native.resolve, text, sets))
    controller = resolved.get("controller", {})
    law = dict(controller.get("law", {}))
    ts = controller.get("sample_time")
    if ts is None:
        raise ValueError("part='law' needs a sampled controller (controller.sample_time): a continuous law has no discrete form")
    kind = law.pop("kind", None)
    if kind is None:
        raise ValueError("part='law': the scenario's controller.law has no kind")
    return _blocks.Law(kind, float(ts), **law)


def _plant_system(ct: Any, model: Any, dt: Optional[float], outputs: str, name: Optional[str]) -> Any:
    states, inputs, disturbances, plant_outputs = model.signals
    nu = len(inputs)
    as_states = outputs == "states"

    def split(u):
        u = np.asarray(u, dtype=float).ravel()
        return np.ascontiguousarray(u[:nu]), np.ascontiguousarray(u[nu:])

    def outfcn(t, x, u, params):
        if as_states:
            return np.array(x, dtype=float)
        control, _ = split(u)
        return model.output(float(t), np.ascontiguousarray(x, dtype=float), control)

    common = dict(
        inputs=list(inputs) + list(disturbances),
        outputs=list(states) if as_states else list(plant_outputs),
        states=list(states),
        name=name,
    )
    if dt is None:

        def updfcn(t, x, u, params):
            control, w = split(u)
            return model.rhs(float(t), np.ascontiguousarray(x, dtype=float), control, w)

        return ct.nlsys(updfcn, outfcn, dt=0, **common)
    steps = round(float(dt) / model.dt)
    if steps < 1 or not math.isclose(steps * model.dt, float(dt), rel_tol=1e-9):
        raise ValueError(f"dt: {dt} s is not a multiple of the scenario's simulation.dt = {model.dt} s")

    def step(t, x, u, params):
        control, w = split(u)
        start = round(float(t) / model.dt)
        return model.advance(start, np.ascontiguousarray(x, dtype=float), control, steps, w)

    return ct.nlsys(step, outfcn, dt=steps * model.dt, **common)


def _linear_system(ct: Any, model: Any, at: Mapping[str, Sequence[float]], name: Optional[str]) -> Any:
    unknown = set(at) - {"x", "u", "w"}
    if unknown:
        raise ValueError(f"at: unknown {sorted(unknown)}; valid: 'x', 'u', 'w'")
    point = {k: [float(v) for v in at[k]] if k in at else None for k in ("x", "u", "w")}
    lin = json.loads(_call(model.linearize, point["x"], point["u"], point["w"]))
    n, m, q, p = (len(lin[k]) for k in ("states", "inputs", "disturbances", "outputs"))
    a = np.array(lin["a"], dtype=float).reshape(n, n)
    b = np.hstack([np.array(lin["b"], dtype=float).reshape(n, m), np.array(lin["e"], dtype=float).reshape(n, q)])
    c = np.array(lin["c"], dtype=float).reshape(p, n)
    d = np.hstack([np.array(lin["d"], dtype=float).reshape(p, m), np.zeros((p, q))])
    label = lambda chans: [ch["name"] for ch in chans]  # noqa: E731
    return ct.ss(
        a,
        b,
        c,
        d,
        states=label(lin["states"]),
        inputs=label(lin["inputs"]) + label(lin["disturbances"]),
        outputs=label(lin["outputs"]),
        name=name,
    )


def _block_system(ct: Any, block: "_blocks.Block", name: Optional[str]) -> Any:
    """A discrete nlsys whose state is a handle into copies of the block's state."""
    store = [block.copy()]
    steps: dict[tuple, tuple[list[float], int]] = {}
    fields = block.fields

    def advance(x, u) -> tuple[list[float], int]:
        handle = int(round(float(np.asarray(x).ravel()[0])))
        if not 0 <= handle < len(store):
            raise ValueError(f"the law's state is a handle (0..{len(store) - 1}), got {handle}: start it at 0")
        values = tuple(float(v) for v in np.asarray(u, dtype=float).ravel())
        key = (handle,) + values
        if key not in steps:
            b = store[handle].copy()
            out = b.step(*values)
            store.append(b)
            steps[key] = ([out[f] for f in fields], len(store) - 1)
        return steps[key]

    def updfcn(t, x, u, params):
        return np.array([float(advance(x, u)[1])])

    def outfcn(t, x, u, params):
        return np.array(advance(x, u)[0])

    return ct.nlsys(
        updfcn,
        outfcn,
        inputs=list(block.inputs),
        outputs=list(fields),
        states=["handle"],
        dt=block.sample_time,
        name=name or block.kind,
    )
