//! `auvpf sweep` and `auvpf merge` end to end: exit codes, refusals without output,
//! sharding through the command line, failed runs counted.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn auvpf(args: &[&str], cwd: &Path) -> Output {
    auvpf_testkit::auvpf!(args, cwd)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

const BASE: [&str; 6] = ["sweep", "nominal", "--set", "duration=0.5", "--runs", "5"];

#[test]
fn bad_vary_exits_2_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    for (vary, needle) in [
        ("plant.scale.m33=uniform:1.3:0.7", "LO > HI"),
        (
            "plant.scale.m99=uniform:0.7:1.3",
            "unknown key `plant.scale.m99`",
        ),
        ("controller.k1=normal:1:-2", "SD < 0"),
        ("controller.k1=grid:0:1:1", "STEPS >= 2"),
        ("controller.k1=poisson:3", "unknown distribution"),
        ("controller.k1", "expected KEY=DIST"),
    ] {
        let mut args = BASE.to_vec();
        args.extend(["--vary", vary, "--out", "out"]);
        let o = auvpf(&args, tmp.path());
        assert_eq!(o.status.code(), Some(2), "{vary}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{vary}: {}", stderr(&o));
        assert!(
            stderr(&o).contains(vary.split('=').next().unwrap()),
            "names the key"
        );
        assert!(!tmp.path().join("out").exists(), "{vary}: output written");
        assert!(!tmp.path().join("runs").exists());
    }
    for bad in [
        ["--shard", "4/3"],
        ["--controllers", "pid"],
        ["--runs", "0"],
    ] {
        let mut args = BASE.to_vec();
        args.extend(bad);
        let o = auvpf(&args, tmp.path());
        assert_eq!(o.status.code(), Some(2), "{bad:?}: {}", stderr(&o));
        assert!(!tmp.path().join("runs").exists());
    }
}

#[test]
fn shards_merge_to_the_unsharded_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let common = [
        "--vary",
        "controller.k1=uniform:0.5:2",
        "--vary",
        "controller.k2=list:5,10",
        "--controllers",
        "eso-ntd-backstepping,fuzzy-smc",
        "--seed",
        "3",
        "-q",
    ];
    let mut whole = BASE.to_vec();
    whole.extend(common);
    whole.extend(["--out", "whole", "-j", "2"]);
    let o = auvpf(&whole, tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for k in 1..=2 {
        let shard = format!("{k}/2");
        let out = format!("shards/{k}");
        let mut args = BASE.to_vec();
        args.extend(common);
        args.extend(["--shard", shard.as_str(), "--out", out.as_str(), "-j", "1"]);
        let o = auvpf(&args, tmp.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let o = auvpf(
        &["merge", "shards/1", "shards/2", "--out", "merged"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(stdout(&o).contains("20 runs"), "{}", stdout(&o));
    for f in ["runs.csv", "stats.json", "stats.md", "sweep.toml"] {
        let a = fs::read(tmp.path().join("whole").join(f)).unwrap();
        let b = fs::read(tmp.path().join("merged").join(f)).unwrap();
        assert!(a == b, "{f} differs");
    }
    let header = fs::read_to_string(tmp.path().join("whole/runs.csv")).unwrap();
    assert!(
        header.starts_with("index,controller,controller.k1,controller.k2,status,error,z_e.iae,")
    );

    // One shard missing; a directory that is not a shard.
    let o = auvpf(&["merge", "shards/1", "--out", "m2"], tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("missing 1 of 2 shards: 2/2"),
        "{}",
        stderr(&o)
    );
    let o = auvpf(&["merge", "shards/1", "whole", "--out", "m2"], tmp.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let o = auvpf(&["merge", "nope", "--out", "m2"], tmp.path());
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(!tmp.path().join("m2").exists());
}

#[test]
fn failed_runs_are_counted_and_the_sweep_exits_0() {
    let tmp = tempfile::tempdir().unwrap();
    let mut args = BASE[..4].to_vec();
    args.extend([
        "--vary",
        "vehicle.m11=normal:1116:1500",
        "--runs",
        "12",
        "--out",
        "f",
    ]);
    let o = auvpf(&args, tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = fs::read_to_string(tmp.path().join("f/runs.csv")).unwrap();
    let failed = csv.lines().filter(|l| l.contains(",failed,")).count();
    let ok = csv.lines().filter(|l| l.contains(",ok,")).count();
    assert!(failed > 0 && ok > 0, "{csv}");
    assert!(
        stdout(&o).contains(&format!("12 runs: {ok} ok, {failed} failed")),
        "{}",
        stdout(&o)
    );
    assert!(stdout(&o).contains("re-run: auvpf run nominal --set duration=0.5 --set vehicle.m11="));
    // The printed re-run command works on its own.
    let md = fs::read_to_string(tmp.path().join("f/stats.md")).unwrap();
    let cmd = md.split("```sh\n").nth(1).unwrap().lines().next().unwrap();
    let mut words: Vec<&str> = cmd.split(' ').skip(1).collect();
    words.extend(["--out", "rerun", "-q"]);
    let o = auvpf(&words, tmp.path());
    assert_eq!(
        o.status.code(),
        Some(2),
        "the worst run is the first invalid one"
    );
    assert!(stderr(&o).contains("vehicle.m11"), "{}", stderr(&o));
}

#[test]
fn keep_trajectories_and_default_output_directory() {
    let tmp = tempfile::tempdir().unwrap();
    let o = auvpf(
        &[
            "sweep",
            "case2",
            "--set",
            "duration=0.2",
            "--runs",
            "2",
            "--vary",
            "disturbance.seed=seq:1",
            "--keep-trajectories",
            "--every",
            "100",
            "-q",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let dir = tmp.path().join("runs/case2-sweep");
    let csv = fs::read_to_string(dir.join("runs.csv")).unwrap();
    let seeds: Vec<&str> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    assert_eq!(seeds, ["1", "2"]);
    for i in 0..2 {
        let traj = dir.join(format!("runs/{i}/trajectory.csv"));
        assert_eq!(fs::read_to_string(traj).unwrap().lines().count(), 1 + 3);
    }
}

fn resume_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "sweep",
        "case2",
        "--set",
        "duration=0.3",
        "--runs",
        "30",
        "--vary",
        "disturbance.seed=seq:1",
        "--vary",
        "controller.k1=uniform:4:6",
        "--seed",
        "7",
        "--batch",
        "4",
        "-q",
        "--out",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

const SWEEP_FILES: [&str; 4] = ["runs.csv", "stats.json", "stats.md", "sweep.toml"];

fn assert_same_sweep(a: &Path, b: &Path) {
    for f in SWEEP_FILES {
        assert!(
            fs::read(a.join(f)).unwrap() == fs::read(b.join(f)).unwrap(),
            "{f} differs between {} and {}",
            a.display(),
            b.display()
        );
    }
}

/// Issue 16 item 1: killed after its third batch, `--resume` keeps the 12 finished rows,
/// runs the rest, and the files equal an uninterrupted sweep's; a resume with another
/// definition is refused naming the key.
#[test]
fn resume_after_a_kill_continues_and_gives_identical_files() {
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let o = auvpf(&resume_args(reference.to_str().unwrap(), &[]), tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let dir = tmp.path().join("resumed");
    let d = dir.to_str().unwrap();
    let killed = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(resume_args(d, &[]))
        .env("AUVPF_TEST_KILL_AT", "batch#3")
        .output()
        .unwrap();
    assert_eq!(
        killed.status.code(),
        None,
        "not killed: {}",
        stderr(&killed)
    );
    let partial = fs::read_to_string(dir.join(".partial.runs.csv")).unwrap();
    assert_eq!(partial.lines().count(), 1 + 12);
    // Another definition is refused, naming the key; nothing is lost.
    let mut other = resume_args(d, &["--resume"]);
    other[11] = "8";
    let o = auvpf(&other, tmp.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`seed` differs (7 vs 8)"),
        "{}",
        stderr(&o)
    );
    let o = auvpf(
        &resume_args(d, &["--resume", "--set", "duration=0.2"]),
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`base.duration` differs (0.3 vs 0.2)"),
        "{}",
        stderr(&o)
    );
    // A torn last line (killed mid-write) is dropped and recomputed.
    let mut f = fs::OpenOptions::new()
        .append(true)
        .open(dir.join(".partial.runs.csv"))
        .unwrap();
    std::io::Write::write_all(&mut f, b"12,13,5.1").unwrap();
    drop(f);
    let o = Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(resume_args(d, &["--resume"]))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_sweep(&dir, &reference);
    assert!(!dir.join(".partial.runs.csv").exists() && !dir.join(".partial.sweep.toml").exists());
    // Resuming a finished sweep does nothing and keeps the files.
    let o = auvpf(&resume_args(d, &["--resume"]), tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    assert_same_sweep(&dir, &reference);
}

/// Issue 16 item 1 with kills at random moments: kill, resume (killed again), … until it
/// finishes; the files equal the uninterrupted sweep's. `cargo test -- --ignored` or
/// `scripts/kill-stress.sh` (KILLS sets the number of kills).
#[test]
#[ignore = "stress test: run by scripts/kill-stress.sh"]
fn resume_after_random_kills_gives_identical_files() {
    let kills: u64 = std::env::var("KILLS")
        .ok()
        .and_then(|k| k.parse().ok())
        .unwrap_or(100);
    let tmp = tempfile::tempdir().unwrap();
    let reference = tmp.path().join("reference");
    let o = auvpf(&resume_args(reference.to_str().unwrap(), &[]), tmp.path());
    assert!(o.status.success());
    let mut rng = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        rng
    };
    // Time of a whole uninterrupted sweep, to spread the kills over it.
    let t0 = std::time::Instant::now();
    let o = auvpf(
        &resume_args(tmp.path().join("timing").to_str().unwrap(), &[]),
        tmp.path(),
    );
    assert!(o.status.success());
    let whole = t0.elapsed().as_micros() as u64 + 1;
    let mut sweeps = 0;
    let mut done_kills = 0;
    let budget = std::time::Duration::from_secs(
        std::env::var("KILL_SECONDS")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(25),
    );
    let started = std::time::Instant::now();
    while done_kills < kills && started.elapsed() < budget {
        sweeps += 1;
        let dir = tmp.path().join(format!("s{sweeps}"));
        let d = dir.to_str().unwrap().to_string();
        loop {
            let mut child = Command::new(env!("CARGO_BIN_EXE_auvpf"))
                .args(resume_args(&d, &["--resume"]))
                .stderr(std::process::Stdio::null())
                .spawn()
                .unwrap();
            std::thread::sleep(std::time::Duration::from_micros(next() % whole));
            let _ = Command::new("kill")
                .args(["-9", &child.id().to_string()])
                .status();
            let status = child.wait().unwrap();
            if status.success() {
                break;
            }
            done_kills += 1;
        }
        assert_same_sweep(&dir, &reference);
    }
    assert!(
        done_kills >= 30,
        "only {done_kills} kills within {budget:?}: the machine is too slow for the harness"
    );
    eprintln!("{done_kills} kills over {sweeps} sweeps: every resumed sweep identical");
}

/// Issue 16 item 5: `--format parquet` writes runs.parquet with the columns and types of
/// runs.csv and the same values (floats bit for bit, empty cells as nulls), read back here
/// with the parquet crate; merge writes it too, identical to the unsharded one's rows.
#[test]
fn parquet_output_matches_runs_csv() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    use parquet::record::Field;
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("pq");
    let d = dir.to_str().unwrap();
    // Floats, an integer key, a string key (choice), failed runs (divergent k4) and
    // undefined metrics (short duration: empty steady windows).
    let args = [
        "sweep",
        "nominal",
        "--set",
        "duration=0.5",
        "--runs",
        "12",
        "--seed",
        "5",
        "--vary",
        "controller.k1=uniform:0.5:2",
        "--vary",
        "disturbance.seed=seq:3",
        "--vary",
        "controller.kind=choice:backstepping,fuzzy-smc,eso-ntd-backstepping",
        "--vary",
        "vehicle.m11=normal:100:1500",
        "--format",
        "parquet",
        "-q",
        "--out",
        d,
    ];
    let o = auvpf(&args, tmp.path());
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = fs::read_to_string(dir.join("runs.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 12);
    assert!(
        rows.iter().any(|r| r.contains(&"failed")),
        "no failed run to check nulls"
    );
    let file = fs::File::open(dir.join("runs.parquet")).unwrap();
    let reader = SerializedFileReader::new(file).unwrap();
    let schema = reader.metadata().file_metadata().schema_descr();
    let names: Vec<String> = schema
        .columns()
        .iter()
        .map(|c| c.name().to_string())
        .collect();
    assert_eq!(names, header);
    let mut n = 0;
    for (row, cells) in reader.get_row_iter(None).unwrap().zip(&rows) {
        let row = row.unwrap();
        for ((name, field), cell) in row.get_column_iter().zip(cells) {
            let same = match field {
                Field::Null => cell.is_empty(),
                Field::Long(v) => cell.parse::<i64>() == Ok(*v),
                Field::Double(v) => cell.parse::<f64>().map(f64::to_bits) == Ok(v.to_bits()),
                Field::Str(s) => s == cell,
                other => panic!("{name}: unexpected type {other:?}"),
            };
            assert!(same, "{name}: parquet {field:?} vs csv `{cell}`");
        }
        n += 1;
    }
    assert_eq!(n, rows.len());
    let types: Vec<_> = schema.columns().iter().map(|c| c.physical_type()).collect();
    use parquet::basic::Type as T;
    assert_eq!(types[0], T::INT64, "index");
    assert_eq!(types[1], T::DOUBLE, "controller.k1");
    assert_eq!(types[2], T::INT64, "disturbance.seed");
    assert_eq!(types[3], T::BYTE_ARRAY, "controller.kind");
    assert_eq!(
        types[4],
        T::DOUBLE,
        "vehicle.m11 (integers given for a float key)"
    );
    assert!(types[7..].iter().all(|t| *t == T::DOUBLE), "metrics");
}

/// `--lanes N` (runs stepped together in SIMD lanes): the same files as `--lanes 1`; a
/// bad N, or lanes with `--keep-trajectories`, exit 2 naming `--lanes` and write nothing.
#[test]
fn lanes_give_the_scalar_sweep_and_bad_lanes_are_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let args = |lanes: &'static str, out: &'static str| {
        vec![
            "sweep",
            "case2",
            "--set",
            "duration=3",
            "--runs",
            "6",
            "--vary",
            "disturbance.seed=seq:1",
            "--lanes",
            lanes,
            "-q",
            "--out",
            out,
        ]
    };
    for (lanes, out) in [("1", "one"), ("4", "four"), ("8", "eight")] {
        let o = auvpf(&args(lanes, out), tmp.path());
        assert_eq!(o.status.code(), Some(0), "{lanes}: {}", stderr(&o));
    }
    for f in ["runs.csv", "stats.json", "stats.md", "sweep.toml"] {
        let one = fs::read(tmp.path().join("one").join(f)).unwrap();
        for out in ["four", "eight"] {
            assert!(
                one == fs::read(tmp.path().join(out).join(f)).unwrap(),
                "{out}/{f}"
            );
        }
    }
    for (extra, needle) in [
        (vec!["--lanes", "3"], "must be one of 1, 2, 4, 8"),
        (vec!["--lanes", "0"], "must be one of 1, 2, 4, 8"),
        (
            vec!["--lanes", "4", "--keep-trajectories"],
            "no trajectories",
        ),
    ] {
        let mut a = BASE.to_vec();
        a.extend(extra.iter().copied());
        a.extend(["--out", "bad"]);
        let o = auvpf(&a, tmp.path());
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(
            stderr(&o).contains("--lanes") && stderr(&o).contains(needle),
            "{}",
            stderr(&o)
        );
        assert!(
            !tmp.path().join("bad").exists(),
            "{extra:?}: output written"
        );
    }
}
