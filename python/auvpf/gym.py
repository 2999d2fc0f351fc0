"""Gymnasium environments of auvpf: path following in the vertical plane and in 3-D, for
learning and benchmarking controllers (needs the optional dependency ``gymnasium``:
``pip install './python[gym]'``).

>>> import gymnasium, auvpf.gym
>>> env = gymnasium.make("PathFollowing-v0", scenario="uncertain", residual=True)
>>> obs, info = env.reset(seed=1)
>>> obs.shape
(10,)
>>> env3d = gymnasium.make("PathFollowing-v0", scenario="remus-helix", residual=True)
>>> env3d.observation_space.shape, env3d.action_space.shape
((19,), (3,))
>>> round(env3d.unwrapped.limits[2], 2)  # F̄_r, N·m
3.62

Importing the module registers ``PathFollowing-v0`` (entry point
:class:`PathFollowingEnv`, vector entry point :class:`PathFollowingVecEnv`, for
``gymnasium.make_vec(..., vectorization_mode="vector_entry_point")``).

**The simulation** is the ``auvpf run`` of the scenario (any built-in name or TOML path,
with ``set=`` overrides as the CLI's ``--set``): its plant, sea, sensors, path and sample
time T, stepped in Rust a sample at a time with the command supplied from outside
(``auvpf_sim::external``; on a 3-D scenario, ``vehicle.preset = "remus100-6dof"`` as
``remus-helix``, ``remus-lawnmower``, ``remus-mss-waypoints``, ``remus-lawnmower-sea``,
the 6-DOF loop of SPEC §17, ``auvpf_sim::external3d``). One step holds the action for
``action_repeat`` samples. Everything below is the vertical plane's; **3-D** says what
differs on a 3-D scenario.

**Action** (``Box(-1, 1, (2,), float64)``, clipped): ``a = (a_u, a_q)``.

- ``residual=False``: the command itself, ``F_u = a_u·F̄_u`` (N), ``F_q = a_q·F̄_q`` (N·m),
  with F̄ (``limits``) what the vehicle can apply at the desired speed u_d: its limits
  (``vehicle.limits``), or less where its propeller and stern planes give less, on the
  REMUS 100 the thrust at full propeller speed K_T·n_max² (10.8 N) and the planes'
  torque at their angle limit |M_uuδ|·max(u_d, 0.5)²·δ_max (3.62 N·m at 1.5 m/s; it
  grows as u²); then saturated (and on the REMUS 100 allocated to propeller and stern
  planes) as every controller's command.
- ``residual=True``: an offset on Controller 1's demand (Eq. 20, the scenario's gains,
  observers and guidance; ``controller.kind`` is ignored), ``ΔF = a·residual_scale·F̄``,
  added before the saturation; Controller 1's observers see the inputs applied. A zero
  action is ``auvpf run SCENARIO --set controller.kind=eso-ntd-backstepping`` bit for
  bit, with the seed's ``--set`` (:func:`seed_overrides`).
- **3-D**: ``Box(-1, 1, (3,), float64)``, ``a = (a_u, a_q, a_r)``: the yaw torque
  ``F_r = a_r·F̄_r`` (N·m) joins, F̄_r = |N_uuδr|·max(u_d, 0.5)²·δ_r,max the rudder's
  torque at its angle limit at the desired speed u_d (``limits[2]``; 3.62 N·m on the
  REMUS 100); F_u and F_q are scaled and limited as in the plane, the three are allocated to
  propeller, stern plane and rudder (whose angle limit bounds F_r). ``residual=True``
  offsets Controller 1 in 3-D (both planes, SPEC §17) by ``a·residual_scale·F̄``.

**Observation** (``Box(-inf, inf, (10,), float64)``), :data:`OBSERVATION` in order: the
measurement the controller reads, ``x, z`` (m, z down), ``theta`` (rad, nose-up), ``u, w``
(m/s), ``q`` (rad/s) — the true state when the sensors are ideal, the ``x_meas`` …
``q_meas`` columns otherwise — then the guidance's errors on that measurement at the
virtual target ω_k: ``x_e, z_e`` (m), ``v_e`` (rad), Eq. 3, and ``v_e_tilde`` =
v_e − v_LOS (rad, Eq. 8). With a navigation filter (``[navigation]``, e.g. ``ocean-nav``)
the controller reads the filter's estimate, and so does the observation.
**3-D**: ``Box(-inf, inf, (19,), float64)``, :data:`OBSERVATION_3D` in order: the 12-state
measurement ``x, y, z`` (m, z down), ``phi, theta, psi`` (rad, zyx Euler angles), ``u, v,
w`` (m/s), ``p, q, r`` (rad/s) (the ``*_meas`` columns with sensors), then the 3-D errors
of the measurement against the virtual target ``x_e, y_e, z_e`` (m, SPEC §17's frame:
y_e to starboard of the path, z_e below it), the vertical course error ``v_e`` and
``v_e_tilde`` = v_e − v_LOS, the horizontal course error ``chi_e`` = χ − π_h and
``chi_e_tilde`` = χ_e − χ_LOS (rad, wrapped). ``env.observation_names`` is the list of
either shape.

**Reward** of a step over the samples k it holds the action:
``−Σ_k T·(w_z·|z_e(k+1)| + w_u·(F_u,k/F̄_u)² + w_q·(F_q,k/F̄_q)²) − w_fail·[terminated]``,
z_e the *true* cross-track error (m, the ``z_e`` column of ``trajectory.csv``), F the
applied (saturated) inputs; an episode's return is minus the time integral of the cost.
Weights ``reward_weights={"z_e": 1.0, "F_u": 0.01, "F_q": 0.01, "F_r": 0.01,
"failure": 100.0}`` by default (:data:`DEFAULT_WEIGHTS`). **3-D**: the *true* cross-track distance
√(y_e² + z_e²) (m, from the ``y_e`` and ``z_e`` columns) replaces |z_e| under ``w_z``,
and ``w_r·(F_r,k/F̄_r)²`` joins the cost (weight ``"F_r"``, which a vertical-plane
environment ignores).

**Episode end**: ``terminated`` when the state or the command becomes non-finite (the
run's ``failed``) or the hull breaks the surface (``ocean.surface = "stop"``, the run's
``surfaced``) or the scenario's supervisor (``[supervisor]``) enters abort, its emergency
ascent (``aborted``); the observation is then the last one before the failure. In 3-D
the pitch limit |θ| > 80° (SPEC §17, the run's ``failed``) is ``diverged`` too.
``truncated`` after round(duration/T) samples: the last observation is the state at
t = duration.
``info``: ``{"t": s, "status": "running" | "truncated" | "diverged" | "surfaced" | "aborted"}``.

**Seeding**: ``reset(seed=S)`` gives every random source (Case 2's noise, sensors,
current gusts, waves: :data:`SEED_KEYS`) the seed S (0 ≤ S ≤ 2^63 − 1); ``reset()``
without a seed draws S from the environment's ``np_random``.
"""

from __future__ import annotations

import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, SupportsFloat, Tuple, Union, cast

import numpy as np
import numpy.typing as npt

try:
    import gymnasium
    from gymnasium import spaces
    from gymnasium.utils import seeding
    from gymnasium.vector import AutoresetMode, VectorEnv
    from gymnasium.vector.utils import batch_space
except ImportError as e:  # pragma: no cover - the message is the point
    raise ImportError(
        "auvpf.gym needs gymnasium, an optional extra of auvpf: pip install gymnasium, or "
        "install auvpf with it: pip install './python[gym]'"
    ) from e

from . import _native
from ._native import Scenario

__all__ = [
    "DEFAULT_WEIGHTS",
    "OBSERVATION",
    "OBSERVATION_3D",
    "SEED_KEYS",
    "PathFollowingEnv",
    "PathFollowingVecEnv",
    "seed_overrides",
]

#: The observation's entries on a vertical-plane scenario, in order (units in the
#: module's doc).
OBSERVATION: List[str] = list(_native._OBSERVATION)
#: The observation's entries on a 3-D scenario, in order (units in the module's doc).
OBSERVATION_3D: List[str] = list(_native._OBSERVATION_3D)
#: The scenario keys a seed sets: every random source.
SEED_KEYS: List[str] = list(_native._SEED_KEYS)
#: The reward's weights: ``z_e`` per m·s (in 3-D on the cross-track distance), ``F_u``,
#: ``F_q`` and ``F_r`` (3-D only) per s on the squared normalised inputs, ``failure`` once
#: on termination.
DEFAULT_WEIGHTS: Dict[str, float] = {
    "z_e": 1.0,
    "F_u": 0.01,
    "F_q": 0.01,
    "F_r": 0.01,
    "failure": 100.0,
}

_MAX_SEED = 2**63 - 1
_ScenarioLike = Union[str, "os.PathLike[str]", Scenario]
_SetLike = Union[Mapping[str, Any], Sequence[str], None]
_Array = npt.NDArray[np.float64]


def seed_overrides(seed: int) -> List[str]:
    """The ``--set`` of ``auvpf run`` that reproduces ``reset(seed=seed)``."""
    return [f"{key}={int(seed)}" for key in SEED_KEYS]


def _weights(given: Optional[Mapping[str, float]]) -> Dict[str, float]:
    w = dict(DEFAULT_WEIGHTS)
    for key, value in (given or {}).items():
        if key not in w:
            raise ValueError(f"unknown reward weight {key!r}: use {', '.join(w)}")
        w[key] = float(value)
    return w


def _native_options(
    residual: bool, residual_scale: float, action_repeat: int, reward_weights: Optional[Mapping[str, float]]
) -> Dict[str, Any]:
    w = _weights(reward_weights)
    return dict(
        residual=bool(residual),
        residual_scale=float(residual_scale),
        action_repeat=int(action_repeat),
        w_z=w["z_e"],
        w_u=w["F_u"],
        w_q=w["F_q"],
        w_r=w["F_r"],
        w_fail=w["failure"],
    )


def _next_seed(rng: np.random.Generator) -> int:
    """The scenario seed of a reset without one: the next draw of the env's generator."""
    return int(rng.integers(0, _MAX_SEED, dtype=np.int64))


def _check_seed(seed: int) -> int:
    if not 0 <= int(seed) <= _MAX_SEED:
        raise ValueError(f"seed must be in [0, 2**63 - 1], got {seed}")
    return int(seed)


def _spaces(names: Sequence[str], actions: int) -> Tuple["spaces.Space[_Array]", "spaces.Space[_Array]"]:
    obs = spaces.Box(-np.inf, np.inf, (len(names),), np.float64)
    act = spaces.Box(-1.0, 1.0, (actions,), np.float64)
    return cast("spaces.Space[_Array]", obs), cast("spaces.Space[_Array]", act)


class PathFollowingEnv(gymnasium.Env[_Array, _Array]):
    """One path-following run as a Gymnasium environment (see the module's doc).

    Args:
        scenario: a built-in name, a ``.toml`` path or a :class:`auvpf.Scenario`.
        residual: act as an offset on Controller 1's demand instead of the command.
        residual_scale: with ``residual``, the offset of a full action as a fraction of
            the limits.
        action_repeat: samples each action is held (the policy runs at 1/(r·T) Hz).
        reward_weights: overrides of :data:`DEFAULT_WEIGHTS`.
        set: scenario overrides, as the CLI's ``--set`` (``{"duration": 60}``).
    """

    metadata: Dict[str, Any] = {"render_modes": []}

    def __init__(
        self,
        scenario: _ScenarioLike = "uncertain",
        *,
        residual: bool = False,
        residual_scale: float = 0.1,
        action_repeat: int = 1,
        reward_weights: Optional[Mapping[str, float]] = None,
        set: _SetLike = None,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("PathFollowing-v0 does not render (render_mode must be None)")
        self._env = _native._Env(
            scenario, set=set, **_native_options(residual, residual_scale, action_repeat, reward_weights)
        )
        self.limits, self.sample_time, self.duration, self.transitions = _describe(self._env)
        self.observation_names, self.three_d = _layout(self._env)
        self.residual = bool(residual)
        self.observation_space, self.action_space = _spaces(self.observation_names, len(self.limits))
        self.seed_used: Optional[int] = None

    def reset(
        self, *, seed: Optional[int] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[_Array, Dict[str, Any]]:
        """A new run; ``seed`` seeds every random source (and ``np_random``)."""
        super().reset(seed=seed)
        s = _check_seed(seed) if seed is not None else _next_seed(self.np_random)
        self.seed_used = s
        obs = self._env.reset(s)
        return obs, {"t": 0.0, "status": "running", "seed": s}

    def step(self, action: Any) -> Tuple[_Array, SupportsFloat, bool, bool, Dict[str, Any]]:
        """Holds ``action`` for ``action_repeat`` samples."""
        a = np.asarray(action, dtype=np.float64).reshape(len(self.limits))
        obs, reward, terminated, truncated, status, t = self._env.step(a)
        return obs, reward, terminated, truncated, {"t": t, "status": status}

    def inputs(self) -> Tuple[Tuple[float, ...], Tuple[float, ...]]:
        """((F_u, F_q) applied, (F_u_cmd, F_q_cmd) demanded) at the last sample, N and N·m;
        in 3-D (F_u, F_q, F_r) and (F_u_cmd, F_q_cmd, F_r_cmd)."""
        applied, demanded = self._env.inputs()
        return tuple(applied), tuple(demanded)

    def truth(self) -> Tuple[List[float], List[float]]:
        """The true state (x, z, θ, u, w, q) and true errors (x_e, z_e, v_e) now; in 3-D the
        12 states (x y z φ θ ψ u v w p q r) and (x_e, y_e, z_e)."""
        state, errors = self._env.truth()
        return list(state), list(errors)


class PathFollowingVecEnv(VectorEnv[_Array, _Array, "npt.NDArray[Any]"]):
    """``num_envs`` copies of :class:`PathFollowingEnv` stepped together in Rust with the
    GIL released. Same arguments as the single environment, and ``threads``: 1 (the
    default) steps the copies in a plain loop, ``k`` > 1 on a rayon pool of k threads,
    ``None`` one thread per CPU. The plain loop is the default because it was the faster
    on the 2-core machine of the README's table at every size measured (N = 8, 64; a
    step of 1 or 10 samples): a step's work is too small for the pool's hand-over there. Autoreset is Gymnasium's default ``NEXT_STEP``: the step after an
    episode ends resets that copy (reward 0, flags false), with the next seed of its own
    generator, exactly as ``SyncVectorEnv`` over single environments.
    """

    metadata: Dict[str, Any] = {"autoreset_mode": AutoresetMode.NEXT_STEP}

    def __init__(
        self,
        num_envs: int,
        scenario: _ScenarioLike = "uncertain",
        *,
        residual: bool = False,
        residual_scale: float = 0.1,
        action_repeat: int = 1,
        reward_weights: Optional[Mapping[str, float]] = None,
        set: _SetLike = None,
        threads: Optional[int] = 1,
        render_mode: Optional[str] = None,
    ) -> None:
        if render_mode is not None:
            raise ValueError("PathFollowing-v0 does not render (render_mode must be None)")
        self._vec = _native._VecEnv(
            scenario,
            int(num_envs),
            set=set,
            threads=threads,
            **_native_options(residual, residual_scale, action_repeat, reward_weights),
        )
        self.num_envs = int(num_envs)
        self.limits, self.sample_time, self.duration, self.transitions = _describe(self._vec)
        self.observation_names, self.three_d = _layout(self._vec)
        self.single_observation_space, self.single_action_space = _spaces(
            self.observation_names, len(self.limits)
        )
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs: List[Optional[np.random.Generator]] = [None] * self.num_envs
        self._autoreset = np.zeros(self.num_envs, dtype=bool)
        self._zeros = np.zeros((self.num_envs, len(self.limits)))

    def _seed_of(self, i: int, seed: Optional[int]) -> int:
        if seed is not None:
            self._rngs[i] = seeding.np_random(seed)[0]
            return _check_seed(seed)
        rng = self._rngs[i]
        if rng is None:
            rng = self._rngs[i] = seeding.np_random()[0]
        return _next_seed(rng)

    def reset(
        self, *, seed: Union[int, Sequence[Optional[int]], None] = None, options: Optional[Dict[str, Any]] = None
    ) -> Tuple[_Array, Dict[str, Any]]:
        """Resets every copy: ``seed`` an int (copy i gets ``seed + i``) or one per copy."""
        if seed is None:
            seeds: List[Optional[int]] = [None] * self.num_envs
        elif isinstance(seed, (int, np.integer)):
            seeds = [int(seed) + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"{len(seeds)} seeds for {self.num_envs} environments")
        drawn = np.array([self._seed_of(i, s) for i, s in enumerate(seeds)], dtype=np.uint64)
        obs, _, _, _, _ = self._vec.step(self._zeros, np.ones(self.num_envs, dtype=bool), drawn)
        self._autoreset[:] = False
        return obs, {}

    def step(
        self, actions: Any
    ) -> Tuple[_Array, "npt.NDArray[Any]", "npt.NDArray[Any]", "npt.NDArray[Any]", Dict[str, Any]]:
        """One step of every copy (the copies that ended last step are reset instead)."""
        a = np.ascontiguousarray(actions, dtype=np.float64).reshape(self.num_envs, len(self.limits))
        mask = self._autoreset
        seeds = np.zeros(self.num_envs, dtype=np.uint64)
        for i in np.flatnonzero(mask):
            seeds[i] = self._seed_of(int(i), None)
        obs, rewards, terminated, truncated, t = self._vec.step(a, mask.copy(), seeds)
        self._autoreset = terminated | truncated
        return obs, rewards, terminated, truncated, {"t": t, "_t": np.ones(self.num_envs, dtype=bool)}


def _describe(native: Any) -> Tuple[Tuple[float, ...], float, float, int]:
    """(F̄_u, F̄_q) or in 3-D (F̄_u, F̄_q, F̄_r), T, duration, round(duration/T)."""
    f_u, f_q, sample_time, duration, steps = native.describe()
    _, f_r = native.layout()
    limits = (f_u, f_q) if f_r is None else (f_u, f_q, f_r)
    return limits, sample_time, duration, steps


def _layout(native: Any) -> Tuple[List[str], bool]:
    """The observation's names (:data:`OBSERVATION` or :data:`OBSERVATION_3D`) and whether
    the scenario is 3-D."""
    names, f_r = native.layout()
    return list(names), f_r is not None


if "PathFollowing-v0" not in gymnasium.registry:
    gymnasium.register(
        id="PathFollowing-v0",
        entry_point="auvpf.gym:PathFollowingEnv",
        vector_entry_point="auvpf.gym:PathFollowingVecEnv",
    )
