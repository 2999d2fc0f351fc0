//! What the page asks of the module, as JSON requests and answers (the hot path, stepping
//! and reading rows, goes through [`Playground::step`] and [`Playground::chunk`] without
//! JSON). Plain Rust, so the native tests exercise exactly what the page calls.

use crate::lane::{path3_points, Lane, LanePath};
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

/// Points of a 3-D path (a lawnmower's turns are 10 m of its 1 km).
const PATH_POINTS_3D: usize = 2000;

/// One request.
#[derive(Debug, Deserialize)]
#[serde(tag = "op", rename_all = "snake_case", deny_unknown_fields)]
enum Request {
    /// The built-in scenarios: name and description.
    Scenarios,
    /// Prepare a run in `lane`: of built-in `scenario`, or of `toml`, a scenario file's
    /// text (the page's editor), when given.
    Load {
        lane: usize,
        #[serde(default)]
        scenario: String,
        #[serde(default)]
        toml: Option<String>,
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
                toml,
                sets,
                every,
            } => {
                let slot = self.slot(lane)?;
                *slot = None;
                let l = match toml {
                    Some(text) => Lane::load_text(&text, &sets, every),
                    None => Lane::load(&scenario, &sets, every),
                }
                .map_err(|e| message(&e))?;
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
            .is_none_or(Lane::is_done)
    }

    /// `lane`'s rows so far as `trajectory.csv` (the CLI's bytes once the run has ended).
    pub fn trajectory_csv(&self, lane: usize) -> Result<Vec<u8>, String> {
        Ok(self.lane(lane)?.trajectory_csv())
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

/// The built-in scenarios the page runs: every one, the vertical-plane ones and the 3-D
/// ones (SPEC §17).
pub fn playable() -> impl Iterator<Item = &'static (&'static str, &'static str)> {
    builtin::BUILTIN.iter()
}

/// Whether built-in scenario `name` is a 3-D one (false for one that does not load).
pub fn is_3d(name: &str) -> bool {
    builtin::resolve(name)
        .ok()
        .and_then(|source| Scenario::load(&source, &[]).ok())
        .is_some_and(|(s, _)| three_d::is_3d(&s))
}

fn scenarios() -> Value {
    let list: Vec<Value> = playable()
        .map(|(name, text)| {
            let description = text
                .parse::<toml::Table>()
                .ok()
                .and_then(|t| t.get("description")?.as_str().map(str::to_string))
                .unwrap_or_default();
            json!({ "name": name, "description": description, "three_d": is_3d(name) })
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
        "edited": l.is_edited(),
        "toml": s.to_toml(),
        "description": s.description,
        "controller": value_of("controller.kind"),
        "three_d": l.is_3d(),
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
/// at least the initial position's x): [[x, z], …] in the vertical plane, [[ω, x, y,
/// z], …] in 3-D (m; ω in the path's unit).
fn path_points(l: &Lane) -> Value {
    let s = l.scenario();
    let omega0 = s.initial.omega;
    let span = (s.controller.gains.u_d.abs() * s.duration).max(1.0) * 1.05;
    match l.path() {
        LanePath::Vertical(p) => json!((0..PATH_POINTS)
            .map(|i| {
                let g = p.geometry(omega0 + span * i as f64 / (PATH_POINTS - 1) as f64);
                [g.x_f, g.z_f]
            })
            .collect::<Vec<_>>()),
        LanePath::ThreeD(p) => json!(path3_points(p, omega0, span, PATH_POINTS_3D)),
    }
}

fn summary(l: &Lane) -> Result<Value, String> {
    if let Some(e) = l.error() {
        return Err(format!("the run could not be computed: {e}"));
    }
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
        // Every built-in scenario, the 3-D ones (SPEC §17: three paths, the lawnmower at
        // sea, four supervised faults) flagged as such.
        let all: Vec<&str> = builtin::BUILTIN.iter().map(|(n, _)| *n).collect();
        assert_eq!(names, all);
        let flagged: Vec<&str> = list
            .as_array()
            .unwrap()
            .iter()
            .filter(|s| s["three_d"] == true)
            .map(|s| s["name"].as_str().unwrap())
            .collect();
        assert_eq!(flagged.len(), 9, "{flagged:?}");
        for n in &flagged {
            let (s, _) = auvpf_sim::Scenario::load(&builtin::resolve(n).unwrap(), &[]).unwrap();
            assert!(auvpf_sim::three_d::is_3d(&s), "{n}");
            assert!(n.contains("helix") || n.contains("lawnmower") || n.contains("remus"));
        }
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

    /// A 3-D scenario through the requests: flagged, its path on the helix of its file
    /// (radius 30 m about (0, 30), 5 m descent per turn, ω the arc length), its rows in
    /// order and its metrics with the 3-D part.
    #[test]
    fn a_3d_run_through_the_requests() {
        let mut p = Playground::default();
        let info = ask(
            &mut p,
            json!({"op": "load", "lane": 0, "scenario": "remus-helix", "sets": ["duration=4"]}),
        );
        assert_eq!(info["three_d"], true);
        assert_eq!(info["total_samples"], 4001);
        let cols: Vec<&str> = info["columns"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        for c in [
            "t",
            "x",
            "y",
            "z",
            "psi",
            "y_e",
            "z_e",
            "omega",
            "delta_cmd",
            "delta_r_cmd",
        ] {
            assert!(cols.contains(&c), "{c} not in {cols:?}");
        }
        let path = info["path"].as_array().unwrap();
        assert_eq!(path.len(), PATH_POINTS_3D);
        let ell = (30.0f64.powi(2) + (5.0 / std::f64::consts::TAU).powi(2)).sqrt();
        for pt in path {
            let [w, x, y, z] = [0, 1, 2, 3].map(|i| pt[i].as_f64().unwrap());
            assert!((x.hypot(y - 30.0) - 30.0).abs() < 1e-9, "{pt}");
            let depth = 10.0 + 5.0 / std::f64::consts::TAU * w / ell;
            assert!((z - depth).abs() < 1e-9, "{pt}");
        }
        // ω from the start over 1.05 u_d · duration metres of arc.
        let last = path[PATH_POINTS_3D - 1][0].as_f64().unwrap();
        assert!((last - 1.05 * 1.5 * 4.0).abs() < 1e-9, "{last}");
        let mut rows = 0;
        let mut t_last = -1.0;
        let t = cols.iter().position(|c| *c == "t").unwrap();
        while !p.done(0) {
            let n = p.step(0, 333);
            assert_eq!(p.chunk(0).len(), n as usize * cols.len());
            for r in p.chunk(0).chunks(cols.len()) {
                assert!(r[t] > t_last, "rows out of order");
                t_last = r[t];
            }
            rows += n;
        }
        assert_eq!(t_last, 4.0);
        let sum = ask(&mut p, json!({"op": "summary", "lane": 0}));
        assert_eq!(sum["status"], "ok");
        assert_eq!(sum["rows"], rows);
        assert_eq!(rows, 401);
        assert!(sum["metrics"]["three_d"]["y_e"]["rms"].as_f64().unwrap() >= 0.0);
        let csv = p.trajectory_csv(0).unwrap();
        let text = String::from_utf8(csv).unwrap();
        assert_eq!(text.lines().count(), 402);
        assert_eq!(text.lines().next().unwrap(), cols.join(","));
        assert!(p
            .trajectory_csv(1)
            .unwrap_err()
            .contains("lane 1 has no run"));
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
            (
                json!({"op": "load", "lane": 0, "scenario": "remus-helix",
                       "sets": ["disturbance.kind=eq35"]}),
                "disturbance.kind",
            ),
        ] {
            let e = p.request(&req.to_string()).unwrap_err();
            assert!(e.contains(says), "{req}: {e}");
        }
        assert_eq!(p.step(0, 10), -1);
        assert!(p.chunk(5).is_empty() && p.done(5));
    }
}
