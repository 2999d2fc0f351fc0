"""The 3-D supervisor from Python (SPEC §16 in 3-D, issues 24/25): ``Controller.
step_supervised`` of a ``remus100-6dof`` scenario, and by hand ``Controller.step_full``
+ ``Supervisor.step_3d`` + ``Controller.hold``, fed a 3-D fault run's recorded
measurements make that run's decisions exactly: every sample's ``mode``,
``mode_reason`` and ``mode_t``, the summary's switch times, the applied propeller,
stern-plane and rudder commands and the controller's telemetry (which the depth and
heading hold of degraded mode changes), bit for bit; bad arguments raise naming the
key."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvpf
from conftest import assert_same_bits

STATES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")
APPLIED = ("n_cmd", "delta_cmd", "delta_r_cmd")

# (scenario, seconds, faulted channel or None, actuator the fault overrides after the
# supervisor and from when, expected summary): the heading dropout (sensors "typical")
# goes degraded (stale_psi) and back; the rudder jam (no sensors) saturates the rudder
# for 10 s, which only the 3-D check (δ_r at its limit) sees, and goes degraded.
CASES = [
    ("fault-remus3d-heading-dropout", 40.0, "psi", None, 30.981),
    ("fault-remus3d-rudder-jam", 50.0, None, ("delta_r_cmd", 30.0), 44.908),
]


def recorded(name, seconds):
    """The run of ``name`` for ``seconds`` with every sample recorded, its
    measurements (``*_meas`` with sensors, else the state) and per-sample ages.

    The ages: a run records only the stalest one (``stale_age``); it goes to the faulted
    channel (or x with no sensor fault) and 0 to the others. The decision reads the ages
    only through "age <= stale_timeout" per channel, the largest age and the first
    channel holding it above ``stale_timeout``: while ``stale_age`` is at most
    ``stale_timeout`` (healthy sensors' ages are below their periods, < 0.15 s) every
    channel is fresh either way, and above it only the faulted channel can be that old.
    The per-sample comparison would catch it otherwise."""
    r = auvpf.run(name, every=1, set={"duration": seconds, "steady_after": 10.0})
    assert r.scenario["vehicle.preset"] == "remus100-6dof"
    tr = r.trajectory
    sensed = "x_meas" in tr
    meas = np.column_stack([tr[f"{c}_meas" if sensed else c] for c in STATES])
    return r, meas, sensed


def ages_at(tr, k, channel):
    ages = [0.0] * 12
    ages[STATES.index(channel) if channel else 0] = float(tr["stale_age"][k])
    return ages


def check(name, r, sup, got, tel, override, sensed, degraded_t):
    tr, s = r.trajectory, r.summary["supervisor"]
    n = len(tr["t"])
    for col in ("mode", "mode_reason", "mode_t"):
        assert_same_bits(got[col], tr[col], f"{name}: {col}")
    # The applied commands, except where the fault overrides an actuator after the
    # supervisor.
    keep = np.ones(n, dtype=bool)
    for col in APPLIED:
        mask = keep
        if override and override[0] == col:
            mask = tr["t"] < override[1]
            assert mask.sum() > n // 2
        assert_same_bits(got[col][mask], tr[col][mask], f"{name}: {col}")
    # The controller's every signal: with the hold of degraded mode it flies the run's
    # line. With sensors the recorded errors are the truth's (not the controller's).
    for key, values in tel.items():
        if sensed and key in ("x_e", "y_e", "z_e"):
            continue
        assert_same_bits(values, tr[key], f"{name}: telemetry {key}")
    # The summary's switches are the events'.
    assert s["degraded_t"] == degraded_t
    first = [e for e in sup.events if e[1] == "degraded"][0]
    assert first[0] == s["degraded_t"]
    assert sup.mode == s["mode"] and sup.mode_reason == s["mode_reason"]
    assert sup.since == s["mode_t"]
    # The run did go degraded, and the degraded samples held the line.
    assert np.any(got["mode"] == 1) and not np.any(got["mode"] == 2)


def note(got, tel, k, c, sup, ctrl):
    """Sample k's applied command, supervisor signals and controller telemetry."""
    got["n_cmd"][k], got["delta_cmd"][k], got["delta_r_cmd"][k] = c.n, c.delta, c.delta_r
    st = sup.telemetry
    for col in ("mode", "mode_reason", "mode_t"):
        got[col][k] = st[col]
    t = ctrl.telemetry
    for key in tel:
        tel[key][k] = t[key]


def empty(n, names):
    return {k: np.empty(n) for k in names}


@pytest.mark.parametrize("name,seconds,channel,override,degraded_t", CASES, ids=[c[0] for c in CASES])
def test_step_supervised_replays_the_3d_run_bit_for_bit(name, seconds, channel, override, degraded_t):
    r, meas, sensed = recorded(name, seconds)
    tr = r.trajectory
    n = len(tr["t"])
    ctrl = auvpf.Controller(r.scenario)
    assert ctrl.three_d and ctrl.supervisor is not None
    sup = ctrl.supervisor
    names = ctrl.telemetry_names
    got = empty(n, ("mode", "mode_reason", "mode_t", *APPLIED))
    tel = empty(n, names)
    for k in range(n):
        c = ctrl.step_supervised(float(tr["t"][k]), *meas[k], ages=ages_at(tr, k, channel))
        assert isinstance(c, auvpf.Command3d)
        note(got, tel, k, c, sup, ctrl)
    check(name, r, sup, got, tel, override, sensed, degraded_t)
    if channel == "psi":
        assert sup.events[0][2] == "stale_psi"
    else:
        assert sup.events[0][2] == "saturation"


@pytest.mark.parametrize("name,seconds,channel,override,degraded_t", CASES, ids=[c[0] for c in CASES])
def test_supervisor_step_3d_by_hand_replays_the_3d_run(name, seconds, channel, override, degraded_t):
    """The same loop written out: step_full, Supervisor.step_3d, then hold at the
    measured depth and heading while degraded (the hold keeps the line it began on)."""
    r, meas, sensed = recorded(name, seconds)
    tr = r.trajectory
    n = len(tr["t"])
    ctrl = auvpf.Controller(r.scenario)
    sup = auvpf.Supervisor(r.scenario)
    assert sup.limits["delta_r"] > 0 and "n" in sup.limits
    names = ctrl.telemetry_names
    got = empty(n, ("mode", "mode_reason", "mode_t", *APPLIED))
    tel = empty(n, names)
    for k in range(n):
        m = meas[k]
        c = sup.step_3d(float(tr["t"][k]), m, ctrl.step_full(*m), ages=ages_at(tr, k, channel))
        if sup.mode == "degraded":
            ctrl.hold(float(m[2]), float(m[5]))
        else:
            ctrl.hold()
        note(got, tel, k, c, sup, ctrl)
    check(name, r, sup, got, tel, override, sensed, degraded_t)


def test_step_3d_judges_the_rudder():
    """A non-finite δ_r or F_r aborts (reason non_finite) with F_r 0 and the rudder
    centred; a fresh finite command within limits passes through unchanged."""
    sup = auvpf.Supervisor("fault-remus3d-rudder-jam")
    m = [0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    cmd = (10.0, 1.0, 0.5, 150.0, 0.01, 0.02)
    c = sup.step_3d(0.0, m, cmd)
    assert (c.f_u, c.f_q, c.f_r, c.n, c.delta, c.delta_r) == cmd
    assert (sup.mode, sup.mode_reason) == ("nominal", "none")
    c = sup.step_3d(0.001, m, (10.0, 1.0, 0.5, 150.0, 0.01, math.nan))
    assert (sup.mode, sup.mode_reason) == ("abort", "non_finite")
    assert c.delta_r == 0.0 and c.f_r == 0.0
    # Abort is final: a good command after it is still the ascent, rudder centred.
    c = sup.step_3d(0.002, m, cmd)
    assert sup.mode == "abort" and c.delta_r == 0.0 and c.f_r == 0.0 and c.n != 150.0
    # A stale 3-D channel (ψ, the sixth) names itself.
    sup.reset()
    ages = [0.0] * 12
    ages[5] = 1.5
    sup.step_3d(0.0, m, cmd, ages=ages)
    assert (sup.mode, sup.mode_reason) == ("degraded", "stale_psi")
    assert auvpf.Supervisor.reason_name(35) == "stale_r"


def test_3d_arguments_are_refused_by_key():
    sup = auvpf.Supervisor("fault-remus3d-rudder-jam")
    m = [0.0] * 12
    cmd = (0.0,) * 6
    for kwargs, key in [
        (dict(t=0.0, measurement=[0.0] * 6, command=cmd), "measurement"),
        (dict(t=0.0, measurement=m, command=(0.0,) * 4), "command"),
        (dict(t=0.0, measurement=m, command=cmd, ages=[0.0] * 6), "ages"),
        (dict(t=math.inf, measurement=m, command=cmd), "t"),
        (dict(t=0.0, measurement=m, command=cmd, rudder_max=-1.0), "rudder_max"),
    ]:
        with pytest.raises(auvpf.ScenarioError) as e:
            sup.step_3d(**kwargs)
        assert e.value.key == key, kwargs
    # A vertical-plane supervisor has no rudder: it must be given.
    flat = auvpf.Supervisor("fault-paper-fin-jam")
    with pytest.raises(auvpf.ScenarioError) as e:
        flat.step_3d(0.0, m, cmd)
    assert e.value.key == "rudder_max"
    ctrl = auvpf.Controller("fault-remus3d-rudder-jam")
    with pytest.raises(auvpf.ScenarioError) as e:
        ctrl.hold(10.0)
    assert e.value.key == "heading"
    with pytest.raises(auvpf.ScenarioError) as e:
        ctrl.hold(math.nan, 0.0)
    assert e.value.key == "depth"
    with pytest.raises(auvpf.ScenarioError) as e:
        ctrl.step_supervised(0.0, *m, ages=[0.0] * 6)
    assert e.value.key == "ages"
    with pytest.raises(auvpf.ScenarioError) as e:
        auvpf.Controller("fault-paper-fin-jam").hold(10.0, 0.0)
    assert e.value.key == "vehicle.preset"
