"""auvpf.Supervisor (SPEC §16, issue 24 item 2) from Python: fed a fault scenario's
recorded inputs sample by sample it makes that run's decisions exactly (every sample's
mode, reason and mode time, the switch times and reasons of summary.json, the applied
command), bad keys raise naming the key, its decisions are a pure function of its
inputs, and a Controller of a supervised scenario owns one."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvpf

CHANNELS = ["x", "z", "theta", "u", "w", "q"]
# The channels a sensor fault makes stale: its own, or the DVL's two body velocities.
DVL = [3, 4]


def replay(name, duration=40.0):
    """Runs fault scenario ``name`` on the paper vehicle, recording every sample, then
    feeds a fresh ``auvpf.Supervisor`` of the same scenario every sample's recorded
    inputs: t, the measurement the controller saw (``x_meas`` … ``q_meas``), the
    controller's command (``F_u``, ``F_q``: the telemetry's applied command, before the
    supervisor) and the ages.

    The ages: a run records only the stalest one (``stale_age``); the replay gives it to
    the faulted channel(s) and 0 to the others. The decision reads the ages only through
    "age <= stale_timeout" per channel, the largest age and the first channel holding it
    when that is above ``stale_timeout``: while ``stale_age`` is at most ``stale_timeout``
    (the healthy sensors' ages are below their periods, < 0.15 s) every channel is fresh
    either way, and above it only a faulted channel can be that old. The per-sample
    comparison below would catch it otherwise."""
    r = auvpf.run(name, every=1, set={"duration": duration})
    assert r.scenario["navigation.kind"] == "none"
    assert r.scenario["vehicle.preset"] == "paper"
    tr = r.trajectory
    sup = auvpf.Supervisor(r.scenario)
    limits = sup.limits
    faults = r.summary["faults"]
    touched = sorted(
        {CHANNELS.index(f["channel"]) for f in faults if f.get("channel") in CHANNELS}
        | {ch for f in faults if f["kind"].startswith("dvl") for ch in DVL}
    )
    meas = np.column_stack([tr[f"{c}_meas"] for c in CHANNELS])
    f_u, f_q = tr["F_u"], tr["F_q"]
    out = {"mode": [], "mode_reason": [], "mode_t": [], "F_u": [], "F_q": []}
    for k, t in enumerate(tr["t"]):
        ages = [0.0] * 6
        for ch in touched or [0]:
            ages[ch] = tr["stale_age"][k]
        cmd = sup.step(t, meas[k], (f_u[k], f_q[k]), ages=ages)
        tel = sup.telemetry
        out["mode"].append(tel["mode"])
        out["mode_reason"].append(tel["mode_reason"])
        out["mode_t"].append(sup.since)
        out["F_u"].append(cmd.f_u)
        out["F_q"].append(cmd.f_q)
    return r, sup, {k: np.array(v) for k, v in out.items()}, limits


@pytest.mark.parametrize(
    "name",
    [
        "fault-paper-sensor-dropout",  # degraded (stale_z) at 30.9 s, abort at 34.9 s
        "fault-paper-sensor-freeze",  # abort, frozen_theta
        "fault-paper-fin-jam",  # abort, pitch_max
        "fault-paper-dvl-bottom-lock-lost",  # degraded, back to nominal
    ],
)
def test_a_fault_runs_recorded_inputs_give_its_decisions_exactly(name):
    r, sup, got, limits = replay(name)
    tr, s = r.trajectory, r.summary["supervisor"]
    for col in ["mode", "mode_reason", "mode_t"]:
        bad = np.flatnonzero(got[col] != tr[col])
        assert bad.size == 0, f"{name}: {col} differs first at t = {tr['t'][bad[0]]}"
    # The applied command by mode: the controller's, its surge reduced, the ascent.
    k = r.scenario["supervisor.degraded_thrust"]
    a = sup.abort_command
    mode = tr["mode"]
    want_u = np.where(mode == 0, tr["F_u"], np.where(mode == 1, k * tr["F_u"], a.f_u))
    want_q = np.where(mode == 2, a.f_q, tr["F_q"])
    assert np.array_equal(got["F_u"], want_u) and np.array_equal(got["F_q"], want_q)
    # summary.json's switch times and reasons, from the events.
    assert (sup.mode, sup.mode_reason, sup.since) == (s["mode"], s["mode_reason"], s["mode_t"])
    degraded = [t for t, mode, _ in sup.events if mode == "degraded"]
    aborts = [(t, reason) for t, mode, reason in sup.events if mode == "abort"]
    assert (degraded[0] if degraded else None) == s["degraded_t"]
    assert (aborts[0][0] if aborts else None) == s["abort_t"]
    assert (aborts[0][1] if aborts else None) == s["abort_reason"]
    assert len(sup.events) >= 1, name
    # The codes the trajectory records name the same modes and reasons.
    assert supervisor_names(tr["mode"][-1], tr["mode_reason"][-1]) == (s["mode"], s["mode_reason"])


def supervisor_names(mode, reason):
    return auvpf.Supervisor.mode_name(int(mode)), auvpf.Supervisor.reason_name(int(reason))


def test_the_same_inputs_give_the_same_decisions():
    """A pure function of the inputs so far: two supervisors fed one random sequence
    (noisy depths across the envelope, random ages and commands, a NaN now and then)
    decide alike at every sample, and a reset one decides as a fresh one."""
    rng = np.random.default_rng(24)
    n = 3000
    z = 10.0 + np.cumsum(rng.normal(0.0, 0.02, n))
    theta = rng.normal(0.0, 0.1, n)
    ages = rng.exponential(0.05, (n, 6))
    ages[1000:1600, 1] = np.arange(600) * 0.003  # the depth cell falls silent: degraded
    cmd = rng.normal(0.0, 1500.0, (n, 2))
    cmd[2500] = math.nan  # abort
    a, b = auvpf.Supervisor("fault-paper-sensor-dropout"), auvpf.Supervisor("fault-paper-sensor-dropout")
    modes = set()

    def feed(s, k):
        m = (2.0 + k * 0.002, z[k], theta[k], 1.5, 0.05, 0.01)
        c = s.step(k * 0.001, m, tuple(cmd[k]), ages=tuple(ages[k]))
        return (c.f_u, c.f_q, s.mode, s.mode_reason, s.since, tuple(s.telemetry.values()))

    first = []
    for k in range(n):
        da, db = feed(a, k), feed(b, k)
        assert repr(da) == repr(db), k  # repr: NaN == NaN
        modes.add(da[2])
        first.append(da)
    assert modes == {"nominal", "degraded", "abort"} and a.mode == "abort"
    assert a.events == b.events and a.events[-1][1] == "abort"
    a.reset()
    assert (a.mode, a.mode_reason, a.since, a.events) == ("nominal", "none", 0.0, [])
    for k in range(n):
        assert repr(feed(a, k)) == repr(first[k]), k


def test_abort_commands_are_within_the_limits():
    for name in ["fault-paper-sensor-dropout", "fault-remus-fin-jam"]:
        s = auvpf.Supervisor(name)
        lim, c = s.limits, s.abort_command
        assert abs(c.f_u) <= lim["F_u"] and abs(c.f_q) <= lim["F_q"]
        if "n" in lim:
            assert abs(c.n) <= lim["n"] and abs(c.delta) <= lim["delta"]
        # Driven out of its envelope it applies exactly that command, then stays.
        actuated = "n" in lim
        cmd = (100.0, 10.0, 50.0, 0.1) if actuated else (100.0, 10.0)
        out = s.step(0.0, (0.0, 1e3, 0.0, 1.5, 0.0, 0.0), cmd)
        assert (s.mode, s.mode_reason) == ("abort", "depth_max") and out == c
        assert s.step(0.001, (0.0, 10.0, 0.0, 1.5, 0.0, 0.0), cmd) == c and s.mode == "abort"


@pytest.mark.parametrize(
    "make, key",
    [
        (lambda: auvpf.Supervisor("fault-paper-sensor-dropout", set={"supervisor.depth_max": -3.0}),
         "supervisor.depth_max"),
        (lambda: auvpf.Supervisor.from_parameters(supervisor={"stale_abort": 0.5}), "supervisor.stale_abort"),
        (lambda: auvpf.Supervisor.from_parameters(supervisor={"depth_maxx": 3.0}), "supervisor.depth_maxx"),
        (lambda: auvpf.Supervisor.from_parameters(supervisor={"abort": {"fin": 2.0}}), "supervisor.abort.fin"),
        (lambda: auvpf.Supervisor("uncertain").step(0.0, (1.0, 2.0), (0.0, 0.0)), "measurement"),
        (lambda: auvpf.Supervisor("uncertain").step(0.0, [0.0] * 6, (0.0, 0.0), ages=[0.0]), "ages"),
        (lambda: auvpf.Supervisor("uncertain").step(0.0, [0.0] * 6, (0.0, 0.0, 1.0, 0.0)), "command"),
        (lambda: auvpf.Supervisor("remus-tanh").step(0.0, [0.0] * 6, (0.0, 0.0)), "command"),
        (lambda: auvpf.Supervisor("uncertain").step(math.nan, [0.0] * 6, (0.0, 0.0)), "t"),
        (lambda: auvpf.Controller("uncertain").step_supervised(0.0, 2.0, 11.0, 0.0, 1.5, 0.0, 0.0),
         "supervisor"),
    ],
)
def test_bad_keys_and_inputs_raise_naming_the_key(make, key):
    with pytest.raises(auvpf.ScenarioError) as e:
        make()
    assert e.value.key == key, (e.value.key, str(e.value))
    assert key in str(e.value)


def test_a_supervised_controller_owns_its_supervisor():
    """Controller.step_supervised is the controller then its supervisor, as by hand."""
    name = "fault-paper-sensor-dropout"
    c, by_hand = auvpf.Controller(name), auvpf.Controller(name)
    sup = auvpf.Supervisor(name)
    assert c.supervisor is not None and auvpf.Controller("uncertain").supervisor is None
    m = [2.0, 11.0, 0.0, 1.5, 0.0, 0.0]
    for k in range(200):
        t = k * 0.001
        ages = [0.0, 2.0 * t, 0.0, 0.0, 0.0, 0.0]
        m[1] = 11.0 + 600.0 * t * t  # dives through depth_max = 25 m at t = 0.153 s
        got = c.step_supervised(t, *m, ages=ages)
        want = sup.step(t, m, by_hand.step_full(*m), ages=ages)
        assert got == want, k
    assert c.supervisor.events == sup.events and c.supervisor.mode == sup.mode
    assert c.supervisor.telemetry == sup.telemetry


def test_degraded_holds_the_depth_it_began_at():
    """In degraded, step_supervised holds the depth seen when degraded began (SPEC §16):
    the same as stepping the controller by hand with hold_depth from the next sample."""
    name = "fault-paper-sensor-dropout"
    c, by_hand = auvpf.Controller(name), auvpf.Controller(name)
    sup = auvpf.Supervisor(name)
    m = [2.0, 11.0, 0.0, 1.5, 0.0, 0.0]
    held = None
    for k in range(1500):
        t = k * 0.001
        ages = [0.0, max(0.0, t - 0.2), 0.0, 0.0, 0.0, 0.0]  # depth cell silent from 0.2 s
        m[1] = 11.0 + 0.5 * t
        got = c.step_supervised(t, *m, ages=ages)
        want = sup.step(t, m, by_hand.step_full(*m), ages=ages)
        assert got == want, k
        if sup.mode == "degraded" and held is None:
            held = m[1]
        by_hand.hold_depth(held if sup.mode == "degraded" else None)
    assert held is not None and sup.mode == "degraded"
    assert c.telemetry["z_F"] == held == by_hand.telemetry["z_F"]


def test_hold_depth_moves_the_virtual_target_to_the_held_line():
    c = auvpf.Controller("uncertain")
    c.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    free = c.telemetry["z_F"]
    c.hold_depth(14.0)
    c.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    assert c.telemetry["z_F"] == 14.0 != free
    c.hold_depth(None)
    c.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    assert c.telemetry["z_F"] != 14.0
