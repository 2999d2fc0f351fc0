//! Command-line definition.

use clap::{Args, Parser, Subcommand};
use std::path::PathBuf;

use crate::examples;

/// Robust path-following control of underactuated AUVs in the vertical plane: the
/// paper's ESO + NTD + back-stepping controller, baselines, a REMUS 100, the sea.
#[derive(Debug, Parser)]
#[command(name = "auvpf", version, after_help = examples::TOP)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run one scenario and write trajectory.csv, summary.json and scenario.toml.
    #[command(after_help = examples::RUN)]
    Run(RunArgs),
    /// Run one scenario once per controller (same seed and disturbances) and tabulate the metrics.
    #[command(after_help = examples::COMPARE)]
    Compare(CompareArgs),
    /// Draw the figures of a run, comparison, sweep or tune directory (a run's as the paper's).
    #[command(after_help = examples::PLOT)]
    Plot(PlotArgs),
    /// Write DIR/report.html: one self-contained page with parameters, metrics and all figures.
    #[command(after_help = examples::REPORT)]
    Report(ReportArgs),
    /// List the built-in scenarios, or print one (`scenarios show NAME`).
    #[command(after_help = examples::SCENARIOS)]
    Scenarios(ScenariosArgs),
    /// Monte Carlo / grid campaign over perturbed parameters, seeds and gains.
    #[command(after_help = examples::SWEEP)]
    Sweep(SweepArgs),
    /// Merge shard directories of one sweep into the unsharded result.
    #[command(after_help = examples::MERGE)]
    Merge(MergeArgs),
    /// Find gains: minimise an objective over scenario keys (CMA-ES, seeded,
    /// parallel), nominal or robust over perturbed plants.
    #[command(after_help = examples::TUNE)]
    Tune(TuneArgs),
    /// Run one scenario's closed loop in real time (monotonic absolute-deadline timer,
    /// SCHED_FIFO and mlockall when permitted) and report its jitter and deadline misses.
    #[command(after_help = examples::SERVE)]
    Serve(ServeArgs),
    /// Serve the browser playground (built by scripts/build-web.sh) on this machine.
    #[command(after_help = examples::SERVE_WEB)]
    ServeWeb(ServeWebArgs),
    /// The scenario's controller as a ROS 2 node: nav_msgs/Odometry (or the exact
    /// auvpf_msgs/VehicleState) in, auvpf_msgs/Command out, one step per state.
    #[cfg(feature = "ros2")]
    #[command(after_help = examples::ROS2)]
    Ros2(Ros2Args),
    /// The scenario's plant, sensors and navigation as a process on the ROS 2 bus:
    /// publishes the state, applies the commands (lock-stepped, or at real time).
    #[cfg(feature = "ros2")]
    #[command(after_help = examples::SIM_SERVE)]
    SimServe(SimServeArgs),
}

/// Options shared by everything that loads a scenario.
#[derive(Debug, Args, Clone)]
pub struct ScenarioArgs {
    /// A built-in scenario name (see `auvpf scenarios`) or a path to a .toml file.
    pub scenario: String,
    /// Override a scenario key, dotted as in the file: `--set controller.k1=2` (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
}

#[derive(Debug, Args)]
pub struct RunArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Output directory [default: runs/<scenario name>].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record every N-th sample (10 = 100 Hz at T = 1 ms). Metrics always use every sample.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    pub every: u64,
    /// Controller to use: eso-ntd-backstepping, backstepping, fuzzy-smc, pid-depth or open-loop (same as --set controller.kind=NAME).
    #[arg(long)]
    pub controller: Option<String>,
    /// Do not print the metrics table.
    #[arg(long, short)]
    pub quiet: bool,
    /// Also draw the figures into DIR/plots/.
    #[arg(long)]
    pub plot: bool,
}

#[derive(Debug, Args)]
pub struct CompareArgs {
    /// One scenario (compared across controllers) or several (compared with each other,
    /// e.g. `case2 high-bandwidth` for Fig. 22): built-in names or .toml paths.
    #[arg(required = true, num_args = 1..)]
    pub scenarios: Vec<String>,
    /// Override a key in every scenario, dotted as in the file (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Comma-separated controllers [default: all three for one scenario; each scenario's own for several].
    #[arg(long, value_delimiter = ',')]
    pub controllers: Vec<String>,
    /// Compare the controllers of these `auvpf tune` directories, each with its best
    /// values, on the one SCENARIO; refused unless they were tuned with the same
    /// objective, budget and robust set.
    #[arg(long, num_args = 1.., value_name = "DIR", conflicts_with = "controllers")]
    pub tuned: Vec<PathBuf>,
    /// Output directory [default: runs/<scenario>-compare].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Record every N-th sample in each run's trajectory.csv.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    pub every: u64,
    /// Also draw the figures into DIR/plots/.
    #[arg(long)]
    pub plot: bool,
}

#[derive(Debug, Args)]
pub struct TuneArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// A key to tune and its bounds, linear or log-scaled: `controller.k1=0.5:10:log`
    /// (repeatable).
    #[arg(long = "param", value_name = "KEY=LO:HI[:log]")]
    pub params: Vec<String>,
    /// A weighted sum of summary.json metrics to minimise, e.g.
    /// `z_e.steady_max_abs + 1e-4*effort_F_q` [default: z_e.iae + W*tv_F_q, W = 0.5 / the
    /// vehicle's pitch-torque authority].
    #[arg(long, value_name = "EXPR")]
    pub objective: Option<String>,
    /// Number of evaluations (candidate parameter sets).
    #[arg(long, default_value_t = 200)]
    pub budget: u64,
    /// Seed of the optimiser and of the robust draws.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// CMA-ES population (restarts double it) [default: 4 + floor(3 ln(number of --param)), CMA-ES's].
    #[arg(long)]
    pub population: Option<u64>,
    /// Robust mode: perturb a key in every evaluation's runs, as `sweep --vary` does
    /// (repeatable; needs --runs).
    #[arg(long = "robust", value_name = "KEY=DIST")]
    pub robust: Vec<String>,
    /// Robust mode: runs per evaluation (the same draws for every candidate).
    #[arg(long)]
    pub runs: Option<u64>,
    /// Robust mode: how an evaluation's runs are combined: mean, p95 or max [default: mean].
    #[arg(long, value_name = "mean|p95|max")]
    pub aggregate: Option<String>,
    /// Controller to tune (same as --set controller.kind=NAME).
    #[arg(long)]
    pub controller: Option<String>,
    /// Output directory [default: runs/<scenario name>-<controller>-tune].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads [default: RAYON_NUM_THREADS or one per CPU].
    #[arg(long, short = 'j', value_parser = clap::value_parser!(u64).range(1..1025))]
    pub threads: Option<u64>,
    /// Print only errors and warnings (no progress bar, no summary).
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct PlotArgs {
    /// A directory written by `auvpf run`, `compare`, `sweep`, `merge` or `tune`.
    pub dir: PathBuf,
    /// Image format.
    #[arg(long, default_value = "png", value_parser = ["png", "svg"])]
    pub format: String,
    /// Where to write the figures [default: DIR/plots].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Image width in pixels.
    #[arg(long, default_value_t = 1200)]
    pub width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 800)]
    pub height: u32,
    /// Show only T0 <= t <= T1 (seconds) in the time plots and the path, e.g. `--window 70:85`.
    #[arg(long, value_name = "T0:T1", value_parser = parse_window)]
    pub window: Option<(f64, f64)>,
    /// Sweep figures: logarithmic metric axes wherever a value is positive [default: per
    /// metric, log when the values span more than two decades].
    #[arg(long, conflicts_with = "linear")]
    pub log: bool,
    /// Sweep figures: linear metric axes over every value (no log, no clipping of outliers).
    #[arg(long)]
    pub linear: bool,
}

/// A count of at least 1 (`--every`, `--runs`).
fn at_least_one(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(0) => Err("must be at least 1".into()),
        Ok(n) => Ok(n),
        Err(e) => Err(format!("`{s}` is not a whole number: {e}")),
    }
}

fn parse_window(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(':')
        .ok_or("expected T0:T1 in seconds, e.g. 70:85")?;
    let parse = |v: &str| v.trim().parse::<f64>().map_err(|e| format!("`{v}`: {e}"));
    let (t0, t1) = (parse(a)?, parse(b)?);
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(format!("need finite T0 < T1, got {t0}:{t1}"));
    }
    Ok((t0, t1))
}

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A directory written by `auvpf run`, `compare`, `sweep`, `merge` or `tune`.
    pub dir: PathBuf,
}

#[derive(Debug, Args)]
pub struct ScenariosArgs {
    #[command(subcommand)]
    pub action: Option<ScenariosAction>,
}

#[derive(Debug, Subcommand)]
pub enum ScenariosAction {
    /// Print a scenario file: a built-in one (by name) or one of yours (by path).
    #[command(after_help = examples::SCENARIOS_SHOW)]
    Show {
        /// A built-in scenario name or a path to a .toml file.
        name: String,
    },
}

#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Replicates per grid point (random keys are drawn afresh for each); total runs =
    /// RUNS × (product of the grid/list sizes) × (number of --controllers).
    #[arg(long, default_value_t = 1, value_parser = at_least_one)]
    pub runs: u64,
    /// Vary a scenario key (dotted, as --set): uniform:LO:HI, normal:MEAN:SD,
    /// scale-uniform:LO:HI, choice:A,B,..., grid:LO:HI:STEPS, list:A,B,..., seq:START[:STEP]
    /// (repeatable).
    #[arg(long = "vary", value_name = "KEY=DIST")]
    pub vary: Vec<String>,
    /// Seed of the random draws: run parameters depend only on the seed and the run index.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Run every parameter set once per controller (comma-separated machine names).
    #[arg(long, value_delimiter = ',', value_name = "A,B")]
    pub controllers: Vec<String>,
    /// Output directory [default: runs/<scenario name>-sweep, or
    /// runs/<name>-sweep-shard-K-of-M with --shard].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Run only shard K of M (runs with index ≡ K−1 mod M); combine with `auvpf merge`.
    #[arg(long, value_name = "K/M")]
    pub shard: Option<String>,
    /// Also write a run directory (trajectory.csv, summary.json, scenario.toml) per run
    /// under OUT/runs/<index>/.
    #[arg(long)]
    pub keep_trajectories: bool,
    /// With --keep-trajectories: record every N-th sample.
    #[arg(long, default_value_t = 10, value_parser = at_least_one, requires = "keep_trajectories")]
    pub every: u64,
    /// Worker threads [default: RAYON_NUM_THREADS or one per CPU].
    #[arg(long, short = 'j', value_parser = clap::value_parser!(u64).range(1..1025))]
    pub threads: Option<u64>,
    /// Continue the interrupted sweep in OUT (same command): finished runs are kept, the
    /// others run; refused if OUT holds a sweep with another definition.
    #[arg(long)]
    pub resume: bool,
    /// Output format of the rows: csv (runs.csv) or parquet (runs.parquet beside runs.csv).
    #[arg(long, default_value = "csv", value_name = "csv|parquet")]
    pub format: String,
    /// Print only errors and warnings.
    #[arg(long, short)]
    pub quiet: bool,
    /// Runs per batch (rows reach the disk batch by batch) [default: AUVPF_SWEEP_BATCH, or
    /// max(256, 32 per thread)]. Results do not depend on it.
    #[arg(long, hide = true, value_parser = at_least_one)]
    pub batch: Option<u64>,
    /// Step N runs together in SIMD lanes (1, 2, 4 or 8): the paper vehicle with
    /// Controller 1 on the tanh or sine path in a calm sea (uncertain, case1, case2) only,
    /// every other run alone; results are byte-identical to N = 1. Not with
    /// --keep-trajectories.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub lanes: u64,
}

#[derive(Debug, Args)]
pub struct MergeArgs {
    /// Shard directories of one sweep (every shard exactly once).
    #[arg(required = true)]
    pub dirs: Vec<PathBuf>,
    /// Output directory [default: runs/<scenario name>-sweep].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Output format of the rows: csv (runs.csv) or parquet (runs.parquet beside runs.csv).
    #[arg(long, default_value = "csv", value_name = "csv|parquet")]
    pub format: String,
    /// Print only errors.
    #[arg(long, short)]
    pub quiet: bool,
}

#[derive(Debug, Args)]
pub struct ServeArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    /// Ticks per second [default: the controller's sample rate 1/T]. Every tick is one
    /// controller sample whatever the rate, so the run is `auvpf run`'s bit for bit.
    #[arg(long, value_name = "HZ")]
    pub rate: Option<f64>,
    /// Wall-clock seconds to serve: ceil(S × rate) ticks, the scenario shortened to them
    /// [default: the whole scenario].
    #[arg(long, value_name = "S")]
    pub duration: Option<f64>,
    /// Run the loop under SCHED_FIFO at this priority (1–99); refused (no root or
    /// CAP_SYS_NICE): a warning, and the normal scheduler.
    #[arg(long, value_name = "PRIO", value_parser = clap::value_parser!(i32).range(1..=99))]
    pub fifo: Option<i32>,
    /// Lock the process's memory (mlockall); refused: a warning, and unlocked memory.
    #[arg(long)]
    pub mlock: bool,
    /// Also write the run directory (trajectory.csv, summary.json, scenario.toml) and
    /// timing.json (the jitter statistics) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// With --out: record every N-th sample in trajectory.csv.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    pub every: u64,
    /// Controller to use (same as --set controller.kind=NAME).
    #[arg(long)]
    pub controller: Option<String>,
}

#[derive(Debug, Args)]
pub struct ServeWebArgs {
    /// The port to listen on (0: any free port; the address is printed).
    #[arg(long, default_value_t = 8080)]
    pub port: u16,
    /// The built page (scripts/build-web.sh writes it).
    #[arg(long, default_value = "web/dist")]
    pub dir: PathBuf,
    /// The address to listen on (0.0.0.0 to let other machines in).
    #[arg(long, default_value = "127.0.0.1")]
    pub bind: String,
}

/// Where on the ROS 2 bus (both ends must agree).
#[cfg(feature = "ros2")]
#[derive(Debug, Args, Clone)]
pub struct BusArgs {
    /// Absolute namespace of the topics <ns>/odom, <ns>/state, <ns>/command.
    #[arg(long, default_value = "/auvpf")]
    pub namespace: String,
    /// DDS domain [default: $ROS_DOMAIN_ID, else 0].
    #[arg(long, value_name = "ID")]
    pub domain: Option<u16>,
    /// Run under SCHED_FIFO at this priority (1–99), the bus's own threads too (they
    /// inherit it); refused (no root or CAP_SYS_NICE): a warning, and the normal scheduler.
    #[arg(long, value_name = "PRIO", value_parser = clap::value_parser!(i32).range(1..=99))]
    pub fifo: Option<i32>,
}

#[cfg(feature = "ros2")]
#[derive(Debug, Args)]
pub struct Ros2Args {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub bus: BusArgs,
    /// The measurement: `state` (auvpf_msgs/VehicleState on <ns>/state, exact) or
    /// `odometry` (nav_msgs/Odometry on <ns>/odom, ENU/FLU: what any ROS 2 vehicle
    /// publishes; its pitch quaternion costs an ulp now and then).
    #[arg(long, default_value = "state")]
    pub input: String,
    /// Give up when no state came for S seconds.
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    pub idle_timeout: f64,
    /// Controller to use (same as --set controller.kind=NAME).
    #[arg(long)]
    pub controller: Option<String>,
}

#[cfg(feature = "ros2")]
#[derive(Debug, Args)]
pub struct SimServeArgs {
    #[command(flatten)]
    pub scenario: ScenarioArgs,
    #[command(flatten)]
    pub bus: BusArgs,
    /// Free-running on the wall clock instead of lock-stepped: a command later than half
    /// a tick is not applied at its sample (the newest one is held).
    #[arg(long)]
    pub real_time: bool,
    /// With --real-time: ticks per second [default: the scenario's 1/T]; every tick is
    /// one sample whatever the rate.
    #[arg(long, value_name = "HZ", requires = "real_time")]
    pub rate: Option<f64>,
    /// Give up when a sample's command has not come for S seconds.
    #[arg(long, value_name = "S", default_value_t = 60.0)]
    pub timeout: f64,
    /// Write the run directory (trajectory.csv, summary.json, scenario.toml) and
    /// bus.json (the round trips) into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// With --out: record every N-th sample in trajectory.csv.
    #[arg(long, default_value_t = 10, value_parser = at_least_one)]
    pub every: u64,
    /// Controller the node runs (same as --set controller.kind=NAME): names the signals.
    #[arg(long)]
    pub controller: Option<String>,
}
