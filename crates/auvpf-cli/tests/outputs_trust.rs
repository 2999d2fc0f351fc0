//! Issue 8 "Outputs you can trust", items 3, 4 and 5, end to end through the binary:
//! - kills at every step of a write (test-only kill points, `AUVPF_TEST_KILL_AT`) leave the
//!   complete old set, the complete new set, or a directory that plot, report, merge and
//!   `run DIR/scenario.toml` refuse;
//! - a directory altered after the fact (a mixed set) is refused naming the file;
//! - SIGINT/SIGTERM remove the temporary files; stale ones of dead processes go at the next
//!   write;
//! - a full disk (a small tmpfs) leaves an incomplete directory that plot and report refuse.
//!
//! Random kills in the hundreds are in `kill_stress.rs` (ignored by default, run by
//! `scripts/kill-stress.sh`).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_auvpf"))
}

fn auvpf(args: &[&str]) -> Output {
    bin().args(args).output().expect("binary runs")
}

fn auvpf_killed_at(point: &str, args: &[&str]) -> Output {
    bin()
        .args(args)
        .env("AUVPF_TEST_KILL_AT", point)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The three files of a run directory (None for a missing one).
fn snapshot(dir: &Path) -> Vec<Option<Vec<u8>>> {
    ["trajectory.csv", "summary.json", "scenario.toml"]
        .iter()
        .map(|f| fs::read(dir.join(f)).ok())
        .collect()
}

fn copy_dir(from: &Path, to: &Path) {
    fs::create_dir_all(to).unwrap();
    for e in fs::read_dir(from).unwrap().flatten() {
        let target = to.join(e.file_name());
        if e.path().is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            fs::copy(e.path(), target).unwrap();
        }
    }
}

const OLD: [&str; 4] = ["--set", "duration=1", "--set", "controller.k1=4"];
const NEW: [&str; 4] = ["--set", "duration=1.5", "--set", "controller.k1=6"];

fn run_args<'a>(dir: &'a str, set: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec!["run", "uncertain", "--out", dir, "-q"];
    a.extend_from_slice(set);
    a
}

/// What every reader says about `dir`: Ok for all, or Err naming what is wrong.
fn readers_accept(dir: &Path) -> Result<(), String> {
    let d = dir.to_str().unwrap();
    let plots = dir.parent().unwrap().join("plots-check");
    let plot = auvpf(&["plot", d, "--out", plots.to_str().unwrap()]);
    let report = auvpf(&["report", d]);
    let toml = dir.join("scenario.toml");
    let rerun_out = dir.parent().unwrap().join("rerun-check");
    let rerun = auvpf(&[
        "run",
        toml.to_str().unwrap(),
        "--out",
        rerun_out.to_str().unwrap(),
        "-q",
    ]);
    let results = [
        ("plot", plot),
        ("report", report),
        ("run DIR/scenario.toml", rerun),
    ];
    let ok = results.iter().filter(|(_, o)| o.status.success()).count();
    if ok == results.len() {
        Ok(())
    } else if ok == 0 {
        Err(results
            .iter()
            .map(|(what, o)| format!("{what}: {}", stderr(o).trim()))
            .collect::<Vec<_>>()
            .join("\n"))
    } else {
        panic!(
            "readers disagree on {}: {:?}",
            dir.display(),
            results
                .iter()
                .map(|(w, o)| (w, o.status.code(), stderr(o)))
                .collect::<Vec<_>>()
        );
    }
}

/// Issue 8 item 3: a kill at each step of re-running into an existing directory leaves the
/// old set, the new set, or an incomplete directory that every reader refuses.
#[test]
fn a_kill_at_any_step_leaves_old_new_or_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let refs = [tmp.path().join("old"), tmp.path().join("new")];
    for (dir, set) in refs.iter().zip([OLD, NEW]) {
        let o = auvpf(&run_args(dir.to_str().unwrap(), &set));
        assert!(o.status.success(), "{}", stderr(&o));
    }
    let old = snapshot(&refs[0]);
    let new = snapshot(&refs[1]);
    let points = [
        "begin",
        "renamed:trajectory.csv",
        "renamed:summary.json",
        "renamed:scenario.toml",
        "before-commit",
        "committed",
    ];
    let mut outcomes = Vec::new();
    for point in points {
        let work = tmp.path().join(format!("work-{}", point.replace(':', "-")));
        copy_dir(&refs[0], &work);
        let o = auvpf_killed_at(point, &run_args(work.to_str().unwrap(), &NEW));
        assert_eq!(
            o.status.code(),
            None,
            "{point}: the kill point was not reached"
        );
        let now = snapshot(&work);
        let verdict = readers_accept(&work);
        match &verdict {
            Ok(()) => assert!(
                now == old || now == new,
                "{point}: readers accept a directory that is neither the old nor the new set"
            ),
            Err(msg) => assert!(msg.contains("incomplete"), "{point}: {msg}"),
        }
        outcomes.push((point, verdict.is_ok(), now == new));
        // The next write into a killed directory completes it.
        let o = auvpf(&run_args(work.to_str().unwrap(), &NEW));
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(snapshot(&work) == new, "{point}: rewrite after the kill");
        assert!(readers_accept(&work).is_ok());
    }
    // Killed before the new manifest: refused; killed after it: the new set.
    assert_eq!(
        outcomes.iter().map(|(_, ok, _)| *ok).collect::<Vec<_>>(),
        [false, false, false, false, false, true],
        "{outcomes:?}"
    );
    assert!(outcomes[5].2);
}

/// Issue 8 item 3 (mixed directories): a file swapped for another run's, or a changed
/// scenario.toml, is named by every reader.
#[test]
fn a_mixed_directory_is_refused_naming_the_file() {
    let tmp = tempfile::tempdir().unwrap();
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (dir, set) in [(&a, OLD), (&b, NEW)] {
        assert!(auvpf(&run_args(dir.to_str().unwrap(), &set))
            .status
            .success());
    }
    fs::copy(b.join("trajectory.csv"), a.join("trajectory.csv")).unwrap();
    let msg = readers_accept(&a).unwrap_err();
    assert_eq!(msg.matches("trajectory.csv").count(), 3, "{msg}");
    assert!(msg.contains("mixed"), "{msg}");
    // Same length, other bytes.
    assert!(auvpf(&run_args(a.to_str().unwrap(), &OLD)).status.success());
    let toml = fs::read_to_string(a.join("scenario.toml")).unwrap();
    fs::write(
        a.join("scenario.toml"),
        toml.replacen("k1 = 4.0", "k1 = 5.0", 1),
    )
    .unwrap();
    let msg = readers_accept(&a).unwrap_err();
    assert!(
        msg.contains("scenario.toml") && msg.contains("SHA-256"),
        "{msg}"
    );
}

fn sweep_args<'a>(dir: &'a str, shard: &'a str) -> Vec<&'a str> {
    vec![
        "sweep",
        "nominal",
        "--set",
        "duration=0.3",
        "--runs",
        "6",
        "--seed",
        "3",
        "--vary",
        "controller.k1=uniform:1:2",
        "--shard",
        shard,
        "--out",
        dir,
        "-q",
    ]
}

/// Issue 8 item 3 (sweeps): a shard killed while its files are renamed is refused by merge,
/// which used to accept a new runs.csv beside an old sweep.toml.
#[test]
fn merge_refuses_a_shard_killed_mid_write() {
    let tmp = tempfile::tempdir().unwrap();
    let s1 = tmp.path().join("s1");
    let s2 = tmp.path().join("s2");
    let (d1, d2) = (s1.to_str().unwrap(), s2.to_str().unwrap());
    assert!(auvpf(&sweep_args(d1, "1/2")).status.success());
    assert!(auvpf(&sweep_args(d2, "2/2")).status.success());
    let out = tmp.path().join("merged");
    let merged = auvpf(&["merge", d1, d2, "--out", out.to_str().unwrap(), "-q"]);
    assert!(merged.status.success(), "{}", stderr(&merged));
    for point in ["begin", "batch", "renamed:stats.json", "renamed:runs.csv"] {
        let o = auvpf_killed_at(point, &sweep_args(d2, "2/2"));
        assert_eq!(o.status.code(), None, "{point}");
        let o = auvpf(&["merge", d1, d2, "--out", out.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{point}");
        let e = stderr(&o);
        assert!(e.contains(d2) && e.contains("incomplete"), "{point}: {e}");
    }
    // An altered shard (stats.md edited) is refused too.
    assert!(auvpf(&sweep_args(d2, "2/2")).status.success());
    fs::write(s2.join("stats.md"), "edited\n").unwrap();
    let o = auvpf(&["merge", d1, d2, "--out", out.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("stats.md"), "{}", stderr(&o));
}

/// A PID that is not running.
fn dead_pid() -> u32 {
    (400_000..4_000_000)
        .find(|p| !Path::new(&format!("/proc/{p}")).exists())
        .unwrap()
}

fn temporaries(dir: &Path) -> Vec<String> {
    fs::read_dir(dir)
        .map(|r| {
            r.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .filter(|n| n.starts_with('.') && n.ends_with(".tmp"))
                .collect()
        })
        .unwrap_or_default()
}

/// Issue 8 item 4: SIGINT and SIGTERM remove the temporary files (they used to stay, up to
/// 1 GB), and the directory stays visibly incomplete.
#[test]
fn sigint_and_sigterm_remove_temporary_files() {
    let tmp = tempfile::tempdir().unwrap();
    for (sig, code) in [("INT", 130), ("TERM", 143)] {
        let dir = tmp.path().join(format!("sig{sig}"));
        let child = bin()
            .args([
                "run",
                "uncertain",
                "--every",
                "1",
                "--set",
                "duration=3000",
                "-q",
                "--out",
                dir.to_str().unwrap(),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while temporaries(&dir).is_empty() {
            assert!(
                start.elapsed() < Duration::from_secs(20),
                "no temporary file appeared"
            );
            std::thread::sleep(Duration::from_millis(20));
        }
        std::thread::sleep(Duration::from_millis(100));
        let kill = Command::new("kill")
            .args([format!("-{sig}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(kill.success());
        let out = child.wait_with_output().unwrap();
        assert_eq!(out.status.code(), Some(code), "{}", stderr(&out));
        assert!(
            stderr(&out).contains("removed 1 temporary file"),
            "{}",
            stderr(&out)
        );
        assert_eq!(temporaries(&dir), Vec::<String>::new());
        let msg = readers_accept(&dir).unwrap_err();
        assert!(msg.contains("incomplete"), "{msg}");
    }
}

/// Issue 8 item 4: temporary files of dead processes are removed by the next write into
/// that directory; those of live processes are left alone.
#[test]
fn stale_temporary_files_of_dead_processes_are_removed() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("r");
    fs::create_dir_all(&dir).unwrap();
    let dead = format!(".trajectory.csv.{}.tmp", dead_pid());
    let live = format!(".trajectory.csv.{}.tmp", std::process::id());
    fs::write(dir.join(&dead), vec![b'x'; 1 << 20]).unwrap();
    fs::write(dir.join(&live), b"still being written").unwrap();
    assert!(auvpf(&run_args(dir.to_str().unwrap(), &OLD))
        .status
        .success());
    assert_eq!(temporaries(&dir), vec![live]);
    // In a sweep's run directories too.
    let sweep = tmp.path().join("s");
    let one = sweep.join("runs").join("0");
    fs::create_dir_all(&one).unwrap();
    fs::write(one.join(&dead), b"x").unwrap();
    let mut args = sweep_args(sweep.to_str().unwrap(), "1/1");
    args.push("--keep-trajectories");
    assert!(auvpf(&args).status.success());
    assert!(temporaries(&one).is_empty());
}

/// A small tmpfs, unmounted on drop. `None` (with a loud message) if mounting is not
/// permitted here; under `CI=true` that is a failure.
struct Tmpfs(PathBuf);

impl Tmpfs {
    fn mount(at: &Path, size: &str) -> Option<Self> {
        fs::create_dir_all(at).unwrap();
        let ok = Command::new("mount")
            .args(["-t", "tmpfs", "-o", &format!("size={size}"), "tmpfs"])
            .arg(at)
            .status()
            .is_ok_and(|s| s.success());
        if ok {
            return Some(Tmpfs(at.to_path_buf()));
        }
        let msg = "cannot mount a tmpfs here (needs root): the disk-full tests did NOT run";
        if std::env::var("CI").as_deref() == Ok("true") {
            panic!("{msg}");
        }
        eprintln!("\n!!!!! {msg} !!!!!\n");
        None
    }

    fn resize(&self, size: &str) {
        let ok = Command::new("mount")
            .args(["-o", &format!("remount,size={size}")])
            .arg(&self.0)
            .status()
            .unwrap();
        assert!(ok.success());
    }
}

impl Drop for Tmpfs {
    fn drop(&mut self) {
        let _ = Command::new("umount").arg(&self.0).status();
    }
}

/// Issue 8 item 5: a full disk in a fresh run directory used to leave a complete-looking
/// trajectory.csv without summary.json that plot and report accepted.
#[test]
fn disk_full_in_a_fresh_run_directory_is_refused_by_readers() {
    let tmp = tempfile::tempdir().unwrap();
    let Some(fs_) = Tmpfs::mount(&tmp.path().join("small"), "200k") else {
        return;
    };
    let dir = fs_.0.join("run");
    let o = auvpf(&[
        "run",
        "uncertain",
        "--every",
        "1",
        "--set",
        "duration=20",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("No space left on device"),
        "{}",
        stderr(&o)
    );
    assert!(temporaries(&dir).is_empty(), "{:?}", temporaries(&dir));
    assert!(!dir.join("summary.json").exists());
    // Readers refuse it (their own outputs go outside the full tmpfs).
    let plots = tmp.path().join("plots");
    let plot = auvpf(&[
        "plot",
        dir.to_str().unwrap(),
        "--out",
        plots.to_str().unwrap(),
    ]);
    assert!(!plot.status.success());
    assert!(stderr(&plot).contains("incomplete"), "{}", stderr(&plot));
    let report = auvpf(&["report", dir.to_str().unwrap()]);
    assert!(!report.status.success());
    assert!(
        stderr(&report).contains("incomplete"),
        "{}",
        stderr(&report)
    );
}

fn seeds_sweep<'a>(dir: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "case2",
        "--set",
        "duration=0.4",
        "--runs",
        "40",
        "--vary",
        "disturbance.seed=seq:1",
        "--seed",
        "7",
        "--keep-trajectories",
        "--every",
        "10",
        "--batch",
        "4",
        "--out",
        dir,
    ];
    a.extend_from_slice(extra);
    a
}

/// Issue 16 item 2: a full disk during a sweep stops it with exit 1 and a clear message
/// (it used to exit 0 with "50 of 50 runs failed"); after space is freed, --resume
/// finishes it, byte-identical to an uninterrupted sweep.
#[test]
fn disk_full_stops_a_sweep_and_resume_finishes_it() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let o = auvpf(&seeds_sweep(reference.to_str().unwrap(), &["-q"]));
    assert!(o.status.success(), "{}", stderr(&o));
    let Some(fs_) = Tmpfs::mount(&tmp.path().join("small"), "600k") else {
        return;
    };
    let dir = fs_.0.join("sweep");
    let d = dir.to_str().unwrap();
    let o = auvpf(&seeds_sweep(d, &["-q"]));
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("No space left on device") && e.contains("--resume"),
        "{e}"
    );
    assert!(!e.contains("runs failed"), "{e}");
    assert!(!dir.join("runs.csv").exists());
    fs_.resize("64m");
    let o = auvpf(&seeds_sweep(d, &["--resume"]));
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("resumed:"), "{}", stderr(&o));
    for f in ["runs.csv", "stats.json", "stats.md", "sweep.toml"] {
        assert_eq!(
            fs::read(dir.join(f)).unwrap(),
            fs::read(reference.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// Time budget of a random-kill harness (`KILL_SECONDS`, default 25 s): it stops early
/// rather than overrun CI's bound.
fn kill_budget() -> Duration {
    Duration::from_secs(
        std::env::var("KILL_SECONDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(25),
    )
}

/// Issue 8 item 3 with kills at random moments (hundreds; `KILLS`, default 300): each kill
/// lands in a re-run into a directory that holds a complete set; afterwards the directory
/// verifies as the old set or the new set, or is refused as incomplete; never anything
/// else. Run by `scripts/kill-stress.sh` (or `cargo test -- --ignored`).
#[test]
#[ignore = "stress test: run by scripts/kill-stress.sh"]
fn random_kills_never_leave_a_mixed_directory() {
    use auvpf_campaign::integrity::{verify_dir, DirState, IntegrityError};
    let kills: u64 = std::env::var("KILLS")
        .ok()
        .and_then(|k| k.parse().ok())
        .unwrap_or(300);
    let tmp = tempfile::tempdir().unwrap();
    let sets = [OLD, NEW];
    let refs: Vec<_> = sets
        .iter()
        .enumerate()
        .map(|(i, set)| {
            let d = tmp.path().join(format!("ref{i}"));
            assert!(auvpf(&run_args(d.to_str().unwrap(), set)).status.success());
            snapshot(&d)
        })
        .collect();
    let work = tmp.path().join("work");
    let w = work.to_str().unwrap();
    assert!(auvpf(&run_args(w, &OLD)).status.success());
    let t0 = Instant::now();
    assert!(auvpf(&run_args(w, &NEW)).status.success());
    let whole = t0.elapsed().as_micros() as u64 * 3 / 2 + 1;
    let mut rng = 0x9E37_79B9_7F4A_7C15u64;
    let (mut counts, mut current) = ([0u64; 3], 1usize);
    let budget = kill_budget();
    let started = Instant::now();
    let mut kills_done = 0;
    for k in 0..kills {
        if started.elapsed() > budget {
            break;
        }
        kills_done += 1;
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        let target = 1 - current;
        let mut child = bin()
            .args(run_args(w, &sets[target]))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_micros(rng % whole));
        let _ = Command::new("kill")
            .args(["-9", &child.id().to_string()])
            .status();
        let _ = child.wait();
        match verify_dir(&work) {
            Ok(DirState::Complete(_)) => {
                let now = snapshot(&work);
                let which = refs.iter().position(|r| *r == now);
                let which = which.unwrap_or_else(|| {
                    panic!("kill {k}: a verified directory that is neither set")
                });
                counts[which] += 1;
                current = which;
            }
            Err(IntegrityError::Incomplete { .. }) => {
                counts[2] += 1;
                // Complete it again before the next kill.
                assert!(auvpf(&run_args(w, &sets[target])).status.success());
                current = target;
            }
            other => panic!("kill {k}: {other:?}"),
        }
    }
    let kills = kills_done;
    assert!(
        kills >= 100,
        "only {kills} kills within {budget:?}: the machine is too slow for the harness"
    );
    eprintln!(
        "{kills} random kills: {} left a complete set ({} the old one, {} the new one), \
         {} an incomplete directory that was refused; none a mixed one",
        counts[0] + counts[1],
        counts[0],
        counts[1],
        counts[2]
    );
    assert!(
        counts[2] > 0,
        "no kill landed mid-write: the harness has no teeth"
    );
}

/// Issue 8 item 3 (comparisons): a comparison directory is one unit with its run
/// directories: killed before its manifest it is refused; a run directory altered later
/// is named.
#[test]
fn a_comparison_is_one_unit_with_its_runs() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("cmp");
    let d = dir.to_str().unwrap();
    let args = ["compare", "uncertain", "--set", "duration=1", "--out", d];
    let o = auvpf_killed_at("renamed:comparison.md", &args);
    assert_eq!(o.status.code(), None, "{}", stderr(&o));
    let plots = tmp.path().join("plots");
    let p = plots.to_str().unwrap();
    let o = auvpf(&["plot", d, "--out", p]);
    assert!(!o.status.success());
    assert!(stderr(&o).contains("incomplete"), "{}", stderr(&o));
    let o = auvpf(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(auvpf(&["plot", d, "--out", p]).status.success());
    let sub = fs::read_dir(&dir)
        .unwrap()
        .flatten()
        .find(|e| e.path().join("trajectory.csv").is_file())
        .unwrap()
        .path();
    let traj = sub.join("trajectory.csv");
    let mut bytes = fs::read(&traj).unwrap();
    bytes.truncate(bytes.len() / 2);
    fs::write(&traj, bytes).unwrap();
    let o = auvpf(&["plot", d, "--out", p]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(e.contains("trajectory.csv") && e.contains("bytes"), "{e}");
}
