"""Issue 33, items 7 and 8: no NaN or inf is returned silently (blocks, differentiate), the
Gymnasium environments validate reset options and actions, and Ctrl-C stops long native calls.
"""

from __future__ import annotations

import faulthandler
import math
import os
import signal
import threading
import time
from pathlib import Path

import numpy as np
import pytest

import slidemode
from slidemode import _native
from slidemode.blocks import (
    ExtendedStateObserver,
    Law,
    Levant,
    Pid,
    PracticalFiniteTimeObserver,
    SlidingMode,
    SuperTwisting,
    SuperTwistingDifferentiator,
    SuperTwistingObserver,
    Twisting,
)

H = 1e-3
PENDULUM = str(Path(__file__).resolve().parents[2] / "scenarios" / "pendulum_pd.toml")
# Metrics only, over a short window: memory stays constant however long the run.
LONG = {"metrics.window": [0.0, 1.0], "metrics.final_window": 0.5}

# Every block of slidemode.blocks, and a Law; each with gains large enough that alternating
# inputs of ±1e308 overflow it (twisting is bounded by construction: checked apart).
BLOCKS = {
    "levant": lambda: Levant(2, 5.0, H),
    "super_twisting_differentiator": lambda: SuperTwistingDifferentiator(1.5, 1.1, H),
    "super_twisting": lambda: SuperTwisting(1.5, 1.1, H, error_gain=10.0),
    "sliding_mode": lambda: SlidingMode(2.0, 1.0, H),
    "pid": lambda: Pid(10.0, 0.5, 0.1, H),
    "super_twisting_observer": lambda: SuperTwistingObserver(1.0, 1.0, 0.1, 1.0, H),
    "extended_state_observer": lambda: ExtendedStateObserver(10.0, H),
    "practical_finite_time_observer": lambda: PracticalFiniteTimeObserver(1.0, 1.0, 2.0, 1.0, 1.0, H),
    "law": lambda: Law("super_twisting", H, k1=1.5, k2=1.1, error_gain=10.0, rate_gain=0.0,
                       discretization="explicit_euler"),
}


def _inputs(block, k):
    """Finite sample `k` for every input of `block`."""
    return [0.3 * math.sin(0.1 * k + j) for j in range(len(block.inputs))]


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("name", sorted(BLOCKS) + ["twisting"])
def test_a_non_finite_input_is_refused_before_it_touches_the_state(name, bad):
    make = BLOCKS.get(name, lambda: Twisting(3.0, 1.0, H))
    block, twin = make(), make()
    for k in range(5):
        assert block.step(*_inputs(block, k)) == twin.step(*_inputs(twin, k))
    for j, input_name in enumerate(block.inputs):
        values = _inputs(block, 5)
        values[j] = bad
        with pytest.raises(ValueError, match=f"`{input_name}` must be finite, got .*state is unchanged"):
            block.step(*values)
    # Unchanged: it goes on exactly as the twin that never saw the bad sample.
    for k in range(5, 10):
        out = block.step(*_inputs(block, k))
        assert out == twin.step(*_inputs(twin, k))
        assert all(math.isfinite(v) for v in out.values())
    # `run`: the first bad sample is named, and no sample is stepped.
    arrays = [np.array([_inputs(block, k)[j] for k in range(10, 40)]) for j in range(len(block.inputs))]
    spoiled = [a.copy() for a in arrays]
    spoiled[-1][17] = bad
    spoiled[-1][25] = bad
    with pytest.raises(ValueError, match=rf"`{block.inputs[-1]}\[17\]` must be finite.*no sample was stepped"):
        block.run(*spoiled)
    ran, twin_ran = block.run(*arrays), twin.run(*arrays)
    for f in block.fields:
        assert np.array_equal(ran[f], twin_ran[f]) and np.isfinite(ran[f]).all()


def _extreme(k):
    return 1e308 if k % 2 == 0 else -1e308


@pytest.mark.parametrize("name", sorted(BLOCKS))
def test_an_overflow_raises_diverged_with_the_sample_and_latches_until_reset(name):
    block = BLOCKS[name]()
    n = len(block.inputs)
    k = None
    for i in range(50):
        try:
            block.step(*[_extreme(i)] * n)
        except slidemode.DivergedError as e:
            k, error = i, e
            break
    assert k is not None, f"{name}: ±1e308 never overflowed"
    assert isinstance(error, RuntimeError) and not isinstance(error, ValueError)
    assert error.step == k and error.time == pytest.approx(k * H, abs=0.0)
    assert error.state in block.fields
    assert f"sample {k} since reset" in str(error) and "reset()" in str(error)
    # It keeps the non-finite state and refuses every further sample until reset().
    for call in (lambda: block.step(*[0.0] * n), lambda: block.run(*[np.zeros(3)] * n)):
        with pytest.raises(slidemode.DivergedError, match="diverged earlier") as again:
            call()
        assert (again.value.step, again.value.state) == (k, error.state)
    block.reset()
    fresh = BLOCKS[name]()
    for i in range(5):
        out = block.step(*_inputs(block, i))
        assert out == fresh.step(*_inputs(fresh, i))
    # `run` from a fresh block: the same sample, named by its index in the arrays.
    block = BLOCKS[name]()
    with pytest.raises(slidemode.DivergedError, match=f"index {k} of the arrays") as ran:
        block.run(*[np.array([_extreme(i) for i in range(50)])] * n)
    assert (ran.value.step, ran.value.state, ran.value.time) == (k, error.state, error.time)


def test_a_bounded_law_stays_finite_at_extreme_inputs():
    law = Twisting(3.0, 1.0, H)
    out = law.run(np.array([_extreme(i) for i in range(50)]), np.array([_extreme(i + 1) for i in range(50)]))
    assert set(np.unique(out["u"])) <= {-4.0, -2.0, 2.0, 4.0}


def test_a_model_coefficient_must_be_finite():
    with pytest.raises(slidemode.ScenarioError, match="damping") as e:
        SuperTwistingObserver(1.0, 1.0, math.nan, 1.0, H)
    assert e.value.path == "damping"
    with pytest.raises(slidemode.ScenarioError, match="input_gain"):
        SuperTwistingObserver(1.0, 1.0, 0.1, math.inf, H)


def test_differentiate_raises_diverged_where_the_estimate_overflows():
    t = np.arange(3000) * 1e-3
    with pytest.raises(slidemode.DivergedError) as e:
        slidemode.differentiate(np.sin(t), 1e-3, order=2, lipschitz=1e308)
    assert e.value.state.startswith("estimate.d")
    assert e.value.time == pytest.approx(e.value.step * 1e-3)
    assert 0 < e.value.step < 3000 and f"(step {e.value.step})" in str(e.value)
    # The sample named is the first whose estimate is not finite: the samples before it
    # differentiate to finite values.
    head = slidemode.differentiate(np.sin(t[: e.value.step]), 1e-3, order=2, lipschitz=1e308)
    assert np.isfinite(head).all()
    # A sampled block too: (1e308 − (−1e308)) / dt overflows at sample 1.
    with pytest.raises(slidemode.DivergedError, match=r"t = 0.001 s \(step 1\).*estimate.d1") as e:
        slidemode.differentiate(np.array([1e308, -1e308, 1e308]), 1e-3, method="backward_difference")
    assert (e.value.step, e.value.state) == (1, "estimate.d1")
    # A non-finite sample stays a refusal naming it.
    y = np.sin(t)
    y[7] = np.nan
    with pytest.raises(slidemode.ScenarioError) as refused:
        slidemode.differentiate(y, 1e-3, order=2, lipschitz=5.0)
    assert refused.value.path == "y[7]"


# --- Gymnasium: reset options and actions -------------------------------------------------


@pytest.fixture
def env():
    gym = pytest.importorskip("slidemode.gym")
    return gym.SlidemodeEnv(builtin="pendulum_pd", action_bound=50.0)


@pytest.mark.parametrize(
    "options, message",
    [
        ({"initial_state": [math.nan, 0.0]}, r"initial_state\[0\]: must be finite, got nan"),
        ({"initial_state": [0.0, -math.inf]}, r"initial_state\[1\]: must be finite, got -inf"),
        ({"initial_state": [1.0]}, r"initial_state: needs shape \(2,\).*got shape \(1,\)"),
        ({"initial_state": [[1.0, 0.0]]}, r"initial_state: needs shape \(2,\).*got shape \(1, 2\)"),
        ({"initial_state": "up"}, r"initial_state: needs 2 numbers"),
        ({"initial_sate": [1.0, 0.0]}, r"unknown option 'initial_sate'; valid: 'initial_state'"),
        ({"initial_state": [1.0, 0.0], "seed": 3}, r"unknown option 'seed'"),
        ([("initial_state", [1.0, 0.0])], r"needs a dict, got list"),
    ],
)
def test_reset_options_are_validated(env, options, message):
    with pytest.raises(ValueError, match=message):
        env.reset(options=options)


def test_valid_reset_options_still_work(env):
    obs, _ = env.reset(options={"initial_state": [1.0, 0.5]})
    assert obs[0] == 1.0 and obs[2] == 0.5
    default, _ = env.reset(options={})
    assert default[0] == -1.0 and np.array_equal(env.reset(options=None)[0], default)


@pytest.mark.parametrize(
    "action, message",
    [
        ([math.nan], r"action\[0\]: must be finite, got nan"),
        (np.array([math.inf]), r"action\[0\]: must be finite, got inf"),
        ([1.0, 2.0], r"action: needs shape \(1,\).*got shape \(2,\)"),
        ([[1.0]], r"action: needs shape \(1,\).*got shape \(1, 1\)"),
        (1.0, r"action: needs shape \(1,\).*got shape \(\)"),
        ("push", r"action: needs 1 number "),
    ],
)
def test_actions_are_validated(env, action, message):
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(action)
    # A refused action does not advance the episode.
    _, _, _, _, info = env.step([0.0])
    assert info["time"] == pytest.approx(env.control_period)


def test_gain_tuning_env_validates_its_action_and_options():
    gym = pytest.importorskip("slidemode.gym")
    env = gym.GainTuningEnv(gains={"controller.law.kp[0]": (10.0, 400.0), "controller.law.kd[0]": (5.0, 200.0)},
                            builtin="pendulum_pd", overrides={"simulation.duration": 0.2, "metrics.final_window": 0.1})
    with pytest.raises(ValueError, match="unknown option 'initial_state'; valid: none"):
        env.reset(options={"initial_state": [0.0, 0.0]})
    env.reset(options={})
    with pytest.raises(ValueError, match=r"action\[1\]: must be finite"):
        env.step([110.0, math.nan])
    with pytest.raises(ValueError, match=r"needs shape \(2,\)"):
        env.step([110.0])


def test_the_native_session_refuses_a_non_finite_state():
    session = _native.Session(_native.builtin_scenario("pendulum_pd"), 1e-3)
    with pytest.raises(_native.ScenarioError) as e:
        session.reset([0.0, math.nan])
    assert e.value.args[0] == "initial_state[1]"


# --- Ctrl-C during long native calls ------------------------------------------------------


@pytest.fixture
def sigint():
    """Python's own SIGINT handler (KeyboardInterrupt) for the test, and a hard stop: a test
    that hangs ends the process after 120 s with a traceback instead of blocking CI."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    faulthandler.dump_traceback_later(120, exit=True)
    try:
        yield
    finally:
        faulthandler.cancel_dump_traceback_later()
        signal.signal(signal.SIGINT, previous)


def _send_sigint(how):
    if how == "interrupt_main":
        import _thread

        _thread.interrupt_main()
    else:
        os.kill(os.getpid(), signal.SIGINT)


def _seconds_to_interrupt(call, how="kill", delay=0.3):
    """Runs `call` while another thread sends SIGINT after `delay`; the seconds from the start
    until KeyboardInterrupt arrived, or None if `call` returned first."""
    timer = threading.Timer(delay, _send_sigint, args=(how,))
    finished = False
    start = time.perf_counter()
    try:
        timer.start()
        call()
        finished = True
        timer.cancel()
    except KeyboardInterrupt:
        if not finished:
            return time.perf_counter() - start
    finally:
        timer.join()
    return None


def _natural(call_of, probe, target=3.0, cap=None):
    """A size for `call_of(size)` that takes about `target` seconds here (from a run of size
    `probe`), and the seconds it is expected to take."""
    start = time.perf_counter()
    call_of(probe)
    per = max(time.perf_counter() - start, 1e-6) / probe
    size = max(int(target / per), probe)
    if cap is not None:
        size = min(size, cap)
    return size, size * per


def _assert_interrupted(call, natural, how="kill", delay=0.3):
    elapsed = _seconds_to_interrupt(call, how, delay)
    assert elapsed is not None, "the call returned: SIGINT was not honoured during it"
    # Honoured within ~50 ms plus a poll of 4096 steps, far before the natural end.
    assert elapsed < delay + 1.5 and elapsed < delay + 0.5 * (natural - delay), (elapsed, natural)


def _run_for(duration):
    return slidemode.run(PENDULUM, overrides={**LONG, "simulation.duration": float(duration)}, outputs=["metrics"])


@pytest.mark.parametrize("how", ["interrupt_main", "kill"])
def test_sigint_stops_a_native_run(sigint, how):
    duration, natural = _natural(_run_for, probe=20.0, target=8.0)
    _assert_interrupted(lambda: _run_for(duration), natural, how)
    # Nothing is left over: the next run is the same as before.
    assert _run_for(2.0).metrics == _run_for(2.0).metrics


def test_sigint_stops_a_sweep(sigint):
    def sweep_of(duration, runs=16):
        # 16 runs on 2 cores: groups of 8 in SIMD lanes (the lockstep) where they allow it.
        return slidemode.sweep(PENDULUM, {"controller.law.kp[0]": [100.0 + i for i in range(runs)]},
                               overrides={**LONG, "simulation.duration": float(duration)})

    duration, natural = _natural(sweep_of, probe=5.0, target=8.0)
    _assert_interrupted(lambda: sweep_of(duration), natural)
    # Runs alone (fewer runs than lanes × threads), each interrupted inside.
    duration, natural = _natural(lambda d: sweep_of(d, runs=2), probe=10.0, target=6.0)
    _assert_interrupted(lambda: sweep_of(duration, runs=2), natural)
    table = sweep_of(1.0, runs=2)
    assert list(table["status"]) == ["ok", "ok"]


def test_sigint_stops_differentiate_and_a_block_run(sigint):
    def differentiate(n):
        return slidemode.differentiate(np.sin(np.arange(n) * 1e-3), 1e-3, order=5, lipschitz=5.0)

    n, natural = _natural(differentiate, probe=200_000, target=3.0, cap=12_000_000)
    y = np.sin(np.arange(n) * 1e-3)
    _assert_interrupted(lambda: slidemode.differentiate(y, 1e-3, order=5, lipschitz=5.0), natural)

    def block_run(n):
        return Levant(5, 5.0, H).run(np.sin(np.arange(n) * 1e-3))

    n, natural = _natural(block_run, probe=200_000, target=3.0, cap=15_000_000)
    y = np.sin(np.arange(n) * 1e-3)
    _assert_interrupted(lambda: Levant(5, 5.0, H).run(y), natural)


def test_a_sigint_handler_that_returns_lets_the_run_finish(sigint):
    calls = []
    signal.signal(signal.SIGINT, lambda signum, frame: calls.append(signum))
    duration, _ = _natural(_run_for, probe=20.0, target=1.5)
    expected = _run_for(duration).metrics
    assert _seconds_to_interrupt(lambda: calls.append(_run_for(duration).metrics)) is None
    assert calls == [signal.SIGINT, expected]


def test_sigint_stops_a_run_with_a_callable_plant(sigint):
    def rhs(t, x, u, w):
        return [x[1], (-9.81 * math.sin(x[0]) - 0.18 * x[1] + u[0] + w[0]) / 1.1]

    plant = slidemode.CallablePlant(rhs, ["theta", "omega"], ["torque"], [0], [-1.0, 3.0], ["eta"],
                                    input_matrix=[1.1])

    def run_for(duration):
        return slidemode.run(PENDULUM, overrides={**LONG, "simulation.duration": float(duration)},
                             outputs=["metrics"], plant=plant)

    duration, natural = _natural(run_for, probe=1.0, target=4.0)
    _assert_interrupted(lambda: run_for(duration), natural)
