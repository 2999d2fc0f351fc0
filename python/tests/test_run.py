"""auvpf.run against `auvpf run`: the same trajectory bit for bit, the same summary."""

from __future__ import annotations

import json
import pathlib

import numpy as np
import pytest

import auvpf
from conftest import assert_same_bits, floats, read_csv

# (scenario, every, set): Controller 1 under Eq. 35; seeded Case 2 noise; the REMUS 100
# with actuator columns; a step path with its own metrics; a baseline; an odd decimation.
CASES = [
    ("uncertain", 10, {}),
    ("case2", 7, {"duration": 30.0}),
    ("remus-tanh", 10, {"duration": 40.0}),
    ("nominal", 100, {}),
    ("uncertain", 1, {"duration": 10.0, "controller.kind": "fuzzy-smc"}),
    ("case1", 10, {"duration": 20.0, "controller.guidance.kind": "ilos"}),
]


def cli_sets(set_: dict) -> list:
    args = []
    for k, v in set_.items():
        args += ["--set", f"{k}={v}"]
    return args


@pytest.mark.parametrize("name,every,set_", CASES, ids=[f"{c[0]}-every{c[1]}" for c in CASES])
def test_trajectory_equals_cli_csv_bit_for_bit(cli, tmp_path, name, every, set_):
    out = tmp_path / "run"
    cli("run", name, "--out", str(out), "--every", str(every), "-q", *cli_sets(set_))
    header, cells = read_csv(out / "trajectory.csv")

    r = auvpf.run(name, every=every, set=set_)

    assert list(r.trajectory) == header
    for column in header:
        arr = r.trajectory[column]
        assert isinstance(arr, np.ndarray) and arr.dtype == np.float64 and arr.ndim == 1
        assert_same_bits(arr, floats(cells[column]), column)
    # numpy's own reader gives the same values (==, not allclose).
    table = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1, ndmin=2)
    for i, column in enumerate(header):
        assert (r.trajectory[column] == table[:, i]).all(), column

    summary = json.loads((out / "summary.json").read_text())
    assert r.summary == summary
    assert r.ok and r.status == "ok" and r.error is None
    assert r.scenario.to_toml() == (out / "scenario.toml").read_text()
    assert r.samples == r.scenario.samples


def test_a_diverging_run_is_a_failed_result_like_the_cli(cli, tmp_path):
    set_ = {"plant.scale.m11": 1e-12, "duration": 5.0}
    out = tmp_path / "diverge"
    cli("run", "uncertain", "--out", str(out), "-q", *cli_sets(set_), code=1)
    r = auvpf.run("uncertain", set=set_)
    assert r.status == "failed" and not r.ok
    assert r.summary == json.loads((out / "summary.json").read_text())
    assert "non-finite at t =" in r.error
    header, cells = read_csv(out / "trajectory.csv")
    for column in header:
        assert_same_bits(r.trajectory[column], floats(cells[column]), column)


def test_scalars_are_the_comparison_csv_metrics(cli, tmp_path):
    out = tmp_path / "cmp"
    cli("compare", "uncertain", "--controllers", "eso-ntd-backstepping", "--set", "duration=30",
        "--out", str(out))
    header, cells = read_csv(out / "comparison.csv")
    scalars = auvpf.run("uncertain", set={"duration": 30.0}).scalars()
    assert list(scalars) == header[2:]
    for name in header[2:]:
        assert_same_bits([scalars[name]], floats(cells[name]), name)


def test_to_pandas_holds_the_same_arrays():
    import pandas as pd  # installed by the test command: a missing pandas fails here

    r = auvpf.run("uncertain", set={"duration": 3.0})
    df = r.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert list(df.columns) == list(r.trajectory)
    assert len(df) == 301
    for c in df.columns:
        assert (df[c].to_numpy() == r.trajectory[c]).all()


def test_run_accepts_a_scenario_object_and_a_path(tmp_path):
    s = auvpf.Scenario("case1", set={"duration": 5.0})
    path = tmp_path / "mine.toml"
    s.write(path)
    by_object = auvpf.run(s, every=5)
    by_path = auvpf.run(path, every=5)
    by_str = auvpf.run(str(path), every=5)
    by_name = auvpf.run("case1", every=5, set={"duration": 5.0})
    for other in (by_path, by_str, by_name):
        assert other.summary == by_object.summary
        for c in by_object.trajectory:
            assert_same_bits(other.trajectory[c], by_object.trajectory[c], c)
    # `set` on a Scenario applies after its own overrides.
    longer = auvpf.run(s, set={"duration": 6.0})
    assert longer.samples == 6001


@pytest.mark.parametrize("every", [0, -3])
def test_every_must_be_positive(every):
    with pytest.raises(auvpf.ScenarioError, match=rf"^every: must be >= 1 \(got {every}\)$") as info:
        auvpf.run("uncertain", every=every)
    assert info.value.key == "every"


def test_arrays_are_independent_numpy_arrays():
    r = auvpf.run("uncertain", set={"duration": 1.0})
    t = r.trajectory["t"]
    assert t.flags["C_CONTIGUOUS"] and t.flags["WRITEABLE"]
    assert t[0] == 0.0 and t[-1] == 1.0 and len(t) == 101
    t[0] = 42.0  # writable and not shared with any other column
    assert r.trajectory["x"][0] == 2.0
