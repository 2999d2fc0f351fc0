//! The objective of a tune: a weighted sum of `summary.json` metrics, e.g.
//! `z_e.steady_max_abs + 1e-4*effort_F_q`, and how the runs of one candidate are
//! aggregated in robust mode.
//!
//! Grammar: terms joined by `+` or `-` (a leading sign is allowed); a term is a product
//! (`*`) of exactly one metric name and any number of numeric weights (`2*z_e.iae`,
//! `z_e.iae*2`, `-0.5*tv_F_q`). Numbers are decimal with an optional exponent (`1e-4`).
//! Metric names are the flat names of `summary.json` (and of `runs.csv`): `z_e.iae`,
//! `u_err.steady_rms`, `settling_time_z_e`, `effort_F_q`, `eso_rms.d_v`, …

use crate::sweep::csv::metric_names;
use auvpf_sim::metrics::Metrics;
use auvpf_sim::scenario::Scenario;
use serde::{Deserialize, Serialize};
use std::fmt;

/// The pitch-input penalty of the default objective, in metres·seconds of depth error per
/// full range of pitch torque travelled (see [`default_objective`]).
pub const DEFAULT_TV_WEIGHT: f64 = 0.5;

/// A validated objective: Σ weight·metric, minimised.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    /// The expression as given (trimmed).
    pub text: String,
    /// (weight, metric name) per term, in the order written.
    pub terms: Vec<(f64, String)>,
}

/// Why an objective was refused.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ObjectiveError(pub String);

#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f64),
    Name(String),
    Plus,
    Minus,
    Star,
}

fn tokens(text: &str) -> Result<Vec<Token>, ObjectiveError> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        match c {
            ' ' | '\t' => i += 1,
            '+' => {
                out.push(Token::Plus);
                i += 1;
            }
            '-' => {
                out.push(Token::Minus);
                i += 1;
            }
            '*' => {
                out.push(Token::Star);
                i += 1;
            }
            c if c.is_ascii_digit() || c == '.' => {
                let start = i;
                while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
                    i += 1;
                }
                if i < chars.len() && (chars[i] == 'e' || chars[i] == 'E') {
                    let mut j = i + 1;
                    if j < chars.len() && (chars[j] == '+' || chars[j] == '-') {
                        j += 1;
                    }
                    if j < chars.len() && chars[j].is_ascii_digit() {
                        i = j;
                        while i < chars.len() && chars[i].is_ascii_digit() {
                            i += 1;
                        }
                    }
                }
                let lit: String = chars[start..i].iter().collect();
                match lit.parse::<f64>() {
                    Ok(v) if v.is_finite() => out.push(Token::Number(v)),
                    _ => return Err(ObjectiveError(format!("`{lit}` is not a finite number"))),
                }
            }
            c if c.is_ascii_alphabetic() || c == '_' => {
                let start = i;
                while i < chars.len()
                    && (chars[i].is_ascii_alphanumeric() || chars[i] == '_' || chars[i] == '.')
                {
                    i += 1;
                }
                out.push(Token::Name(chars[start..i].iter().collect()));
            }
            other => {
                return Err(ObjectiveError(format!(
                "unexpected character `{other}`; expected metric names, numbers, `+`, `-` and `*`"
            )))
            }
        }
    }
    Ok(out)
}

impl Objective {
    /// Parses and validates `text`: every metric must be one of `summary.json`'s (an
    /// unknown one is named, with the closest valid name).
    pub fn parse(text: &str) -> Result<Self, ObjectiveError> {
        let text = text.trim();
        let toks = tokens(text)?;
        if toks.is_empty() {
            return Err(ObjectiveError(
                "empty objective; expected a weighted sum of metrics such as `z_e.iae + 0.1*tv_F_q`"
                    .into(),
            ));
        }
        // The stern-plane metrics too: a run on a vehicle without them leaves them
        // undefined, and it scores +∞ like any undefined metric.
        let known = metric_names(true);
        let mut terms = Vec::new();
        let mut i = 0;
        loop {
            // Sign of the term.
            let mut weight = 1.0;
            while let Some(t @ (Token::Plus | Token::Minus)) = toks.get(i) {
                if *t == Token::Minus {
                    weight = -weight;
                }
                if i > 0 && matches!(toks.get(i - 1), Some(Token::Plus | Token::Minus)) {
                    return Err(ObjectiveError("two signs in a row".into()));
                }
                i += 1;
            }
            // Factors of the term.
            let mut metric: Option<String> = None;
            loop {
                match toks.get(i) {
                    Some(Token::Number(v)) => weight *= v,
                    Some(Token::Name(n)) => {
                        if let Some(m) = &metric {
                            return Err(ObjectiveError(format!(
                                "`{m}*{n}`: a term is one metric times numbers (products of metrics are not supported)"
                            )));
                        }
                        if !known.iter().any(|k| k == n) {
                            return Err(ObjectiveError(format!(
                                "unknown metric `{n}`{}; the metrics are those of summary.json: {}",
                                auvpf_sim::named::did_you_mean(n, known.iter().map(String::as_str)),
                                known.join(", ")
                            )));
                        }
                        metric = Some(n.clone());
                    }
                    Some(_) | None => {
                        return Err(ObjectiveError(
                            "expected a metric name or a number after an operator".into(),
                        ))
                    }
                }
                i += 1;
                if toks.get(i) == Some(&Token::Star) {
                    i += 1;
                } else {
                    break;
                }
            }
            let Some(metric) = metric else {
                return Err(ObjectiveError(
                    "a term must name a metric (a constant does not change the optimum)".into(),
                ));
            };
            if !weight.is_finite() {
                return Err(ObjectiveError(format!(
                    "the weight of `{metric}` is not finite"
                )));
            }
            terms.push((weight, metric));
            match toks.get(i) {
                None => break,
                Some(Token::Plus | Token::Minus) => {
                    if i + 1 == toks.len() {
                        return Err(ObjectiveError("the objective ends with an operator".into()));
                    }
                }
                Some(_) => return Err(ObjectiveError("expected `+` or `-` between terms".into())),
            }
        }
        Ok(Self {
            text: text.to_string(),
            terms,
        })
    }

    /// The metric names used, in order, without repeats.
    pub fn metrics(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for (_, m) in &self.terms {
            if !out.contains(&m.as_str()) {
                out.push(m);
            }
        }
        out
    }

    /// Refuses metrics that no run of `base` can have: the ESO errors for a controller
    /// without observers, the step settling times off a step path.
    pub fn check_defined(&self, has_observer: bool, step_path: bool) -> Result<(), ObjectiveError> {
        for m in self.metrics() {
            if m.starts_with("eso_rms.") && !has_observer {
                return Err(ObjectiveError(format!(
                    "`{m}` is not defined for this controller: it has no observer (only eso-ntd-backstepping reports eso_rms)"
                )));
            }
            if m.starts_with("settling_time_z_e_") && !step_path {
                return Err(ObjectiveError(format!(
                    "`{m}` is only defined on a step path (path.kind = \"step\")"
                )));
            }
        }
        Ok(())
    }

    /// The objective of one run: Σ weight·metric, or +∞ with the name of the first metric
    /// that is undefined (`null` in `summary.json`, e.g. a settling time of a run that never
    /// settles) or not finite. A sum that is not a number is +∞ too.
    pub fn evaluate(&self, m: &Metrics) -> Result<f64, String> {
        let scalars = m.scalars();
        let mut sum = 0.0;
        for (w, name) in &self.terms {
            let v = scalars
                .iter()
                .find(|(n, _)| n == name)
                .map_or(f64::NAN, |(_, v)| *v);
            if !v.is_finite() {
                return Err(if v.is_nan() {
                    format!("`{name}` is undefined (null) in this run")
                } else {
                    format!("`{name}` is not finite in this run")
                });
            }
            sum += w * v;
        }
        if sum.is_finite() {
            Ok(sum)
        } else {
            Err("the weighted sum is not finite".into())
        }
    }
}

impl fmt::Display for Objective {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

/// The pitch-torque authority of `s`'s vehicle, N·m: the force limit `vehicle.limits.F_q`
/// on a force-actuated vehicle; on one with stern planes also at most the fins' torque at
/// the desired speed, |M_uuδ| u_d² δ_max (what the allocation can command).
pub fn pitch_authority(s: &Scenario) -> f64 {
    s.vehicle.pitch_authority(s.controller.gains.u_d)
}

/// Four significant digits.
fn round4(x: f64) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    let digits = 3 - x.abs().log10().floor() as i32;
    let scale = 10f64.powi(digits);
    (x * scale).round() / scale
}

/// The default objective for `s`: `z_e.iae + W*tv_F_q` with W = 0.5 / (pitch-torque
/// authority, [`pitch_authority`]) rounded to four digits. The first term is the depth
/// error of the whole manoeuvre, transient and steady state, in m·s; the second charges
/// 0.5 m·s for each full range of pitch torque the input travels (Σ|ΔF_q|), so chatter and
/// limit cycles between the stops are never optimal whatever the vehicle's size: a limit
/// cycle at 0.5 Hz over 40 s between the stops costs 40 m·s, as much as 1 m of steady
/// error over that time. On REMUS 100 at 1.5 m/s W = 0.1380 per N·m, on the paper vehicle
/// 2.5e-4.
pub fn default_objective(s: &Scenario) -> String {
    let w = round4(DEFAULT_TV_WEIGHT / pitch_authority(s));
    format!("z_e.iae + {}*tv_F_q", ryu::Buffer::new().format(w))
}

/// How the runs of one candidate are combined in robust mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Aggregate {
    /// Arithmetic mean (+∞ if any run scores +∞).
    #[default]
    Mean,
    /// 95th percentile, linear interpolation between order statistics (Hyndman & Fan type
    /// 7, as `stats.json`): tolerates failures in up to 5 % of the runs.
    P95,
    /// Worst run.
    Max,
}

impl Aggregate {
    /// Parses `mean`, `p95` or `max`.
    pub fn parse(s: &str) -> Result<Self, String> {
        match s.trim() {
            "mean" => Ok(Self::Mean),
            "p95" => Ok(Self::P95),
            "max" => Ok(Self::Max),
            other => Err(format!("expected mean, p95 or max, got `{other}`")),
        }
    }

    /// The name as parsed.
    pub fn name(self) -> &'static str {
        match self {
            Self::Mean => "mean",
            Self::P95 => "p95",
            Self::Max => "max",
        }
    }

    /// The aggregate of `values` (non-empty; +∞ allowed, NaN read as +∞).
    pub fn apply(self, values: &[f64]) -> f64 {
        let v: Vec<f64> = values
            .iter()
            .map(|x| if x.is_nan() { f64::INFINITY } else { *x })
            .collect();
        if v.is_empty() {
            return f64::INFINITY;
        }
        match self {
            Self::Mean => {
                if v.iter().any(|x| x.is_infinite()) {
                    f64::INFINITY
                } else {
                    v.iter().sum::<f64>() / v.len() as f64
                }
            }
            Self::Max => v.iter().copied().fold(f64::NEG_INFINITY, f64::max),
            Self::P95 => {
                let mut s = v;
                s.sort_by(f64::total_cmp);
                let h = (s.len() - 1) as f64 * 0.95;
                let lo = h.floor() as usize;
                let frac = h - lo as f64;
                match s.get(lo + 1) {
                    None => s[lo],
                    Some(_) if frac == 0.0 => s[lo],
                    Some(next) if next.is_infinite() => f64::INFINITY,
                    Some(next) => s[lo] + frac * (next - s[lo]),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn weights(text: &str) -> Vec<(f64, String)> {
        Objective::parse(text).unwrap().terms
    }

    #[test]
    fn parses_weighted_sums() {
        assert_eq!(
            weights("z_e.steady_max_abs + 1e-4*effort_F_q"),
            vec![
                (1.0, "z_e.steady_max_abs".to_string()),
                (1e-4, "effort_F_q".to_string())
            ]
        );
        assert_eq!(
            weights("-2*z_e.iae*0.5 - tv_F_q*3 + .5*eso_rms.d_v"),
            vec![
                (-1.0, "z_e.iae".to_string()),
                (-3.0, "tv_F_q".to_string()),
                (0.5, "eso_rms.d_v".to_string())
            ]
        );
        assert_eq!(
            weights("2E+1 * u_err.rms"),
            vec![(20.0, "u_err.rms".into())]
        );
    }

    #[test]
    fn refuses_malformed_and_unknown() {
        for (text, needle) in [
            ("", "empty objective"),
            (
                "z_e.iea",
                "unknown metric `z_e.iea`; did you mean `z_e.iae`?",
            ),
            ("z_e.iae + ", "ends with an operator"),
            ("z_e.iae z_e.rms", "expected `+` or `-`"),
            ("z_e.iae * z_e.rms", "products of metrics"),
            ("3 + z_e.iae", "must name a metric"),
            ("z_e.iae + +z_e.rms", "two signs"),
            ("z_e.iae / 2", "unexpected character `/`"),
            ("1e999*z_e.iae", "not a finite number"),
            ("1e300*1e300*z_e.iae", "not finite"),
            ("z_e.iae*", "expected a metric name or a number"),
        ] {
            let e = Objective::parse(text).unwrap_err().0;
            assert!(e.contains(needle), "{text:?}: {e}");
        }
    }

    #[test]
    fn metrics_a_controller_cannot_have_are_refused() {
        let o = Objective::parse("z_e.iae + eso_rms.d_u").unwrap();
        assert!(o.check_defined(true, false).is_ok());
        assert!(o
            .check_defined(false, false)
            .unwrap_err()
            .0
            .contains("no observer"));
        let s = Objective::parse("settling_time_z_e_post_step").unwrap();
        assert!(s.check_defined(false, true).is_ok());
        assert!(s
            .check_defined(false, false)
            .unwrap_err()
            .0
            .contains("step path"));
    }

    #[test]
    fn default_objective_scales_with_the_pitch_authority() {
        let paper = Scenario::default();
        assert_eq!(pitch_authority(&paper), 2000.0);
        assert_eq!(default_objective(&paper), "z_e.iae + 0.00025*tv_F_q");
        let remus = Scenario::on_vehicle(auvpf_sim::scenario::VehicleConfig::Remus100(
            Default::default(),
        ));
        // |M_uuδ| u_d² δ_max = 6.15 · 1.5² · 15° = 3.6224 N·m.
        let a = pitch_authority(&remus);
        assert!((a - 6.15 * 2.25 * 15f64.to_radians()).abs() < 1e-12, "{a}");
        assert_eq!(default_objective(&remus), "z_e.iae + 0.138*tv_F_q");
        assert!(Objective::parse(&default_objective(&remus)).is_ok());
    }

    #[test]
    fn aggregates_with_infinite_runs() {
        let v = [3.0, 1.0, 2.0, 4.0];
        assert_eq!(Aggregate::Mean.apply(&v), 2.5);
        assert_eq!(Aggregate::Max.apply(&v), 4.0);
        // Type 7: h = 0.95·3 = 2.85 → 3 + 0.85·(4 − 3).
        assert!((Aggregate::P95.apply(&v) - 3.85).abs() < 1e-15);
        let inf = f64::INFINITY;
        assert_eq!(Aggregate::Mean.apply(&[1.0, inf]), inf);
        assert_eq!(Aggregate::Max.apply(&[1.0, f64::NAN]), inf);
        // 21 runs, one failed: h = 19 exactly, the p95 is the 20th value, finite.
        let mut many: Vec<f64> = (0..20).map(f64::from).collect();
        many.push(inf);
        assert_eq!(Aggregate::P95.apply(&many), 19.0);
        many.push(inf);
        assert_eq!(Aggregate::P95.apply(&many), inf);
        assert_eq!(Aggregate::P95.apply(&[inf, inf]), inf);
        assert_eq!(Aggregate::parse("p95"), Ok(Aggregate::P95));
        assert!(Aggregate::parse("median").is_err());
    }
}
