//! One run in the page: a scenario (a built-in one with `--set` overrides, exactly as the
//! CLI reads them), its closed loop advanced a chunk of samples at a time, and the rows
//! recorded so far (all of them are kept: the page downloads them as `trajectory.csv`).
//!
//! A vertical-plane run is stepped by the simulator's own [`Stepper`]. A 3-D run (SPEC
//! §17) is [`three_d::simulate`], the loop `auvpf run` calls, which has no resumable
//! stepper: the first [`Lane::step`] computes the whole run (the rows `auvpf run`
//! records), and the steps then hand its rows out a chunk of samples at a time. The page
//! runs that first step in a worker (`web/worker.js`) and draws the rows at the speed
//! asked for, as it draws a vertical run.

use crate::hash::TrajectoryHash;
use auvpf_core::path3::Path3;
use auvpf_sim::build::{self, AnyController, AnyPath};
use auvpf_sim::load::Source;
use auvpf_sim::paths::AnyPath3;
use auvpf_sim::recorder::{CsvSink, MemorySink, Sink};
use auvpf_sim::run::{RunOutcome, Stepper};
use auvpf_sim::{builtin, three_d, Scenario, ScenarioError};
use std::io;
use std::ops::Range;

/// The file name an edited scenario goes by (in the command the page shows).
pub const EDITED: &str = "scenario.toml";

/// Every row recorded so far, the ones the last step recorded, and their hash.
#[derive(Debug, Default)]
struct Rows {
    /// Row-major values of every row so far.
    all: Vec<f64>,
    /// The last step's rows: a range of `all`'s indices.
    chunk: Range<usize>,
    hash: TrajectoryHash,
    /// Rows recorded in all.
    count: u64,
}

impl Sink for Rows {
    fn begin(&mut self, _: &[&'static str]) -> io::Result<()> {
        Ok(())
    }
    fn row(&mut self, values: &[f64]) -> io::Result<()> {
        self.hash.push_row(values);
        self.all.extend_from_slice(values);
        self.count += 1;
        Ok(())
    }
}

/// How a lane's run advances.
enum Engine {
    /// A vertical-plane run, stepped (None once it has ended).
    Vertical(Option<Box<Stepper<Box<AnyController>>>>),
    /// A 3-D run (SPEC §17): computed whole by the first step.
    ThreeD {
        /// The whole run's outcome, once computed.
        computed: Option<Box<RunOutcome>>,
        /// Samples handed out so far.
        samples: u64,
        /// Rows handed out so far.
        rows: usize,
    },
}

/// The path of a lane's scenario, for drawing it.
pub enum LanePath {
    /// A vertical-plane path z_F(x_F) (m).
    Vertical(AnyPath),
    /// A 3-D path p_F(ω) (m; SPEC §17).
    ThreeD(AnyPath3),
}

/// A scenario being simulated in the page.
pub struct Lane {
    /// The built-in scenario it starts from.
    base: String,
    /// The `KEY=VALUE` overrides, in the order given.
    sets: Vec<String>,
    scenario: Scenario,
    warnings: Vec<String>,
    path: LanePath,
    columns: Vec<&'static str>,
    every: u64,
    engine: Engine,
    outcome: Option<RunOutcome>,
    /// Why the run could not be computed (a bug: a loaded scenario runs).
    error: Option<String>,
    rows: Rows,
}

impl Lane {
    /// Loads built-in scenario `base` with `sets` (`controller.k1=3`, as `--set` takes
    /// them) and prepares its run, recording every `every`-th sample as `auvpf run
    /// --every` does. Refuses what the CLI refuses, with the CLI's message.
    pub fn load(base: &str, sets: &[String], every: u64) -> Result<Self, ScenarioError> {
        let source = match builtin::builtin(base) {
            Some(_) => builtin::resolve(base)?,
            None => {
                return Err(ScenarioError::UnknownScenario {
                    name: base.into(),
                    suggestion: auvpf_sim::named::did_you_mean(
                        base,
                        builtin::BUILTIN.iter().map(|(n, _)| *n),
                    ),
                    known: builtin::names(),
                })
            }
        };
        Self::from_source(base, &source, sets, every)
    }

    /// Loads a scenario file's text (the page's editor) as `auvpf run scenario.toml
    /// --set …` reads the file, and prepares its run like [`Lane::load`].
    pub fn load_text(text: &str, sets: &[String], every: u64) -> Result<Self, ScenarioError> {
        let source = Source {
            origin: EDITED.into(),
            text: text.into(),
        };
        Self::from_source(EDITED, &source, sets, every)
    }

    /// The scenario of `source` with `sets`, run as `auvpf run BASE --set …` runs it.
    fn from_source(
        base: &str,
        source: &Source,
        sets: &[String],
        every: u64,
    ) -> Result<Self, ScenarioError> {
        let (scenario, warnings) = Scenario::load(source, sets)?;
        let every = every.max(1);
        let (engine, columns, path) = if three_d::is_3d(&scenario) {
            let engine = Engine::ThreeD {
                computed: None,
                samples: 0,
                rows: 0,
            };
            let path = LanePath::ThreeD(three_d::path(&scenario)?);
            (engine, columns_3d(&scenario)?, path)
        } else {
            let ctrl = Box::new(build::controller(&scenario)?);
            let stepper = Stepper::new(&scenario, ctrl, every)?;
            let columns = stepper.columns();
            let path = LanePath::Vertical(build::path(&scenario)?);
            (Engine::Vertical(Some(Box::new(stepper))), columns, path)
        };
        Ok(Self {
            base: base.into(),
            sets: sets.to_vec(),
            path,
            warnings,
            columns,
            every,
            engine,
            scenario,
            outcome: None,
            error: None,
            rows: Rows::default(),
        })
    }

    /// Whether the scenario came from an edited file ([`Lane::load_text`]).
    pub fn is_edited(&self) -> bool {
        self.base == EDITED
    }

    /// Whether the scenario is a 3-D one (SPEC §17).
    pub fn is_3d(&self) -> bool {
        matches!(self.engine, Engine::ThreeD { .. })
    }

    /// Simulates up to `max_samples` more samples; returns how many rows they recorded
    /// (then in [`Lane::chunk`]). Returns 0 once the run has ended.
    pub fn step(&mut self, max_samples: u64) -> usize {
        let before = self.rows.all.len();
        match &mut self.engine {
            Engine::Vertical(slot) => {
                let Some(stepper) = slot.as_mut() else {
                    self.rows.chunk = before..before;
                    return 0;
                };
                for _ in 0..max_samples {
                    // `Rows` never fails, so neither does the step.
                    if !stepper.step(&mut self.rows).unwrap_or(false) {
                        break;
                    }
                }
                if stepper.is_done() {
                    self.outcome = slot.take().map(|s| s.finish());
                }
                self.rows.chunk = before..self.rows.all.len();
            }
            Engine::ThreeD {
                computed,
                samples,
                rows,
            } => {
                if computed.is_none() && self.error.is_none() && self.outcome.is_none() {
                    match three_d::simulate(&self.scenario, self.every, &mut self.rows) {
                        Ok(o) => *computed = Some(Box::new(o)),
                        Err(e) => self.error = Some(e.to_string()),
                    }
                }
                let Some(o) = computed.as_ref() else {
                    self.rows.chunk = 0..0;
                    return 0;
                };
                let n = self.columns.len();
                let from = *rows;
                *samples = samples.saturating_add(max_samples).min(o.samples);
                // Sample k records a row when k % every == 0: after s samples, ⌈s/every⌉
                // rows; at the end every row the run recorded.
                *rows = if *samples == o.samples {
                    self.rows.all.len() / n
                } else {
                    samples.div_ceil(self.every) as usize
                };
                self.rows.chunk = from * n..*rows * n;
                if *samples == o.samples {
                    self.outcome = computed.take().map(|o| *o);
                }
            }
        }
        self.rows.chunk.len() / self.columns.len()
    }

    /// The rows of the last [`Lane::step`], row-major in the order of [`Lane::columns`].
    pub fn chunk(&self) -> &[f64] {
        &self.rows.all[self.rows.chunk.clone()]
    }

    /// Every row handed out so far, row-major.
    pub fn rows(&self) -> &[f64] {
        &self.rows.all[..self.rows.chunk.end]
    }

    /// The recorded columns (those of `trajectory.csv`).
    pub fn columns(&self) -> &[&'static str] {
        &self.columns
    }

    /// The resolved scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Warnings of the scenario (gains outside Eq. 24's conditions, …).
    pub fn warnings(&self) -> &[String] {
        &self.warnings
    }

    /// The path, for drawing it whole before the run.
    pub fn path(&self) -> &LanePath {
        &self.path
    }

    /// Samples simulated so far and in the whole run.
    pub fn progress(&self) -> (u64, u64) {
        let total = self.scenario.steps() + 1;
        match (&self.engine, &self.outcome) {
            (_, Some(o)) => (o.samples, total),
            (Engine::Vertical(Some(s)), _) => (s.samples(), total),
            (Engine::ThreeD { samples, .. }, _) => (*samples, total),
            (Engine::Vertical(None), None) => (0, total),
        }
    }

    /// The outcome, once the run has ended.
    pub fn outcome(&self) -> Option<&RunOutcome> {
        self.outcome.as_ref()
    }

    /// Why the run could not be computed, if it could not.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Whether the run has ended (or could not run).
    pub fn is_done(&self) -> bool {
        self.outcome.is_some() || self.error.is_some()
    }

    /// The hash of every row recorded so far ([`crate::hash`]; for a 3-D run, once
    /// computed, of all its rows).
    pub fn hash(&self) -> TrajectoryHash {
        self.rows.hash
    }

    /// Rows recorded so far.
    pub fn rows_recorded(&self) -> u64 {
        self.rows.count
    }

    /// The rows handed out so far as `auvpf run` writes `trajectory.csv` (the same
    /// writer: a header, then shortest round-trip floats), the same bytes once the run
    /// has ended.
    pub fn trajectory_csv(&self) -> Vec<u8> {
        let mut csv = CsvSink::new(Vec::new());
        // Writing to a Vec never fails, and every row has the header's length.
        let _ = csv.begin(&self.columns);
        for row in self.rows().chunks(self.columns.len()) {
            let _ = csv.row(row);
        }
        csv.into_inner()
    }

    /// The CLI command that runs the same scenario: `auvpf run NAME --set K=V …`.
    pub fn command(&self) -> String {
        let mut c = format!("auvpf run {}", self.base);
        for s in &self.sets {
            c.push_str(" --set ");
            c.push_str(&shell_word(s));
        }
        c
    }

    /// The scenario as a file for `auvpf run FILE`: every key resolved (what the CLI
    /// writes into a run's `scenario.toml`), after a comment naming the command that
    /// gives the same run.
    pub fn scenario_toml(&self) -> String {
        format!(
            "# Made in the auvpf browser playground. The same run, from the command line:\n\
             #   auvpf run scenario.toml\n\
             #   {}\n\n{}",
            self.command(),
            self.scenario.to_toml()
        )
    }
}

/// The columns of a 3-D run: those the run's first sample records (its loop names them
/// as it starts), from a run of the same scenario ended at t = 0.
fn columns_3d(s: &Scenario) -> Result<Vec<&'static str>, ScenarioError> {
    let mut first = s.clone();
    first.duration = 0.0;
    let mut sink = MemorySink::default();
    three_d::simulate(&first, 1, &mut sink)
        .map_err(|e| ScenarioError::invalid("", format!("the 3-D run does not start: {e}")))?;
    Ok(sink.columns)
}

/// Points of `p` from ω0 over `length` m of arc, `n` of them (n ≥ 2): ω advances by
/// the arc step times dω/ds at each point. [ω, x_F, y_F, z_F] each (unit ω, m).
pub fn path3_points(p: &AnyPath3, omega0: f64, length: f64, n: usize) -> Vec<[f64; 4]> {
    let ds = length / (n.max(2) - 1) as f64;
    let mut omega = omega0;
    (0..n)
        .map(|_| {
            let g = p.geometry(omega);
            let out = [omega, g.p_f[0], g.p_f[1], g.p_f[2]];
            let rate = if g.domega_ds.is_finite() {
                g.domega_ds
            } else {
                0.0
            };
            omega += ds * rate;
            out
        })
        .collect()
}

/// `s` quoted for a POSIX shell when it needs to be.
fn shell_word(s: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "._-=+:/,".contains(c);
    if !s.is_empty() && s.chars().all(plain) {
        s.to_string()
    } else {
        format!("'{}'", s.replace('\'', r"'\''"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use auvpf_sim::run;

    fn sets(s: &[&str]) -> Vec<String> {
        s.iter().map(|x| x.to_string()).collect()
    }

    /// Stepping in uneven chunks records exactly the rows and metrics of one
    /// `run::simulate` (the CLI's loop), on the paper's vehicle, the REMUS and at sea.
    #[test]
    fn chunks_give_the_rows_and_metrics_of_one_run() {
        for (name, extra) in [
            ("uncertain", vec![]),
            ("ocean", vec!["duration=20"]),
            ("remus-tanh", vec!["duration=30"]),
            ("case2", vec!["duration=80", "controller.kind=fuzzy-smc"]),
        ] {
            let overrides = sets(&extra);
            let mut lane = Lane::load(name, &overrides, 10).unwrap();
            let mut rows = Vec::new();
            let mut chunk = 1;
            while lane.outcome().is_none() {
                lane.step(chunk);
                rows.extend_from_slice(lane.chunk());
                chunk = chunk * 7 % 4999 + 1;
            }
            let (s, _) = Scenario::load(&builtin::resolve(name).unwrap(), &overrides).unwrap();
            let mut sink = MemorySink::default();
            let native = run::simulate(&s, 10, &mut sink).unwrap();
            assert_eq!(lane.columns(), &sink.columns[..], "{name}");
            assert_eq!(rows.len(), sink.data.len(), "{name}");
            let same_bits = rows
                .iter()
                .zip(&sink.data)
                .all(|(a, b)| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan()));
            assert!(same_bits, "{name}: rows differ");
            let o = lane.outcome().unwrap();
            assert_eq!(o.metrics, native.metrics, "{name}");
            assert_eq!(
                (o.samples, o.failure.clone()),
                (native.samples, native.failure)
            );
            let mut h = TrajectoryHash::default();
            h.push_row(&sink.data);
            assert_eq!(lane.hash(), h);
            assert_eq!(lane.rows_recorded() as usize, sink.len());
            assert_eq!(lane.step(100), 0, "a finished run stays finished");
        }
    }

    /// A 3-D run handed out in uneven chunks is the rows and metrics of one
    /// `three_d::simulate` (the loop `auvpf run` calls), and its `trajectory.csv` the
    /// bytes the CLI's writer gives: the helix, the lawnmower at sea (waves, current,
    /// pressure depth cell) and a supervised fault with real sensors. Its columns, known
    /// before the run, are the run's.
    #[test]
    fn a_3d_lane_is_the_clis_3d_run() {
        for (name, extra) in [
            ("remus-helix", vec!["duration=12"]),
            ("remus-lawnmower-sea", vec!["duration=6"]),
            ("fault-remus3d-heading-dropout", vec!["duration=31"]),
        ] {
            let overrides = sets(&extra);
            let mut lane = Lane::load(name, &overrides, 10).unwrap();
            assert!(lane.is_3d());
            let columns = lane.columns().to_vec();
            let mut rows = Vec::new();
            let mut chunk = 1;
            while !lane.is_done() {
                let n = lane.step(chunk);
                assert_eq!(n * columns.len(), lane.chunk().len());
                rows.extend_from_slice(lane.chunk());
                assert_eq!(lane.rows(), &rows[..], "{name}");
                chunk = chunk * 7 % 4999 + 1;
            }
            let (s, _) = Scenario::load(&builtin::resolve(name).unwrap(), &overrides).unwrap();
            let mut sink = MemorySink::default();
            let native = three_d::simulate(&s, 10, &mut sink).unwrap();
            assert_eq!(columns, sink.columns, "{name}");
            assert!(
                rows.len() == sink.data.len()
                    && rows
                        .iter()
                        .zip(&sink.data)
                        .all(|(a, b)| a.to_bits() == b.to_bits()),
                "{name}: rows differ"
            );
            let o = lane.outcome().unwrap();
            assert_eq!(o.metrics, native.metrics, "{name}");
            assert!(o.metrics.three_d.is_some());
            assert_eq!((o.samples, &o.failure), (native.samples, &native.failure));
            let mut csv = CsvSink::new(Vec::new());
            three_d::simulate(&s, 10, &mut csv).unwrap();
            assert!(
                lane.trajectory_csv() == csv.into_inner(),
                "{name}: CSV bytes"
            );
            let mut h = TrajectoryHash::default();
            h.push_row(&sink.data);
            assert_eq!(lane.hash(), h);
            assert_eq!(lane.rows_recorded() as usize, sink.len());
            assert_eq!(lane.step(100), 0, "a finished run stays finished");
            assert_eq!(lane.progress(), (native.samples, s.steps() + 1));
        }
    }

    /// A vertical run's `trajectory.csv` is the CLI writer's bytes too.
    #[test]
    fn a_vertical_lane_writes_the_clis_csv() {
        let overrides = sets(&["duration=5"]);
        let mut lane = Lane::load("uncertain", &overrides, 10).unwrap();
        assert!(!lane.is_3d());
        while !lane.is_done() {
            lane.step(123);
        }
        let (s, _) = Scenario::load(&builtin::resolve("uncertain").unwrap(), &overrides).unwrap();
        let mut csv = CsvSink::new(Vec::new());
        run::simulate(&s, 10, &mut csv).unwrap();
        assert!(lane.trajectory_csv() == csv.into_inner());
    }

    /// The downloaded file loads (as `auvpf run FILE` loads it) into the same scenario,
    /// and the command it names does too.
    #[test]
    fn the_scenario_file_and_the_command_give_the_same_scenario() {
        let overrides = sets(&[
            "controller.k1=3.25",
            "controller.eso.omega2=12.5",
            "disturbance.kind=none",
            "sensors.preset=typical",
        ]);
        let lane = Lane::load("uncertain", &overrides, 10).unwrap();
        let text = lane.scenario_toml();
        let file = auvpf_sim::load::Source {
            origin: "scenario.toml".into(),
            text: text.clone(),
        };
        let (from_file, _) = Scenario::load(&file, &[]).unwrap();
        assert_eq!(from_file.to_toml(), lane.scenario().to_toml());
        assert_eq!(from_file.controller.gains.k1, 3.25);
        assert!(text.contains(
            "#   auvpf run uncertain --set controller.k1=3.25 --set controller.eso.omega2=12.5 \
             --set disturbance.kind=none --set sensors.preset=typical\n"
        ));
    }

    /// An edited scenario file runs as `auvpf run scenario.toml` runs it: the helix with
    /// another radius and duration, typed into the resolved file, is the run of the
    /// built-in with those `--set`s (the same scenario, the same rows); a broken file is
    /// refused naming its key.
    #[test]
    fn an_edited_file_is_the_run_of_its_keys() {
        let helix = Lane::load("remus-helix", &[], 10).unwrap();
        let text = helix
            .scenario()
            .to_toml()
            .replacen("duration = 377.0", "duration = 5.0", 1)
            .replacen("radius = 30.0", "radius = 40.0", 1);
        assert!(text.contains("radius = 40.0") && text.contains("duration = 5.0"));
        let mut edited = Lane::load_text(&text, &[], 10).unwrap();
        let mut set =
            Lane::load("remus-helix", &sets(&["duration=5", "path.radius=40"]), 10).unwrap();
        assert_eq!(edited.scenario(), set.scenario());
        assert_eq!(edited.command(), "auvpf run scenario.toml");
        for l in [&mut edited, &mut set] {
            while !l.is_done() {
                l.step(700);
            }
        }
        assert_eq!(edited.hash(), set.hash());
        assert_eq!(edited.rows_recorded(), 501);
        let e = Lane::load_text(&text.replacen("radius = 40.0", "radius = -1.0", 1), &[], 10)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("path.radius"), "{e}");
        let e = Lane::load_text("duration = [", &[], 10)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("scenario.toml"), "{e}");
    }

    #[test]
    fn bad_input_is_refused_with_the_clis_message() {
        let e = Lane::load("uncertian", &[], 10).err().unwrap().to_string();
        assert!(e.contains("did you mean `uncertain`?"), "{e}");
        let e = Lane::load("uncertain", &sets(&["controller.eso.omega1=5000"]), 10)
            .err()
            .unwrap()
            .to_string();
        assert!(e.contains("controller.eso.omega1"), "{e}");
        // A built-in name only: the page never reads files.
        assert!(Lane::load("/etc/passwd", &[], 10).is_err());
    }

    #[test]
    fn shell_words_are_quoted_when_needed() {
        assert_eq!(shell_word("controller.k1=3"), "controller.k1=3");
        assert_eq!(shell_word("a=b c"), "'a=b c'");
        assert_eq!(shell_word("x='y'"), r"'x='\''y'\'''");
    }
}
