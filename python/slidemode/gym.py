"""Gymnasium environments on slidemode's plants (``pip install gymnasium``).

The agent is the controller: the action is the plant input, held over one control period
(zero-order hold); the scenario's plant, references and disturbances are integrated by
slidemode's integrator at the scenario's ``dt`` (references must be plain signals, not the
third-order filter, which is a state of the loop). The observation is the outputs, the tracking
errors ``e = y − r`` and their rates (from the plant's output rate). The reward of a period is
``−(error_weight · ∫ e² dt + input_weight · u² · T)``, summed over channels; a divergence ends
the episode (``terminated``) with ``−divergence_penalty`` added; reaching the scenario's
``simulation.duration`` truncates it. ``reset(options={"initial_state": [...]})`` starts from
another state (one finite value per plant state; any other option key is refused);
``initial_state_spread`` draws one uniformly within ± that much of each state's scenario value
(relative), from the environment's seeded generator. An action must have the action space's
shape and finite values (it is then clipped to the bound); anything else raises ``ValueError``
naming what is wrong, as do unknown or malformed reset options.

:class:`GainTuningEnv` is the other form: the action is a law's gains and one step runs the
whole scenario (``slidemode/PendulumPdTuning-v0`` tunes seed 000's PD gains).

Registered ids: ``slidemode/Pendulum-v0`` (seed 000's pendulum, torque ±50 N m),
``slidemode/DcMotorPendulum-v0`` (seed 001's DC motor–pendulum tracking sin(t/2), ±12 V), and
``slidemode/Electropneumatic-v0`` (seeds 002/003's actuator, valve voltage ±10 V).
"""

from __future__ import annotations

import sys
from typing import Any, Mapping, Optional

import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised without the extra
    raise ImportError(
        "slidemode.gym needs gymnasium: pip install gymnasium (or the extra: pip install '.[gym]')"
    ) from e

from . import _native
from ._api import ScenarioLike, _assignments, _call, _scenario_text

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def _vector(name: str, value: Any, n: int, what: str) -> np.ndarray:
    """``value`` as ``n`` finite floats, or a ``ValueError`` naming ``name`` and what is valid."""
    try:
        a = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: needs {n} number{'s' * (n != 1)} ({what}), got {value!r}") from None
    if a.shape != (n,):
        raise ValueError(f"{name}: needs shape ({n},) ({what}), got shape {a.shape}: {value!r}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{name}[{i}]: must be finite, got {a[i]} ({what})")
    return a


def _options(options: Optional[Mapping[str, Any]], valid: Mapping[str, str]) -> dict:
    """``reset``'s options checked against ``valid`` (key -> what it takes): a ``ValueError``
    for anything but a mapping of known keys."""
    if options is None:
        return {}
    if not isinstance(options, Mapping):
        raise ValueError(f"reset(options=...): needs a dict, got {type(options).__name__}")
    unknown = [k for k in options if k not in valid]
    if unknown:
        takes = "; ".join(f"{k!r} ({v})" for k, v in valid.items()) or "none (this environment takes no options)"
        raise ValueError(f"reset(options=...): unknown option {unknown[0]!r}; valid: {takes}")
    return dict(options)


def _number(name: str, value: Any, minimum: float = 0.0) -> float:
    """A finite float ``>= minimum``, or a ``ValueError`` naming ``name``."""
    v = float(value)
    if not (np.isfinite(v) and v >= minimum):
        raise ValueError(f"{name}: must be a finite number >= {minimum:g}, got {value!r}")
    return v


class SlidemodeEnv(gymnasium.Env):
    """A scenario's plant as a Gymnasium environment (see the module doc)."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        scenario: Optional[ScenarioLike] = None,
        builtin: Optional[str] = None,
        control_period: float = 1e-3,
        action_bound: Optional[float] = None,
        error_weight: float = 1.0,
        input_weight: float = 0.0,
        divergence_penalty: float = 1e3,
        initial_state_spread: float = 0.0,
        overrides: Optional[Mapping[str, Any]] = None,
    ):
        if (scenario is None) == (builtin is None):
            raise ValueError("give exactly one of scenario and builtin")
        text = _native.builtin_scenario(builtin) if builtin else _scenario_text(scenario)
        text = _call(_native.resolve, text, _assignments(overrides))
        self._session = _call(_native.Session, text, float(control_period))
        self._x0 = np.asarray(tomllib.loads(text)["plant"]["initial_state"], dtype=np.float64)
        inputs, outputs, self.output_units = self._session.signals
        self.input_names, self.output_names = list(inputs), list(outputs)
        bound = action_bound if action_bound is not None else self._session.saturation
        if bound is None:
            raise ValueError("the scenario has no actuator saturation: give action_bound")
        bound = _number("action_bound", bound)
        if bound == 0.0:
            raise ValueError("action_bound: must be positive, got 0.0")
        self.control_period = float(control_period)
        self.error_weight = _number("error_weight", error_weight)
        self.input_weight = _number("input_weight", input_weight)
        self.divergence_penalty = _number("divergence_penalty", divergence_penalty)
        self.initial_state_spread = _number("initial_state_spread", initial_state_spread)
        self.action_space = spaces.Box(-bound, bound, shape=(len(inputs),), dtype=np.float64)
        ny = len(outputs)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(3 * ny,), dtype=np.float64)

    def _observation(self, s: dict) -> np.ndarray:
        obs = np.concatenate([s["outputs"], s["errors"], s["error_rates"]]).astype(np.float64)
        # A diverged state may be non-finite; the observation stays a point of the space.
        return np.nan_to_num(obs, nan=0.0, posinf=1e300, neginf=-1e300)

    def _what_state(self) -> str:
        return f"one value per plant state, {len(self._x0)}; the scenario's is {self._x0.tolist()}"

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """Back to t = 0 (see the module doc); ``options`` may hold ``initial_state``."""
        options = _options(options, {"initial_state": f"a state vector: {self._what_state()}"})
        super().reset(seed=seed)
        x0 = None
        if "initial_state" in options:
            state = options["initial_state"]
            x0 = [float(v) for v in _vector("initial_state", state, len(self._x0), self._what_state())]
        elif self.initial_state_spread > 0.0:
            spread = self.initial_state_spread
            x0 = list(self._x0 * (1.0 + self.np_random.uniform(-spread, spread, self._x0.shape)))
        s = _call(self._session.reset, x0)
        return self._observation(s), {"time": s["time"]}

    def step(self, action):
        """One control period with ``action`` (shape ``(inputs,)``, finite; clipped to the bound)."""
        what = f"one value per plant input: {', '.join(self.input_names)}"
        u = np.clip(_vector("action", action, len(self.input_names), what), self.action_space.low, self.action_space.high)
        s = _call(self._session.step, [float(v) for v in u])
        applied = np.asarray(s["input"])
        reward = -(
            self.error_weight * float(np.sum(s["error_energy"]))
            + self.input_weight * float(np.sum(applied**2)) * self.control_period
        )
        terminated = bool(s["diverged"])
        if terminated:
            reward -= self.divergence_penalty
        truncated = bool(s["done"]) and not terminated
        info = {"time": s["time"], "references": s["references"], "input": applied}
        return self._observation(s), float(reward), terminated, truncated, info


class GainTuningEnv(gymnasium.Env):
    """Tuning a law as an environment: the action is the law's gains, one step runs the whole
    scenario with them (a one-step episode) and the reward scores the run.

    ``gains`` maps key paths to ``(lo, hi)`` bounds, e.g. ``{"controller.law.kp[0]": (10, 300)}``;
    the action is their values in that order. ``reward(metrics) -> float`` scores the run's
    ``metrics.json`` dict (default: ``−(Σ ise + input_weight · Σ energy)``); a run that diverges
    or that the simulator refuses scores ``failure_reward``. The observation is a constant
    (``[0.0]``): the problem is a bandit, the form a gradient-free or RL tuner takes.
    """

    metadata = {"render_modes": []}

    def __init__(
        self,
        gains: Mapping[str, tuple],
        scenario: Optional[ScenarioLike] = None,
        builtin: Optional[str] = None,
        reward: Optional[Any] = None,
        input_weight: float = 0.0,
        failure_reward: float = -1e6,
        overrides: Optional[Mapping[str, Any]] = None,
    ):
        from ._api import DivergedError, ScenarioError, run

        if (scenario is None) == (builtin is None):
            raise ValueError("give exactly one of scenario and builtin")
        if not gains:
            raise ValueError("gains: name at least one key path with its (lo, hi) bounds")
        self._text = _native.builtin_scenario(builtin) if builtin else _scenario_text(scenario)
        self._overrides = dict(overrides or {})
        self._keys = list(gains)
        lo = np.array([float(gains[k][0]) for k in self._keys])
        hi = np.array([float(gains[k][1]) for k in self._keys])
        if not np.all(lo < hi):
            raise ValueError("gains: every bound needs lo < hi")
        self.action_space = spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float64)
        self.input_weight = float(input_weight)
        self.failure_reward = float(failure_reward)
        self._reward = reward or self._default_reward
        self._run, self._errors = run, (DivergedError, ScenarioError)

    def _default_reward(self, metrics: dict) -> float:
        ise = sum(e["ise"] for e in metrics["errors"].values())
        energy = sum(u["energy"] for u in metrics["inputs"].values())
        return -(ise + self.input_weight * energy)

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        """A new episode; no options (any key is refused)."""
        _options(options, {})
        super().reset(seed=seed)
        return np.zeros(1), {}

    def step(self, action):
        """One whole run with the gains ``action`` (shape ``(gains,)``, finite; clipped to the bounds)."""
        what = f"one value per gain: {', '.join(self._keys)}"
        values = np.clip(_vector("action", action, len(self._keys), what), self.action_space.low, self.action_space.high)
        overrides = {**self._overrides, **{k: float(v) for k, v in zip(self._keys, values)}}
        try:
            result = self._run(self._text, overrides=overrides, outputs=["metrics"])
            reward, info = float(self._reward(result.metrics)), {"metrics": result.metrics}
        except self._errors as e:
            reward, info = self.failure_reward, {"failure": str(e)}
        return np.zeros(1), reward, True, False, info


_REGISTERED = {
    "slidemode/Pendulum-v0": {"builtin": "pendulum_pd", "action_bound": 50.0},
    "slidemode/DcMotorPendulum-v0": {"builtin": "dc_motor_pendulum_pd", "action_bound": 12.0},
    "slidemode/Electropneumatic-v0": {"builtin": "electropneumatic_pd", "action_bound": 10.0},
}

for _id, _kwargs in _REGISTERED.items():
    if _id not in gymnasium.registry:
        gymnasium.register(id=_id, entry_point="slidemode.gym:SlidemodeEnv", kwargs=_kwargs)

if "slidemode/PendulumPdTuning-v0" not in gymnasium.registry:
    gymnasium.register(
        id="slidemode/PendulumPdTuning-v0",
        entry_point="slidemode.gym:GainTuningEnv",
        kwargs={
            "builtin": "pendulum_pd",
            "gains": {"controller.law.kp[0]": (10.0, 400.0), "controller.law.kd[0]": (5.0, 200.0)},
            "overrides": {"simulation.duration": 2.0, "metrics.final_window": 1.0},
        },
    )
