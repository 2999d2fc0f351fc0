#!/usr/bin/env python3
"""Throughput of the Gymnasium environment PathFollowing-v0: environment steps per second
of one PathFollowingEnv stepped from Python, against PathFollowingVecEnv stepping N = 8
and 64 copies in Rust (GIL released; one thread, and rayon on every core), and against
the simulator's own run loop (``auvpf.run``'s Rust part alone, no Python per sample).

    pip install './python[gym]'
    python docs/gym-throughput.py          # about a minute; prints the README's table

One step is one sample (T = 1 ms; action_repeat = 1 unless said, else samples are
counted) of scenario `uncertain` (calm sea,
ideal sensors) and `ocean` (current, waves, typical sensors, actuator lags), with
residual = True and random actions drawn beforehand. Each figure is the median of 5
repeats of a fixed number of steps: steps per second of wall time, and per second of the
process's CPU time (all its threads), which a busy machine changes less.

    python docs/gym-throughput.py --only single|vec64

does 128 000 steps of `ocean` and exits (one env; or 2000 steps of N = 64): a whole
process to time, alternating the two, for the README's A/B line.
"""

from __future__ import annotations

import os
import platform
import statistics
import sys
import time
from typing import Optional, Tuple

import numpy as np

import auvpf
import auvpf.gym as ag
from auvpf import _native

REPEATS = 5


def single(scenario: str, steps: int) -> Tuple[float, float]:
    env = ag.PathFollowingEnv(scenario, residual=True)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, 2))
    walls, cpus = [], []
    for _ in range(REPEATS):
        env.reset(seed=1)
        t0, c0 = time.perf_counter(), time.process_time()
        for a in actions:
            env.step(a)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    return steps / statistics.median(walls), steps / statistics.median(cpus)


def vector(scenario: str, n: int, steps: int, threads: Optional[int], repeat: int = 1) -> Tuple[float, float]:
    vec = ag.PathFollowingVecEnv(n, scenario, residual=True, threads=threads, action_repeat=repeat)
    actions = np.random.default_rng(0).uniform(-1, 1, (steps, n, 2))
    walls, cpus = [], []
    for _ in range(REPEATS):
        vec.reset(seed=1)
        t0, c0 = time.perf_counter(), time.process_time()
        for a in actions:
            vec.step(a)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    work = n * steps * repeat
    return work / statistics.median(walls), work / statistics.median(cpus)


def rust_loop(scenario: str) -> Tuple[float, float]:
    s = auvpf.Scenario(scenario, set={"duration": 20.0, "steady_after": 10.0})
    c0 = time.process_time()
    seconds = _native._rust_reference_seconds(s, every=1000, repeats=REPEATS)
    cpu = (time.process_time() - c0) / REPEATS
    return s.samples / statistics.median(seconds), s.samples / cpu


def cpu() -> str:
    try:
        with open("/proc/cpuinfo", encoding="utf-8") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def fixed_work(kind: str) -> None:
    """128 000 steps of `ocean` and nothing else, for a whole-process A/B timing:
    `single` (one env, from Python) or `vec64` (N = 64, 2000 steps, one thread)."""
    if kind == "single":
        env = ag.PathFollowingEnv("ocean", residual=True)
        env.reset(seed=1)
        zero = np.zeros(2)
        for _ in range(128_000):
            env.step(zero)
    else:
        vec = ag.PathFollowingVecEnv(64, "ocean", residual=True, threads=1)
        vec.reset(seed=1)
        zeros = np.zeros((64, 2))
        for _ in range(2_000):
            vec.step(zeros)


def main() -> None:
    if len(sys.argv) == 3 and sys.argv[1] == "--only":
        return fixed_work(sys.argv[2])
    cores = os.cpu_count()
    print(f"{cpu()}, {cores} logical CPUs, {platform.system()} {platform.release()}, "
          f"Python {platform.python_version()}, auvpf {auvpf.__version__}; load average "
          f"{os.getloadavg()[0]:.1f} at the start (the cores are shared).\n")
    print("| 1 step = 1 sample of 1 ms | uncertain: steps/s | per CPU-second | ocean: steps/s | per CPU-second |")
    print("|---|---|---|---|---|")
    rows = [
        ("PathFollowingEnv, stepped from Python", lambda s: single(s, 20_000)),
        ("PathFollowingVecEnv N = 8, one thread", lambda s: vector(s, 8, 4_000, 1)),
        (f"PathFollowingVecEnv N = 8, rayon ({cores} threads)", lambda s: vector(s, 8, 4_000, None)),
        ("PathFollowingVecEnv N = 64, one thread", lambda s: vector(s, 64, 1_000, 1)),
        (f"PathFollowingVecEnv N = 64, rayon ({cores} threads)", lambda s: vector(s, 64, 1_000, None)),
        ("PathFollowingVecEnv N = 64, action_repeat = 10, one thread", lambda s: vector(s, 64, 200, 1, 10)),
        (f"PathFollowingVecEnv N = 64, action_repeat = 10, rayon ({cores} threads)",
         lambda s: vector(s, 64, 200, None, 10)),
        ("the simulator's own run loop (auvpf.run in Rust, no Python)", rust_loop),
    ]
    for name, f in rows:
        (a, b), (c, d) = f("uncertain"), f("ocean")
        print(f"| {name} | {a:,.0f} | {b:,.0f} | {c:,.0f} | {d:,.0f} |")


if __name__ == "__main__":
    main()
