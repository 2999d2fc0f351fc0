"""auvpf.gym: the Gymnasium environment PathFollowing-v0 and its vector version.

The strong property: with residual=True a zero action is Controller 1's own run, so the
environment's measurements, true states and applied inputs equal `auvpf run`'s
trajectory.csv (every sample, every bit) with the seed's --set. The vector environment
equals gymnasium's own SyncVectorEnv over single environments, autoresets included.
"""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import auvpf
import auvpf.gym as ag
from conftest import assert_same_bits, floats, read_csv

SHORT = {"duration": 0.5, "steady_after": 0.1}


def test_check_env_passes_without_a_warning():
    for residual in (False, True):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            # The only ones allowed: the observation is unbounded (x grows along the
            # path; a finite bound would be a made-up number).
            warnings.filterwarnings("ignore", ".*Box observation space (minimum|maximum) value is")
            env = gymnasium.make("PathFollowing-v0", scenario="ocean", residual=residual,
                                 set=SHORT).unwrapped
            check_env(env, skip_render_check=False)
    made = gymnasium.make("PathFollowing-v0", scenario="uncertain", set=SHORT)
    assert isinstance(made.unwrapped, ag.PathFollowingEnv)
    obs, info = made.reset(seed=3)
    assert made.observation_space.contains(obs) and info["seed"] == 3


def _episode(env: ag.PathFollowingEnv, seed: int, actions: np.ndarray):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(np.append(obs, [r, term, trunc]))
        if term or trunc:
            break
    return np.concatenate(out)


def test_a_seeded_reset_reproduces_the_episode_and_another_seed_differs():
    env = ag.PathFollowingEnv("ocean", residual=True, set=SHORT, action_repeat=5)
    actions = np.random.default_rng(0).uniform(-1, 1, (200, 2))
    a, b = _episode(env, 11, actions), _episode(env, 11, actions)
    assert_same_bits(a, b, "same seed")
    c = _episode(env, 12, actions)
    assert a.shape == c.shape and not np.array_equal(a, c), "the seed reaches the sensors"
    # reset() without a seed continues from the seeded generator: reproducible too.
    e1, e2 = (ag.PathFollowingEnv("ocean-sensors", set=SHORT) for _ in range(2))
    for e in (e1, e2):
        e.reset(seed=5)
        e.reset()
    assert e1.seed_used == e2.seed_used and e1.seed_used != 5


@pytest.mark.parametrize("scenario", ["ocean", "case2"])
def test_a_zero_residual_is_the_cli_run_of_the_same_seed_bit_for_bit(cli, tmp_path, scenario):
    seed = 424242
    duration = "1.5"
    out = tmp_path / scenario
    args = ["run", scenario, "--every", "1", "--out", str(out), "--set", f"duration={duration}",
            "--set", "controller.kind=eso-ntd-backstepping"]
    for s in ag.seed_overrides(seed):
        args += ["--set", s]
    cli(*args, code=0)
    header, cells = read_csv(out / "trajectory.csv")
    col = {h: floats(cells[h]) for h in header}

    env = ag.PathFollowingEnv(scenario, residual=True, set={"duration": float(duration)})
    obs, _ = env.reset(seed=seed)
    measured, truth, applied = [obs[:6]], [env.truth()[0]], []
    z_e = [env.truth()[1][1]]
    truncated = False
    while not truncated:
        obs, _, terminated, truncated, _ = env.step(np.zeros(2))
        assert not terminated
        applied.append(env.inputs()[0])
        measured.append(obs[:6])
        truth.append(env.truth()[0])
        z_e.append(env.truth()[1][1])
    n = len(col["t"])
    assert len(truth) == n, "one observation per sample, t = 0 … duration"
    names = ["x", "z", "theta", "u", "w", "q"]
    for i, name in enumerate(names):
        assert_same_bits([s[i] for s in truth], col[name], f"{scenario}: {name}")
        meas = col.get(f"{name}_meas", col[name])  # ideal sensors: the state itself
        assert_same_bits([m[i] for m in measured], meas, f"{scenario}: {name}_meas")
    assert_same_bits(z_e, col["z_e"], f"{scenario}: z_e")
    # The last sample is observed, never commanded: the inputs of samples 0 … n-2.
    assert_same_bits([a[0] for a in applied], col["F_u"][:-1], f"{scenario}: F_u")
    assert_same_bits([a[1] for a in applied], col["F_q"][:-1], f"{scenario}: F_q")


def test_the_reward_is_the_documented_cost():
    w = {"z_e": 2.0, "F_u": 0.3, "F_q": 0.7, "failure": 50.0}
    env = ag.PathFollowingEnv("uncertain", set=SHORT, reward_weights=w)
    env.reset(seed=1)
    _, r, *_ = env.step(np.array([0.5, -0.25]))
    (f_u, f_q), _ = env.inputs()
    assert (f_u, f_q) == (0.5 * env.limits[0], -0.25 * env.limits[1])
    z_e = env.truth()[1][1]
    expected = -env.sample_time * (2.0 * abs(z_e) + 0.3 * 0.25 + 0.7 * 0.0625)
    assert r == pytest.approx(expected, rel=1e-15, abs=0)
    # Over r samples the step's reward is the sum of its samples' (actions clipped).
    one = ag.PathFollowingEnv("uncertain", set=SHORT, reward_weights=w)
    rep = ag.PathFollowingEnv("uncertain", set=SHORT, reward_weights=w, action_repeat=4)
    one.reset(seed=1)
    rep.reset(seed=1)
    steps = [one.step(np.array([3.0, -0.1])) for _ in range(4)]
    obs_rep, r_rep, *_ = rep.step(np.array([1.0, -0.1]))
    assert r_rep == pytest.approx(sum(s[1] for s in steps), rel=1e-14)
    assert_same_bits(obs_rep, steps[-1][0], "four samples later")


def test_a_unit_action_is_what_the_remus_can_apply():
    # F̄ is the propeller's thrust at n_max and the stern plane's torque at δ_max and u_d
    # (SPEC §10's K_T, M_uuδ and REMUS 100 actuator limits), not the 2000 N, 2000 N·m
    # clip of vehicle.limits, which the allocation saturates far below.
    n_max = 2500.0 * 2.0 * np.pi / 60.0
    f_u_bar = 1.5698e-4 * n_max**2
    f_q_bar = 6.15 * 1.5**2 * np.radians(15.0)
    env = ag.PathFollowingEnv("remus-tanh", set={"duration": 5.0})
    assert env.limits == pytest.approx((f_u_bar, f_q_bar), rel=1e-12)
    assert ag.PathFollowingEnv("uncertain", set=SHORT).limits == (2000.0, 2000.0)
    hold = round(3.0 / env.sample_time)

    def held(a: float) -> "tuple[tuple[float, ...], tuple[float, ...], float]":
        rep = ag.PathFollowingEnv("remus-tanh", set={"duration": 5.0}, action_repeat=hold)
        rep.reset(seed=1)
        rep.step(np.array([a, -a]))
        applied, demanded = rep.inputs()
        assert demanded == (a * env.limits[0], -a * env.limits[1])
        return applied, demanded, rep.truth()[0][3]

    # Held for 3 s, propeller and plane have reached a part action's demand: none of it is
    # lost to saturation (with the 2000 N, 2000 N·m scale both saturated at any |a| > 1 %).
    for a in (0.25, 0.5):
        applied, demanded, _ = held(a)
        assert applied == pytest.approx(demanded, rel=1e-3), (a, applied, demanded)
    # A unit action is the full propeller and the full plane, whose torque at the speed
    # reached, u, is |M_uuδ| u² δ_max (F̄_q is it at u_d).
    applied, _, u = held(1.0)
    assert applied[0] == pytest.approx(f_u_bar, rel=1e-3)
    assert applied[1] == pytest.approx(-6.15 * u**2 * np.radians(15.0), rel=1e-3)


def test_truncation_at_the_duration_with_action_repeat():
    env = ag.PathFollowingEnv("uncertain", set={"duration": 0.05}, action_repeat=7)
    assert env.transitions == 50
    env.reset(seed=0)
    flags = [env.step(np.zeros(2))[2:4] for _ in range(8)]
    assert flags[:-1] == [(False, False)] * 7 and flags[-1] == (False, True)
    assert env.step(np.zeros(2))[4]["t"] == pytest.approx(0.05)


def test_a_diverging_scenario_terminates_with_the_penalty():
    env = ag.PathFollowingEnv("uncertain", residual=True,
                              set={"plant.scale.m11": 1e-12, "duration": 5.0})
    env.reset(seed=0)
    for k in range(10):
        obs, r, terminated, truncated, info = env.step(np.zeros(2))
        if terminated:
            break
    assert terminated and not truncated and info["status"] == "diverged", info
    assert r <= -100.0 and np.isfinite(obs).all() and k < 5
    # ocean-waves surfaces on purpose at t = 107.17 s (the CLI's exit 1): terminated.
    env = ag.PathFollowingEnv("ocean-waves", residual=True, action_repeat=1000)
    env.reset(seed=1)
    while True:
        _, _, terminated, truncated, info = env.step(np.zeros(2))
        if terminated or truncated:
            break
    assert terminated and info["status"] == "surfaced", info


def test_a_supervisor_abort_terminates_the_episode():
    # The depth cell falls silent; the scenario's supervisor aborts (SPEC §16).
    env = ag.PathFollowingEnv("fault-remus-sensor-dropout", residual=True, action_repeat=100)
    env.reset(seed=1)
    while True:
        _, r, terminated, truncated, info = env.step(np.zeros(2))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["status"] == "aborted", info
    duration = auvpf.Scenario("fault-remus-sensor-dropout").duration
    assert info["t"] < duration and r <= -100.0, info


@pytest.mark.parametrize("threads", [1, 2])
def test_the_vector_env_equals_sync_vector_env_over_single_envs(threads):
    n = 5
    kw = dict(residual=True, action_repeat=10, set={"duration": 0.3, "steady_after": 0.1})
    vec = ag.PathFollowingVecEnv(n, "ocean", threads=threads, **kw)
    ref = gymnasium.vector.SyncVectorEnv([lambda: ag.PathFollowingEnv("ocean", **kw)] * n)
    assert vec.observation_space == ref.observation_space
    assert vec.action_space == ref.action_space
    o1, _ = vec.reset(seed=100)
    o2, _ = ref.reset(seed=100)
    assert_same_bits(o1, o2, "reset")
    rng = np.random.default_rng(1)
    resets = 0
    for step in range(100):  # 30 steps per episode: three autoresets per copy
        a = rng.uniform(-1.2, 1.2, (n, 2))
        got, want = vec.step(a), ref.step(a)
        for g, w, what in zip(got[:4], want[:4], ["obs", "reward", "terminated", "truncated"]):
            assert_same_bits(np.asarray(g, float), np.asarray(w, float), f"step {step}: {what}")
        resets += int(got[3].sum())
    assert resets >= 3 * n


def test_make_vec_uses_the_rust_vector_env():
    v = gymnasium.make_vec("PathFollowing-v0", num_envs=3, vectorization_mode="vector_entry_point",
                           scenario="uncertain", set=SHORT)
    assert isinstance(v.unwrapped, ag.PathFollowingVecEnv)
    obs, _ = v.reset(seed=0)
    assert obs.shape == (3, len(ag.OBSERVATION)) and ag.OBSERVATION[7] == "z_e"


def test_bad_input_is_refused_naming_what():
    env = ag.PathFollowingEnv("uncertain", set=SHORT)
    with pytest.raises(ValueError, match="call reset"):
        env.step(np.zeros(2))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="seed"):
        env.reset(seed=2**63)
    with pytest.raises(ValueError, match="unknown reward weight 'z'"):
        ag.PathFollowingEnv("uncertain", reward_weights={"z": 1.0})
    with pytest.raises(ValueError, match="action_repeat"):
        ag.PathFollowingEnv("uncertain", action_repeat=0)
    with pytest.raises(auvpf.ScenarioError) as e:
        ag.PathFollowingEnv("uncertain", set={"controller.eso.omega1": -1.0})
    assert e.value.key == "controller.eso.omega1"
    vec = ag.PathFollowingVecEnv(2, "uncertain", set=SHORT)
    with pytest.raises(ValueError, match="never reset"):
        vec.step(np.zeros((2, 2)))
    vec.reset(seed=0)
    with pytest.raises(ValueError, match="environment 1"):
        vec.step(np.array([[0.0, 0.0], [np.inf, 0.0]]))


def test_the_module_doc_example_runs():
    import doctest

    result = doctest.testmod(ag)
    assert result.attempted >= 3 and result.failed == 0, result
