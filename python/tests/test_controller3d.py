"""The 3-D controllers from Python (SPEC §17, issue 25 item 6): ``auvpf.Controller`` of a
``remus100-6dof`` scenario, fed the 12-state measurements a CLI run recorded, returns the
run's commands (``F_u F_q F_r n_cmd delta_cmd delta_r_cmd``) and its ``*_cmd`` telemetry
bit for bit at every sample; ``auvpf.run`` of a 3-D scenario gives the CLI's trajectory;
a measurement of the wrong plane is refused by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

import auvpf
from conftest import assert_same_bits, floats, read_csv

STATES = ("x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r")

# (scenario, set): both 3-D laws; the lawnmower has its 0.3 m/s cross current.
TRACES = [
    ("remus-helix", {}),
    ("remus-lawnmower", {"controller.kind": "pid-depth-heading"}),
]


def record(cli, tmp_path, name, set_, seconds):
    """A CLI run of `seconds` with every sample recorded: header and float columns."""
    args = ["--set", f"duration={seconds}", "--set", "steady_after=10"]
    for k, v in set_.items():
        args += ["--set", f"{k}={v}"]
    out = tmp_path / "trace"
    cli("run", name, "--every", "1", "--out", str(out), "-q", *args)
    header, cells = read_csv(out / "trajectory.csv")
    return header, {c: floats(cells[c]) for c in header}


@pytest.mark.parametrize("name,set_", TRACES, ids=[t[0] for t in TRACES])
def test_3d_controller_replays_the_run_commands_bit_for_bit(cli, tmp_path, name, set_):
    seconds = 60.0
    header, cols = record(cli, tmp_path, name, set_, seconds)
    n = len(cols["t"])
    assert n == round(seconds / 0.001) + 1
    ctrl = auvpf.Controller(name, set={"duration": seconds, "steady_after": 10, **set_})
    assert ctrl.three_d and ctrl.has_actuators
    assert ctrl.name == set_.get("controller.kind", "eso-ntd-backstepping")
    names = ctrl.telemetry_names
    assert set(names) <= set(header), set(names) - set(header)
    got = {k: np.empty(n) for k in ("F_u", "F_q", "F_r", "n_cmd", "delta_cmd", "delta_r_cmd")}
    tel = {k: np.empty(n) for k in names}
    measured = [cols[c] for c in STATES]
    for k in range(n):
        c = ctrl.step_full(*[float(a[k]) for a in measured])
        got["F_u"][k], got["F_q"][k], got["F_r"][k] = c.f_u, c.f_q, c.f_r
        got["n_cmd"][k], got["delta_cmd"][k], got["delta_r_cmd"][k] = c.n, c.delta, c.delta_r
        t = ctrl.telemetry
        for key in names:
            tel[key][k] = t[key]
    for key, values in got.items():
        assert_same_bits(values, cols[key], f"{name}: {key}")
    # Every signal, the *_cmd ones among them (F_u_cmd F_q_cmd F_r_cmd).
    assert {"F_u_cmd", "F_q_cmd", "F_r_cmd"} <= set(names)
    for key, values in tel.items():
        assert_same_bits(values, cols[key], f"{name}: telemetry {key}")
    # The rudder works: the helix and the lawnmower's turns need it.
    assert np.ptp(got["delta_r_cmd"]) > 0.01


def test_step_returns_the_three_forces():
    a = auvpf.Controller("remus-helix")
    b = auvpf.Controller("remus-helix")
    m = (0.0, 0.0, 10.0, -0.0998, -0.05707, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0)
    f = a.step(*m)
    c = b.step_full(*m)
    assert isinstance(c, auvpf.Command3d)
    assert f == (c.f_u, c.f_q, c.f_r)
    assert c.n > 0.0
    assert c == auvpf.Controller("remus-helix").step_full(*m)
    assert "Command3d(f_u=" in repr(c)


def test_a_measurement_of_the_wrong_plane_is_refused():
    three = auvpf.Controller("remus-helix")
    with pytest.raises(auvpf.MeasurementError, match="12-state") as e:
        three.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    assert e.value.key == "measurement" and e.value.value == 6
    with pytest.raises(auvpf.MeasurementError, match="12-state") as e:
        three.step_full(*[0.0] * 7)
    assert e.value.value == 7
    plane = auvpf.Controller("remus-tanh")
    assert not plane.three_d
    with pytest.raises(auvpf.MeasurementError, match="6-state") as e:
        plane.step(*[0.0] * 12)
    assert e.value.key == "measurement" and e.value.value == 12
    with pytest.raises(auvpf.MeasurementError, match="6-state"):
        plane.step_full(*[0.0] * 12)
    # Neither refusal changed anything: the next good step is a fresh controller's.
    m = (0.0, 0.0, 10.0, -0.0998, -0.05707, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0)
    assert three.step_full(*m) == auvpf.Controller("remus-helix").step_full(*m)
    v = (2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    assert plane.step(*v) == auvpf.Controller("remus-tanh").step(*v)


def test_non_finite_and_unusable_3d_measurements_are_refused_by_name():
    c = auvpf.Controller("remus-helix")
    good = [0.0, 0.0, 10.0, 0.0, 0.0, 0.0, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    for i, field in enumerate(STATES):
        m = list(good)
        m[i] = math.nan if i % 2 else math.inf
        with pytest.raises(auvpf.MeasurementError) as e:
            c.step(*m)
        assert e.value.key == f"measurement.{field}"
    assert c.step_full(*good) == auvpf.Controller("remus-helix").step_full(*good)
    huge = list(good)
    huge[6] = 1e308
    with pytest.raises(auvpf.MeasurementError) as e:
        c.step(*huge)
    assert e.value.key in c.telemetry_names
    with pytest.raises(auvpf.ScenarioError) as e:
        c.step(*good)
    assert e.value.key == "controller"
    c.reset()
    assert c.step_full(*good) == auvpf.Controller("remus-helix").step_full(*good)


def test_vertical_plane_only_methods_name_the_vehicle():
    c = auvpf.Controller("remus-helix")
    with pytest.raises(auvpf.ScenarioError) as e:
        c.hold_depth(12.0)
    assert e.value.key == "vehicle.preset"
    with pytest.raises(auvpf.ScenarioError) as e:
        c.step_navigated()
    assert e.value.key == "navigation.kind"


def test_telemetry_names_units_and_zero_before_the_first_step():
    c = auvpf.Controller("remus-helix")
    names = c.telemetry_names
    assert names[:17] == [
        "x_F", "y_F", "z_F", "x_e", "y_e", "z_e", "v_e", "v_los", "chi_e", "chi_los",
        "F_u_cmd", "F_q_cmd", "F_r_cmd", "F_u", "F_q", "F_r", "omega",
    ]
    assert {"d_r_hat", "d_beta_hat", "r_c", "r_c_dot"} <= set(names)
    assert [n for n, _ in c.telemetry_units] == names
    assert dict(c.telemetry_units)["F_r"] == "N·m"
    assert all(v == 0.0 for v in c.telemetry.values())
    assert c.has_observer
    assert not auvpf.Controller(
        "remus-helix", set={"controller.kind": "pid-depth-heading"}
    ).has_observer


def test_run_of_a_3d_scenario_is_the_cli_run(cli, tmp_path):
    header, cols = record(cli, tmp_path, "remus-lawnmower", {}, 20.0)
    r = auvpf.run("remus-lawnmower", every=1, set={"duration": 20.0, "steady_after": 10})
    assert r.ok, r.error
    assert list(r.trajectory) == header
    for key in header:
        assert_same_bits(r.trajectory[key], cols[key], f"auvpf.run remus-lawnmower: {key}")
    assert r.metrics["three_d"]
