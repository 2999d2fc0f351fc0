use crate::cli::{PlotArgs, ReportArgs};
use crate::report::Report;
use auvpf_plot::{
    plot_dir, plot_dir_full_rate, write_report, AxisChoice, Envelope, Format, FullRate, PlotOptions,
};
use auvpf_sim::metrics::Metrics;
use auvpf_sim::recorder::Sink;
use auvpf_sim::three_d::simulate_scenario as simulate;
use auvpf_sim::Scenario;
use std::path::Path;
use std::process::ExitCode;
use std::str::FromStr;

fn print_result(r: &auvpf_plot::PlotReport) {
    for note in &r.skipped {
        errln!("note: {note}");
    }
    for p in &r.written {
        outln!("wrote {}", p.display());
    }
}

/// Builds a full-rate [`Envelope`] from every sample of a re-simulation.
struct EnvelopeSink {
    t_end: f64,
    envelope: Option<Envelope>,
}

impl Sink for EnvelopeSink {
    fn begin(&mut self, columns: &[&'static str]) -> std::io::Result<()> {
        self.envelope = Envelope::new(columns, self.t_end);
        Ok(())
    }

    fn row(&mut self, values: &[f64]) -> std::io::Result<()> {
        if let Some(e) = &mut self.envelope {
            e.push(values);
        }
        Ok(())
    }
}

/// Every sample of one run as an envelope: the scenario simulated again, recording every
/// sample into the envelope instead of a file. The simulation is deterministic (seeded
/// noise), so this is the same run; it is checked by comparing the metrics with the first
/// pass (`metrics`), and None (figures from trajectory.csv) if they differ.
fn full_rate_envelope(s: &Scenario, metrics: &Metrics) -> Option<Envelope> {
    let mut sink = EnvelopeSink {
        t_end: s.duration,
        envelope: None,
    };
    let again = simulate(s, 1, &mut sink).ok()?;
    same_metrics(&again.metrics, metrics)
        .then_some(sink.envelope)
        .flatten()
}

/// Whether two runs' metrics are bit for bit the same, NaN (a failed run's) included.
fn same_metrics(a: &Metrics, b: &Metrics) -> bool {
    let (a, b) = (a.scalars(), b.scalars());
    a.len() == b.len()
        && a.iter()
            .zip(&b)
            .all(|((n, x), (m, y))| n == m && x.to_bits() == y.to_bits())
}

/// Figures into `DIR/plots/` right after a run or comparison (`--plot`), drawn from every
/// sample: `runs` are the (label, scenario, metrics) of the runs just written (label = the
/// sub-directory of a comparison, any name for a single run).
pub fn plot_after_run(dir: &Path, runs: &[(String, &Scenario, &Metrics)]) -> Result<(), Report> {
    let envelopes: Vec<(String, Option<Envelope>)> = std::thread::scope(|scope| {
        let handles: Vec<_> = runs
            .iter()
            .map(|(label, s, m)| scope.spawn(move || (label.clone(), full_rate_envelope(s, m))))
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|_| (String::new(), None)))
            .collect()
    });
    let mut full = FullRate::new();
    for (label, env) in envelopes {
        match env {
            Some(e) => full.insert(label, e),
            None => errln!(
                "note: {label}: the full-rate re-run did not reproduce the run; its figures \
                 are drawn from trajectory.csv"
            ),
        }
    }
    let r = plot_dir_full_rate(dir, &PlotOptions::default(), &full).map_err(Report::failed)?;
    print_result(&r);
    Ok(())
}

/// Refuses a DIR argument that does not exist or is not a directory, saying which.
fn check_dir(dir: &Path) -> Result<(), Report> {
    let reason = match std::fs::metadata(dir) {
        Ok(m) if m.is_dir() => return Ok(()),
        Ok(_) => "not a directory".to_owned(),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            "no such directory (auvpf run, compare, sweep, merge or tune writes one)".to_owned()
        }
        Err(e) => format!("cannot be read: {e}"),
    };
    Err(Report::input(format!("{}: {reason}", dir.display())))
}

pub fn plot(a: PlotArgs) -> Result<ExitCode, Report> {
    let format =
        Format::from_str(&a.format).map_err(|e| Report::input(format!("--format: {e}")))?;
    check_dir(&a.dir)?;
    let opts = PlotOptions {
        format,
        out_dir: a.out,
        width: a.width,
        height: a.height,
        window: a.window,
        scale: match (a.log, a.linear) {
            (true, _) => AxisChoice::Log,
            (_, true) => AxisChoice::Linear,
            _ => AxisChoice::Auto,
        },
    };
    let r = plot_dir(&a.dir, &opts).map_err(|e| match e {
        auvpf_plot::PlotError::Options { .. } | auvpf_plot::PlotError::UnknownDir { .. } => {
            Report::input(e)
        }
        other => Report::failed(other),
    })?;
    print_result(&r);
    Ok(ExitCode::SUCCESS)
}

pub fn report(a: ReportArgs) -> Result<ExitCode, Report> {
    check_dir(&a.dir)?;
    let path = write_report(&a.dir).map_err(|e| match e {
        auvpf_plot::PlotError::UnknownDir { .. } => Report::input(e),
        other => Report::failed(other),
    })?;
    outln!("wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Issue 9, item 4: `--plot` draws every sample. The re-simulation must see every one
    /// of the run's samples and reproduce its metrics; a mismatch falls back to the CSV.
    #[test]
    fn full_rate_envelope_sees_every_sample_of_the_same_run() {
        let source = auvpf_sim::builtin::resolve("case2").unwrap();
        let (s, _) = Scenario::load(&source, &["duration=3".to_owned()]).unwrap();
        let mut sink = auvpf_sim::recorder::NullSink;
        let first = simulate(&s, 10, &mut sink).unwrap();
        let env = full_rate_envelope(&s, &first.metrics).expect("same run");
        assert_eq!(env.samples(), first.samples);
        assert_eq!(env.samples(), 3001, "3 s at T = 1 ms, every sample");
        let mut other = first.metrics.clone();
        other.z_e.rms *= 1.0 + 1e-12;
        assert!(full_rate_envelope(&s, &other).is_none(), "not the same run");
        // A failed run's NaN metrics still compare equal to themselves.
        let mut failed = first.metrics.clone();
        failed.effort_f_u = f64::NAN;
        assert!(same_metrics(&failed, &failed.clone()));
        assert!(!same_metrics(&failed, &first.metrics));
    }
}
