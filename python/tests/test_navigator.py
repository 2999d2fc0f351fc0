"""auvpf.Navigator (SPEC §15) from Python: fed readings of a simulated dive at each
sensor's own rate, it estimates better than the raw readings, its latency compensation
beats fusing the DVL as if current, refusals name their key, and a Controller of a
scenario with ``navigation.kind = "ekf"`` owns one and steps through it."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvpf

# Reading noise of the synthetic sensors, and the navigator told the same.
NOISE = {"x": 0.05, "z": 0.01, "theta": 0.0035, "u": 0.01, "w": 0.01, "q": 0.001}
# Samples between readings (T = 1 ms) and latency in samples, per channel.
EVERY = {"x": 20, "z": 100, "theta": 20, "u": 143, "w": 143, "q": 20}
LATENCY = {"x": 0, "z": 0, "theta": 0, "u": 100, "w": 100, "q": 0}
CHANNELS = ["x", "z", "theta", "u", "w", "q"]
# Tuned to `case2`'s world as crates/auvpf-sim/tests/navigation.rs tunes it: `ocean-nav`'s
# filter, told the readings' noise and that this world has no waves (its sea would turn the
# wave states on: SPEC §14's head and orbital flow, which a calm dive does not have).
SETS = {
    "navigation.waves.mode": "off",
    **{f"navigation.noise.{c}": s for c, s in NOISE.items()},
    **{f"navigation.process.{c}": 3.2e-4 for c in ["u", "w", "q"]},
    **{f"navigation.process.d_{c}": 0.01 for c in ["u", "w", "q"]},
}


def truth():
    """20 s of Controller 1 on `case2` (the nominal plant, Case 2's disturbance), every
    sample: the states and the applied inputs."""
    r = auvpf.run("case2", every=1, set={"duration": 20.0, "steady_after": 10.0})
    t = r.trajectory
    return np.column_stack([t[c] for c in CHANNELS]), t["F_u"], t["F_q"]


def navigate(states, f_u, f_q, compensate=True, seed=7):
    """The filter's estimate (its telemetry: no output lag) and the held raw readings
    at every sample."""
    rng = np.random.default_rng(seed)
    nav = auvpf.Navigator("ocean-nav", set=SETS)
    held = states[0].copy()
    nav.reset(*states[0])
    est, raw = [states[0]], [held.copy()]
    for k in range(1, len(states)):
        for i, c in enumerate(CHANNELS):
            taken = k - LATENCY[c]
            if taken > 0 and taken % EVERY[c] == 0:
                value = states[taken, i] + NOISE[c] * rng.standard_normal()
                nav.update(c, value, LATENCY[c] if compensate else 0)
                held[i] = value
        nav.estimate()
        tel = nav.telemetry
        est.append([tel[f"{c}_nav"] for c in CHANNELS])
        raw.append(held.copy())
        nav.step(f_u[k], f_q[k])
    return np.array(est), np.array(raw)


@pytest.fixture(scope="module")
def dive():
    return truth()


def rms(e, start=2000):
    return np.sqrt(np.mean(e[start:] ** 2, axis=0))


def test_the_estimate_beats_the_raw_readings(dive):
    states, f_u, f_q = dive
    est, raw = navigate(states, f_u, f_q)
    e, r = rms(est - states), rms(raw - states)
    for i, c in enumerate(CHANNELS):
        assert e[i] < r[i], (c, e[i], r[i])


def test_latency_compensation_beats_fusing_late_readings(dive):
    """From the first DVL ping on: u climbs 0.5 m/s in the first seconds, so a ping
    fused 0.1 s late is off by centimetres per second (in the steady state, where u
    barely moves, the two are alike)."""
    states, f_u, f_q = dive
    good, _ = navigate(states, f_u, f_q, compensate=True)
    late, _ = navigate(states, f_u, f_q, compensate=False)
    g, l = rms(good - states, 200), rms(late - states, 200)
    u = CHANNELS.index("u")
    assert g[u] < 0.75 * l[u], (g[u], l[u])


def test_refusals_name_the_key():
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.Navigator("ocean")
    assert info.value.key == "navigation.kind"
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.Navigator("ocean-nav", set={"navigation.history": 5})
    assert info.value.key == "navigation.history"
    n = auvpf.Navigator("ocean-nav")
    with pytest.raises(auvpf.ScenarioError) as info:
        n.update("u", 1.5)
    assert info.value.key == "navigator"
    n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    for args, key in [(("y", 1.0), "channel"), (("u", math.nan), "u"), (("z", 11.0, 100_000), "age")]:
        with pytest.raises(auvpf.ScenarioError) as info:
            n.update(*args)
        assert info.value.key == key, args
    with pytest.raises(auvpf.ScenarioError) as info:
        n.step(math.inf, 0.0)
    assert info.value.key == "F_u"


def test_telemetry_is_the_trajectory_columns_and_a_silent_dvl_is_stale():
    n = auvpf.Navigator("ocean-nav")
    n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    for k in range(1, 1500):
        if k % 20 == 0:
            n.update("q", 0.0)
            n.update("theta", 0.0)
        n.step(0.0, 0.0)
    tel = n.telemetry
    assert len(tel) == 24 and list(tel)[:2] == ["x_nav", "z_nav"]
    assert [name for name, _ in n.telemetry_units] == list(tel)
    r = auvpf.run("ocean-nav", set={"duration": 0.1})
    assert list(tel) == [c for c in r.trajectory if c in tel]
    assert n.stale["u"] and not n.stale["q"]


def test_a_controller_owns_its_navigator():
    assert auvpf.Controller("uncertain").navigator is None
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.Controller("uncertain").step_navigated()
    assert info.value.key == "navigation.kind"
    a, b = auvpf.Controller("ocean-nav"), auvpf.Controller("ocean-nav")
    nb = auvpf.Navigator("ocean-nav")
    na = a.navigator
    assert isinstance(na, auvpf.Navigator)
    for n in (na, nb):
        n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    for k in range(1, 500):
        for n in (na, nb):
            if k % 100 == 0:
                n.update("z", 11.0 + 0.001 * k)
        by_itself = a.step_navigated()
        by_hand = b.step(*nb.estimate())
        nb.step(*by_hand)
        assert by_itself == by_hand, k
