"""auvpf: robust path-following control of underactuated AUVs in the vertical plane.

The simulator and the controllers of the Rust crates ``auvpf-sim`` and ``auvpf-core``,
for Python. Everything the ``auvpf`` command line does with a scenario is here, with the
same keys, validation, messages and numbers:

>>> import auvpf
>>> [name for name in sorted(auvpf.scenarios()) if name.startswith("case")]
['case1', 'case2']
>>> r = auvpf.run("uncertain", set={"duration": 5.0})
>>> r.trajectory["z_e"].shape          # one float64 array per column, every 10th sample
(501,)
>>> r.summary["status"]
'ok'

- :class:`Scenario` loads a built-in scenario or a TOML file, applies dotted-key
  overrides (``set={"controller.k1": 2.0}``, as the CLI's ``--set``) and writes the
  resolved TOML.
- :func:`run`, :func:`compare` and :func:`sweep` simulate, in Rust, with the GIL released;
  trajectories and sweep tables are numpy arrays (``to_pandas()`` when pandas is
  installed), summaries and statistics the dicts of ``summary.json`` and ``stats.json``.
- :class:`Controller` is any controller of a scenario as an object you step from your own
  simulator: ``F_u, F_q = ctrl.step(x, z, theta, u, w, q)`` once per sample period; of
  a 3-D scenario (``vehicle.preset = "remus100-6dof"``, SPEC §17) it takes the 12-state
  measurement, ``F_u, F_q, F_r = ctrl.step(x, y, z, phi, theta, psi, u, v, w, p, q, r)``,
  and ``ctrl.step_full(...)`` gives a :class:`Command3d` with the rudder command.
- :class:`Navigator` is the navigation filter of a scenario with ``navigation.kind =
  "ekf"`` (SPEC §15), fed each sensor's readings at its own rate; a :class:`Controller`
  of such a scenario owns one and :meth:`Controller.step_navigated` steps through it.
- :class:`Supervisor` is the watchdog of a scenario's ``[supervisor]`` (SPEC §16) between
  the controller and the actuators: ``cmd = sup.step(t, measurement, command, ages)``
  once per sample, its ``mode``, ``mode_reason``, ``since`` and ``events`` after; a
  :class:`Controller` of such a scenario owns one (:meth:`Controller.step_supervised`).
- Bad input raises :class:`ScenarioError` (a ``ValueError``) whose ``key`` names the
  dotted key; doubtful values warn with :class:`ScenarioWarning`.

Conventions: x forward and z **down** (depth) in m, pitch θ positive nose-up in rad, body
velocities u, w in m/s and pitch rate q in rad/s; inputs F_u in N and F_q in N·m.
"""

from __future__ import annotations

import json
import os
from typing import TYPE_CHECKING, Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

from . import _native
from ._native import (
    Command,
    Command3d,
    Controller,
    MeasurementError,
    Navigator,
    Scenario,
    ScenarioError,
    ScenarioWarning,
    Supervisor,
    format_value,
)

if TYPE_CHECKING:  # pragma: no cover
    import pandas  # type: ignore[import-untyped, unused-ignore]

__version__: str = _native.__version__

__all__ = [
    "Command",
    "Command3d",
    "Comparison",
    "Controller",
    "Navigator",
    "Run",
    "Scenario",
    "MeasurementError",
    "ScenarioError",
    "ScenarioWarning",
    "Supervisor",
    "Sweep",
    "compare",
    "format_value",
    "run",
    "scenarios",
    "sweep",
]

#: What functions accept as a scenario: a built-in name, a path, or a :class:`Scenario`.
ScenarioLike = Union[str, "os.PathLike[str]", Scenario]
#: Overrides: ``{"controller.k1": 2.0}`` or ``["controller.k1=2.0"]`` (CLI ``--set`` form).
SetLike = Union[Mapping[str, Any], Sequence[str], None]


def scenarios() -> Dict[str, str]:
    """The built-in scenarios, name → description, as ``auvpf scenarios`` lists them."""
    return dict(_native.scenarios())


def _pandas() -> Any:
    try:
        import pandas
    except ImportError as e:
        raise ImportError(
            "to_pandas() needs pandas, an optional extra of auvpf: pip install pandas, or "
            "install auvpf with it: pip install './python[pandas]'"
        ) from e
    return pandas


class Run:
    """One closed-loop run: its trajectory, summary and scenario.

    Attributes:
        scenario: the resolved :class:`Scenario` that ran.
        trajectory: column name → 1-D float64 numpy array, one value per recorded sample
            (the columns of ``trajectory.csv``, SPEC §8: ``t``, ``x`` … ``q``, ``x_F`` …,
            ``d_u`` …; names and order as the CLI writes them).
        summary: ``summary.json`` as a dict: ``scenario``, ``controller``, ``status``
            (``"ok"`` or ``"failed"``), ``error`` and ``metrics``; with ``[[faults]]``
            also ``faults`` (the events), with ``[supervisor]`` also ``supervisor`` (its
            final ``mode`` and ``mode_reason``, ``degraded_t``, ``abort_t``, SPEC §16).
        samples: number of samples simulated (metrics use every one of them).
    """

    __slots__ = ("scenario", "trajectory", "summary", "samples", "_scalars")

    def __init__(self, data: Tuple[Any, ...]) -> None:
        scenario, names, arrays, summary_json, scalars, samples = data
        self.scenario: Scenario = scenario
        self.trajectory: Dict[str, "npt.NDArray[np.float64]"] = dict(zip(names, arrays))
        self.summary: Dict[str, Any] = json.loads(summary_json)
        self.samples: int = samples
        self._scalars: List[Tuple[str, float]] = scalars

    @property
    def status(self) -> str:
        """``"ok"``, or ``"failed"`` when the state became non-finite (see :attr:`error`)."""
        return str(self.summary["status"])

    @property
    def ok(self) -> bool:
        """Whether the run finished."""
        return bool(self.summary["status"] == "ok")

    @property
    def error(self) -> Optional[str]:
        """Why the run stopped early (time and variables), or ``None``."""
        error = self.summary["error"]
        return None if error is None else str(error)

    @property
    def controller(self) -> str:
        """The controller's machine name."""
        return str(self.summary["controller"])

    @property
    def metrics(self) -> Dict[str, Any]:
        """``summary["metrics"]``: nested as in ``summary.json``."""
        metrics: Dict[str, Any] = self.summary["metrics"]
        return metrics

    def scalars(self) -> Dict[str, float]:
        """Every scalar metric flat, named as the columns of ``comparison.csv`` and
        ``runs.csv`` (``"z_e.steady_max_abs"``); undefined ones are NaN."""
        return dict(self._scalars)

    def to_pandas(self) -> "pandas.DataFrame":
        """The trajectory as a DataFrame (one column per signal; needs pandas)."""
        return _pandas().DataFrame(self.trajectory, copy=False)

    def __repr__(self) -> str:
        rows = len(next(iter(self.trajectory.values()), ()))
        return (
            f"<auvpf.Run {self.summary['scenario']!r} with {self.controller}: {self.status}, "
            f"{self.samples} samples, {rows} recorded>"
        )


class Comparison:
    """Runs of the same scenario (same seed, same disturbances) with several controllers,
    or of several scenarios against each other.

    Attributes:
        scenario: the title (``"uncertain"``, or ``"case2 vs high-bandwidth"``).
        runs: label (controller name, scenario name, or ``<name>-<controller>``) → :class:`Run`.
        summary: ``comparison.json`` as a dict.
    """

    __slots__ = ("scenario", "runs", "summary", "_markdown", "_csv")

    def __init__(self, data: Tuple[Any, ...]) -> None:
        title, runs, markdown, csv, json_text = data
        self.scenario: str = title
        self.runs: Dict[str, Run] = {label: Run(d) for label, d in runs}
        self.summary: Dict[str, Any] = json.loads(json_text)
        self._markdown: str = markdown
        self._csv: str = csv

    def table(self) -> Dict[str, Dict[str, float]]:
        """label → flat metrics (:meth:`Run.scalars`)."""
        return {label: r.scalars() for label, r in self.runs.items()}

    def to_markdown(self) -> str:
        """The table of ``comparison.md``, byte for byte (four significant digits, the
        best value of each row in bold)."""
        return self._markdown

    def to_csv(self) -> str:
        """The text of ``comparison.csv``."""
        return self._csv

    def to_pandas(self) -> "pandas.DataFrame":
        """Metrics as rows and labels as columns, as in ``comparison.md`` (needs pandas)."""
        pd = _pandas()
        table = self.table()
        names: List[str] = []
        for row in table.values():
            names.extend(n for n in row if n not in names)
        return pd.DataFrame(
            {label: [row.get(n, float("nan")) for n in names] for label, row in table.items()},
            index=pd.Index(names, name="metric"),
        )

    def __repr__(self) -> str:
        return f"<auvpf.Comparison {self.scenario!r}: {', '.join(self.runs)}>"


class Sweep:
    """A finished sweep: one row per run and the statistics.

    Attributes:
        runs: column → 1-D numpy array, the columns of ``runs.csv`` in order: ``index``
            (int64), ``controller`` (with ``controllers=``), one per varied key (float64,
            int64, bool or str), ``status``, ``error`` (``None`` when ok), then every
            metric (float64, NaN where empty). String columns are object arrays.
        stats: ``stats.json`` as a dict (per controller and metric: count, mean, sd, min,
            p5, p50, p95, max over the ok runs; failed runs; the worst run).
        dir: the output directory when ``out=`` was given, else ``None`` (the files were
            written to a temporary directory, now removed).
        total: runs of the whole sweep (all shards).
        resumed: runs taken over from an interrupted sweep (``resume=True``).
    """

    __slots__ = ("runs", "stats", "dir", "total", "resumed")

    def __init__(self, data: Tuple[Any, ...]) -> None:
        columns, stats_json, directory, total, resumed = data
        self.runs: Dict[str, "npt.NDArray[Any]"] = {}
        for name, kind, values in columns:
            self.runs[name] = np.array(values, dtype=object) if kind == "str" else values
        self.stats: Dict[str, Any] = json.loads(stats_json)
        self.dir: Optional[str] = directory
        self.total: int = total
        self.resumed: int = resumed

    def to_pandas(self) -> "pandas.DataFrame":
        """The runs table as a DataFrame (needs pandas)."""
        return _pandas().DataFrame(self.runs, copy=False)

    def __repr__(self) -> str:
        s = self.stats
        return f"<auvpf.Sweep {s['scenario']!r}: {s['runs']} runs, {s['ok']} ok, {s['failed']} failed>"


def run(scenario: ScenarioLike, *, every: int = 10, set: SetLike = None) -> Run:
    """Runs one scenario in Rust (GIL released) and returns its :class:`Run`.

    Args:
        scenario: a built-in name (``"uncertain"``), a path to a ``.toml`` file, or a
            :class:`Scenario`.
        every: record every ``every``-th sample (10 = 100 Hz at T = 1 ms), as the CLI's
            ``--every``; the first sample is always recorded. Metrics use every sample.
        set: dotted-key overrides applied after the file (and after a Scenario's own):
            ``{"controller.k1": 2.0, "controller.kind": "fuzzy-smc"}``, or a list of
            ``"KEY=VALUE"`` strings read exactly as the CLI reads ``--set``.

    The trajectory equals the CLI's ``trajectory.csv`` of ``auvpf run`` with the same
    arguments, bit for bit. A run whose state becomes non-finite is returned with
    ``status == "failed"`` (the CLI's exit code 1), holding the samples up to then.

    Raises:
        ScenarioError: a scenario that cannot be loaded or validated (``e.key`` names it).
    """
    return Run(_native.run(scenario, every=every, set=set))


def compare(
    scenarios: Union[ScenarioLike, Sequence[ScenarioLike]],
    *,
    controllers: Union[str, Iterable[str], None] = None,
    every: int = 10,
    set: SetLike = None,
) -> Comparison:
    """Runs a scenario once per controller, or several scenarios against each other, in
    parallel (GIL released), as ``auvpf compare``.

    Args:
        scenarios: one scenario (name, path or :class:`Scenario`) or a list of them.
        controllers: machine names (a list or ``"a,b"``); default: the paper's three for one
            scenario on the paper's vehicle (every closed-loop controller on REMUS 100),
            each scenario's own controller for several scenarios.
        every: record every ``every``-th sample of each run.
        set: overrides applied to every scenario.

    :meth:`Comparison.to_markdown` is the CLI's ``comparison.md`` byte for byte.
    """
    return Comparison(_native.compare(scenarios, controllers=controllers, every=every, set=set))


def sweep(
    scenario: ScenarioLike,
    *,
    runs: int = 1,
    vary: Union[Mapping[str, str], Sequence[str], None] = None,
    seed: int = 1,
    controllers: Union[str, Iterable[str], None] = None,
    set: SetLike = None,
    shard: Union[str, Tuple[int, int], None] = None,
    out: Union[str, "os.PathLike[str]", None] = None,
    threads: Optional[int] = None,
    resume: bool = False,
    keep_trajectories: bool = False,
    every: int = 10,
) -> Sweep:
    """A Monte Carlo or grid campaign, as ``auvpf sweep``, on all cores with the GIL
    released.

    Args:
        scenario: a built-in name, a path, or a :class:`Scenario` loaded from one.
        runs: replicates per grid point (``--runs``).
        vary: key → distribution, ``{"plant.scale.m11": "uniform:0.7:1.3"}``, or
            ``["KEY=DIST", ...]`` (``--vary``; uniform, normal, scale-uniform, choice, grid,
            list, seq).
        seed: seed of the random draws (``--seed``): each run's parameters depend only on
            the seed and the run's index.
        controllers: run every parameter set once per controller (``--controllers``).
        set: base overrides (``--set``).
        shard: ``"K/M"`` or ``(K, M)``: only the runs with index ≡ K−1 (mod M).
        out: also keep the sweep directory (``runs.csv``, ``stats.json``, ``stats.md``,
            ``sweep.toml``, ``manifest.json``; the CLI's files, byte for byte).
        threads: worker threads (default: one per CPU, or ``RAYON_NUM_THREADS``).
        resume: continue the interrupted sweep in ``out`` (``--resume``).
        keep_trajectories: write ``out/runs/<index>/`` run directories (needs ``out``).
        every: with ``keep_trajectories``, record every ``every``-th sample.

    The numbers are the CLI's for the same arguments, bit for bit, on any number of threads.
    """
    return Sweep(
        _native.sweep(
            scenario,
            runs=runs,
            vary=vary,
            seed=seed,
            controllers=controllers,
            set=set,
            shard=shard,
            out=out,
            threads=threads,
            resume=resume,
            keep_trajectories=keep_trajectories,
            every=every,
        )
    )
