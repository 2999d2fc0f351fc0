//! The Examples sections of `auvpf --help` and of every subcommand's `--help`.
//!
//! They form one sequence: run in an empty directory in the order of the help (`auvpf
//! --help`, then each command as `auvpf --help` lists it, a command's own subcommands right
//! after it), every example works, using only what the examples before it wrote.
//! `tests/messages.rs` takes them from the help texts and runs them so, in a shell (globs
//! and redirections as typed). Format, which that test parses: a command starts with
//! `  auvpf `; it ends at two spaces (its description follows) or at the end of the line,
//! and a trailing ` \` continues it on the next line; other lines are descriptions.

macro_rules! top_head {
    () => {
        "\
Examples (in an empty directory, each works after the ones before it):
  auvpf scenarios                                  list the built-in scenarios
  auvpf scenarios show uncertain > my.toml         save one as an editable file
  auvpf run uncertain --plot                       the paper's §5.2 run, figures in runs/uncertain/plots
  auvpf run my.toml --set controller.k1=2          your file, one key overridden
  auvpf compare uncertain --plot                   every controller on the same scenario and disturbances
  auvpf plot runs/uncertain-compare --window 70:85
                                                   the comparison's figures again, zoomed on t = 70–85 s
  auvpf report runs/uncertain-compare              one self-contained report.html
  auvpf sweep uncertain --runs 20 --vary plant.scale.m11=uniform:0.7:1.3 --shard 1/2
  auvpf sweep uncertain --runs 20 --vary plant.scale.m11=uniform:0.7:1.3 --shard 2/2
                                                   a seeded Monte Carlo campaign in two shards
                                                   (two machines, or two jobs of a cluster)
  auvpf merge runs/uncertain-sweep-shard-*         join the shards into runs/uncertain-sweep
  auvpf tune remus-tanh --param controller.k1=0.2:20:log --budget 30
                                                   gains for your vehicle (seeded CMA-ES)
  auvpf serve uncertain --duration 1 --fifo 50 --mlock
                                                   the closed loop in real time for 1 s: jitter, misses
  auvpf serve-web --port 0                         the browser playground, on a free port it prints
                                                   (build it first: scripts/build-web.sh; Ctrl-C stops)
"
    };
}

/// The bus's two commands: the node in the background, the plant in the foreground (the
/// shell's status is the foreground one's; the other ends by itself after the last sample).
#[cfg(feature = "ros2")]
macro_rules! top_ros2 {
    () => {
        "
  auvpf ros2 uncertain --set duration=2 & auvpf sim-serve uncertain --set duration=2 --out runs/bus
                                                   controller and plant as two ROS 2 processes,
                                                   lock-stepped: runs/bus is auvpf run's, bit for bit
  auvpf sim-serve uncertain --set duration=2 --real-time & auvpf ros2 uncertain --set duration=2
                                                   the plant at real time: round trip, late commands"
    };
}
#[cfg(not(feature = "ros2"))]
macro_rules! top_ros2 {
    () => {
        ""
    };
}

macro_rules! top_tail {
    () => {
        "
Every command's --help has examples of its own, which continue these.
Keys are those of the scenario files (auvpf scenarios show NAME); every command refuses
bad input before running anything, naming the key (exit 2)."
    };
}

/// After `auvpf --help`'s command list: one example or more per command (`ros2` and
/// `sim-serve` with the `ros2` feature).
pub const TOP: &str = concat!(top_head!(), top_ros2!(), top_tail!());

/// `auvpf run --help`.
pub const RUN: &str = "\
Examples:
  auvpf run uncertain                              the paper's §5.2 run → runs/uncertain/
  auvpf run uncertain --controller fuzzy-smc --out runs/fuzzy
                                                   another controller, into another directory
  auvpf run case1 --plot                           §5.3 Case 1 with its figures (every sample drawn)
  auvpf run remus-tanh --set controller.k1=2 --set duration=60
                                                   the REMUS 100 dive, two keys overridden
  auvpf run runs/uncertain/scenario.toml --out runs/again
                                                   a run again, bit for bit, from its scenario.toml
  auvpf run uncertain --every 1 --quiet --out runs/full-rate
                                                   every 1 ms sample in trajectory.csv, no table";

/// `auvpf compare --help`.
pub const COMPARE: &str = "\
Examples:
  auvpf compare case1                              the paper's three controllers → runs/case1-compare/
  auvpf compare remus-tanh --controllers eso-ntd-backstepping,pid-depth
                                                   two of the REMUS 100's controllers
  auvpf compare case2 high-bandwidth --plot        two scenarios against each other (Fig. 22)
                                                   → runs/case2-vs-high-bandwidth-compare/
  auvpf compare remus-tanh --tuned runs/remus-tanh-eso-ntd-backstepping-tune
                                                   a controller with the best values of its tune
                                                   (auvpf tune --help: several, compared fairly)";

/// `auvpf plot --help`.
pub const PLOT: &str = "\
Examples:
  auvpf plot runs/uncertain                        a run's figures → runs/uncertain/plots/
  auvpf plot runs/uncertain-compare --format svg --out figures
                                                   a comparison's, as SVG, into figures/
  auvpf plot runs/case2-vs-high-bandwidth-compare --window 70:85
                                                   zoomed on t = 70–85 s, around the switch at 75 s
  auvpf plot runs/uncertain-sweep                  a sweep's histograms and scatter plots
  auvpf plot runs/remus-tanh-eso-ntd-backstepping-tune
                                                   a tune's objective and parameters per evaluation";

/// `auvpf report --help`.
pub const REPORT: &str = "\
Examples:
  auvpf report runs/uncertain                      → runs/uncertain/report.html
  auvpf report runs/uncertain-compare              a comparison: the metric table and every figure
  auvpf report runs/uncertain-sweep                a sweep: statistics, histograms, scatter plots
  auvpf report runs/remus-tanh-eso-ntd-backstepping-tune
                                                   a tune: its definition, best values and figures";

/// `auvpf scenarios --help`.
pub const SCENARIOS: &str = "\
Examples:
  auvpf scenarios                                  every built-in scenario, one line each
  auvpf scenarios show remus-tanh > remus.toml     one as a file to edit (every key, commented)
  auvpf run remus.toml --set duration=30           then run your file";

/// `auvpf scenarios show --help`.
pub const SCENARIOS_SHOW: &str = "\
Examples:
  auvpf scenarios show case2                       print §5.3 Case 2's scenario
  auvpf scenarios show nominal > nominal.toml      save it to edit
  auvpf scenarios show nominal.toml                print a file of yours";

/// `auvpf sweep --help`.
pub const SWEEP: &str = "\
Examples:
  auvpf sweep uncertain --runs 20 --vary plant.scale.m11=uniform:0.7:1.3 --seed 2 --out runs/m11
                                                   20 plants, m11 off by up to 30 % (seed 2)
  auvpf sweep case2 --runs 4 --vary disturbance.seed=seq:1 \\
      --controllers eso-ntd-backstepping,fuzzy-smc
                                                   4 noise seeds, each run by two controllers
  auvpf sweep case1 --vary controller.k1=grid:1:9:5 --out runs/k1-grid
                                                   a grid of five gains
  auvpf sweep uncertain --runs 20 --vary plant.scale.m11=uniform:0.7:1.3 --resume
                                                   finish an interrupted sweep: the same command
                                                   again with --resume (finished runs are kept)";

/// `auvpf merge --help`.
pub const MERGE: &str = "\
Examples:
  auvpf sweep uncertain --runs 10 --vary plant.scale.m22=uniform:0.7:1.3 --shard 1/2 --out shards/1
  auvpf sweep uncertain --runs 10 --vary plant.scale.m22=uniform:0.7:1.3 --shard 2/2 --out shards/2
                                                   half of a campaign each (e.g. two cluster jobs)
  auvpf merge shards/* --out runs/m22              join them: the files of one unsharded sweep";

/// `auvpf tune --help`.
pub const TUNE: &str = "\
Examples:
  auvpf tune remus-tanh --controller backstepping --budget 30 \\
      --param controller.k1=0.2:20:log --param controller.delta=0.8:12.8:log
                                                   two gains of the back-stepping baseline
                                                   → runs/remus-tanh-backstepping-tune/
  auvpf run runs/remus-tanh-backstepping-tune/best.toml
                                                   its best run again
  auvpf compare remus-tanh --tuned runs/remus-tanh-eso-ntd-backstepping-tune \\
      runs/remus-tanh-backstepping-tune
                                                   two controllers, each tuned alike, compared
  auvpf tune uncertain --param controller.k1=0.5:10:log --budget 10 \\
      --robust plant.scale.m11=uniform:0.7:1.3 --runs 3 --objective 'z_e.steady_max_abs + 1e-4*effort_F_q'
                                                   robust: every candidate on the same 3 perturbed plants";

/// `auvpf serve --help`. Each takes its --duration of wall clock.
pub const SERVE: &str = "\
Examples:
  auvpf serve uncertain --duration 1               1 s of the §5.2 loop at its 1 kHz: wake-up
                                                   latency, compute time, deadline misses
  auvpf serve uncertain --duration 1 --fifo 50 --mlock --out runs/rt
                                                   under SCHED_FIFO 50, memory locked (root or
                                                   CAP_SYS_NICE; else warned), timing.json too
  auvpf serve case2 --rate 100 --duration 0.5      paced at 100 Hz: a slower wall clock, the
                                                   same samples as auvpf run";

/// `auvpf serve-web --help`. A server runs until it is stopped: the sequence test starts
/// it, fetches its page and stops it.
pub const SERVE_WEB: &str = "\
Examples:
  auvpf serve-web --port 0                         a free port, printed (default 8080; the page:
                                                   scripts/build-web.sh)
  auvpf serve-web --port 0 --bind 0.0.0.0          other machines in too";

/// `auvpf ros2 --help`.
#[cfg(feature = "ros2")]
pub const ROS2: &str = "\
Examples:
  auvpf ros2 uncertain --set duration=2 & auvpf sim-serve uncertain --set duration=2
                                                   the node answers sim-serve's 2001 states
  auvpf ros2 remus-tanh --set duration=1 --input odometry --namespace /remus & auvpf sim-serve remus-tanh --set duration=1 --namespace /remus
                                                   on nav_msgs/Odometry (ENU/FLU) alone, as from
                                                   any ROS 2 vehicle: within an ulp of the pitch
  auvpf ros2 remus-helix --set duration=2 & auvpf sim-serve remus-helix --set duration=2
                                                   3-D (SPEC §17): the 12 states in, the yaw torque
                                                   and rudder too out";

/// `auvpf sim-serve --help`.
#[cfg(feature = "ros2")]
pub const SIM_SERVE: &str = "\
Examples:
  auvpf sim-serve uncertain --set duration=2 --out runs/bus2 & auvpf ros2 uncertain --set duration=2
                                                   lock-stepped: runs/bus2 equals auvpf run's
  auvpf sim-serve uncertain --set duration=1 --real-time --rate 100 & auvpf ros2 uncertain --set duration=1
                                                   free-running at 100 Hz: the round trip and the
                                                   samples whose command came late";
