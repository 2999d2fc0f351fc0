//! Loads `report.html` in headless Chromium: the rendered DOM must hold every figure, the
//! screenshot must not be blank, and the browser console must stay silent.
//!
//! Without Chromium the test **fails** when `CI=true` (CI installs Debian's `chromium`,
//! see `.ci/run`), with a message saying how to install it; elsewhere it is skipped with a
//! notice that plain `cargo test` shows (`auvpf_testkit::require_tool!`). `AUVPF_CHROMIUM=PATH`
//! names the browser to use instead of looking for one.
//!
//! Console messages are detected from Chromium's own log (`--enable-logging=stderr --v=0`
//! prints each one as `INFO:CONSOLE…] "message", source: …`). A positive control page that
//! throws first proves the detection works with the installed Chromium, so a silent console
//! on the report means something.

use crate::common;

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::thread;
use std::time::{Duration, Instant};

/// The longest one Chromium invocation may take.
const TIMEOUT: Duration = Duration::from_secs(60);

/// How to get the browser on Debian (what `.ci/run` does).
const INSTALL: &str = "apt-get install -y chromium";

/// `AUVPF_CHROMIUM` if set (whether or not it exists), else `/usr/bin/chromium`, or
/// `chromium` / `chromium-browser` on PATH.
fn find_chromium() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("AUVPF_CHROMIUM") {
        return Some(PathBuf::from(p)).filter(|p| p.is_file());
    }
    let fixed = PathBuf::from("/usr/bin/chromium");
    if fixed.is_file() {
        return Some(fixed);
    }
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .flat_map(|d| ["chromium", "chromium-browser"].map(|n| d.join(n)))
        .find(|p| p.is_file())
}

/// Output of one headless run.
struct Run {
    stdout: String,
    stderr: String,
}

/// Runs headless Chromium with a fresh profile and `args`, killing it after [`TIMEOUT`].
fn chromium(bin: &Path, args: &[String]) -> Run {
    let profile = tempfile::tempdir().unwrap();
    let mut child = Command::new(bin)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--enable-logging=stderr",
            "--v=0",
        ])
        .arg(format!("--user-data-dir={}", profile.path().display()))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("chromium starts");
    let drain = |mut r: Box<dyn Read + Send>| {
        thread::spawn(move || {
            let mut s = String::new();
            let _ = r.read_to_string(&mut s);
            s
        })
    };
    let out = drain(Box::new(child.stdout.take().unwrap()));
    let err = drain(Box::new(child.stderr.take().unwrap()));
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("chromium did not finish within {TIMEOUT:?}: {args:?}");
        }
        thread::sleep(Duration::from_millis(50));
    }
    Run {
        stdout: out.join().unwrap(),
        stderr: err.join().unwrap(),
    }
}

/// Console messages and uncaught errors in Chromium's log.
fn console_messages(stderr: &str) -> Vec<&str> {
    stderr
        .lines()
        .filter(|l| l.contains(":CONSOLE") || l.contains("Uncaught"))
        .collect()
}

/// `file://` URL of a local file.
fn url(p: &Path) -> String {
    format!("file://{}", p.canonicalize().unwrap().display())
}

#[test]
fn report_renders_in_headless_chromium() {
    let bin = find_chromium();
    auvpf_testkit::require_tool!(
        "report_renders_in_headless_chromium",
        &format!("chromium ({INSTALL}, or AUVPF_CHROMIUM=PATH)"),
        bin.is_some()
    );
    let bin = bin.unwrap();
    let tmp = tempfile::tempdir().unwrap();

    // Positive control: the detector must see a thrown error.
    let bad = tmp.path().join("bad.html");
    std::fs::write(
        &bad,
        "<!DOCTYPE html><p>x</p><script>throw new Error('kaboom')</script>",
    )
    .unwrap();
    let control = chromium(&bin, &["--dump-dom".to_owned(), url(&bad)]);
    assert!(
        console_messages(&control.stderr)
            .iter()
            .any(|l| l.contains("kaboom")),
        "console logging not detected, the check would be blind:\n{}",
        control.stderr
    );

    let dir = tmp.path().join("cmp");
    common::write_compare(&dir);
    let report = auvpf_plot::write_report(&dir).unwrap();

    let dom = chromium(&bin, &["--dump-dom".to_owned(), url(&report)]);
    assert_eq!(console_messages(&dom.stderr), Vec::<&str>::new());
    let figs = [
        "path",
        "errors",
        "velocities",
        "inputs",
        "uncertainties",
        "estimation_errors",
        "ntd",
        "attack",
    ];
    for f in figs {
        assert!(
            dom.stdout.contains(&format!("<figure id=\"fig-{f}\">")),
            "fig-{f} not in DOM"
        );
    }
    assert_eq!(dom.stdout.matches("<svg").count(), figs.len());
    assert!(dom.stdout.matches("<polyline").count() > 50);
    assert!(dom.stdout.contains("<table class=\"comparison\">"));

    let shot = tmp.path().join("shot.png");
    let args = [
        format!("--screenshot={}", shot.display()),
        "--window-size=1280,2400".to_owned(),
        "--hide-scrollbars".to_owned(),
        url(&report),
    ];
    let run = chromium(&bin, &args);
    assert_eq!(console_messages(&run.stderr), Vec::<&str>::new());
    let (w, h, ch, px) = common::read_png(&shot);
    assert_eq!((w, h), (1280, 2400));
    let (colours, ink) = common::pixel_stats((w, ch, &px), (0, 0, w, h));
    assert!(
        colours > 50 && ink > 100_000,
        "blank page? {colours} colours, {ink} ink"
    );
}

/// Runs this test binary's `report_renders_in_headless_chromium` alone with the browser
/// pointed at a path that does not exist, and `CI` as given.
fn run_without_browser(ci: Option<&str>) -> std::process::Output {
    let mut cmd = Command::new(std::env::current_exe().unwrap());
    let name = auvpf_testkit::test_name!("report_renders_in_headless_chromium");
    cmd.args(["--exact", &name, "--test-threads=1"])
        .env("AUVPF_CHROMIUM", "/nonexistent/auvpf-test/chromium")
        .env_remove("CI");
    if let Some(v) = ci {
        cmd.env("CI", v);
    }
    cmd.output().unwrap()
}

/// Issue 8, item 2: with `CI=true` a missing browser passed the report test. It must fail
/// there, saying how to install Chromium, and elsewhere skip visibly: the notice is on the
/// standard error of a run *without* `--nocapture`.
#[test]
fn missing_browser_fails_under_ci_and_skips_visibly_elsewhere() {
    let ci = run_without_browser(Some("true"));
    let text = String::from_utf8_lossy(&ci.stdout);
    assert!(
        !ci.status.success(),
        "CI=true without a browser passed:\n{text}"
    );
    assert!(text.contains(INSTALL), "no install hint:\n{text}");

    let dev = run_without_browser(None);
    let err = String::from_utf8_lossy(&dev.stderr);
    assert!(
        dev.status.success(),
        "{}",
        String::from_utf8_lossy(&dev.stdout)
    );
    assert!(
        err.contains("SKIPPED: report_renders_in_headless_chromium (needs chromium")
            && err.contains(INSTALL),
        "skip notice not visible without --nocapture:\n{err}"
    );
    assert!(run_without_browser(Some("false")).status.success());
    assert!(
        run_without_browser(Some("1")).status.success(),
        "only CI=true fails"
    );
}
