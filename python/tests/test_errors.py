"""Errors are Python exceptions carrying the key, with the CLI's messages; never a crash."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import auvpf

# (python set, the same assignments as the CLI's --set arguments, the key the error names)
BAD_SETS = [
    ({"controller.k5": 1.0}, ["controller.k5=1.0"], "controller.k5"),
    ({"vehicle.limits.F_q": "big"}, ['vehicle.limits.F_q="big"'], "vehicle.limits.F_q"),
    ({"duration": math.nan}, ["duration=nan"], "duration"),
    ({"controller.eso.omega1": 5000.0}, ["controller.eso.omega1=5000.0"], "controller.eso.omega1"),
    ({"path.kind": "spiral"}, ["path.kind=spiral"], "path.kind"),
    ({"plant.scale.m22": 0.0}, ["plant.scale.m22=0.0"], "plant.scale.m22"),
    ({"name": ".."}, ['name=".."'], "name"),
    ({"a..b": 1}, ["a..b=1"], "a..b"),
    ({"disturbance.kind": "eq53"}, ["disturbance.kind=eq53"], "disturbance.kind"),
    ({"controller.kind": "fuzy-smc"}, ["controller.kind=fuzy-smc"], "controller.kind"),
    ({"rk4_substeps": 10**9}, ["rk4_substeps=1000000000"], "rk4_substeps"),
    ({"duration.x": 1}, ["duration.x=1"], "duration"),
    ({"sample_time": -0.001}, ["sample_time=-0.001"], "sample_time"),
    (
        {"path.kind": "waypoints", "path.points": [[0.0, 5.0], [1.0]]},
        ["path.kind=waypoints", "path.points=[[0.0, 5.0], [1.0]]"],
        "path.points[1]",
    ),
    ({"vehicle.m33": -1.0}, ["vehicle.m33=-1.0"], "vehicle.m33"),
    # Only the selected controller's parameters are checked (issue 21): select fuzzy-smc.
    (
        {"controller.kind": "fuzzy-smc", "controller.smc.phi_q": 0.0},
        ["controller.kind=fuzzy-smc", "controller.smc.phi_q=0.0"],
        "controller.smc.phi_q",
    ),
]


def cli_sets(assignments):
    return [a for s in assignments for a in ("--set", s)]


@pytest.mark.parametrize("set_,assignments,key", BAD_SETS, ids=[c[2] for c in BAD_SETS])
def test_bad_sets_raise_scenario_error_naming_the_key_with_the_cli_message(
    cli, tmp_path, set_, assignments, key
):
    expected = cli.error("run", "uncertain", "--out", str(tmp_path / "x"), *cli_sets(assignments))
    assert not (tmp_path / "x").exists()
    for call in (
        lambda: auvpf.Scenario("uncertain", set=set_),
        lambda: auvpf.run("uncertain", set=set_),
        lambda: auvpf.Controller("uncertain", set=set_),
        lambda: auvpf.Scenario("uncertain", set=assignments),  # the CLI's own strings
    ):
        with pytest.raises(auvpf.ScenarioError) as info:
            call()
        e = info.value
        assert isinstance(e, ValueError)
        assert str(e) == expected
        assert e.key == key
        assert e.reason and e.reason in str(e)


def test_malformed_toml_and_unknown_names_have_no_key(cli, tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\n[controller\nk1 = 2\n')
    for arg in (str(bad), "uncertian", str(tmp_path / "missing.toml")):
        expected = cli.error("run", arg, "--out", str(tmp_path / "o"))
        with pytest.raises(auvpf.ScenarioError) as info:
            auvpf.Scenario(arg)
        assert str(info.value) == expected
        assert info.value.key is None
    syntax = cli.error("run", str(bad), "--out", str(tmp_path / "o"))
    assert str(bad) in syntax and "line 2" in syntax
    with pytest.raises(auvpf.ScenarioError, match="did you mean `uncertain`"):
        auvpf.run("uncertian")


def test_sweep_arguments_are_refused_like_the_cli(cli, tmp_path):
    cases = [
        (dict(vary={"plant.scale.m11": "uniform:2:1"}), ["--vary", "plant.scale.m11=uniform:2:1"],
         "plant.scale.m11"),
        (dict(vary=["controller.k9=uniform:0:1"]), ["--vary", "controller.k9=uniform:0:1"],
         "controller.k9"),
        (dict(vary={"disturbance.seed": "uniform:0:1e30"}),
         ["--vary", "disturbance.seed=uniform:0:1e30"], "disturbance.seed"),
        (dict(shard="3/2"), ["--shard", "3/2"], "shard"),
        (dict(shard=(0, 4)), ["--shard", "0/4"], "shard"),
        (dict(controllers="backstepping,fuzy-smc"), ["--controllers", "backstepping,fuzy-smc"],
         "controllers"),
        (dict(seed=2**63), ["--seed", str(2**63)], "seed"),
    ]
    for kwargs, args, key in cases:
        expected = cli.error("sweep", "uncertain", "--out", str(tmp_path / "s"), *args)
        with pytest.raises(auvpf.ScenarioError) as info:
            auvpf.sweep("uncertain", **kwargs)
        assert (str(info.value), info.value.key) == (expected, key), kwargs
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.sweep("uncertain", runs=0)
    assert info.value.key == "runs" and "must be >= 1" in str(info.value)
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.sweep("uncertain", threads=0)
    assert info.value.key == "threads"


def test_compare_controllers_are_checked_like_the_cli(cli, tmp_path):
    args = ["--controllers", "backstepping,backstepping"]
    expected = cli.error("compare", "uncertain", "--out", str(tmp_path / "c"), *args)
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.compare("uncertain", controllers=["backstepping", "backstepping"])
    assert str(info.value) == expected and info.value.key == "controllers"


def test_doubtful_values_warn_with_the_cli_text(cli, tmp_path):
    p = cli("run", "uncertain", "--set", "controller.k1=0.4", "--set", "duration=1",
            "--out", str(tmp_path / "w"), "-q")
    cli_warnings = [l[len("warning: "):] for l in p.stderr.splitlines() if l.startswith("warning: ")]
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        auvpf.run("uncertain", set={"controller.k1": 0.4, "duration": 1.0})
    ours = [str(w.message) for w in caught if issubclass(w.category, auvpf.ScenarioWarning)]
    assert ours == cli_warnings and len(ours) == 2
    # Attributed to the caller's line, not to the package's wrapper.
    assert all(w.filename == __file__ for w in caught)


def test_values_python_cannot_express_in_a_scenario_are_type_errors():
    with pytest.raises(TypeError, match="duration"):
        auvpf.Scenario("uncertain", set={"duration": object()})
    with pytest.raises(TypeError, match="not one string"):
        auvpf.Scenario("uncertain", set="duration=5")
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.Scenario("uncertain", set={"disturbance.seed": 2**70})
    assert info.value.key == "disturbance.seed"
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.Scenario("uncertain", set={"controller.k1=3": 1.0})
    assert info.value.key == "controller.k1=3"


def test_non_finite_measurements_never_crash_the_controller():
    c = auvpf.Controller("uncertain")
    assert c.step(math.nan, 11.0, 0.0, 1.5, 0.0, 0.0) == (0.0, 0.0)
    assert c.step(2.0, math.inf, 0.0, 1.5, 0.0, 0.0) == (0.0, 0.0)
    f_u, f_q = c.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    assert f_u == 596.25  # still the first sample: the bad ones left the state as it was


def test_runs_a_drawn_value_makes_invalid_are_failed_rows_not_exceptions(cli, tmp_path):
    vary = ["plant.scale.m11=uniform:-1:1"]
    out = tmp_path / "cli"
    cli("sweep", "uncertain", "--runs", "6", "--vary", vary[0], "--set", "duration=1",
        "--out", str(out), "-q")
    s = auvpf.sweep("uncertain", runs=6, vary=vary, set={"duration": 1.0})
    failed = [i for i, st in enumerate(s.runs["status"]) if st == "failed"]
    assert failed, "some m11 multipliers in [-1, 1] are <= 0"
    assert all("plant.scale.m11" in s.runs["error"][i] for i in failed)
    assert s.stats["failed"] == len(failed)
    lines = (out / "runs.csv").read_text().splitlines()[1:]
    assert [l.split(",")[3] or None for l in lines] == list(s.runs["error"])


def test_tables_too_large_for_memory_are_refused_before_running():
    """An allocation failing mid-run would abort the interpreter: refuse up front."""
    t0 = __import__("time").perf_counter()
    with pytest.raises(MemoryError, match="every >= "):
        auvpf.run("uncertain", every=1, set={"duration": 9e5})  # 9e8 samples x 40 columns
    with pytest.raises(MemoryError, match="shard="):
        auvpf.sweep("uncertain", runs=10**8, vary={"disturbance.seed": "seq:1"})
    assert __import__("time").perf_counter() - t0 < 5.0  # refused, not attempted


# Issue 30, item 4: every argument out of range is a ScenarioError naming the argument,
# as the CLI names its options (`every=0` was a plain ValueError, `seed=-1` and
# `every=2**70` OverflowErrors, `compare([])` a TypeError).
def _toml_scenario() -> auvpf.Scenario:
    return auvpf.Scenario.from_toml(auvpf.Scenario("uncertain").to_toml())


BAD_ARGUMENTS = [
    ("run every=0", lambda: auvpf.run("uncertain", every=0), "every"),
    ("run every=-3", lambda: auvpf.run("uncertain", every=-3), "every"),
    ("run every=2**70", lambda: auvpf.run("uncertain", every=2**70), "every"),
    ("compare every=0", lambda: auvpf.compare("uncertain", every=0), "every"),
    ("compare []", lambda: auvpf.compare([]), "scenarios"),
    ("sweep every=0", lambda: auvpf.sweep("uncertain", every=0), "every"),
    ("sweep runs=-1", lambda: auvpf.sweep("uncertain", runs=-1), "runs"),
    ("sweep runs=2**80", lambda: auvpf.sweep("uncertain", runs=2**80), "runs"),
    ("sweep seed=-1", lambda: auvpf.sweep("uncertain", seed=-1), "seed"),
    ("sweep seed=2**64", lambda: auvpf.sweep("uncertain", seed=2**64), "seed"),
    ("sweep threads=2**70", lambda: auvpf.sweep("uncertain", threads=2**70), "threads"),
    ("sweep resume", lambda: auvpf.sweep("uncertain", resume=True), "out"),
    ("sweep keep", lambda: auvpf.sweep("uncertain", keep_trajectories=True), "out"),
    ("sweep of a TOML string", lambda: auvpf.sweep(_toml_scenario()), "scenario"),
    ("reset nan", lambda: auvpf.Controller("uncertain").reset(math.nan), "omega0"),
    ("reset inf", lambda: auvpf.Controller("uncertain").reset(math.inf), "omega0"),
]


@pytest.mark.parametrize("name,call,key", BAD_ARGUMENTS, ids=[c[0] for c in BAD_ARGUMENTS])
def test_bad_arguments_raise_scenario_error_naming_the_argument(name, call, key):
    with pytest.raises(auvpf.ScenarioError) as info:
        call()
    e = info.value
    assert isinstance(e, ValueError)
    assert e.key == key, (name, e.key, str(e))
    # (A sweep's count is refused by the sweep plan, with the CLI's `--runs: …`.)
    assert str(e).startswith((f"{key}: ", f"--{key}: ")), str(e)
    assert e.reason and e.reason in str(e), str(e)


def test_every_zero_is_refused_as_the_cli_refuses_it(cli, tmp_path):
    # The CLI: "invalid value '0' for '--every <EVERY>': must be at least 1", exit 2.
    message = cli.error("run", "uncertain", "--every", "0", "--out", str(tmp_path / "x"))
    assert "--every" in message and "at least 1" in message
    with pytest.raises(auvpf.ScenarioError) as info:
        auvpf.run("uncertain", every=0)
    assert info.value.key == "every" and "must be >= 1 (got 0)" in str(info.value)


def test_whole_numbers_of_any_int_type_are_taken_and_other_types_stay_type_errors():
    r = auvpf.run("uncertain", every=np.int64(500), set={"duration": 1.0})
    assert len(r.trajectory["t"]) == 3  # t = 0, 0.5, 1 s
    assert len(auvpf.run("uncertain", every=True, set={"duration": 0.01}).trajectory["t"]) == 11
    for bad in (1.5, "10", None):
        with pytest.raises(TypeError):
            auvpf.run("uncertain", every=bad)
    # In range, the values behave as before.
    c = auvpf.Controller("uncertain")
    c.reset(5.0)
    c.reset()
