"""Gymnasium environments: the checker, determinism, and a PD policy that stabilizes."""

from __future__ import annotations

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")
from gymnasium.utils.env_checker import check_env  # noqa: E402

import slidemode.gym  # noqa: E402,F401  (registers the ids)


@pytest.mark.parametrize(
    "env_id", ["slidemode/Pendulum-v0", "slidemode/DcMotorPendulum-v0", "slidemode/Electropneumatic-v0"]
)
def test_registered_envs_pass_the_checker(env_id):
    env = gymnasium.make(env_id)
    check_env(env.unwrapped, skip_render_check=True)
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert np.isfinite(reward) and not terminated


def test_a_pd_policy_tracks_and_episodes_repeat():
    def episode():
        env = slidemode.gym.SlidemodeEnv(builtin="pendulum_pd", action_bound=50.0, overrides={"simulation.duration": 6.0})
        obs, _ = env.reset(seed=1)
        total, errors = 0.0, []
        while True:
            e, de = obs[1], obs[2]
            obs, r, terminated, truncated, _ = env.step([1.1 * -(110.0 * e + 85.0 * de)])
            total += r
            errors.append(obs[1])
            if terminated or truncated:
                return total, np.array(errors), terminated

    total, errors, terminated = episode()
    # Seed 000's PD (u = −J(110 e + 85 ė)) under η(t): the error falls from 2.6 rad to the
    # PD's steady-state band (no integral action against the disturbance), below 0.06 rad.
    assert not terminated and len(errors) == 6000
    assert np.abs(errors[-1000:]).max() < 0.06 and abs(errors[0]) > 1.0
    assert episode()[0] == total
    # No control: the reward is worse.
    env = slidemode.gym.SlidemodeEnv(builtin="pendulum_pd", action_bound=50.0, overrides={"simulation.duration": 6.0})
    env.reset(seed=1)
    idle = sum(env.step([0.0])[1] for _ in range(6000))
    assert idle < total


def test_bad_settings_are_refused():
    with pytest.raises(ValueError):
        slidemode.gym.SlidemodeEnv(builtin="pendulum_pd")  # no saturation, no action_bound
    with pytest.raises(slidemode.ScenarioError):
        slidemode.gym.SlidemodeEnv(builtin="pendulum_pd", action_bound=1.0, control_period=1.5e-4)
    env = slidemode.gym.SlidemodeEnv(builtin="pendulum_pd", action_bound=1.0, initial_state_spread=0.1)
    a, _ = env.reset(seed=5)
    b, _ = env.reset(seed=5)
    c, _ = env.reset(seed=6)
    assert np.array_equal(a, b) and not np.array_equal(a, c)


def test_gain_tuning_env_scores_whole_runs():
    env = gymnasium.make("slidemode/PendulumPdTuning-v0")
    check_env(env.unwrapped, skip_render_check=True)
    env.reset(seed=0)
    _, nominal, terminated, _, info = env.step([110.0, 85.0])
    assert terminated and "metrics" in info
    assert nominal == -info["metrics"]["errors"]["theta"]["ise"]
    # Over 2 s, a heavily overdamped choice tracks worse; a stiffer one better.
    env.reset()
    assert env.step([10.0, 200.0])[1] < nominal < env.step([400.0, 50.0])[1]
    # Refused gains (kd out of its range for this law is fine; a negative kp is refused) score
    # the failure reward instead of raising.
    tuning = slidemode.gym.GainTuningEnv(gains={"plant.mass": (-1.0, -0.5)}, builtin="pendulum_pd",
                                         overrides={"simulation.duration": 0.5, "metrics.final_window": 0.2})
    tuning.reset()
    _, r, _, _, info = tuning.step([-0.7])
    assert r == -1e6 and "plant.mass" in info["failure"]
