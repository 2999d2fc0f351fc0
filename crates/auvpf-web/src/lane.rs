//! One run in the page: a scenario (a built-in one with `--set` overrides, exactly as the
//! CLI reads them), its closed loop advanced a chunk of samples at a time by the
//! simulator's own [`Stepper`], and the rows recorded since the last chunk.

use crate::hash::TrajectoryHash;
use auvpf_sim::build::{self, AnyController, AnyPath};
use auvpf_sim::recorder::Sink;
use auvpf_sim::run::{RunOutcome, Stepper};
use auvpf_sim::{builtin, Scenario, ScenarioError};
use std::io;

/// The rows recorded since the last chunk, and the hash of every row so far.
#[derive(Debug, Default)]
struct Rows {
    /// Row-major values of the last chunk's rows.
    chunk: Vec<f64>,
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
        self.chunk.extend_from_slice(values);
        self.count += 1;
        Ok(())
    }
}

/// A scenario being simulated in the page.
pub struct Lane {
    /// The built-in scenario it starts from.
    base: String,
    /// The `KEY=VALUE` overrides, in the order given.
    sets: Vec<String>,
    scenario: Scenario,
    warnings: Vec<String>,
    path: AnyPath,
    columns: Vec<&'static str>,
    stepper: Option<Stepper<Box<AnyController>>>,
    outcome: Option<RunOutcome>,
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
        let (scenario, warnings) = Scenario::load(&source, sets)?;
        let ctrl = Box::new(build::controller(&scenario)?);
        let stepper = Stepper::new(&scenario, ctrl, every)?;
        Ok(Self {
            base: base.into(),
            sets: sets.to_vec(),
            path: build::path(&scenario)?,
            warnings,
            columns: stepper.columns(),
            stepper: Some(stepper),
            scenario,
            outcome: None,
            rows: Rows::default(),
        })
    }

    /// Simulates up to `max_samples` more samples; returns how many rows they recorded
    /// (then in [`Lane::chunk`]). Returns 0 once the run has ended.
    pub fn step(&mut self, max_samples: u64) -> usize {
        self.rows.chunk.clear();
        let Some(stepper) = self.stepper.as_mut() else {
            return 0;
        };
        for _ in 0..max_samples {
            // `Rows` never fails, so neither does the step.
            if !stepper.step(&mut self.rows).unwrap_or(false) {
                break;
            }
        }
        if stepper.is_done() {
            self.outcome = self.stepper.take().map(Stepper::finish);
        }
        self.rows.chunk.len() / self.columns.len()
    }

    /// The rows of the last [`Lane::step`], row-major in the order of [`Lane::columns`].
    pub fn chunk(&self) -> &[f64] {
        &self.rows.chunk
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
    pub fn path(&self) -> &AnyPath {
        &self.path
    }

    /// Samples simulated so far and in the whole run.
    pub fn progress(&self) -> (u64, u64) {
        let total = self.scenario.steps() + 1;
        match (&self.stepper, &self.outcome) {
            (Some(s), _) => (s.samples(), total),
            (None, Some(o)) => (o.samples, total),
            (None, None) => (0, total),
        }
    }

    /// The outcome, once the run has ended.
    pub fn outcome(&self) -> Option<&RunOutcome> {
        self.outcome.as_ref()
    }

    /// The hash of every row recorded so far ([`crate::hash`]).
    pub fn hash(&self) -> TrajectoryHash {
        self.rows.hash
    }

    /// Rows recorded so far.
    pub fn rows_recorded(&self) -> u64 {
        self.rows.count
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
    use auvpf_sim::recorder::MemorySink;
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
