"""auvpf.Navigator (SPEC §15) from Python: fed readings of a simulated dive at each
sensor's own rate, it estimates better than the raw readings, its latency compensation
beats fusing the DVL as if current, refusals name their key, and a Controller of a
scenario with ``navigation.kind = "ekf"`` owns one and steps through it.

With ``navigation.prediction = "inertial"`` it takes the accelerometers' specific force
(``Navigator.specific_force``, ``Controller.step_navigated(specific_force=...)``): fed
synthetic accelerometers of the same dive it beats the readings and the model's
prediction on w; one step adds T·f_u to u; with the model's prediction a specific force
changes nothing, bit for bit. (Not compared with ``auvpf.run``'s ``*_nav`` columns: a run
records neither the accelerometers' readings nor the sample each reading arrived at, only
the held ``*_meas`` values, so no Python loop can be fed what the simulator's navigator
was fed. The C ABI's tests compare the same navigator with the core's bit for bit.)"""

from __future__ import annotations

import math
import struct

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


# `ocean-nav`'s `typical` AHRS accelerometers (an MTi-300 at 50 Hz: 2.9e-3 m/s² a
# reading), stated so that the inertial prediction has its channels.
ACC_EVERY = 20
ACC_SD = 60e-6 * 9.81 * 25**0.5
G = 9.81
ACCELEROMETERS = {"sensors.acc_u.rate": 50, "sensors.acc_w.rate": 50}
INERTIAL = {**ACCELEROMETERS, "navigation.prediction": "inertial"}


def truth():
    """20 s of Controller 1 on `case2` (the nominal plant, Case 2's disturbance), every
    sample: the states and the applied inputs."""
    r = auvpf.run("case2", every=1, set={"duration": 20.0, "steady_after": 10.0})
    t = r.trajectory
    return np.column_stack([t[c] for c in CHANNELS]), t["F_u"], t["F_q"]


def navigate(states, f_u, f_q, compensate=True, seed=7, specific=None, sets=None):
    """The filter's estimate (its telemetry: no output lag) and the held raw readings
    at every sample; with ``specific`` (the accelerometers' readings, one row a sample)
    every ``ACC_EVERY``-th row is given before the step (``sets``: more keys)."""
    rng = np.random.default_rng(seed)
    nav = auvpf.Navigator("ocean-nav", set={**SETS, **(sets or {})})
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
        if specific is not None and (k - 1) % ACC_EVERY == 0:
            # The motion from the navigator's sample k - 1 to k.
            nav.specific_force(*specific[k - 1])
        nav.step(f_u[k], f_q[k])
    return np.array(est), np.array(raw)


def accelerometers(states, seed=3):
    """What a pair of accelerometers at the origin of the body axes read on ``states``
    (one row a sample, T = 1 ms): f = ν̇ + ω × ν − Rᵀ(θ)(0, g), f_u = u̇ + q w + g sin θ,
    f_w = ẇ − q u − g cos θ (crates/auvpf-sim/src/sensors.rs), ν̇ the forward difference
    (the motion to the next sample), plus the MTi-300's white noise."""
    _, _, theta, u, w, q = states.T
    u_dot = np.append(np.diff(u), 0.0) / 1e-3
    w_dot = np.append(np.diff(w), 0.0) / 1e-3
    f = np.column_stack([u_dot + q * w + G * np.sin(theta), w_dot - q * u - G * np.cos(theta)])
    return f + ACC_SD * np.random.default_rng(seed).standard_normal(f.shape)


def read_pitch_and_depth(navigators, states, k):
    """Sample ``k``'s exact pitch (50 Hz) and depth (10 Hz) readings, to every one of
    ``navigators`` alike."""
    for n in navigators:
        if k % 20 == 0:
            n.update("theta", states[k, 2])
        if k % 100 == 0:
            n.update("z", states[k, 1])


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


def test_the_inertial_estimate_beats_the_readings_and_the_model_on_w(dive):
    """The model's prediction knows w only through the heave dynamics and the 7 Hz DVL;
    the accelerometers measure ẇ every 20 ms. Over 20 seeds of the readings' and the
    accelerometers' noise (seeds 0-19, 10-29) the inertial w error was 0.20-0.61 of
    the model's (median 0.34), and every channel beat the readings; here (seeds 7, 3)
    0.50. (u is not better: the model knows the thrust, and the ratio's median was 1.02.)"""
    states, f_u, f_q = dive
    specific = accelerometers(states)
    inertial, raw = navigate(states, f_u, f_q, specific=specific, sets=INERTIAL)
    model, _ = navigate(states, f_u, f_q, sets=ACCELEROMETERS)
    e, r, m = rms(inertial - states), rms(raw - states), rms(model - states)
    for i, c in enumerate(CHANNELS):
        assert e[i] < r[i], (c, e[i], r[i])
    w = CHANNELS.index("w")
    assert e[w] < 0.75 * m[w], (e[w], m[w])


def test_one_inertial_step_integrates_the_specific_force():
    """Level, q = w = 0, no accelerometer bias yet at the reset: u̇ = f_u, ẇ = f_w + g."""
    for a_u, a_w in [(0.0, -G), (0.5, -G), (0.0, -G + 0.2)]:
        n = auvpf.Navigator("ocean-nav", set=INERTIAL)
        assert n.prediction == "inertial"
        n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
        n.specific_force(a_u, a_w)
        n.step(300.0, 0.0)
        tel = n.telemetry
        assert tel["u_nav"] == pytest.approx(1.5 + 1e-3 * a_u, abs=1e-12), (a_u, a_w)
        assert tel["w_nav"] == pytest.approx(1e-3 * (a_w + G), abs=1e-12), (a_u, a_w)


def bits(tel):
    return [struct.pack("<d", v) for v in tel.values()]


def test_with_the_models_prediction_the_specific_force_changes_nothing(dive):
    states, f_u, f_q = dive
    fed, plain = (auvpf.Navigator("ocean-nav", set=ACCELEROMETERS) for _ in range(2))
    assert fed.prediction == plain.prediction == "model"
    for n in (fed, plain):
        n.reset(*states[0])
    specific = accelerometers(states)
    for k in range(1, 1000):
        read_pitch_and_depth((fed, plain), states, k)
        assert fed.estimate() == plain.estimate(), k
        fed.specific_force(*specific[k])
        for n in (fed, plain):
            n.step(f_u[k], f_q[k])
        assert bits(fed.telemetry) == bits(plain.telemetry), k


def test_the_specific_force_refusals_name_their_key():
    n = auvpf.Navigator("ocean-nav", set=INERTIAL)
    with pytest.raises(auvpf.ScenarioError) as info:
        n.specific_force(0.0, -G)
    assert info.value.key == "navigator"
    n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    # An inertial step with no specific force since the reset: refused, naming what is
    # missing and how to give it, and the navigator is still at its reset state.
    before = bits(n.telemetry)
    with pytest.raises(auvpf.ScenarioError) as info:
        n.step(300.0, 0.0)
    assert info.value.key == "specific_force"
    assert "Navigator.specific_force(f_u, f_w)" in str(info.value), str(info.value)
    assert "navigation.prediction" in str(info.value)
    for args, key in [((math.nan, -G), "f_u"), ((math.inf, -G), "f_u"),
                      ((0.0, math.nan), "f_w"), ((0.0, -math.inf), "f_w")]:
        with pytest.raises(auvpf.ScenarioError) as info:
            n.specific_force(*args)
        assert info.value.key == key, args
    # Refused readings are no sample: the step is still refused.
    with pytest.raises(auvpf.ScenarioError) as info:
        n.step(300.0, 0.0)
    assert info.value.key == "specific_force"
    assert bits(n.telemetry) == before
    n.specific_force(0.0, -G)
    n.step(300.0, 0.0)
    # A reset forgets it.
    n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    with pytest.raises(auvpf.ScenarioError) as info:
        n.step(300.0, 0.0)
    assert info.value.key == "specific_force"
    assert repr(n).endswith("prediction='inertial')"), repr(n)


def test_a_controller_steps_its_inertial_navigator_with_the_specific_force(dive):
    states, _, _ = dive
    specific = accelerometers(states)
    a, b = (auvpf.Controller("ocean-nav", set=INERTIAL) for _ in range(2))
    na, nb = a.navigator, auvpf.Navigator("ocean-nav", set=INERTIAL)
    assert na.prediction == "inertial"
    with pytest.raises(auvpf.ScenarioError) as info:
        a.step_navigated(specific_force=(0.0, -G))
    assert info.value.key == "navigator"
    for n in (na, nb):
        n.reset(*states[0])
    # Without any specific force: refused before the controller steps (b, stepped by
    # hand below, stays in step with a).
    with pytest.raises(auvpf.ScenarioError) as info:
        a.step_navigated()
    assert info.value.key == "specific_force"
    assert "step_navigated(specific_force=(f_u, f_w))" in str(info.value), str(info.value)
    with pytest.raises(auvpf.ScenarioError) as info:
        a.step_navigated(specific_force=(math.nan, -G))
    assert info.value.key == "f_u"
    for k in range(1, 500):
        read_pitch_and_depth((na, nb), states, k)
        # At 50 Hz: between readings the navigator holds the last one.
        given = tuple(specific[k]) if k % ACC_EVERY == 1 else None
        by_itself = a.step_navigated(specific_force=given)
        by_hand = b.step(*nb.estimate())
        if given is not None:
            nb.specific_force(*given)
        nb.step(*by_hand)
        assert by_itself == by_hand, k
        assert bits(na.telemetry) == bits(nb.telemetry), k
    # The model's prediction takes one too, and ignores it.
    c, d = (auvpf.Controller("ocean-nav", set=ACCELEROMETERS) for _ in range(2))
    for n in (c.navigator, d.navigator):
        n.reset(*states[0])
    for k in range(1, 200):
        assert c.step_navigated(specific_force=tuple(specific[k])) == d.step_navigated(), k
    assert bits(c.navigator.telemetry) == bits(d.navigator.telemetry)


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
