//! `runs.csv`: one row per run.
//!
//! Columns: `index`, `controller` (only with `--controllers`), one column per varied key
//! (named by its dotted key), `status` (`ok` | `failed`), `error` (empty when ok), then every
//! scalar metric of [`Metrics::scalars`] (the full list, whatever the path or controller;
//! empty cells for metrics a run does not have, for NaN, and for failed runs). Cells never
//! contain commas, quotes or line breaks (they are replaced in error messages), so every
//! row splits on `,`. Floats are written in shortest round-trip form.

use super::plan::{Plan, RunRecord};
use auvpf_sim::metrics::{EsoRms, Metrics, Metrics3d, SignalMetrics};

/// Every metric column name, in [`Metrics::scalars`] order, with all optional ones; the
/// stern-plane metrics only `with_fins` (a sweep whose vehicle may have stern planes).
pub fn metric_names(with_fins: bool) -> Vec<String> {
    let fin = with_fins.then_some(0.0);
    let s = signal(Some(0.0));
    let full = Metrics {
        z_e: s,
        x_e: s,
        v_e_los: s,
        u_err: s,
        settling_time_z_e: Some(0.0),
        settling_time_z_e_pre_step: Some(0.0),
        settling_time_z_e_post_step: Some(0.0),
        effort_f_u: 0.0,
        effort_f_q: 0.0,
        saturation_f_u: 0.0,
        saturation_f_q: 0.0,
        tv_f_u: 0.0,
        tv_f_q: 0.0,
        eso_rms: Some(EsoRms {
            d_u: 0.0,
            d_w: 0.0,
            d_q: 0.0,
            d_v: 0.0,
        }),
        saturation_delta: fin,
        effort_delta: fin,
        tv_delta: fin,
        navigation: None,
        three_d: None,
    };
    full.scalars().into_iter().map(|(n, _)| n).collect()
}

/// The metric columns of a 3-D run beyond [`metric_names`] (SPEC §17: `cross_track.*`,
/// `y_e.*`, `chi_e_los.*`, `roll.*`, `saturation_delta_r`), in [`Metrics::scalars`]
/// order, which puts them first.
pub fn metric_names_3d() -> Vec<String> {
    let s = signal(Some(0.0));
    let mut m = template();
    m.three_d = Some(Metrics3d {
        cross_track: s,
        y_e: s,
        chi_e_los: s,
        roll: s,
        saturation_delta_r: 0.0,
    });
    let plain = metric_names(true);
    m.scalars()
        .into_iter()
        .map(|(n, _)| n)
        .filter(|n| !plain.contains(n))
        .collect()
}

/// A signal's metrics, zero, with `steady` as its steady-window values.
fn signal(steady: Option<f64>) -> SignalMetrics {
    SignalMetrics {
        iae: 0.0,
        rms: 0.0,
        max_abs: 0.0,
        steady_rms: steady,
        steady_max_abs: steady,
    }
}

/// A metrics value with every field zero (for [`metric_names_3d`]).
fn template() -> Metrics {
    let s = signal(None);
    Metrics {
        z_e: s,
        x_e: s,
        v_e_los: s,
        u_err: s,
        settling_time_z_e: None,
        settling_time_z_e_pre_step: None,
        settling_time_z_e_post_step: None,
        effort_f_u: 0.0,
        effort_f_q: 0.0,
        saturation_f_u: 0.0,
        saturation_f_q: 0.0,
        tv_f_u: 0.0,
        tv_f_q: 0.0,
        eso_rms: None,
        saturation_delta: None,
        effort_delta: None,
        tv_delta: None,
        navigation: None,
        three_d: None,
    }
}

/// Replaces the characters that would need CSV quoting.
pub fn sanitize(s: &str) -> String {
    s.chars()
        .map(|c| match c {
            ',' => ';',
            '"' => '\'',
            '\n' | '\r' => ' ',
            c => c,
        })
        .collect()
}

/// A parameter value as a cell.
pub fn value_cell(v: &toml::Value) -> String {
    match v {
        toml::Value::Float(f) => ryu::Buffer::new().format(*f).to_string(),
        toml::Value::String(s) => sanitize(s),
        other => sanitize(&other.to_string()),
    }
}

/// Column layout of a plan's `runs.csv`.
#[derive(Debug, Clone)]
pub struct Layout {
    /// Whether a `controller` column follows `index`.
    pub controller: bool,
    /// Number of varied-key columns.
    pub keys: usize,
    /// Metric column names.
    pub metrics: Vec<String>,
}

impl Layout {
    /// The layout of `plan`'s file.
    pub fn of(plan: &Plan) -> Self {
        Self {
            controller: !plan.controllers().is_empty(),
            keys: plan.keys().len(),
            metrics: if plan.is_3d() {
                let mut m = metric_names_3d();
                m.extend(metric_names(true));
                m
            } else {
                metric_names(plan.may_have_fins())
            },
        }
    }

    /// The header line (without newline).
    pub fn header(&self, plan: &Plan) -> String {
        let mut cols = vec!["index".to_string()];
        if self.controller {
            cols.push("controller".into());
        }
        cols.extend(plan.keys().iter().cloned());
        cols.extend(["status".into(), "error".into()]);
        cols.extend(self.metrics.iter().cloned());
        cols.join(",")
    }

    /// One row (without newline).
    pub fn row(&self, rec: &RunRecord) -> String {
        let mut cells = vec![rec.params.index.to_string()];
        if self.controller {
            cells.push(rec.params.controller.map_or("", |c| c.name()).into());
        }
        cells.extend(rec.params.values.iter().map(value_cell));
        cells.push(if rec.ok() { "ok" } else { "failed" }.into());
        cells.push(rec.error.as_deref().map(sanitize).unwrap_or_default());
        let mut buf = ryu::Buffer::new();
        match &rec.metrics {
            Some(m) => {
                let vals = m.scalars();
                for name in &self.metrics {
                    let v = vals.iter().find(|(n, _)| n == name).map(|(_, v)| *v);
                    cells.push(match v {
                        Some(v) if !v.is_nan() => buf.format(v).to_string(),
                        _ => String::new(),
                    });
                }
            }
            None => cells.extend(self.metrics.iter().map(|_| String::new())),
        }
        cells.join(",")
    }

    /// Parses a row; `Err` says what is wrong with it.
    pub fn parse<'a>(&self, line: &'a str) -> Result<Row<'a>, String> {
        let cells: Vec<&str> = line.split(',').collect();
        let expected = 1 + usize::from(self.controller) + self.keys + 2 + self.metrics.len();
        if cells.len() != expected {
            return Err(format!("{} cells, expected {expected}", cells.len()));
        }
        let index = cells[0]
            .parse()
            .map_err(|_| format!("bad index `{}`", cells[0]))?;
        let mut i = 1;
        let controller = self.controller.then(|| {
            i += 1;
            cells[1]
        });
        i += self.keys;
        let ok = match cells[i] {
            "ok" => true,
            "failed" => false,
            other => return Err(format!("bad status `{other}`")),
        };
        let error = cells[i + 1];
        let metrics = cells[i + 2..]
            .iter()
            .map(|c| {
                if c.is_empty() {
                    Ok(f64::NAN)
                } else {
                    c.parse()
                }
            })
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| format!("bad metric value: {e}"))?;
        Ok(Row {
            index,
            controller,
            ok,
            error,
            metrics,
        })
    }
}

/// A parsed `runs.csv` row.
#[derive(Debug, Clone)]
pub struct Row<'a> {
    /// Run index.
    pub index: u64,
    /// Controller cell, if the file has that column.
    pub controller: Option<&'a str>,
    /// Status `ok`.
    pub ok: bool,
    /// Error cell.
    pub error: &'a str,
    /// Metric values in [`Layout::metrics`] order (NaN for empty cells).
    pub metrics: Vec<f64>,
}

/// Index of the first field of a row (cheap, for merging).
pub fn row_index(line: &str) -> Option<u64> {
    line.split(',').next()?.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_3d_sweep_has_the_3d_columns_first_and_each_once() {
        let three = metric_names_3d();
        assert_eq!(three.len(), 4 * 5 + 1);
        assert_eq!(three[0], "cross_track.iae");
        assert!(three.contains(&"cross_track.steady_max_abs".to_string()));
        assert_eq!(three.last().map(String::as_str), Some("saturation_delta_r"));
        let plain = metric_names(true);
        assert!(three.iter().all(|n| !plain.contains(n)));
    }
}
