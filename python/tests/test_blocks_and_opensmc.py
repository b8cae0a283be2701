"""Core blocks from Python, and the cross-check against OpenSMC (PyPI `opensmc` 2.0.0).

Conventions, matched explicitly below:
* errors: slidemode's laws read ``e = y − r``; OpenSMC's controllers ``e = x_ref − x``.
* OpenSMC's ``TwistingSMC`` uses ``σ = c e + ė`` and, for σ̇, ``c ė`` (it drops the
  acceleration term) and divides by ``g_sign = −1``; slidemode's twisting is the textbook relay
  on its two inputs, so it is fed ``(−σ, −c ė)``.
* OpenSMC's ``ClassicalSMC`` with the ``SuperTwisting`` reaching law adds the equivalent
  control ``c ė`` (J = 1) to ``−reaching(s)``; slidemode's super-twisting block (explicit Euler)
  on ``σ = c E + Ė`` with ``E = −e`` gives the reaching part, and the test adds ``c ė``.
* Levant's differentiator: OpenSMC implements the recursive form; slidemode the non-recursive
  one. At order 1 they are the same equations (λ = 1.5 on the root term, 1.1 on the relay),
  both explicit Euler returning the estimate before the update; at order 2 they differ (their
  λ tables belong to different forms), so only convergence is compared there.
"""

from __future__ import annotations

import numpy as np
import pytest

import slidemode
from slidemode.blocks import Levant, Pid, SlidingMode, SuperTwisting, SuperTwistingDifferentiator, Twisting

H = 1e-3


def test_blocks_step_and_run_agree_and_reset():
    law = Twisting(r1=3.0, r2=1.0, sample_time=H)
    assert law.inputs == ["error", "error_rate"] and law.fields[0] == "u"
    e = np.sin(np.arange(100) * 0.1)
    d = np.cos(np.arange(100) * 0.1)
    stepped = [law.step(a, b)["u"] for a, b in zip(e, d)]
    law.reset()
    ran = law.run(e, d)["u"]
    assert np.array_equal(ran, stepped)
    # ±r1 ± r2, and −r2 at e = 0 exactly (sign 0 = 0).
    assert set(np.unique(ran)) <= {-4.0, -2.0, 2.0, 4.0, -1.0}
    lev = Levant(order=2, lipschitz=5.0, sample_time=H, discretization="taylor")
    t = np.arange(0, 5, H)
    z = lev.run(np.sin(t))
    assert np.abs(z["z1"][t > 2] - np.cos(t[t > 2])).max() < 1e-3
    for block in (SuperTwisting(1.5, 1.1, H), SlidingMode(2.0, 1.0, H, "tanh", 0.1), Pid(1.0, 0.5, 0.1, H)):
        out = block.run(e, d)
        assert np.isfinite(out["u"]).all()
    with pytest.raises(slidemode.ScenarioError) as err:
        Twisting(r1=1.0, r2=3.0, sample_time=H)
    assert err.value.path == "r1" or err.value.path == "r2"
    with pytest.raises(slidemode.ScenarioError):
        Levant(order=7, lipschitz=1.0, sample_time=H)
    with pytest.raises(TypeError):
        law.step(1.0)


def double_integrator(controller, steps=4000, x0=(1.0, 0.0), disturbance=0.3):
    """x'' = u + d(t), explicit Euler at H; `controller(x, v) -> u`."""
    x, v = x0
    xs = []
    for k in range(steps):
        u = controller(x, v)
        d = disturbance * np.sin(2.0 * k * H)
        x, v = x + H * v, v + H * (u + d)
        xs.append((x, v, u))
    return np.array(xs)


def test_twisting_matches_opensmc_bit_for_bit():
    from opensmc.controllers import TwistingSMC

    r1, r2, c = 6.0, 3.0, 1.0
    theirs = TwistingSMC(r1=r1, r2=r2, c=c)

    def opensmc(x, v):
        u, _ = theirs.compute(0.0, np.array([x, v]), np.array([0.0, 0.0]))
        return float(u)

    ours = Twisting(r1=r1, r2=r2, sample_time=H)

    def slidemode_law(x, v):
        e, edot = 0.0 - x, 0.0 - v  # OpenSMC's errors
        sigma, sigma_dot = c * e + edot, c * edot
        return ours.step(-sigma, -sigma_dot)["u"]

    a = double_integrator(opensmc)
    b = double_integrator(slidemode_law)
    assert np.array_equal(a, b)
    assert abs(a[-1, 0]) < 0.05


def test_super_twisting_matches_opensmc_to_round_off():
    from opensmc.controllers import ClassicalSMC
    from opensmc.reaching import SuperTwisting as OpenSuperTwisting

    k1, k2, c = 2.0, 1.5, 2.0
    theirs = ClassicalSMC(reaching=OpenSuperTwisting(k1=k1, k2=k2, dt=H), c=c, J=1.0)

    def opensmc(x, v):
        u, _ = theirs.compute(0.0, np.array([x, v]), np.array([0.0, 0.0]))
        return float(u)

    ours = SuperTwisting(k1=k1, k2=k2, sample_time=H, error_gain=c, rate_gain=1.0)

    def slidemode_law(x, v):
        e_ours, edot_ours = x - 0.0, v - 0.0  # slidemode's errors: y − r
        edot_theirs = -edot_ours
        return c * edot_theirs + ours.step(e_ours, edot_ours)["u"]

    a = double_integrator(opensmc)
    b = double_integrator(slidemode_law)
    # |s|^½ is a power in OpenSMC and a square root here: equal to an ulp, and the relay's
    # decisions agree along the whole run, so the trajectories agree to round-off.
    assert np.allclose(a, b, rtol=1e-12, atol=1e-12)
    assert abs(a[-1, 0]) < 0.05


def test_levant_order_1_matches_opensmc_and_order_2_converges_in_both():
    from opensmc.estimators import LevantDifferentiator

    t = np.arange(0.0, 4.0, H)
    f = np.sin(t) + 0.5 * t
    lipschitz = 2.0
    theirs = LevantDifferentiator(order=1, L=lipschitz, dt=H)
    before = []
    for fk in f:
        before.append(theirs.derivatives)  # the state the next estimate is returned from
        theirs.estimate(0.0, None, 0.0, y=fk)
    before = np.array(before)
    ours = Levant(order=1, lipschitz=lipschitz, sample_time=H).run(f)
    assert np.allclose(ours["z0"], before[:, 0], rtol=1e-12, atol=1e-12)
    assert np.allclose(ours["z1"], before[:, 1], rtol=1e-12, atol=1e-12)
    # The super-twisting differentiator with k1 = 1.5 √L, k2 = 1.1 L is the same block.
    sta = SuperTwistingDifferentiator(1.5 * np.sqrt(lipschitz), 1.1 * lipschitz, H).run(f)
    assert np.allclose(sta["z1"], ours["z1"], rtol=1e-12, atol=1e-12)
    # Order 2: different forms (recursive there, non-recursive here); both converge.
    theirs2 = LevantDifferentiator(order=2, L=5.0, dt=H)
    z2 = []
    for fk in f:
        z2.append(theirs2.derivatives)
        theirs2.estimate(0.0, None, 0.0, y=fk)
    z2 = np.array(z2)
    ours2 = Levant(order=2, lipschitz=5.0, sample_time=H).run(f)
    late = t > 2.5
    exact = np.cos(t[late]) + 0.5
    assert np.abs(ours2["z1"][late] - exact).max() < 1e-2
    assert np.abs(z2[late, 1] - exact).max() < 1e-2


def test_observers_estimate_velocity_and_disturbance():
    from slidemode.blocks import ExtendedStateObserver, PracticalFiniteTimeObserver, SuperTwistingObserver

    h = 1e-4
    n = 40000
    # x1'' = −0.1 x1' + 5.4 u + w, u = sin t, w = 0.8: B1 recovers x2 from x1.
    x1, x2 = 0.0, 0.0
    positions, velocities, inputs = [], [], []
    for k in range(n):
        u = np.sin(k * h)
        positions.append(x1)
        velocities.append(x2)
        inputs.append(u)
        x1, x2 = x1 + h * x2, x2 + h * (-0.1 * x2 + 5.4 * u + 0.8)
    b1 = SuperTwistingObserver(a1=3.7, a2=41.6, damping=0.1, input_gain=5.4, sample_time=h).run(positions, inputs)
    assert abs(b1[b1_velocity_field(b1)][-1] - velocities[-1]) < 1e-2
    # x' = known + d with d = 0.5: the ESO's disturbance estimate converges to it.
    x = 0.0
    measured, known = [], []
    for k in range(n):
        kn = -x + np.cos(k * h)
        measured.append(x)
        known.append(kn)
        x = x + h * (kn + 0.5)
    eso = ExtendedStateObserver(bandwidth=50.0, sample_time=h).run(measured, known)
    d_field = [f for f in eso if "disturbance" in f][0]
    assert abs(eso[d_field][-1] - 0.5) < 1e-3
    pfto = PracticalFiniteTimeObserver(kf1=30.0, kf2=200.0, r=3.0, omega1=0.5, omega2=0.5, sample_time=h)
    out = pfto.run(measured, known)
    assert all(np.isfinite(v).all() for v in out.values())


def b1_velocity_field(out):
    """The field of B1's velocity estimate."""
    names = [f for f in out if f.startswith("x2") or "velocity" in f]
    assert names, list(out)
    return names[0]


def test_any_law_by_name_on_your_own_data():
    from slidemode.blocks import Law

    # The implicit constant-rate law on a linear surface, hand-checked (spec R1): ε = 10,
    # h = 0.01, σ = ė = 0.05 (e = 0) → R = −5, and σ = 0.5 → R = −10.
    law = Law("smc", 0.01, surface={"kind": "linear", "lambda": 1.0},
              reaching={"kind": "constant_rate", "gain": 10.0}, discretization="implicit_euler")
    assert law.inputs == ["error", "error_rate", "reference_rate", "reference_acceleration"]
    assert law.step(0.0, 0.05, 0.0, 0.0)["reaching"] == pytest.approx(-5.0, abs=1e-12)
    assert law.step(0.0, 0.5, 0.0, 0.0)["reaching"] == -10.0
    # Run over arrays and reset: the same numbers.
    e = 0.3 * np.sin(np.arange(200) * 0.05)
    d = 0.3 * np.cos(np.arange(200) * 0.05)
    z = np.zeros(200)
    law.reset()
    ran = law.run(e, d, z, z)["u"]
    law.reset()
    assert np.array_equal(ran, [law.step(a, b, 0.0, 0.0)["u"] for a, b in zip(e, d)])
    # Levant's quasi-continuous controller (spec H1): (σ, σ') = (4, −1) → u = −α/3.
    qc = Law("quasi_continuous", 1e-3, alpha=3.0)
    assert qc.step(4.0, -1.0, 0.0, 0.0)["u"] == pytest.approx(-1.0)
    # Bad input names the key.
    with pytest.raises(slidemode.ScenarioError) as err:
        Law("smc", 1e-3, surface={"kind": "terminal", "beta": 1.0, "gamma": 1.5},
            reaching={"kind": "constant_rate", "gain": 1.0}, discretization="explicit_euler")
    assert err.value.path == "surface.gamma[0]"
    with pytest.raises(slidemode.ScenarioError) as err:
        Law("smc", 1e-3, surface={"kind": "linear", "lambda": 1.0}, reaching={"kind": "constant_rate", "gain": 1.0})
    assert err.value.path == "discretization"
    with pytest.raises(slidemode.ScenarioError) as err:
        Law("no_such_law", 1e-3)
    assert err.value.path == "kind"


def test_differentiators_start_on_their_first_sample():
    from slidemode.blocks import SuperTwistingObserver

    f = 2.0 + np.sin(np.arange(0.0, 1.0, H))
    first = Levant(order=1, lipschitz=2.0, sample_time=H).run(f)
    zero = Levant(order=1, lipschitz=2.0, sample_time=H, start="zero").run(f)
    # The explicit scheme returns the state before each sample: z0(0) is the start.
    assert first["z0"][0] == f[0] and zero["z0"][0] == 0.0
    # No start-up kick: the rate estimate stays near the true rate (cos 0 = 1) from the start.
    assert np.abs(first["z1"][:2000] - 1.0).max() < np.abs(zero["z1"][:2000] - 1.0).max()
    sta = SuperTwistingDifferentiator(2.1, 2.2, H).run(f)
    assert sta["z0"][0] == f[0]
    given = SuperTwistingDifferentiator(2.1, 2.2, H, initial_state=(0.5, 0.0)).run(f)
    assert given["z0"][0] == 0.5
    b1 = SuperTwistingObserver(a1=3.7, a2=41.6, damping=0.1, input_gain=5.4, sample_time=H).run(f, np.zeros_like(f))
    assert b1["x1_hat"][0] == f[0]
    with pytest.raises(slidemode.ScenarioError) as err:
        Levant(order=1, lipschitz=2.0, sample_time=H, start="zero", initial_state=[0.0, 0.0])
    assert err.value.path == "start"
    with pytest.raises(slidemode.ScenarioError) as err:
        SuperTwistingDifferentiator(2.1, 2.2, H, start="first")
    assert "first_sample" in str(err.value)
