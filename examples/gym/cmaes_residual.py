#!/usr/bin/env python3
"""Improves a linear residual policy on top of Controller 1 with CMA-ES (numpy only),
on training seeds, and evaluates it against Controller 1 alone on unseen seeds.

    pip install './python[gym]'
    python examples/gym/cmaes_residual.py [SCENARIO]   # 30-60 s on 2 cores (ocean: ~1 min)

The environment is ``PathFollowing-v0`` with ``residual=True``: the policy's action, in
[-1, 1]², is an offset of ``RESIDUAL_SCALE`` × the limits on Controller 1's (F_u, F_q)
demand, held for ``REPEAT`` samples (a 50 Hz policy over the 1 kHz controller). The
policy is linear in a few features of the observation (the guidance errors and body
rates, scaled to O(1)) with a bias: a = clip(W·φ), W of shape 2 × 7, W = 0 being
Controller 1 itself. CMA-ES (Hansen's (μ/μ_w, λ)-CMA-ES with rank-one and rank-μ
updates) maximises the mean return over ``TRAIN_SEEDS``; every candidate of a
generation runs in one ``PathFollowingVecEnv`` (λ × seeds copies stepped in Rust).

The test: the best mean W against W = 0 on ``TEST_SEEDS`` never used in training, by
the return (the environment's documented reward) and by the mean true |z_e| (m), with
the per-seed differences' mean and standard error. The printed table is the README's.
"""

from __future__ import annotations

import sys
import time
from typing import Dict, List, Tuple

import numpy as np

import auvpf
import auvpf.gym as ag

# The uncertain plant in a 0.3 m/s head current with seeded Gauss-Markov gusts; any
# scenario name or TOML path as the first argument (`ocean` adds waves, sensors, lags).
SCENARIO = sys.argv[1] if len(sys.argv) > 1 else "ocean-current"
SET = {"duration": 40.0, "steady_after": 10.0}
REPEAT = 20  # samples per action: 50 Hz at T = 1 ms
RESIDUAL_SCALE = 0.1
TRAIN_SEEDS = list(range(1, 7))
TEST_SEEDS = list(range(1001, 1025))
GENERATIONS = 20
POPULATION = 12
SIGMA0 = 0.3
FEATURES = ["z_e", "v_e_tilde", "x_e", "u_err", "w", "q", "bias"]

U_D = float(auvpf.Scenario(SCENARIO)["controller.u_d"])
OBS = {name: i for i, name in enumerate(ag.OBSERVATION)}
# Scales that make each feature O(1) in this scenario (m, rad, m, m/s, m/s, rad/s).
SCALE = np.array([1.0, 0.1, 1.0, 0.1, 0.1, 0.05, 1.0])


def features(obs: np.ndarray) -> np.ndarray:
    """φ(obs) for a batch of observations (N × 10 → N × 7)."""
    f = np.stack(
        [
            obs[:, OBS["z_e"]],
            obs[:, OBS["v_e_tilde"]],
            obs[:, OBS["x_e"]],
            obs[:, OBS["u"]] - U_D,
            obs[:, OBS["w"]],
            obs[:, OBS["q"]],
            np.ones(len(obs)),
        ],
        axis=1,
    )
    return f / SCALE


def rollout(
    policies: np.ndarray, seeds: List[int], weights: Dict[str, float]
) -> Tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """One episode per (policy, seed), all in one vector env: the returns, the part of
    them after t = steady_after, the time each episode ended (s) and whether it
    terminated (surfaced or diverged), each an array of shape policies × seeds."""
    n_pol = len(policies)
    lanes = [(p, s) for p in range(n_pol) for s in seeds]
    vec = ag.PathFollowingVecEnv(
        len(lanes), SCENARIO, residual=True, residual_scale=RESIDUAL_SCALE,
        action_repeat=REPEAT, reward_weights=weights, set=SET,
    )
    obs, _ = vec.reset(seed=[s for _, s in lanes])
    w = policies[[p for p, _ in lanes]]  # lanes × 2 × 7
    total = np.zeros(len(lanes))
    late = np.zeros(len(lanes))
    t_end = np.zeros(len(lanes))
    failed = np.zeros(len(lanes), dtype=bool)
    done = np.zeros(len(lanes), dtype=bool)
    while not done.all():
        a = np.clip(np.einsum("nij,nj->ni", w, features(obs)), -1.0, 1.0)
        obs, r, term, trunc, info = vec.step(a)
        live = ~done
        total += np.where(live, r, 0.0)
        late += np.where(live & (info["t"] > SET["steady_after"]), r, 0.0)
        ended = live & (term | trunc)
        t_end[ended] = info["t"][ended]
        failed |= ended & term
        done |= ended
    shape = (n_pol, len(seeds))
    return total.reshape(shape), late.reshape(shape), t_end.reshape(shape), failed.reshape(shape)


def cma_es(f, x0: np.ndarray, sigma: float, lam: int, generations: int, rng) -> Tuple[np.ndarray, List[float]]:
    """Minimises f (vectorised over a population) from x0; returns the final mean and
    the best value of each generation."""
    n = len(x0)
    mu = lam // 2
    wts = np.log(mu + 0.5) - np.log(np.arange(1, mu + 1))
    wts /= wts.sum()
    mueff = 1.0 / np.sum(wts**2)
    cc = (4 + mueff / n) / (n + 4 + 2 * mueff / n)
    cs = (mueff + 2) / (n + mueff + 5)
    c1 = 2 / ((n + 1.3) ** 2 + mueff)
    cmu = min(1 - c1, 2 * (mueff - 2 + 1 / mueff) / ((n + 2) ** 2 + mueff))
    damps = 1 + 2 * max(0.0, np.sqrt((mueff - 1) / (n + 1)) - 1) + cs
    chi_n = np.sqrt(n) * (1 - 1 / (4 * n) + 1 / (21 * n**2))
    mean, pc, ps, C = x0.copy(), np.zeros(n), np.zeros(n), np.eye(n)
    history = []
    for g in range(generations):
        eigval, B = np.linalg.eigh(C)
        D = np.sqrt(np.maximum(eigval, 1e-20))
        z = rng.standard_normal((lam, n))
        y = z @ (B * D).T
        x = mean + sigma * y
        values = f(x)
        order = np.argsort(values)
        history.append(float(values[order[0]]))
        y_sel = y[order[:mu]]
        y_w = wts @ y_sel
        mean = mean + sigma * y_w
        c_inv_sqrt = B @ np.diag(1 / D) @ B.T
        ps = (1 - cs) * ps + np.sqrt(cs * (2 - cs) * mueff) * (c_inv_sqrt @ y_w)
        hsig = np.linalg.norm(ps) / np.sqrt(1 - (1 - cs) ** (2 * (g + 1))) / chi_n < 1.4 + 2 / (n + 1)
        pc = (1 - cc) * pc + hsig * np.sqrt(cc * (2 - cc) * mueff) * y_w
        C = ((1 - c1 - cmu) * C + c1 * (np.outer(pc, pc) + (1 - hsig) * cc * (2 - cc) * C)
             + cmu * (y_sel.T * wts) @ y_sel)
        sigma *= np.exp((cs / damps) * (np.linalg.norm(ps) / chi_n - 1))
        print(f"generation {g + 1:2d}: best mean return {-values[order[0]]:.4f}, sigma {sigma:.3f}",
              file=sys.stderr, flush=True)
    return mean, history


def main() -> None:
    t0 = time.perf_counter()
    rng = np.random.default_rng(2026)
    dim = 2 * len(FEATURES)

    def objective(x: np.ndarray) -> np.ndarray:
        returns, _, _, _ = rollout(x.reshape(-1, 2, len(FEATURES)), TRAIN_SEEDS, ag.DEFAULT_WEIGHTS)
        return -returns.mean(axis=1)

    base_train = -objective(np.zeros((1, dim)))[0]
    mean, _ = cma_es(objective, np.zeros(dim), SIGMA0, POPULATION, GENERATIONS, rng)
    train = -objective(mean[None])[0]
    trained = mean.reshape(2, len(FEATURES))

    pols = np.stack([np.zeros((2, len(FEATURES))), trained])
    ret, _, _, failed = rollout(pols, TEST_SEEDS, ag.DEFAULT_WEIGHTS)
    only_z = {"z_e": 1.0, "F_u": 0.0, "F_q": 0.0, "failure": 0.0}
    iae, iae_late, t_end, _ = rollout(pols, TEST_SEEDS, only_z)
    mean_abs_z = -iae / t_end  # over the time each run lasted
    late_span = np.maximum(t_end - SET["steady_after"], 1e-9)
    mean_abs_z_late = -iae_late / late_span
    elapsed = time.perf_counter() - t0

    def row(name: str, v: np.ndarray, higher_is_better: bool) -> str:
        d = v[1] - v[0]
        se = d.std(ddof=1) / np.sqrt(len(d))
        improved = int(((d > 0) if higher_is_better else (d < 0)).sum())
        return (f"| {name} | {v[0].mean():.4f} | {v[1].mean():.4f} | {d.mean():+.4f} ± {se:.4f} "
                f"| {improved}/{len(d)} |")

    print(f"Scenario `{SCENARIO}` ({SET['duration']:g} s), residual scale {RESIDUAL_SCALE}, "
          f"action repeat {REPEAT}; CMA-ES λ = {POPULATION}, {GENERATIONS} generations on "
          f"training seeds {TRAIN_SEEDS}; tested on {len(TEST_SEEDS)} unseen seeds "
          f"{TEST_SEEDS[0]}–{TEST_SEEDS[-1]}; {elapsed:.0f} s.\n")
    print(f"Mean training return: Controller 1 {base_train:.4f}, with the residual {train:.4f}.\n")
    print("| unseen seeds | Controller 1 | + linear residual | difference (mean ± s.e.) | seeds improved |")
    print("|---|---|---|---|---|")
    print(row("return (higher is better)", ret, True))
    print(row("mean true abs(z_e) over the run, m (lower is better)", mean_abs_z, False))
    print(row(f"the same for t > {SET['steady_after']:g} s, m (lower is better)", mean_abs_z_late, False))
    print(row("time before surfacing or the end, s (higher is better)", t_end, True))
    print(f"\nRuns that surfaced or diverged: Controller 1 {int(failed[0].sum())}/{len(TEST_SEEDS)}, "
          f"with the residual {int(failed[1].sum())}/{len(TEST_SEEDS)}.")
    print("\nW (rows F_u, F_q; columns " + ", ".join(FEATURES) + "):\n")
    print("```")
    print(np.array2string(trained, precision=3, suppress_small=True))
    print("```")


if __name__ == "__main__":
    main()
