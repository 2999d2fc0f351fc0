"""Type stubs of auvpf's native module (built from crates/auvpf-py).

Use the package's names (``auvpf.Scenario``, ``auvpf.run``, …); the functions here
return raw tuples that ``auvpf/__init__.py`` wraps into result objects.
"""

import os
from typing import Any, Dict, Iterable, List, Literal, Mapping, Optional, Sequence, Tuple, Union, final

import numpy as np
import numpy.typing as npt

_SetLike = Union[Mapping[str, Any], Sequence[str], None]
_PathLike = Union[str, "os.PathLike[str]"]

__all__ = [
    "Command",
    "Command3d",
    "Controller",
    "Navigator",
    "Scenario",
    "MeasurementError",
    "ScenarioError",
    "ScenarioWarning",
    "Supervisor",
    "compare",
    "format_value",
    "run",
    "scenarios",
    "sweep",
    "_rust_reference_seconds",
    "_Env",
    "_VecEnv",
    "_OBSERVATION",
    "_OBSERVATION_3D",
    "_SEED_KEYS",
    "__version__",
]
__version__: str

class ScenarioError(ValueError):
    """A scenario, an override or an argument that cannot be used.

    ``str(e)`` is the message the ``auvpf`` command line prints after ``error:``.
    """

    #: The dotted scenario key (``"controller.eso.omega1"``, ``"path.points[1]"``), the
    #: argument's name (``"shard"``, ``"controllers"``), or ``None`` (malformed TOML, an
    #: unknown scenario name, an unreadable file).
    key: Optional[str]
    #: The message without the key.
    reason: str

class MeasurementError(ValueError):
    """A measurement the controller cannot use; the controller's state is as before the
    call, so the next good measurement continues as if the refused one never came."""

    #: ``"measurement.u"`` … when a field is NaN or infinite; else the signal a finite
    #: measurement would have made non-finite (``"F_u_cmd"``, ``"d_u_hat"``).
    key: str
    #: The offending value.
    value: float

class ScenarioWarning(UserWarning):
    """A legal but doubtful scenario value (a gain outside the paper's stability
    conditions, an empty steady-state window)."""

@final
class Scenario:
    """A scenario: a built-in one or a TOML file, with overrides, every default filled in,
    validated exactly as the CLI validates it.

    >>> s = Scenario("uncertain", set={"controller.k1": 2.0})
    >>> s["controller.k1"]
    2.0
    """

    def __new__(cls, source: Union[_PathLike, "Scenario"], *, set: _SetLike = None) -> "Scenario":
        """Loads ``source`` (a built-in name such as ``"uncertain"``, a path to a ``.toml``
        file, or a Scenario whose overrides ``set`` extends) and applies ``set``: a dict of
        dotted keys to Python values (``{"controller.k1": 2.0, "path.kind": "sine"}``) or a
        list of ``"KEY=VALUE"`` strings read exactly as ``--set``.

        Raises:
            ScenarioError: unknown key, wrong type, impossible value, malformed TOML,
                unknown scenario name; ``e.key`` names the key.
        """
    @staticmethod
    def from_toml(text: str, *, set: _SetLike = None, origin: str = "<string>") -> "Scenario":
        """A scenario from TOML text, as in a scenario file."""
    @staticmethod
    def from_dict(table: Mapping[str, Any], *, set: _SetLike = None) -> "Scenario":
        """A scenario from nested dicts shaped like a scenario file
        (``{"path": {"kind": "sine"}, "controller": {"k1": 2.0}}``)."""
    def with_set(self, set: _SetLike) -> "Scenario":
        """This scenario with more overrides, applied after its own."""
    @property
    def name(self) -> str:
        """Scenario name."""
    @property
    def description(self) -> str:
        """One-line description."""
    @property
    def origin(self) -> str:
        """``builtin:NAME``, the file's path, ``<string>`` or ``<dict>``."""
    @property
    def source(self) -> str:
        """The TOML text it was loaded from, before overrides."""
    @property
    def overrides(self) -> List[str]:
        """The ``KEY=VALUE`` overrides applied, in order (the CLI's ``--set`` arguments)."""
    @property
    def warnings(self) -> List[str]:
        """Warnings about legal but doubtful values."""
    @property
    def duration(self) -> float:
        """Simulated time, s."""
    @property
    def sample_time(self) -> float:
        """Controller sample period T, s."""
    @property
    def samples(self) -> int:
        """Samples of a run: round(duration / T) + 1."""
    @property
    def controller(self) -> str:
        """``controller.kind``."""
    def to_toml(self) -> str:
        """The resolved scenario as TOML, every default written out (``scenario.toml``)."""
    def write(self, path: _PathLike) -> None:
        """Writes :meth:`to_toml` to ``path`` atomically."""
    def to_dict(self) -> Dict[str, Any]:
        """The resolved scenario as nested dicts."""
    def __getitem__(self, key: str, /) -> Any:
        """The resolved value at a dotted key; ``KeyError`` if there is none."""
    def get(self, key: str, default: Any = None) -> Any:
        """The resolved value at a dotted key, or ``default``."""
    def __eq__(self, other: object, /) -> bool: ...

@final
class Command:
    """The commands of one sample."""

    #: Surge force F_u, N (saturated; on a vehicle with actuators, the force the actuator
    #: commands produce).
    f_u: float
    #: Pitch torque F_q, N·m (likewise).
    f_q: float
    #: Propeller speed command n_cmd, rad/s; None on a vehicle without actuators.
    n: Optional[float]
    #: Stern-plane angle command δ_cmd, rad; None on a vehicle without actuators.
    delta: Optional[float]

@final
class Command3d:
    """The commands of one sample of a 3-D controller (SPEC §17), as ``auvpf run``'s 3-D
    loop applies them."""

    #: Surge force F_u, N (column ``F_u``: what ``n`` produces).
    f_u: float
    #: Pitch torque F_q, N·m (column ``F_q``: what ``delta`` produces).
    f_q: float
    #: Yaw torque F_r, N·m (column ``F_r``: what ``delta_r`` produces).
    f_r: float
    #: Propeller speed command n_cmd, rad/s (column ``n_cmd``).
    n: float
    #: Stern-plane angle command δ_s, rad (column ``delta_cmd``; positive: nose down).
    delta: float
    #: Rudder angle command δ_r, rad (column ``delta_r_cmd``; positive: nose to port).
    delta_r: float

@final
class Controller:
    """A path-following controller of a scenario, stepped from Python (SPEC §5): call
    :meth:`step` once every :attr:`sample_time` seconds with the measurement at that
    instant and hold the returned inputs until the next call.

    >>> c = Controller("uncertain")
    >>> c.step(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    (596.25, 2000.0)
    """

    def __new__(cls, scenario: Union[_PathLike, Scenario], *, set: _SetLike = None) -> "Controller":
        """The controller of ``scenario`` (its ``controller.kind``, gains, observers,
        nominal vehicle model, limits, path, sample time and ``initial.omega``)."""
    @staticmethod
    def from_parameters(
        *,
        kind: Optional[str] = None,
        path: Optional[Mapping[str, Any]] = None,
        controller: Optional[Mapping[str, Any]] = None,
        vehicle: Optional[Mapping[str, Any]] = None,
        sample_time: Optional[float] = None,
        omega0: Optional[float] = None,
    ) -> "Controller":
        """A controller from explicit parameters, named as the scenario file's keys:
        ``kind`` (``eso-ntd-backstepping``, ``backstepping``, ``fuzzy-smc``, ``pid-depth``,
        ``open-loop``), ``path`` (``[path]``), ``controller`` (``[controller]``), ``vehicle``
        (``[vehicle]``), ``sample_time`` (s), ``omega0`` (initial path parameter)."""
    def step(
        self, x: float, z: float, theta: float, u: float, w: float, q: float, *rest: float
    ) -> Tuple[float, ...]:
        """One sample: x, z (m, z down), θ (rad, nose-up), u, w (m/s), q (rad/s) in;
        saturated ``(F_u, F_q)`` (N, N·m) out. A measurement the controller cannot use
        (a NaN or infinite field, or a finite one that would make a command or a state
        non-finite) raises :class:`MeasurementError` and leaves the state as it was.

        A 3-D controller (:attr:`three_d`) takes the 12 values x, y, z, φ, θ, ψ, u, v, w,
        p, q, r (m, rad, m/s, rad/s) positionally and returns ``(F_u, F_q, F_r)`` (N,
        N·m, N·m); six values given to it, or twelve to a vertical-plane one, raise
        :class:`MeasurementError` with ``key`` ``"measurement"``."""
    def step_full(
        self, x: float, z: float, theta: float, u: float, w: float, q: float, *rest: float
    ) -> Union[Command, Command3d]:
        """Like :meth:`step`, also returning the propeller and stern-plane commands: a
        :class:`Command`, or for a 3-D controller (12 values) a :class:`Command3d` with
        the yaw torque and the rudder command too."""
    @property
    def three_d(self) -> bool:
        """Whether the controller is 3-D (a ``remus100-6dof`` scenario, SPEC §17)."""
    @property
    def telemetry(self) -> Dict[str, float]:
        """Telemetry of the last step, named as the trajectory columns (``x_F``, ``z_e``,
        ``F_q_cmd``, ``omega``, ``d_u_hat``, …)."""
    @property
    def telemetry_names(self) -> List[str]:
        """The keys of :attr:`telemetry`, in order."""
    @property
    def telemetry_units(self) -> List[Tuple[str, str]]:
        """``(name, unit)`` of every telemetry value, in order (the declared signals)."""
    def reset(self, omega0: Optional[float] = None) -> None:
        """Forgets all internal state; the next step starts again at ``omega0``
        (a non-finite one raises :class:`ScenarioError` with ``key`` ``"omega0"``)."""
    @property
    def name(self) -> str:
        """Machine name of the controller."""
    @property
    def sample_time(self) -> float:
        """Sample period T, s."""
    @property
    def has_observer(self) -> bool:
        """Whether the telemetry has ESO estimates and NTD outputs (Controller 1)."""
    @property
    def has_actuators(self) -> bool:
        """Whether the vehicle has a propeller and stern planes."""
    @property
    def scenario(self) -> Scenario:
        """The scenario the controller was built from."""
    def step_navigated(
        self, *, specific_force: Optional[Tuple[float, float]] = None
    ) -> Tuple[float, float]:
        """One sample through :attr:`navigator`: its estimate into the controller, the
        saturated ``(F_u, F_q)`` into ``navigator.step``, and out. ``specific_force``:
        this sample's accelerometer reading ``(f_u, f_w)`` (m/s², body axes, ``(0, -g)``
        at rest and level), given to ``navigator.specific_force`` first; an inertial
        navigator (``navigation.prediction = "inertial"``) with none since its reset
        raises ``ScenarioError`` (key ``"specific_force"``) before the controller steps."""
    @property
    def navigator(self) -> Optional["Navigator"]:
        """The scenario's :class:`Navigator` (``navigation.kind = "ekf"``), else None."""
    def step_supervised(
        self,
        t: float,
        x: float,
        z: float,
        theta: float,
        u: float,
        w: float,
        q: float,
        *rest: float,
        ages: Optional[Sequence[float]] = None,
    ) -> Union[Command, Command3d]:
        """One sample of the run loop's order: the measurement at ``t`` (s) into the
        controller, its command with ``ages`` (6 numbers, s) into :attr:`supervisor`, and
        out the command to apply; while the supervisor is degraded the controller holds the
        depth it began at (:meth:`hold_depth`), as ``auvpf run`` does. Without
        ``[supervisor]`` raises ``ScenarioError`` (key ``"supervisor"``).

        A 3-D controller takes the 12 values x y z φ θ ψ u v w p q r positionally and
        ``ages`` as 12 numbers (s, state order), judges with :meth:`Supervisor.step_3d`
        and returns its :class:`Command3d`; degraded holds the depth and heading it began
        at (:meth:`hold`)."""
    def hold_depth(self, depth: Optional[float] = None) -> None:
        """From the next step, hold ``depth`` (m) on a level line from the virtual
        target instead of following the path; ``None`` follows the path again (SPEC §16's
        degraded mode). A 3-D controller raises ``ScenarioError`` (its hold is
        :meth:`hold`)."""
    def hold(self, depth: Optional[float] = None, heading: Optional[float] = None) -> None:
        """A 3-D controller's hold: from the next step, ``depth`` (m) and ``heading``
        (rad) on a level straight line from the virtual target; neither follows the path
        again; a hold in force keeps its line. Both or neither, finite."""
    @property
    def supervisor(self) -> Optional["Supervisor"]:
        """The scenario's :class:`Supervisor` (``[supervisor]``), else None."""

@final
class Navigator:
    """The navigation filter of a scenario with ``navigation.kind = "ekf"`` (SPEC §15):
    each sample, :meth:`update` with every reading that arrived (its ``age`` the
    sensor's latency in samples), :meth:`estimate` for the controller, :meth:`step` with
    the inputs held until the next sample; with ``navigation.prediction = "inertial"``,
    :meth:`specific_force` with the accelerometers' reading before :meth:`step`.

    >>> n = Navigator("ocean-nav")
    >>> n.reset(2.0, 11.0, 0.0, 1.5, 0.0, 0.0)
    >>> n.update("z", 11.0)
    >>> round(n.estimate()[1], 6)
    11.0
    """

    def __new__(cls, scenario: Union[_PathLike, Scenario], *, set: _SetLike = None) -> "Navigator":
        """The navigator of ``scenario``'s ``[navigation]`` and ``[sensors]`` keys."""
    def reset(self, x: float, z: float, theta: float, u: float, w: float, q: float) -> None:
        """Starts (again) from this state (the first readings)."""
    def update(self, channel: str, value: float, age: int = 0) -> None:
        """A reading of ``channel`` (``"x"``, ``"z"``, ``"theta"``, ``"u"``, ``"w"``,
        ``"q"``) that arrived now, describing the sample ``age`` samples ago."""
    def estimate(self) -> Tuple[float, float, float, float, float, float]:
        """``(x, z, theta, u, w, q)`` at the current sample, through the output stage."""
    def specific_force(self, f_u: float, f_w: float) -> None:
        """The accelerometers' latest reading, the specific force ``(f_u, f_w)`` in body
        axes, m/s² (x forward, z down: ``(0, -g)`` at rest and level), for
        ``navigation.prediction = "inertial"``: each sample a reading arrived, before
        :meth:`step` (held until the next). Accepted and ignored with the model's
        prediction; NaN or infinite raises ``ScenarioError`` (key ``"f_u"`` / ``"f_w"``)."""
    def step(self, f_u: float, f_q: float) -> None:
        """Advances a sample with the inputs (N, N·m) held until then; an inertial
        navigator with no :meth:`specific_force` since its reset raises ``ScenarioError``
        (key ``"specific_force"``)."""
    @property
    def prediction(self) -> Literal["model", "inertial"]:
        """What drives the prediction of u and w (``navigation.prediction``)."""
    @property
    def telemetry(self) -> Dict[str, float]:
        """``x_nav`` … ``q_nav``, ``P_x`` … ``P_q``, ``nis_<ch>``, ``rejected_<ch>``."""
    @property
    def telemetry_units(self) -> List[Tuple[str, str]]:
        """``(name, unit)`` of every telemetry value, in order."""
    @property
    def stale(self) -> Dict[str, bool]:
        """Per channel, whether it has had no accepted reading for ``navigation.timeout``."""
    @property
    def max_age(self) -> int:
        """The oldest reading it can fuse, samples."""
    @property
    def sample_time(self) -> float:
        """Sample period T, s."""

@final
class Supervisor:
    """The supervisor of a scenario's ``[supervisor]`` keys (SPEC §16), between the
    controller and the actuators: each sample, :meth:`step` with the state the
    controller saw, its command and each channel's age; apply what it returns. Modes go
    ``"nominal"`` → ``"degraded"`` → ``"abort"`` (final); the decision is a pure function
    of the inputs so far.

    >>> s = Supervisor("fault-paper-sensor-dropout")
    >>> s.step(0.0, (2.0, 11.0, 0.0, 1.5, 0.0, 0.0), (596.25, 2000.0))
    Command(f_u=596.25, f_q=2000.0, n=None, delta=None)
    >>> s.step(0.001, (2.0, 30.0, 0.0, 1.5, 0.0, 0.0), (596.25, 2000.0)).f_u
    0.0
    >>> (s.mode, s.mode_reason, s.since, s.events)
    ('abort', 'depth_max', 0.001, [(0.001, 'abort', 'depth_max')])
    """

    def __new__(cls, scenario: Union[_PathLike, Scenario], *, set: _SetLike = None) -> "Supervisor":
        """The supervisor of ``scenario``'s ``[supervisor]`` (defaults without one) and
        its vehicle's actuator limits."""
    @staticmethod
    def from_parameters(
        *,
        supervisor: Optional[Mapping[str, Any]] = None,
        vehicle: Optional[Mapping[str, Any]] = None,
    ) -> "Supervisor":
        """A supervisor from explicit ``[supervisor]`` and ``[vehicle]`` keys."""
    def step(
        self,
        t: float,
        measurement: Sequence[float],
        command: Union[Command, Sequence[float]],
        ages: Optional[Sequence[float]] = None,
        estimate: Optional[Sequence[float]] = None,
    ) -> Command:
        """One sample at ``t`` (s): the measurement (x, z, θ, u, w, q), the controller's
        command (``(F_u, F_q)``, or ``(F_u, F_q, n, delta)`` with actuators, or a
        :class:`Command`), each channel's age (6 numbers, s; default 0), an optional
        navigation estimate judged instead; returns the command to apply."""
    def step_3d(
        self,
        t: float,
        measurement: Sequence[float],
        command: Union[Command3d, Sequence[float]],
        ages: Optional[Sequence[float]] = None,
        rudder_max: Optional[float] = None,
    ) -> Command3d:
        """One sample of a 3-D vehicle at ``t`` (s): the 12-state measurement (x y z φ θ
        ψ u v w p q r), the 3-D controller's command (a :class:`Command3d` or ``(F_u,
        F_q, F_r, n, delta, delta_r)``), each of the 12 channels' age (s; default 0),
        the rudder limit (rad; default the 3-D vehicle's). Returns the command to apply
        (abort: the ascent, F_r 0, rudder centred)."""
    @property
    def mode(self) -> str:
        """``"nominal"``, ``"degraded"`` or ``"abort"``."""
    @property
    def mode_reason(self) -> str:
        """``"none"``, ``"depth_max"``, ``"stale_z"``, ``"frozen_theta"``, …"""
    @property
    def since(self) -> float:
        """When the current mode began, s."""
    @property
    def events(self) -> List[Tuple[float, str, str]]:
        """Every change of mode or reason: ``(t, mode, reason)``, in order."""
    @property
    def telemetry(self) -> Dict[str, float]:
        """``mode``, ``mode_reason`` (codes), ``mode_t``, ``stale_age``, ``saturated_for``."""
    @property
    def abort_command(self) -> Command:
        """The emergency-ascent command, within the limits."""
    @property
    def limits(self) -> Dict[str, float]:
        """``F_u`` (N), ``F_q`` (N·m), and ``n`` (rad/s), ``delta`` (rad) with actuators,
        ``delta_r`` (rad) on a 3-D vehicle."""
    @staticmethod
    def mode_name(code: int) -> Optional[str]:
        """The name of a ``mode`` column code, or None."""
    @staticmethod
    def reason_name(code: int) -> Optional[str]:
        """The name of a ``mode_reason`` column code, or None."""
    def reset(self) -> None:
        """Back to nominal at t = 0, its events forgotten."""

def scenarios() -> List[Tuple[str, str]]:
    """(name, description) of every built-in scenario."""

def run(
    scenario: Union[_PathLike, Scenario], *, every: int = 10, set: _SetLike = None
) -> Tuple[Scenario, List[str], List[npt.NDArray[np.float64]], str, List[Tuple[str, float]], int]:
    """(scenario, column names, arrays, summary JSON, scalar metrics, samples)."""

def compare(
    scenarios: Union[_PathLike, Scenario, Sequence[Union[_PathLike, Scenario]]],
    *,
    controllers: Union[str, Iterable[str], None] = None,
    every: int = 10,
    set: _SetLike = None,
) -> Tuple[str, List[Tuple[str, Tuple[Any, ...]]], str, str, str]:
    """(title, [(label, run tuple)], comparison.md, comparison.csv, comparison JSON)."""

def sweep(
    scenario: Union[_PathLike, Scenario],
    *,
    runs: int = 1,
    vary: Union[Mapping[str, str], Sequence[str], None] = None,
    seed: int = 1,
    controllers: Union[str, Iterable[str], None] = None,
    set: _SetLike = None,
    shard: Union[str, Tuple[int, int], None] = None,
    out: Optional[_PathLike] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    keep_trajectories: bool = False,
    every: int = 10,
) -> Tuple[List[Tuple[str, str, Any]], str, Optional[str], int, int]:
    """([(column, kind, values)], stats JSON, directory or None, total runs, resumed runs)."""

def format_value(x: float) -> str:
    """A metric value as ``comparison.md`` prints it (four significant digits)."""

def _rust_reference_seconds(
    scenario: Union[_PathLike, Scenario], *, every: int = 10, repeats: int = 5, set: _SetLike = None
) -> List[float]:
    """Benchmark reference: wall time of loading and simulating in Rust alone, per repeat."""

#: The observation entries of :class:`_Env` and :class:`_VecEnv`, in order.
_OBSERVATION: List[str]
#: The observation entries on a 3-D scenario, in order.
_OBSERVATION_3D: List[str]
#: The scenario keys a gym seed sets.
_SEED_KEYS: List[str]

@final
class _Env:
    """One external-command run (``auvpf.gym.PathFollowingEnv`` wraps it)."""

    def __new__(
        cls,
        scenario: Union[_PathLike, Scenario],
        *,
        set: _SetLike = None,
        residual: bool = False,
        residual_scale: float = 1.0,
        action_repeat: int = 1,
        w_z: float = 1.0,
        w_u: float = 0.0,
        w_q: float = 0.0,
        w_r: float = 0.0,
        w_fail: float = 100.0,
    ) -> "_Env": ...
    def reset(self, seed: int) -> npt.NDArray[np.float64]:
        """A new run, every random source seeded by ``seed``; the observation."""
    def step(
        self, action: npt.NDArray[np.float64]
    ) -> Tuple[npt.NDArray[np.float64], float, bool, bool, str, float]:
        """(observation, reward, terminated, truncated, status, t)."""
    def inputs(self) -> Tuple[List[float], List[float]]:
        """([F_u, F_q] applied, [F_u_cmd, F_q_cmd] demanded) at the last sample; in 3-D
        with F_r and F_r_cmd."""
    def truth(self) -> Tuple[List[float], List[float]]:
        """The true state and the true errors (x_e, z_e, v_e; in 3-D x_e, y_e, z_e) at the
        coming sample."""
    def describe(self) -> Tuple[float, float, float, float, int]:
        """(F̄_u, F̄_q, T, duration, round(duration/T))."""
    def layout(self) -> Tuple[List[str], Optional[float]]:
        """(the observation's names, F̄_r or None on a vertical-plane scenario)."""

@final
class _VecEnv:
    """N external-command runs stepped together in Rust, GIL released."""

    def __new__(
        cls,
        scenario: Union[_PathLike, Scenario],
        num_envs: int,
        *,
        set: _SetLike = None,
        residual: bool = False,
        residual_scale: float = 1.0,
        action_repeat: int = 1,
        w_z: float = 1.0,
        w_u: float = 0.0,
        w_q: float = 0.0,
        w_r: float = 0.0,
        w_fail: float = 100.0,
        threads: Optional[int] = None,
    ) -> "_VecEnv": ...
    def step(
        self,
        actions: npt.NDArray[np.float64],
        mask: npt.NDArray[np.bool_],
        seeds: npt.NDArray[np.uint64],
    ) -> Tuple[
        npt.NDArray[np.float64],
        npt.NDArray[np.float64],
        npt.NDArray[np.bool_],
        npt.NDArray[np.bool_],
        npt.NDArray[np.float64],
    ]:
        """Resets the lanes of ``mask`` with ``seeds``, steps the others; (observations,
        rewards, terminated, truncated, t)."""
    def describe(self) -> Tuple[float, float, float, float, int]:
        """(F̄_u, F̄_q, T, duration, round(duration/T))."""
    def layout(self) -> Tuple[List[str], Optional[float]]:
        """(the observation's names, F̄_r or None on a vertical-plane scenario)."""
    def __len__(self) -> int: ...
