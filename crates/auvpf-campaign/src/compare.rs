//! Runs one scenario once per controller (same seed, same disturbances) and tabulates
//! the metrics: `comparison.json`, `comparison.csv`, `comparison.md`.

use crate::integrity::DirWriter;
use crate::output::{run_to_dir, OutputError, RunDirError, Summary};
use auvpf_sim::metrics::Metrics;
use auvpf_sim::scenario::{ControllerKind, Scenario};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// One controller's entry in `comparison.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Entry {
    /// Controller machine name.
    pub name: String,
    /// `"ok"`, `"surfaced"` or `"failed"` (only `"ok"` can be bold).
    pub status: String,
    /// Failure reason, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Metrics as in `summary.json`.
    pub metrics: Metrics,
}

/// `comparison.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    /// Scenario name.
    pub scenario: String,
    /// One entry per controller, in the order asked for.
    pub controllers: Vec<Entry>,
}

/// Runs `base` once per controller in parallel, writing `dir/<controller>/` run directories
/// and the comparison files. The controllers differ only in `controller.kind`.
pub fn compare(
    base: &Scenario,
    kinds: &[ControllerKind],
    dir: &Path,
    every: u64,
) -> Result<Comparison, RunDirError> {
    let variants = kinds
        .iter()
        .map(|&kind| {
            let mut s = base.clone();
            s.controller.kind = kind;
            (kind.name().to_string(), s)
        })
        .collect::<Vec<_>>();
    compare_variants(&base.name, &variants, dir, every)
}

/// Runs labelled scenarios in parallel (e.g. one scenario per controller, or two
/// scenarios that differ in observer bandwidth), writing `dir/<label>/` run directories
/// and the comparison files. Labels must be distinct and usable as directory names.
pub fn compare_variants(
    title: &str,
    variants: &[(String, Scenario)],
    dir: &Path,
    every: u64,
) -> Result<Comparison, RunDirError> {
    let mut unit = DirWriter::begin(dir, "compare")?;
    let results: Vec<Result<Summary, RunDirError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = variants
            .iter()
            .map(|(label, s)| {
                let sub = dir.join(label);
                scope.spawn(move || run_to_dir(s, &sub, every).map(|o| Summary::from_outcome(&o)))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a run thread panicked"))
            .collect()
    });
    let mut controllers = Vec::with_capacity(variants.len());
    for ((label, _), r) in variants.iter().zip(results) {
        let s = r?;
        controllers.push(Entry {
            name: label.clone(),
            status: s.status,
            error: s.error,
            metrics: s.metrics,
        });
    }
    let cmp = Comparison {
        scenario: title.to_string(),
        controllers,
    };
    write_files(&cmp, &mut unit)?;
    for (label, _) in variants {
        unit.record_existing(&format!("{label}/{}", crate::integrity::MANIFEST))?;
    }
    unit.commit()?;
    Ok(cmp)
}

fn write_files(cmp: &Comparison, unit: &mut DirWriter) -> Result<(), OutputError> {
    let mut json = serde_json::to_string_pretty(cmp).expect("comparison serializes");
    json.push('\n');
    unit.write("comparison.json", json.as_bytes())?;
    unit.write("comparison.csv", cmp.to_csv().as_bytes())?;
    unit.write("comparison.md", cmp.to_markdown().as_bytes())
}

impl Comparison {
    /// Metric names (the union over all entries, in first-seen order) and, per entry,
    /// each metric's value (None where undefined or missing).
    fn table(&self) -> (Vec<String>, Vec<Vec<Option<f64>>>) {
        let scalars: Vec<Vec<(String, f64)>> = self
            .controllers
            .iter()
            .map(|e| e.metrics.scalars())
            .collect();
        let mut names: Vec<String> = Vec::new();
        for (n, _) in scalars.iter().flatten() {
            if !names.contains(n) {
                names.push(n.clone());
            }
        }
        let values = scalars
            .iter()
            .map(|row| {
                let value = |name: &String| row.iter().find(|(n, _)| n == name).map(|(_, v)| *v);
                names
                    .iter()
                    .map(|n| value(n).filter(|v| v.is_finite()))
                    .collect()
            })
            .collect();
        (names, values)
    }

    /// One row per controller, one column per scalar metric; empty cell where undefined.
    /// Names are quoted as RFC 4180 requires when they hold a comma, quote or line break.
    pub fn to_csv(&self) -> String {
        let (names, values) = self.table();
        let mut out = format!("controller,status,{}\n", names.join(","));
        let mut buf = ryu::Buffer::new();
        for (e, row) in self.controllers.iter().zip(&values) {
            out += &format!("{},{}", csv_field(&e.name), csv_field(&e.status));
            for v in row {
                out.push(',');
                if let Some(v) = v {
                    out += buf.format(*v);
                }
            }
            out.push('\n');
        }
        out
    }

    /// Markdown table, metrics as rows and controllers as columns. Every metric here is
    /// "lower is better"; a row's value is bold only where it is the single best of the
    /// runs that finished (see [`best_entry`]). Names are escaped for Markdown.
    pub fn to_markdown(&self) -> String {
        let mut out = format!(
            "Scenario {}. Best (lowest) value per row in **bold**; \
             ties at the printed precision and failed runs are never bold.\n\n",
            md_code(&self.scenario)
        );
        out += "| metric |";
        for e in &self.controllers {
            out += &format!(" {} |", md_escape(&e.name));
        }
        out += "\n|---|";
        out += &"---:|".repeat(self.controllers.len());
        out.push('\n');
        out += "| status |";
        for e in &self.controllers {
            out += &format!(" {} |", md_escape(&e.status));
        }
        out.push('\n');
        let ok: Vec<bool> = self.controllers.iter().map(|e| e.status == "ok").collect();
        let (names, values) = self.table();
        for (i, n) in names.iter().enumerate() {
            let vals: Vec<Option<f64>> = values.iter().map(|row| row[i]).collect();
            let best = best_entry(&vals, &ok);
            out += &format!("| {} |", md_escape(n));
            for (j, v) in vals.iter().enumerate() {
                out += &match v {
                    Some(x) if best == Some(j) => format!(" **{}** |", format_value(*x)),
                    Some(x) => format!(" {} |", format_value(*x)),
                    None => " – |".into(),
                };
            }
            out.push('\n');
        }
        let failed: Vec<&str> = self
            .controllers
            .iter()
            .filter(|e| e.status != "ok")
            .map(|e| e.name.as_str())
            .collect();
        if !failed.is_empty() {
            let list: Vec<String> = failed.iter().map(|n| md_escape(n)).collect();
            out += &format!(
                "\nFailed: {}. A failed run's metrics cover only the samples before it \
                 stopped; they are shown but never bold.\n",
                list.join(", ")
            );
        }
        out
    }
}

/// The entry whose value is the single lowest of a row, compared at the printed precision
/// ([`format_value`]) among the entries with `ok[i]` (finished runs) and a value. None
/// when fewer than two such entries have a value or when the lowest printed value is
/// shared: a tie, or a lone value, names no winner.
pub fn best_entry(values: &[Option<f64>], ok: &[bool]) -> Option<usize> {
    let printed: Vec<(usize, f64)> = values
        .iter()
        .zip(ok)
        .enumerate()
        .filter_map(|(i, (v, &ok))| {
            let v = (*v).filter(|v| ok && v.is_finite())?;
            Some((i, format_value(v).parse::<f64>().unwrap_or(v)))
        })
        .collect();
    if printed.len() < 2 {
        return None;
    }
    let low = printed.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let mut at_low = printed.iter().filter(|p| p.1 == low);
    match (at_low.next(), at_low.next()) {
        (Some(&(i, _)), None) => Some(i),
        _ => None,
    }
}

/// A metric value as printed in `comparison.md`: four significant digits, scientific
/// outside [1e-3, 1e4) (`0.002372`, `28.32`, `4.547e4`, `3.000e-7`), `0` for zero.
pub fn format_value(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if !x.is_finite() {
        format!("{x}")
    } else if (1e-3..1e4).contains(&x.abs()) {
        let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        // Rounding can carry into a new digit (9999.7 → "10000"): print that in the
        // scientific form like every other value of that size.
        if s.trim_start_matches('-')
            .split('.')
            .next()
            .map_or(0, str::len)
            > 4
        {
            format!("{x:.3e}")
        } else {
            s
        }
    } else {
        format!("{x:.3e}")
    }
}

/// Text for a Markdown table cell: ASCII punctuation that Markdown or a table would
/// interpret is backslash-escaped (`|`, `*`, `` ` ``, `[`, `<`, …; `_` unless it stands
/// between two letters or digits, where it cannot start emphasis), line breaks become
/// spaces. Letters, digits, `-`, `.` and intra-word `_` stay, so built-in names and metric
/// names are unchanged.
pub fn md_escape(s: &str) -> String {
    let chars: Vec<char> = s.chars().collect();
    let mut out = String::with_capacity(s.len());
    for (i, &c) in chars.iter().enumerate() {
        let word = |j: Option<usize>| {
            j.and_then(|j| chars.get(j))
                .is_some_and(|c| c.is_alphanumeric())
        };
        match c {
            '_' if word(i.checked_sub(1)) && word(Some(i + 1)) => out.push(c),
            '\\' | '`' | '*' | '_' | '{' | '}' | '[' | ']' | '<' | '>' | '(' | ')' | '#' | '+'
            | '!' | '|' | '~' | '&' | '$' => {
                out.push('\\');
                out.push(c);
            }
            '\n' | '\r' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// `s` as a Markdown code span when it can be one (no backtick, no line break), else
/// escaped text.
fn md_code(s: &str) -> String {
    if s.contains(['`', '\n', '\r']) {
        md_escape(s)
    } else {
        format!("`{s}`")
    }
}

/// A CSV field, quoted (RFC 4180) when it holds a comma, quote or line break.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn four_significant_digits() {
        assert_eq!(format_value(0.0023720), "0.002372");
        assert_eq!(format_value(28.3231), "28.32");
        assert_eq!(format_value(45473.2), "4.547e4");
        assert_eq!(format_value(3.0e-7), "3.000e-7");
        assert_eq!(format_value(1.0), "1.000");
        assert_eq!(format_value(-0.5), "-0.5000");
        assert_eq!(format_value(9999.7), "1.000e4");
        assert_eq!(format_value(0.00099996), "1.000e-3");
    }

    #[test]
    fn best_is_unique_at_the_printed_precision_among_finished_runs() {
        let all_ok = [true, true, true];
        // 0.05171 for all three at four digits: no winner, though the raw values differ.
        let x_e_rms = [Some(0.051_712), Some(0.051_714), Some(0.051_709)];
        assert_eq!(best_entry(&x_e_rms, &all_ok), None);
        // Two tie for best (case1 saturation_F_q): no winner.
        assert_eq!(
            best_entry(&[Some(0.0), Some(0.0), Some(6.9e-4)], &all_ok),
            None
        );
        assert_eq!(
            best_entry(&[Some(2.0), Some(1.0), Some(3.0)], &all_ok),
            Some(1)
        );
        // A failed run is never best, even with the lowest number.
        let ok = [false, true, true];
        assert_eq!(
            best_entry(&[Some(0.007), Some(79.3), Some(52.6)], &ok),
            Some(2)
        );
        // A lone finished value names no winner.
        assert_eq!(best_entry(&[Some(0.007), Some(79.3), None], &ok), None);
        assert_eq!(best_entry(&[Some(1.0)], &[true]), None);
    }

    fn entry(name: &str, status: &str, z_e_rms: f64) -> Entry {
        let s = auvpf_sim::metrics::SignalMetrics {
            iae: z_e_rms,
            rms: z_e_rms,
            max_abs: z_e_rms,
            steady_rms: None,
            steady_max_abs: None,
        };
        Entry {
            name: name.into(),
            status: status.into(),
            error: None,
            metrics: Metrics {
                z_e: s,
                x_e: s,
                v_e_los: s,
                u_err: s,
                settling_time_z_e: None,
                settling_time_z_e_pre_step: None,
                settling_time_z_e_post_step: None,
                effort_f_u: 1.0,
                effort_f_q: 1.0,
                saturation_f_u: 0.0,
                saturation_f_q: 0.0,
                tv_f_u: 1.0,
                tv_f_q: 1.0,
                eso_rms: None,
                saturation_delta: None,
                effort_delta: None,
                tv_delta: None,
                navigation: None,
                three_d: None,
            },
        }
    }

    /// SPEC §14: a run whose hull broke the surface is failed for the table: never bold,
    /// even with the lowest value, and listed with the failed runs.
    #[test]
    fn a_surfaced_run_is_never_bold() {
        let cmp = Comparison {
            scenario: "s".into(),
            controllers: vec![
                entry("pid-depth", "surfaced", 0.001),
                entry("eso-ntd-backstepping", "ok", 0.5),
                entry("fuzzy-smc", "ok", 0.6),
            ],
        };
        let md = cmp.to_markdown();
        assert!(md.contains("| status | surfaced | ok | ok |"), "{md}");
        assert!(
            md.contains("| z_e.rms | 0.001000 | **0.5000** | 0.6000 |"),
            "{md}"
        );
        assert!(md.contains("Failed: pid-depth."), "{md}");
    }

    #[test]
    fn markdown_escapes_names_and_never_bolds_a_failed_run() {
        let cmp = Comparison {
            scenario: "a|b `x`".into(),
            controllers: vec![
                entry("diverged", "failed", 0.007),
                entry("pipe|*star*", "ok", 0.75),
                entry("fuzzy-smc", "ok", 0.65),
            ],
        };
        let md = cmp.to_markdown();
        assert!(md.starts_with("Scenario a\\|b \\`x\\`. "), "{md}");
        assert!(
            md.contains("| metric | diverged | pipe\\|\\*star\\* | fuzzy-smc |"),
            "{md}"
        );
        assert!(
            md.contains("| z_e.rms | 0.007000 | 0.7500 | **0.6500** |"),
            "{md}"
        );
        assert!(!md.contains("**0.007000**"), "{md}");
        // Every table row has exactly 4 cells: an unescaped | would add one.
        for line in md.lines().filter(|l| l.starts_with('|')) {
            let cells = line.replace("\\|", "").matches('|').count();
            assert_eq!(cells, 5, "{line}");
        }
        assert!(md.contains("Failed: diverged."), "{md}");
        let csv = cmp.to_csv();
        assert!(csv.contains("\npipe|*star*,ok,"), "{csv}");
        let quoted = Comparison {
            scenario: "s".into(),
            controllers: vec![entry("a,\"b\"", "ok", 1.0)],
        };
        assert!(quoted.to_csv().contains("\n\"a,\"\"b\"\"\",ok,"));
    }
}
