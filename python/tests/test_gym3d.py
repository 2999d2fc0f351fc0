"""auvpf.gym on 3-D scenarios (SPEC §17, the 6-DOF REMUS 100): PathFollowing-v0 with the
action (a_u, a_q, a_r) and the 19-entry observation OBSERVATION_3D.

The strong property, as in the vertical plane: with residual=True a zero action is
Controller 1's own 3-D run, so the environment's measurements, true states, true errors
and applied inputs equal `auvpf run`'s trajectory.csv (every sample, every bit) with the
seed's --set, on the ideal helix and on the lawnmower at sea. The reward is minus the
integral of the documented cost computed from that trajectory.csv's columns.
"""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import auvpf.gym as ag
from conftest import assert_same_bits, floats, read_csv
from test_gym import _episode

SHORT = {"duration": 0.5, "steady_after": 0.1}
STATES = ["x", "y", "z", "phi", "theta", "psi", "u", "v", "w", "p", "q", "r"]


def _cli_run(cli, tmp_path, scenario: str, seed: int, duration: str):
    out = tmp_path / scenario
    args = ["run", scenario, "--every", "1", "--out", str(out), "--set", f"duration={duration}",
            "--set", "controller.kind=eso-ntd-backstepping"]
    for s in ag.seed_overrides(seed):
        args += ["--set", s]
    cli(*args, code=0)
    header, cells = read_csv(out / "trajectory.csv")
    return {h: floats(cells[h]) for h in header}


def test_the_3d_layout_and_check_env_pass_without_a_warning():
    assert ag.OBSERVATION_3D[:12] == STATES
    assert ag.OBSERVATION_3D[12:] == ["x_e", "y_e", "z_e", "v_e", "v_e_tilde", "chi_e", "chi_e_tilde"]
    for residual in (False, True):
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            # As in the plane: only the unbounded observation space's warnings.
            warnings.filterwarnings("ignore", ".*Box observation space (minimum|maximum) value is")
            env = gymnasium.make("PathFollowing-v0", scenario="remus-lawnmower-sea",
                                 residual=residual, set=SHORT).unwrapped
            check_env(env, skip_render_check=False)
        assert env.three_d and env.observation_names == ag.OBSERVATION_3D
        assert env.observation_space.shape == (19,) and env.action_space.shape == (3,)
    env = ag.PathFollowingEnv("remus-helix", set=SHORT)
    # F̄_r = |N_uuδr| u_d² δ_r,max (SPEC §17: N_uuδr = −6.15, u_d = 1.5 m/s, δ_max = 15°).
    assert len(env.limits) == 3
    assert env.limits[2] == pytest.approx(6.15 * 1.5**2 * np.radians(15.0), rel=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # remus-tanh's k4 = 0.5 stability note
        plane = ag.PathFollowingEnv("remus-tanh", set=SHORT)
    assert not plane.three_d and plane.action_space.shape == (2,) and len(plane.limits) == 2


# The ideal helix and waypoints, the sea with a seed, and typical (seeded, noisy, delayed)
# sensors under a supervisor: the observation is then the *_meas columns, the errors the
# truth's.
@pytest.mark.parametrize("scenario,seed", [("remus-helix", 1), ("remus-mss-waypoints", 5),
                                           ("remus-lawnmower-sea", 424242),
                                           ("fault-remus3d-heading-dropout", 99)])
def test_a_zero_residual_is_the_cli_3d_run_of_the_same_seed_bit_for_bit(cli, tmp_path, scenario, seed):
    duration = "1.5"
    col = _cli_run(cli, tmp_path, scenario, seed, duration)
    env = ag.PathFollowingEnv(scenario, residual=True, set={"duration": float(duration)})
    obs, _ = env.reset(seed=seed)
    measured, truth, errors, applied = [obs[:12]], [env.truth()[0]], [env.truth()[1]], []
    truncated = False
    while not truncated:
        obs, _, terminated, truncated, _ = env.step(np.zeros(3))
        assert not terminated
        applied.append(env.inputs()[0])
        measured.append(obs[:12])
        truth.append(env.truth()[0])
        errors.append(env.truth()[1])
    n = len(col["t"])
    assert len(truth) == n, "one observation per sample, t = 0 … duration"
    for i, name in enumerate(STATES):
        assert_same_bits([s[i] for s in truth], col[name], f"{scenario}: {name}")
        meas = col.get(f"{name}_meas", col[name])  # ideal sensors: the state itself
        assert_same_bits([m[i] for m in measured], meas, f"{scenario}: {name}_meas")
    for i, name in enumerate(["x_e", "y_e", "z_e"]):
        assert_same_bits([e[i] for e in errors], col[name], f"{scenario}: {name}")
    # The last sample is observed, never commanded: the inputs of samples 0 … n-2.
    for i, name in enumerate(["F_u", "F_q", "F_r"]):
        assert_same_bits([a[i] for a in applied], col[name][:-1], f"{scenario}: {name}")
    assert np.abs(col["F_r"]).max() > 0, "the rudder works"
    if "x_meas" in col:
        assert not np.array_equal(col["psi_meas"], col["psi"]), "the sensors are not ideal"


def test_the_reward_is_minus_the_integral_of_the_cost_of_the_trajectory(cli, tmp_path):
    seed, duration, repeat = 7, "1.2", 10
    col = _cli_run(cli, tmp_path, "remus-lawnmower-sea", seed, duration)
    w = {"z_e": 2.0, "F_u": 0.3, "F_q": 0.7, "F_r": 0.5, "failure": 50.0}
    env = ag.PathFollowingEnv("remus-lawnmower-sea", residual=True, action_repeat=repeat,
                              reward_weights=w, set={"duration": float(duration)})
    env.reset(seed=seed)
    rewards = []
    while True:
        _, r, terminated, truncated, _ = env.step(np.zeros(3))
        rewards.append(r)
        assert not terminated
        if truncated:
            break
    f_u, f_q, f_r = env.limits
    T = env.sample_time
    # Sample k's cost: the inputs applied at k, the true cross-track distance at k + 1.
    cross = np.sqrt(col["y_e"] ** 2 + col["z_e"] ** 2)[1:]
    effort = (w["F_u"] * (col["F_u"] / f_u) ** 2 + w["F_q"] * (col["F_q"] / f_q) ** 2
              + w["F_r"] * (col["F_r"] / f_r) ** 2)[:-1]
    cost = T * (w["z_e"] * cross + effort)
    assert len(cost) == env.transitions == repeat * len(rewards)
    per_step = -cost.reshape(len(rewards), repeat).sum(axis=1)
    np.testing.assert_allclose(rewards, per_step, rtol=1e-13, atol=0)
    assert sum(rewards) == pytest.approx(-cost.sum(), rel=1e-12)
    assert (w["F_r"] * (col["F_r"] / f_r) ** 2).sum() > 0, "the rudder term counts"


def test_actions_are_clipped_to_the_box():
    kw = dict(set=SHORT, reward_weights={"F_u": 0.1, "F_q": 0.1, "F_r": 0.1})
    a, b = ag.PathFollowingEnv("remus-helix", **kw), ag.PathFollowingEnv("remus-helix", **kw)
    a.reset(seed=3)
    b.reset(seed=3)
    for _ in range(20):
        got = a.step(np.array([3.0, -7.0, 2.5]))
        want = b.step(np.array([1.0, -1.0, 1.0]))
        assert_same_bits(got[0], want[0], "observation")
        assert got[1] == want[1] and got[2:4] == want[2:4]
    demanded = a.inputs()[1]
    assert demanded == (a.limits[0], -a.limits[1], a.limits[2])
    # The rudder's angle limit bounds what is applied at the speed of the moment.
    assert 0 < abs(a.inputs()[0][2]) < 1.5 * a.limits[2]


def test_a_seeded_3d_reset_reproduces_the_episode_and_another_seed_differs():
    env = ag.PathFollowingEnv("remus-lawnmower-sea", residual=True, set=SHORT, action_repeat=5)
    actions = np.random.default_rng(0).uniform(-1, 1, (200, 3))
    a, b = _episode(env, 11, actions), _episode(env, 11, actions)
    assert_same_bits(a, b, "same seed")
    c = _episode(env, 12, actions)
    assert a.shape == c.shape and not np.array_equal(a, c), "the seed reaches the waves"


def test_the_pitch_limit_terminates_a_3d_episode():
    # Full thrust and pitch torque 100 m deep: |θ| passes 80° (SPEC §17), `diverged`.
    env = ag.PathFollowingEnv("remus-helix", set={"initial.z": 100.0, "duration": 60.0},
                              action_repeat=100)
    env.reset(seed=0)
    while True:
        obs, r, terminated, truncated, info = env.step(np.array([1.0, -1.0, 0.0]))
        if terminated or truncated:
            break
    assert terminated and not truncated and info["status"] == "diverged", info
    assert r <= -100.0 and np.isfinite(obs).all() and info["t"] < 60.0
    assert abs(env.truth()[0][4]) <= np.radians(80.0)


@pytest.mark.parametrize("threads", [1, 2])
def test_the_3d_vector_env_equals_sync_vector_env_over_single_envs(threads):
    n = 3
    kw = dict(residual=True, action_repeat=10, set={"duration": 0.3, "steady_after": 0.1})
    vec = ag.PathFollowingVecEnv(n, "remus-lawnmower-sea", threads=threads, **kw)
    ref = gymnasium.vector.SyncVectorEnv([lambda: ag.PathFollowingEnv("remus-lawnmower-sea", **kw)] * n)
    assert vec.observation_space == ref.observation_space
    assert vec.action_space == ref.action_space and vec.single_action_space.shape == (3,)
    o1, _ = vec.reset(seed=100)
    o2, _ = ref.reset(seed=100)
    assert_same_bits(o1, o2, "reset")
    rng = np.random.default_rng(1)
    resets = 0
    for step in range(70):  # 30 steps per episode: two autoresets per copy
        a = rng.uniform(-1.2, 1.2, (n, 3))
        got, want = vec.step(a), ref.step(a)
        for g, w, what in zip(got[:4], want[:4], ["obs", "reward", "terminated", "truncated"]):
            assert_same_bits(np.asarray(g, float), np.asarray(w, float), f"step {step}: {what}")
        resets += int(got[3].sum())
    assert resets >= 2 * n


def test_bad_3d_input_is_refused_naming_what():
    env = ag.PathFollowingEnv("remus-helix", set=SHORT)
    env.reset(seed=0)
    with pytest.raises(ValueError):
        env.step(np.zeros(2))  # the Python side's reshape to the 3 entries
    with pytest.raises(ValueError, match="3 entries"):
        env._env.step(np.zeros(2))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([0.0, 0.0, np.nan]))
    vec = ag.PathFollowingVecEnv(2, "remus-helix", set=SHORT)
    vec.reset(seed=0)
    with pytest.raises(ValueError, match=r"shape \(2, 3\)"):
        vec._vec.step(np.zeros((2, 2)), np.zeros(2, dtype=bool), np.zeros(2, dtype=np.uint64))
    with pytest.raises(ValueError, match="environment 1"):
        vec.step(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, np.inf]]))
