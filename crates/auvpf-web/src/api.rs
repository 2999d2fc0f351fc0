//! What the page asks of the module, as JSON requests and answers (the hot path, stepping
//! and reading rows, goes through [`Playground::step`] and [`Playground::chunk`] without
//! JSON). Plain Rust, so the native tests exercise exactly what the page calls.

use crate::lane::Lane;
use auvpf_core::path::Path;
use auvpf_sim::{builtin, keys, three_d, Scenario, ScenarioError};
use serde::Deserialize;
use serde_json::{json, Value};

/// How many runs the page holds at once: A and, in compare mode, B.
pub const LANES: usize = 2;

/// The scenario keys the page's sliders set.
pub const SLIDER_KEYS: [&str; 8] = [
    "controller.k1",
    "controller.k4",
    "controller.eso.omega1",
    "controller.eso.omega2",
    "controller.eso.omega3",
    "controller.eso.omega4",
    "controller.delta",
    "controller.ntd.r",
];

/// The keys the page's switches read (and set through `sets`).
pub const SWITCH_KEYS: [&str; 5] = [
    "disturbance.kind",
    "ocean.current.speed",
    "ocean.current.gm_sd",
    "ocean.waves.hs",
    "sensors.preset",
];

/// Points of the path drawn before a run.
const PATH_POINTS: usize = 400;

/// One request.
#[derive(Debug, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case", deny_unknown_fields)]
enum Request {
    /// The built-in scenarios: name and description.
    Scenarios,
    /// Prepare a run in `lane`.
    Load {
        lane: usize,
        scenario: String,
        #[serde(default)]
        sets: Vec<String>,
        #[serde(default = "default_every")]
        every: u64,
    },
    /// The outcome of `lane`'s finished run (metrics as in `summary.json`, the hash).
    Summary { lane: usize },
    /// `lane`'s scenario as a file for `auvpf run FILE`.
    ScenarioToml { lane: usize },
}

/// `auvpf run`'s default `--every`.
fn default_every() -> u64 {
    10
}

/// The module's state: the page's runs.
#[derive(Default)]
pub struct Playground {
    lanes: [Option<Lane>; LANES],
}

impl Playground {
    /// Answers a JSON request; an error is a message for the page (the CLI's own, for a
    /// scenario it refuses).
    pub fn request(&mut self, text: &str) -> Result<String, String> {
        let req: Request =
            serde_json::from_str(text).map_err(|e| format!("bad request to the module: {e}"))?;
        let answer = match req {
            Request::Scenarios => scenarios(),
            Request::Load {
                lane,
                scenario,
                sets,
                every,
            } => {
                let slot = self.slot(lane)?;
                *slot = None;
                let l = Lane::load(&scenario, &sets, every).map_err(|e| message(&e))?;
                let info = describe(&l);
                *slot = Some(l);
                info
            }
            Request::Summary { lane } => summary(self.lane(lane)?)?,
            Request::ScenarioToml { lane } => Value::String(self.lane(lane)?.scenario_toml()),
        };
        Ok(answer.to_string())
    }

    /// Simulates up to `max_samples` samples of `lane`; returns the rows they recorded
    /// (read them with [`Playground::chunk`]), 0 when the run has ended, or -1 for a lane
    /// with no run.
    pub fn step(&mut self, lane: usize, max_samples: u64) -> i64 {
        match self.lanes.get_mut(lane).and_then(Option::as_mut) {
            Some(l) => l.step(max_samples) as i64,
            None => -1,
        }
    }

    /// The rows of `lane`'s last step (empty for a lane with no run).
    pub fn chunk(&self, lane: usize) -> &[f64] {
        match self.lanes.get(lane).and_then(Option::as_ref) {
            Some(l) => l.chunk(),
            None => &[],
        }
    }

    /// Whether `lane`'s run has ended (true for a lane with no run).
    pub fn done(&self, lane: usize) -> bool {
        self.lanes
            .get(lane)
            .and_then(Option::as_ref)
            .is_none_or(|l| l.outcome().is_some())
    }

    /// Forgets `lane`'s run.
    pub fn clear(&mut self, lane: usize) {
        if let Some(slot) = self.lanes.get_mut(lane) {
            *slot = None;
        }
    }

    fn slot(&mut self, lane: usize) -> Result<&mut Option<Lane>, String> {
        self.lanes
            .get_mut(lane)
            .ok_or_else(|| format!("no lane {lane}: the page has {LANES}"))
    }

    fn lane(&self, lane: usize) -> Result<&Lane, String> {
        self.lanes
            .get(lane)
            .and_then(Option::as_ref)
            .ok_or_else(|| format!("lane {lane} has no run"))
    }
}

/// A scenario error as the CLI prints it (`error: …` without the prefix).
fn message(e: &ScenarioError) -> String {
    e.to_string()
}

/// The built-in scenarios the page runs: the vertical-plane ones (a 3-D scenario, SPEC
/// §17, needs the 6-DOF loop and plan-view plots the page does not have yet).
pub fn playable() -> impl Iterator<Item = &'static (&'static str, &'static str)> {
    builtin::BUILTIN.iter().filter(|(name, _)| {
        builtin::resolve(name)
            .ok()
            .and_then(|source| Scenario::load(&source, &[]).ok())
            .is_some_and(|(s, _)| !three_d::is_3d(&s))
    })
}

fn scenarios() -> Value {
    let list: Vec<Value> = playable()
        .map(|(name, text)| {
            let description = text
                .parse::<toml::Table>()
                .ok()
                .and_then(|t| t.get("description")?.as_str().map(str::to_string))
                .unwrap_or_default();
            json!({ "name": name, "description": description })
        })
        .collect();
    Value::Array(list)
}

/// What the page needs before the run: columns, sizes, the slider and switch values of
/// the resolved scenario, the path to draw, the equivalent command.
fn describe(l: &Lane) -> Value {
    let s = l.scenario();
    let table = match toml::Value::try_from(s) {
        Ok(toml::Value::Table(t)) => t,
        _ => toml::Table::new(),
    };
    let value_of = |key: &str| -> Value {
        match keys::get(&table, key) {
            Some(toml::Value::Float(f)) => json!(f),
            Some(toml::Value::Integer(i)) => json!(i),
            Some(toml::Value::String(v)) => json!(v),
            Some(toml::Value::Boolean(b)) => json!(b),
            _ => Value::Null,
        }
    };
    let values: serde_json::Map<String, Value> = SLIDER_KEYS
        .iter()
        .chain(&SWITCH_KEYS)
        .map(|k| (k.to_string(), value_of(k)))
        .collect();
    json!({
        "name": s.name,
        "description": s.description,
        "controller": value_of("controller.kind"),
        "columns": l.columns(),
        "total_samples": l.progress().1,
        "duration": s.duration,
        "sample_time": s.sample_time,
        "warnings": l.warnings(),
        "command": l.command(),
        "values": values,
        "path": path_points(l),
    })
}

/// The path from the initial ω over the distance the run can cover (u_d · duration, and
/// at least the initial position's x), as [[x, z], …].
fn path_points(l: &Lane) -> Vec<[f64; 2]> {
    let s = l.scenario();
    let omega0 = s.initial.omega;
    let span = (s.controller.gains.u_d.abs() * s.duration).max(1.0) * 1.05;
    (0..PATH_POINTS)
        .map(|i| {
            let g = l
                .path()
                .geometry(omega0 + span * i as f64 / (PATH_POINTS - 1) as f64);
            [g.x_f, g.z_f]
        })
        .collect()
}

fn summary(l: &Lane) -> Result<Value, String> {
    let o = l
        .outcome()
        .ok_or("the run has not ended: step it to the end first")?;
    Ok(json!({
        "scenario": o.scenario,
        "controller": o.controller,
        "status": o.status(),
        "error": o.failure.as_ref().map(|f| f.to_string()),
        "metrics": o.metrics,
        "samples": o.samples,
        "rows": l.rows_recorded(),
        "hash": l.hash().hex(),
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ask(p: &mut Playground, req: Value) -> Value {
        serde_json::from_str(&p.request(&req.to_string()).unwrap()).unwrap()
    }

    #[test]
    fn a_run_through_the_requests() {
        let mut p = Playground::default();
        let list = ask(&mut p, json!({"op": "scenarios"}));
        let names: Vec<&str> = list
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        // Every built-in scenario but the 3-D ones (SPEC §17: three paths, the lawnmower
        // at sea, four supervised faults), which the page refuses.
        let three_d = builtin::BUILTIN
            .iter()
            .filter(|(name, _)| {
                let (s, _) =
                    auvpf_sim::Scenario::load(&builtin::resolve(name).unwrap(), &[]).unwrap();
                auvpf_sim::three_d::is_3d(&s)
            })
            .count();
        assert_eq!(three_d, 8);
        assert_eq!(names.len(), builtin::BUILTIN.len() - three_d);
        assert!(!names
            .iter()
            .any(|n| n.contains("helix") || n.contains("lawnmower") || n.contains("remus3d")));
        assert_eq!(list[1]["name"], "uncertain");
        let info = ask(
            &mut p,
            json!({"op": "load", "lane": 0, "scenario": "uncertain",
                   "sets": ["controller.k1=3", "duration=10"]}),
        );
        assert_eq!(info["values"]["controller.k1"], 3.0);
        assert_eq!(info["values"]["controller.eso.omega4"], 0.5);
        assert_eq!(info["values"]["disturbance.kind"], "eq35");
        assert_eq!(info["values"]["sensors.preset"], "ideal");
        assert_eq!(info["controller"], "eso-ntd-backstepping");
        assert_eq!(info["total_samples"], 10_001);
        let path = info["path"].as_array().unwrap();
        assert_eq!(path.len(), PATH_POINTS);
        // Eq. (36) at x = 0: z = 10 (1 + 0.25 tanh(−5)).
        let z0 = path[0][1].as_f64().unwrap();
        assert!(
            (z0 - 10.0 * (1.0 + 0.25 * (-5.0f64).tanh())).abs() < 1e-9,
            "{z0}"
        );
        assert!(p
            .request(&json!({"op": "summary", "lane": 0}).to_string())
            .unwrap_err()
            .contains("not ended"));
        let cols = info["columns"].as_array().unwrap().len();
        let mut rows = 0;
        while !p.done(0) {
            let n = p.step(0, 777);
            assert_eq!(p.chunk(0).len(), n as usize * cols);
            rows += n;
        }
        let sum = ask(&mut p, json!({"op": "summary", "lane": 0}));
        assert_eq!(sum["status"], "ok");
        assert_eq!(sum["rows"], rows);
        assert_eq!(sum["rows"], 1001);
        assert!(sum["metrics"]["z_e"]["iae"].as_f64().unwrap() > 0.0);
        assert_eq!(sum["hash"].as_str().unwrap().len(), 16);
        let toml = ask(&mut p, json!({"op": "scenario_toml", "lane": 0}));
        assert!(toml.as_str().unwrap().contains("k1 = 3.0"));
    }

    #[test]
    fn bad_requests_are_refused_with_a_message() {
        let mut p = Playground::default();
        for (req, says) in [
            (json!({"op": "fly"}), "unknown variant"),
            (
                json!({"op": "load", "lane": 2, "scenario": "uncertain"}),
                "no lane 2",
            ),
            (
                json!({"op": "load", "lane": 0, "scenario": "uncertain",
                       "sets": ["controller.k9=1"]}),
                "controller.k9",
            ),
            (json!({"op": "summary", "lane": 1}), "lane 1 has no run"),
        ] {
            let e = p.request(&req.to_string()).unwrap_err();
            assert!(e.contains(says), "{req}: {e}");
        }
        assert_eq!(p.step(0, 10), -1);
        assert!(p.chunk(5).is_empty() && p.done(5));
    }
}
