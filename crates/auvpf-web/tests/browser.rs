//! The playground in a real browser: headless Chromium, driven through chromedriver's
//! WebDriver API, loads the built page (`scripts/build-web.sh`) from `auvpf serve-web` on
//! 127.0.0.1 (nothing else is reached: Chromium runs without background networking) and
//!
//! 1. runs `uncertain`: the page's trajectory hash and every plotted z_e value equal this
//!    native build's, bit for bit (the same code, the same `libm`);
//! 2. moves the k1 slider: the page runs again, the values change, and they equal a
//!    native run with `--set controller.k1=…`, so the slider reached its key;
//! 3. downloads scenario.toml and runs it with the CLI (`AUVPF_BIN`): the CLI resolves
//!    it to the same scenario, and its trajectory equals the page's (bit for bit when the
//!    CLI is built with `portable-math`; otherwise within the last digits, see README);
//! 4. compares two controllers: B's run equals a native run of B;
//! 5. saves a screenshot (to `AUVPF_WEB_SCREENSHOT` if set) checked not to be blank and
//!    to show both tracks (and one of the 3-D page in 8, to `AUVPF_WEB_SCREENSHOT_3D`);
//! 6. runs every built-in scenario from the picker (the 3-D ones shortened to 20 s with
//!    the page's override box): each equals its native run;
//! 7. turns the disturbance off, the sea and the real sensors on: each switch gives its
//!    overrides and the native run with them;
//! 8. runs the 3-D `remus-helix` (40 s, typed into the override box): its hash, its y_e
//!    column and the last point of every 3-D figure (plan view, depth along the path,
//!    y_e and z_e, the fin commands, roll and yaw) equal the native run's bit for bit,
//!    the downloaded trajectory.csv is the native writer's bytes and the CLI's `auvpf
//!    run` gives the same file (byte for byte when the CLI is built with
//!    `portable-math`, else within the last digits); compare mode runs B =
//!    pid-depth-heading beside it, equal to its native run, drawn in the figures and the
//!    screenshot; then `remus-lawnmower-sea` (20 s: waves, current) likewise, and the
//!    page's load and 3-D run times are printed;
//! 9. edits the duration in the page's TOML editor: the run is that of `auvpf run
//!    scenario.toml`, and of the built-in with the same `--set`;
//! 10. starts the 30-minute `remus-mss-waypoints`: while its worker computes, the page
//!     answers within 2 s (five polls), and picking `uncertain` replaces the run;
//!
//! and the console stays free of errors and warnings (a positive control first).
//!
//! Needs Chromium, chromedriver, the built page and the `auvpf` binary. Without one of
//! them the test **fails** under `CI=true` (`.ci/run` installs them) and elsewhere is
//! skipped with a `SKIPPED` line on stderr saying what to install or build.

#[path = "support/webdriver.rs"]
mod webdriver;

use auvpf_web::hash::TrajectoryHash;
use auvpf_web::lane::Lane;
use serde_json::{json, Value};
use std::io::{BufRead, BufReader, Write as _};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::Duration;
use webdriver::{find_tool, Browser};

/// How long one run in the page may take (150 simulated seconds at 200× real time take
/// under a second; a loaded 2-core machine is much slower).
const RUN_TIMEOUT: Duration = Duration::from_secs(120);

/// The repository's root.
fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn under_ci() -> bool {
    std::env::var("CI").is_ok_and(|v| !matches!(v.trim(), "" | "0" | "false"))
}

/// A missing prerequisite: a failure under CI, a visible skip elsewhere (written to the
/// process's stderr, which libtest does not capture).
fn missing(what: &str, how: &str) {
    assert!(
        !under_ci(),
        "browser test: {what}; CI=true requires it: {how}"
    );
    let _ = writeln!(
        std::io::stderr(),
        "\nSKIPPED the browser test: {what}; {how} to run it (it fails instead when CI=true)"
    );
}

/// The prerequisites, or None after reporting the first one missing.
struct Tools {
    chromium: PathBuf,
    chromedriver: PathBuf,
    dist: PathBuf,
    auvpf: PathBuf,
}

fn tools() -> Option<Tools> {
    let apt = "install Debian's `chromium` and `chromium-driver` (apt-get install -y chromium chromium-driver)";
    let Some(chromium) = find_tool("AUVPF_CHROMIUM", &["chromium", "chromium-browser"]) else {
        missing("chromium not found ($AUVPF_CHROMIUM, /usr/bin, PATH)", apt);
        return None;
    };
    let Some(chromedriver) = find_tool("AUVPF_CHROMEDRIVER", &["chromedriver"]) else {
        missing(
            "chromedriver not found ($AUVPF_CHROMEDRIVER, /usr/bin, PATH)",
            apt,
        );
        return None;
    };
    let dist = std::env::var_os("AUVPF_WEB_DIST")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("web/dist"));
    if !dist.join("auvpf_web.wasm").is_file() {
        missing(
            &format!("no built page in {}", dist.display()),
            "build it with scripts/build-web.sh",
        );
        return None;
    }
    let auvpf = std::env::var_os("AUVPF_BIN")
        .map(PathBuf::from)
        .or_else(|| {
            ["target/debug/auvpf", "target/release/auvpf"]
                .map(|p| repo().join(p))
                .into_iter()
                .find(|p| p.is_file())
        });
    let Some(auvpf) = auvpf.filter(|p| p.is_file()) else {
        missing(
            "the auvpf binary was not found ($AUVPF_BIN, target/{debug,release}/auvpf)",
            "build it with `cargo build -p auvpf-cli`",
        );
        return None;
    };
    Some(Tools {
        chromium,
        chromedriver,
        dist,
        auvpf,
    })
}

/// `auvpf serve-web` on a free port, stopped when dropped.
struct Server {
    child: Child,
    url: String,
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn serve(auvpf: &Path, dist: &Path) -> Server {
    let mut child = Command::new(auvpf)
        .args(["serve-web", "--port", "0", "--dir"])
        .arg(dist)
        .stdout(Stdio::piped())
        .spawn()
        .expect("auvpf serve-web starts");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let url = line
        .split_whitespace()
        .find(|w| w.starts_with("http://"))
        .unwrap_or_else(|| panic!("no URL in {line:?}"))
        .to_string();
    Server { child, url }
}

/// A native run of `uncertain` through the page's own code: (hash, z_e column, rows).
fn native(sets: &[String]) -> (String, Vec<f64>, u64) {
    native_of("uncertain", sets)
}

/// A native run of built-in scenario `name` through the page's own code.
fn native_of(name: &str, sets: &[String]) -> (String, Vec<f64>, u64) {
    let mut lane = Lane::load(name, sets, 10).unwrap();
    let j = lane.columns().iter().position(|c| *c == "z_e").unwrap();
    let n = lane.columns().len();
    let mut z_e = Vec::new();
    while lane.outcome().is_none() {
        lane.step(10_000);
        z_e.extend(lane.chunk().chunks(n).map(|r| r[j]));
    }
    (lane.hash().hex(), z_e, lane.rows_recorded())
}

/// Numbers from JSON, exactly (serde_json's `float_roundtrip`; the page sends shortest
/// round-trip decimals).
fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("not an array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or(f64::NAN))
        .collect()
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Waits until the page has finished run number `run` (or a later one).
fn wait_done(b: &Browser, run: u64) -> Value {
    b.wait_for(
        &format!("run {run} to finish"),
        &format!(
            "const s = window.playground && window.playground.state(); \
             return !!s && (s.state === 'done' || s.state === 'error') && s.run >= {run};"
        ),
        RUN_TIMEOUT,
    );
    let state = b.js("return window.playground.state()", json!([]));
    assert_eq!(state["state"], "done", "the run failed: {state}");
    state
}

/// A native run of `name` through the page's own code, ended.
fn native_lane(name: &str, sets: &[String]) -> Lane {
    let mut lane = Lane::load(name, sets, 10).unwrap();
    while !lane.is_done() {
        lane.step(100_000);
    }
    lane
}

/// One column of a finished lane.
fn column(lane: &Lane, name: &str) -> Vec<f64> {
    let j = lane.columns().iter().position(|c| *c == name).unwrap();
    lane.rows()
        .chunks(lane.columns().len())
        .map(|r| r[j])
        .collect()
}

/// Waits for `name` in `dir` (Chromium renames a download when it is complete) and reads
/// it, removing it so that the next download has the name.
fn downloaded(dir: &Path, name: &str) -> Vec<u8> {
    let file = dir.join(name);
    let start = std::time::Instant::now();
    while !file.is_file() {
        assert!(
            start.elapsed() < Duration::from_secs(30),
            "no download of {name}"
        );
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(300));
    let bytes = std::fs::read(&file).unwrap();
    std::fs::remove_file(&file).unwrap();
    bytes
}

/// Runs built-in `name` with `sets` through the page (the override box), checks the 3-D
/// figures and the downloaded CSV against the native run and the CLI's; returns the
/// page's run number and the page's 3-D loop time, ms.
fn check_3d_run(
    b: &Browser,
    t: &Tools,
    tmp: &Path,
    downloads: &Path,
    run: u64,
    name: &str,
    sets: &[String],
) -> (u64, f64) {
    b.js(
        "document.getElementById('extra').value = arguments[1]; \
         const s = document.getElementById('scenario'); s.value = arguments[0]; \
         s.dispatchEvent(new Event('change'));",
        json!([name, sets.join("\n")]),
    );
    let state = wait_done(b, run + 1);
    let run = state["run"].as_u64().unwrap();
    let lane = &state["lanes"][0];
    assert_eq!(lane["scenario"], name);
    assert_eq!(lane["three_d"], true, "{state}");
    assert_eq!(lane["sets"], json!(sets));
    let native = native_lane(name, sets);
    let rows = native.rows_recorded();
    assert_eq!(
        lane["summary"]["hash"],
        native.hash().hex().as_str(),
        "{name}: page and native differ"
    );
    assert_eq!(lane["summary"]["status"], "ok", "{name}");
    assert_eq!(lane["rows"], rows);
    let page_y_e = floats(&b.js("return window.playground.series(0, 'y_e')", json!([])));
    assert!(
        same_bits(&page_y_e, &column(&native, "y_e")),
        "{name}: y_e differs"
    );
    // Every figure draws every row, and ends where the native run ends.
    let titles = b.js("return window.playground.titles()", json!([]));
    assert!(
        titles["path"]
            .as_str()
            .unwrap()
            .starts_with("Plan view x–y"),
        "{titles}"
    );
    assert!(
        titles["fq"]
            .as_str()
            .unwrap()
            .starts_with("Depth along the path"),
        "{titles}"
    );
    let plotted = b.js("return window.playground.plotted()", json!([]));
    let last = |c: &str| *column(&native, c).last().unwrap();
    let ends_at = |plot: &str, i: usize, x: &str, y: &str| {
        let s = &plotted[plot][i];
        assert_eq!(s["n"], rows, "{plot}[{i}]: {plotted}");
        let got = floats(&s["last"]);
        assert!(
            same_bits(&got, &[last(x), last(y)]),
            "{plot}[{i}] ends at {got:?}, the run at ({}, {})",
            last(x),
            last(y)
        );
    };
    assert_eq!(plotted["path"][0]["label"], "path");
    assert_eq!(plotted["path"][0]["n"], 2000, "the path drawn");
    ends_at("path", 1, "x", "y");
    ends_at("fq", 1, "omega", "z");
    ends_at("ze", 0, "t", "y_e");
    ends_at("ze", 1, "t", "z_e");
    ends_at("fu", 0, "t", "delta_cmd");
    ends_at("fu", 1, "t", "delta_r_cmd");
    ends_at("eso", 0, "t", "phi");
    ends_at("eso", 1, "t", "psi");
    // The path's depth along ω is the path's own (z_F at the first sample).
    let first = floats(&plotted["fq"][0]["first"]);
    assert_eq!(
        first[1].to_bits(),
        column(&native, "z_F")[0].to_bits(),
        "{plotted}"
    );
    // The download is the native writer's bytes; the CLI's run writes the same file.
    b.click("#download-csv");
    let csv = downloaded(downloads, "trajectory.csv");
    assert!(
        csv == native.trajectory_csv(),
        "{name}: the downloaded CSV differs"
    );
    let out = tmp.join(format!("cli-{name}"));
    let mut cmd = Command::new(&t.auvpf);
    cmd.args(["run", "--quiet", "--out"]).arg(&out).arg(name);
    for s in sets {
        cmd.args(["--set", s]);
    }
    let o = cmd.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let cli = std::fs::read(out.join("trajectory.csv")).unwrap();
    if cli == csv {
        let _ = writeln!(
            std::io::stderr(),
            "{name}: the CLI's trajectory.csv equals the page's byte for byte ({} bytes)",
            csv.len()
        );
    } else {
        let (_, header, cli_rows) = csv_hash(&out.join("trajectory.csv"));
        assert_eq!(header, native.columns(), "{name}");
        assert_eq!(cli_rows.len() as u64, rows, "{name}");
        let mut worst = 0.0f64;
        for c in ["x", "y", "z", "y_e", "z_e"] {
            let j = header.iter().position(|h| h == c).unwrap();
            for (r, v) in cli_rows.iter().zip(column(&native, c)) {
                worst = worst.max((r[j] - v).abs());
            }
        }
        assert!(worst < 1e-6, "{name}: CLI and page differ by {worst:e} m");
        let _ = writeln!(
            std::io::stderr(),
            "{name}: the CLI (platform libm) differs from the page (libm crate) by at most \
             {worst:e} m in x y z y_e z_e"
        );
    }
    let ms = lane["compute_ms"].as_f64().unwrap();
    (run, ms)
}

/// The hash, header and rows of a `trajectory.csv` (the definition of `hash`).
fn csv_hash(path: &Path) -> (TrajectoryHash, Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let header = text
        .lines()
        .next()
        .unwrap_or("")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut h = TrajectoryHash::default();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    for r in &rows {
        h.push_row(r);
    }
    (h, header, rows)
}

#[test]
fn the_playground_runs_the_real_simulator_in_chromium() {
    let Some(t) = tools() else { return };
    let tmp = tempfile::tempdir().unwrap();
    let downloads = tmp.path().join("downloads");
    std::fs::create_dir(&downloads).unwrap();
    let server = serve(&t.auvpf, &t.dist);
    let b = Browser::start(&t.chromedriver, &t.chromium, &downloads);

    // Positive control: the console log this test reads does see an error.
    b.goto(&format!("{}?scenario=nominal", server.url));
    b.js("console.error('positive control')", json!([]));
    let control = b.console();
    assert!(
        control.iter().any(|(_, m)| m.contains("positive control")),
        "the console check would be blind: {control:?}"
    );

    // 1. `uncertain`, as the page starts it.
    b.goto(&server.url);
    let state = wait_done(&b, 1);
    let lane = &state["lanes"][0];
    assert_eq!(lane["scenario"], "uncertain");
    assert_eq!(lane["sets"], json!([]));
    let (hash, z_e, rows) = native(&[]);
    assert_eq!(
        lane["summary"]["hash"],
        hash.as_str(),
        "page and native differ"
    );
    assert_eq!(lane["rows"], rows);
    let shown = b.js(
        "return document.getElementById('hash-a').textContent",
        json!([]),
    );
    assert_eq!(shown, hash.as_str(), "the hash the page shows");
    let page_z_e = floats(&b.js("return window.playground.series(0, 'z_e')", json!([])));
    assert!(
        same_bits(&page_z_e, &z_e),
        "z_e differs from the native run"
    );
    // What the z_e plot draws: every row, ending at the run's last value.
    let plotted = b.js("return window.playground.plotted()", json!([]));
    let ze_plot = &plotted["ze"][0];
    assert_eq!(ze_plot["n"], rows, "{plotted}");
    assert_eq!(
        ze_plot["last"][1].as_f64().unwrap().to_bits(),
        z_e[z_e.len() - 1].to_bits()
    );
    assert_eq!(
        plotted["path"].as_array().unwrap().len(),
        2,
        "path and track"
    );
    for p in ["fq", "fu", "eso"] {
        assert!(plotted[p][0]["n"].as_u64() == Some(rows), "{p}: {plotted}");
    }
    // The run was faster than real time (150 s simulated at the default 200x).
    let status = b.js(
        "return document.getElementById('status').textContent",
        json!([]),
    );
    let status = status.as_str().unwrap();
    assert!(status.starts_with("done: t = 150.0 of 150 s ("), "{status}");
    let speedup: f64 = status["done: t = 150.0 of 150 s (".len()..]
        .split('×')
        .next()
        .and_then(|x| x.parse().ok())
        .unwrap_or_else(|| panic!("no speed-up in {status}"));
    assert!(speedup > 1.0, "not faster than real time: {status}");

    // 2. The k1 slider: a new run, other values, those of `--set controller.k1=…`.
    let k1 = b.js(
        "const s = document.getElementById('s-controller.k1'); s.value = 300; \
         s.dispatchEvent(new Event('input')); \
         return document.getElementById('o-controller.k1').textContent",
        json!([]),
    );
    let state = wait_done(&b, 2);
    let lane = &state["lanes"][0];
    let set = format!("controller.k1={}", k1.as_str().unwrap());
    assert_eq!(lane["sets"], json!([set]), "{state}");
    let (hash2, z_e2, _) = native(std::slice::from_ref(&set));
    assert_ne!(hash2, hash);
    assert_eq!(lane["summary"]["hash"], hash2.as_str());
    let page_z_e2 = floats(&b.js("return window.playground.series(0, 'z_e')", json!([])));
    assert!(same_bits(&page_z_e2, &z_e2));
    assert!(
        !same_bits(&page_z_e2, &page_z_e),
        "the slider changed nothing"
    );

    // 3. Download scenario.toml and run it with the CLI.
    b.click("#download");
    let file = downloads.join("scenario.toml");
    let start = std::time::Instant::now();
    while !file.is_file() {
        assert!(start.elapsed() < Duration::from_secs(30), "no download");
        std::thread::sleep(Duration::from_millis(100));
    }
    std::thread::sleep(Duration::from_millis(300)); // Chromium renames when complete
    let text = std::fs::read_to_string(&file).unwrap();
    let expected = Lane::load("uncertain", std::slice::from_ref(&set), 10).unwrap();
    assert_eq!(text, expected.scenario_toml());
    let out = tmp.path().join("cli-run");
    let o = Command::new(&t.auvpf)
        .args(["run", "--quiet", "--out"])
        .arg(&out)
        .arg(&file)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let resolved = std::fs::read_to_string(out.join("scenario.toml")).unwrap();
    let body: String = text
        .lines()
        .skip_while(|l| l.starts_with('#') || l.is_empty())
        .map(|l| format!("{l}\n"))
        .collect();
    assert_eq!(
        resolved, body,
        "the CLI resolved the file to another scenario"
    );
    let (cli_hash, header, cli_rows) = csv_hash(&out.join("trajectory.csv"));
    // The script users run on a trajectory.csv (a second implementation of the hash).
    let py = Command::new("python3")
        .arg(repo().join("scripts/trajectory-hash.py"))
        .arg(out.join("trajectory.csv"))
        .output()
        .expect("python3 runs scripts/trajectory-hash.py");
    let printed = String::from_utf8_lossy(&py.stdout);
    assert!(
        printed.starts_with(&format!("{}  {rows} rows", cli_hash.hex())),
        "scripts/trajectory-hash.py: {printed}"
    );
    assert_eq!(cli_rows.len() as u64, rows);
    let j = header.iter().position(|c| c == "z_e").unwrap();
    let cli_z_e: Vec<f64> = cli_rows.iter().map(|r| r[j]).collect();
    let worst = cli_z_e
        .iter()
        .zip(&z_e2)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    if cli_hash.hex() == hash2 {
        let _ = writeln!(
            std::io::stderr(),
            "the CLI's run equals the page's bit for bit ({hash2})"
        );
    } else {
        // A CLI on the platform's libm (the default build): the same run up to the last
        // digits of the elementary functions, amplified by the closed loop.
        assert!(worst < 1e-6, "CLI and page differ in z_e by {worst:e} m");
        let _ = writeln!(
            std::io::stderr(),
            "the CLI (platform libm) differs from the page (libm crate) by at most \
             {worst:e} m in z_e; hash {} vs {hash2}",
            cli_hash.hex()
        );
    }

    // 4. Compare mode: B = backstepping with the scenario's gains.
    b.click("#compare");
    let state = wait_done(&b, 3);
    let lanes = state["lanes"].as_array().unwrap();
    assert_eq!(lanes.len(), 2, "{state}");
    assert_eq!(lanes[1]["controller"], "backstepping");
    let (hash_b, _, _) = native(&["controller.kind=backstepping".into()]);
    assert_eq!(lanes[1]["summary"]["hash"], hash_b.as_str());
    assert_eq!(
        lanes[0]["summary"]["hash"],
        hash2.as_str(),
        "A is unchanged"
    );
    let shown_b = b.js(
        "return document.getElementById('hash-b').textContent",
        json!([]),
    );
    assert_eq!(shown_b, hash_b.as_str());

    // 5. The screenshot: not blank, with A's and B's colours in it.
    let png = b.screenshot();
    if let Some(p) = std::env::var_os("AUVPF_WEB_SCREENSHOT") {
        // A relative path is the repository's (cargo runs tests in the crate's directory).
        let p = repo().join(p);
        std::fs::write(&p, &png).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    let (colours, a_pixels, b_pixels) = pixel_stats(&png);
    assert!(colours > 50, "blank page? {colours} colours");
    assert!(
        a_pixels > 2000 && b_pixels > 2000,
        "tracks not drawn: A {a_pixels}, B {b_pixels}"
    );

    // 6. Every built-in scenario, picked from the list and run as fast as it goes,
    // equals its native run.
    b.click("#compare");
    let mut run = wait_done(&b, 4)["run"].as_u64().unwrap();
    let names: Vec<&str> = auvpf_web::api::playable().map(|(n, _)| *n).collect();
    let listed = b.js(
        "return Array.from(document.getElementById('scenario').options, o => o.value)",
        json!([]),
    );
    assert_eq!(
        listed,
        json!(names),
        "the picker lists the built-in scenarios"
    );
    b.js("document.getElementById('speed').value = 'max'", json!([]));
    let mut three_d = 0;
    for name in names {
        // A 3-D scenario at 20 s (their full lengths are 120 s to 30 min at 1 kHz).
        let sets: Vec<String> = if auvpf_web::api::is_3d(name) {
            three_d += 1;
            vec!["duration=20".into()]
        } else {
            vec![]
        };
        b.js(
            "document.getElementById('extra').value = arguments[1]; \
             const s = document.getElementById('scenario'); s.value = arguments[0]; \
             s.dispatchEvent(new Event('change'));",
            json!([name, sets.join("\n")]),
        );
        let state = wait_done(&b, run + 1);
        run = state["run"].as_u64().unwrap();
        let lane = &state["lanes"][0];
        assert_eq!(lane["scenario"], name);
        assert_eq!(lane["sets"], json!(sets), "{name}");
        let (hash, _, rows) = native_of(name, &sets);
        assert_eq!(
            lane["summary"]["hash"],
            hash.as_str(),
            "{name}: page and native differ"
        );
        assert_eq!(lane["rows"], rows, "{name}");
    }
    assert_eq!(three_d, 9, "the picker's 3-D scenarios");

    // 7. The switches, one after the other on `uncertain`: each adds its overrides, and
    // the run is the native one with them.
    b.js(
        "document.getElementById('extra').value = ''; \
         const s = document.getElementById('scenario'); s.value = 'uncertain'; \
         s.dispatchEvent(new Event('change'));",
        json!([]),
    );
    run = wait_done(&b, run + 1)["run"].as_u64().unwrap();
    let sea = [
        "ocean.current.speed=0.3",
        "ocean.current.elevation=2.99",
        "ocean.current.gm_sd=0.05",
        "ocean.current.gm_tau=30.0",
        "ocean.waves.hs=2.0",
        "ocean.waves.tp=8.0",
    ];
    let mut expected: Vec<String> = Vec::new();
    for (switch, adds) in [
        ("#sw-disturbance", &["disturbance.kind=none"][..]),
        ("#sw-sea", &sea[..]),
        ("#sw-sensors", &["sensors.preset=typical"][..]),
    ] {
        b.click(switch);
        let state = wait_done(&b, run + 1);
        run = state["run"].as_u64().unwrap();
        expected.extend(adds.iter().map(|a| a.to_string()));
        let lane = &state["lanes"][0];
        assert_eq!(lane["sets"], json!(expected), "{switch}");
        let (hash, _, _) = native(&expected);
        assert_eq!(lane["summary"]["hash"], hash.as_str(), "{switch}");
    }

    // 8. The 3-D figures and the CSV, on the helix and at sea.
    let timing = b.js("return window.playground.timing()", json!([]));
    let wall = std::time::Instant::now();
    let (run, helix_ms) = check_3d_run(
        &b,
        &t,
        tmp.path(),
        &downloads,
        run,
        "remus-helix",
        &["duration=40".into()],
    );
    let helix_wall = wall.elapsed().as_secs_f64();
    // Compare mode in 3-D: B is the other 3-D law, its run the native one, its figures
    // drawn beside A's.
    b.click("#compare");
    let state = wait_done(&b, run + 1);
    let run = state["run"].as_u64().unwrap();
    let lanes = state["lanes"].as_array().unwrap();
    assert_eq!(lanes.len(), 2, "{state}");
    assert_eq!(lanes[1]["controller"], "pid-depth-heading");
    let sets_b = [
        "controller.kind=pid-depth-heading".to_string(),
        "duration=40".into(),
    ];
    assert_eq!(lanes[1]["sets"], json!(sets_b));
    let native_b = native_lane("remus-helix", &sets_b);
    assert_eq!(lanes[1]["summary"]["hash"], native_b.hash().hex().as_str());
    let plotted = b.js("return window.playground.plotted()", json!([]));
    let b_y_e = &plotted["ze"][2];
    assert_eq!(b_y_e["label"], "B y_e", "{plotted}");
    assert_eq!(b_y_e["n"], native_b.rows_recorded());
    assert_eq!(
        b_y_e["last"][1].as_f64().unwrap().to_bits(),
        column(&native_b, "y_e").last().unwrap().to_bits()
    );
    // The switches a 3-D loop refuses are off and greyed; the sensors one stays.
    let disabled = b.js(
        "return ['sw-disturbance', 'sw-sea', 'sw-sensors'].map(i => document.getElementById(i).disabled)",
        json!([]),
    );
    assert_eq!(disabled, json!([true, true, false]));
    let png = b.screenshot();
    if let Some(p) = std::env::var_os("AUVPF_WEB_SCREENSHOT_3D") {
        let p = repo().join(p);
        std::fs::write(&p, &png).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
    let (colours, a_pixels, b_pixels) = pixel_stats(&png);
    assert!(
        colours > 50 && a_pixels > 1000 && b_pixels > 1000,
        "3-D figures not drawn: {colours} colours, A {a_pixels}, B {b_pixels}"
    );
    b.click("#compare");
    let run = wait_done(&b, run + 1)["run"].as_u64().unwrap();
    let (run, sea_ms) = check_3d_run(
        &b,
        &t,
        tmp.path(),
        &downloads,
        run,
        "remus-lawnmower-sea",
        &["duration=20".into()],
    );

    // 9. The editor: the resolved file of remus-lawnmower-sea, its duration edited to
    // 15 s, runs as `auvpf run scenario.toml` runs it.
    let text = b.js(
        "document.getElementById('extra').value = ''; \
         document.getElementById('editor').open = true; \
         const t = document.getElementById('toml'); \
         t.value = t.value.replace('duration = 705.0', 'duration = 15.0'); \
         return t.value",
        json!([]),
    );
    let text = text.as_str().unwrap();
    assert!(text.contains("duration = 15.0"), "{text}");
    b.click("#run-toml");
    let state = wait_done(&b, run + 1);
    let lane = &state["lanes"][0];
    assert_eq!(lane["edited"], true, "{state}");
    assert_eq!(lane["command"], "auvpf run scenario.toml");
    let mut edited = Lane::load_text(text, &[], 10).unwrap();
    while !edited.is_done() {
        edited.step(100_000);
    }
    let by_set = native_lane("remus-lawnmower-sea", &["duration=15".into()]);
    assert_eq!(
        edited.scenario(),
        by_set.scenario(),
        "the edit is the --set"
    );
    assert_eq!(lane["summary"]["hash"], edited.hash().hex().as_str());
    assert_eq!(lane["summary"]["hash"], by_set.hash().hex().as_str());
    assert_eq!(lane["rows"], 1501);
    let run = state["run"].as_u64().unwrap();

    // 10. A long 3-D run (remus-mss-waypoints, 30 min: seconds of computing) is computed
    // off the page's thread: the page answers meanwhile, and picking another scenario
    // replaces the run (its busy worker is ended).
    b.js(
        "document.getElementById('editor').open = false; \
         const s = document.getElementById('scenario'); s.value = 'remus-mss-waypoints'; \
         s.dispatchEvent(new Event('change'));",
        json!([]),
    );
    let mut slowest = Duration::ZERO;
    for _ in 0..5 {
        let t0 = std::time::Instant::now();
        let state = b.js("return window.playground.state()", json!([]));
        slowest = slowest.max(t0.elapsed());
        assert_eq!(state["state"], "running", "{state}");
        assert_eq!(
            state["lanes"][0]["compute_ms"],
            Value::Null,
            "computed already?"
        );
        std::thread::sleep(Duration::from_millis(150));
    }
    assert!(
        slowest < Duration::from_secs(2),
        "the page took {slowest:?} to answer while the worker computed"
    );
    b.js(
        "const s = document.getElementById('scenario'); s.value = 'uncertain'; \
         s.dispatchEvent(new Event('change'));",
        json!([]),
    );
    let state = wait_done(&b, run + 2);
    assert_eq!(state["lanes"][0]["scenario"], "uncertain");
    assert_eq!(state["lanes"][0]["summary"]["hash"], native(&[]).0.as_str());
    let _ = writeln!(
        std::io::stderr(),
        "while the worker computed remus-mss-waypoints the page answered within {slowest:?}"
    );

    let _ = writeln!(
        std::io::stderr(),
        "page timing: module ready at {} ms, the first run (uncertain, 150 s) done at {} ms \
         after navigation; remus-helix 40 s: the 3-D loop {helix_ms:.0} ms, selection to \
         checked {helix_wall:.1} s; remus-lawnmower-sea 20 s: the 3-D loop {sea_ms:.0} ms",
        timing["module_ms"],
        timing["first_run_ms"]
    );

    let errors: Vec<_> = b
        .console()
        .into_iter()
        .filter(|(level, _)| level == "SEVERE" || level == "WARNING")
        .collect();
    assert!(errors.is_empty(), "console: {errors:?}");
}

/// (distinct colours, pixels of A's colour #1f5fbf, pixels of B's #d2561e) of a PNG.
fn pixel_stats(png_bytes: &[u8]) -> (usize, usize, usize) {
    let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
    let mut reader = decoder.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = &buf[..info.buffer_size()];
    let mut colours = std::collections::HashSet::new();
    let (mut a, mut b) = (0, 0);
    let near = |p: &[u8], c: [u8; 3]| (0..3).all(|i| p[i].abs_diff(c[i]) <= 24);
    for p in px.chunks(ch) {
        colours.insert([p[0], p[1], p[2]]);
        a += usize::from(near(p, [0x1f, 0x5f, 0xbf]));
        b += usize::from(near(p, [0xd2, 0x56, 0x1e]));
    }
    (colours.len(), a, b)
}

/// The page's speed: a built-in scenario (`AUVPF_WEB_SCENARIO`, default `uncertain`; a
/// 3-D one too) run to the end in one go, `AUVPF_WEB_REPEAT` times (default 11), in
/// Chromium; prints one JSON line. `scripts/web-numbers.sh` runs it (in release mode,
/// beside the native example) for the README.
#[test]
#[ignore = "a measurement, not a check: scripts/web-numbers.sh runs it"]
fn page_speed() {
    let Some(t) = tools() else { return };
    let repeat: u64 = std::env::var("AUVPF_WEB_REPEAT")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(11);
    let name = std::env::var("AUVPF_WEB_SCENARIO").unwrap_or_else(|_| "uncertain".into());
    let tmp = tempfile::tempdir().unwrap();
    let server = serve(&t.auvpf, &t.dist);
    let b = Browser::start(&t.chromedriver, &t.chromium, tmp.path());
    b.goto(&server.url);
    wait_done(&b, 1);
    let r = b.js(
        "return window.playground.benchmark(arguments[0], arguments[1])",
        json!([name, repeat]),
    );
    let (hash, _, _) = native_of(&name, &[]);
    assert_eq!(r["hash"], hash.as_str(), "the timed run is the native one");
    println!(
        "{}",
        json!({"scenario": name, "hash": r["hash"], "rows": r["rows"],
               "median_ms": r["median_ms"], "runs": repeat, "times_ms": r["times"]})
    );
}

/// Runs this binary's browser test alone with the browser pointed at a path that does
/// not exist, and `CI` as given.
fn run_without_browser(ci: Option<&str>) -> std::process::Output {
    let mut cmd = Command::new(std::env::current_exe().unwrap());
    cmd.args([
        "--exact",
        "the_playground_runs_the_real_simulator_in_chromium",
        "--test-threads=1",
    ])
    .env("AUVPF_CHROMIUM", "/nonexistent/auvpf-test/chromium")
    .env_remove("CI");
    if let Some(v) = ci {
        cmd.env("CI", v);
    }
    cmd.output().unwrap()
}

/// Without a browser the test fails under `CI=true`, saying what to install, and
/// elsewhere passes with a `SKIPPED` line that plain `cargo test` shows.
#[test]
fn a_missing_browser_fails_under_ci_and_skips_visibly_elsewhere() {
    let ci = run_without_browser(Some("true"));
    let text = String::from_utf8_lossy(&ci.stdout);
    assert!(
        !ci.status.success(),
        "CI=true without a browser passed:\n{text}"
    );
    assert!(
        text.contains("apt-get install -y chromium chromium-driver"),
        "{text}"
    );
    let dev = run_without_browser(None);
    let err = String::from_utf8_lossy(&dev.stderr);
    assert!(
        dev.status.success(),
        "{}",
        String::from_utf8_lossy(&dev.stdout)
    );
    assert!(
        err.contains("SKIPPED the browser test: chromium not found"),
        "{err}"
    );
}
