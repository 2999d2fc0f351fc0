//! `auvpf tune` and `auvpf compare --tuned` end to end (issue 17): byte-identical outputs on
//! 1 and 2 threads, bad input refused with exit 2 and nothing written, `best.toml`
//! reproducing the best run, a fair comparison of tuned controllers, a closed stdout.

use std::fs;
use std::path::Path;
use std::process::{Command, Output};

fn auvpf(args: &[&str], cwd: &Path) -> Output {
    auvpf_testkit::auvpf!(args, cwd)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A short tune of Controller 1 on `uncertain` (2 s): two gains, 16 evaluations.
const TUNE: [&str; 12] = [
    "tune",
    "uncertain",
    "--set",
    "duration=2",
    "--param",
    "controller.k1=0.5:10:log",
    "--param",
    "controller.delta=3:30",
    "--budget",
    "16",
    "--seed",
    "5",
];

fn tune(extra: &[&str], cwd: &Path) -> Output {
    let mut args = TUNE.to_vec();
    args.extend(extra);
    auvpf(&args, cwd)
}

/// Every file of a tune directory but the manifest (whose run id differs per write).
const FILES: [&str; 4] = ["tune.csv", "best.toml", "tune.md", "tune.toml"];

#[test]
fn same_tune_same_bytes_on_one_and_two_threads() {
    let tmp = tempfile::tempdir().unwrap();
    let robust = [
        "--robust",
        "plant.scale.m33=uniform:0.8:1.2",
        "--robust",
        "plant.scale.d22=uniform:0.8:1.2",
        "--runs",
        "3",
        "--aggregate",
        "max",
        "-q",
    ];
    for j in ["1", "2"] {
        let mut args = robust.to_vec();
        let out = format!("j{j}");
        args.extend(["-j", j, "--out", &out]);
        let o = tune(&args, tmp.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    for f in FILES {
        let a = fs::read(tmp.path().join("j1").join(f)).unwrap();
        let b = fs::read(tmp.path().join("j2").join(f)).unwrap();
        assert!(a == b, "{f} differs between -j 1 and -j 2");
    }
    let manifest = |d: &str| -> serde_json::Value {
        let text = fs::read_to_string(tmp.path().join(d).join("manifest.json")).unwrap();
        serde_json::from_str::<serde_json::Value>(&text).unwrap()["files"].clone()
    };
    assert_eq!(manifest("j1"), manifest("j2"));
    let csv = fs::read_to_string(tmp.path().join("j1/tune.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 16 * 3, "one row per run");
}

#[test]
fn bad_input_exits_2_names_the_key_and_writes_nothing() {
    let tmp = tempfile::tempdir().unwrap();
    let base = ["tune", "uncertain", "--set", "duration=1", "--out", "out"];
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec!["--param", "controller.k1=5:1"],
            "controller.k1=5:1: LO >= HI",
        ),
        (
            vec!["--param", "controller.k1=0:5:log"],
            "controller.k1=0:5:log: a log scale needs LO > 0",
        ),
        (
            vec!["--param", "controller.k9=1:2"],
            "unknown key `controller.k9`",
        ),
        (
            vec!["--param", "controller.kind=1:2"],
            "`controller.kind` is a string key",
        ),
        (
            vec!["--param", "rk4_substeps=1:4"],
            "`rk4_substeps` is an integer key",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--param",
                "controller.k1=2:3",
            ],
            "tuned twice",
        ),
        (
            vec!["--param", "controller.k1=1:2", "--budget", "0"],
            "--budget: must be at least 1",
        ),
        (vec![], "--param: give at least one"),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--objective",
                "z_e.iae + 1e-4*effort_Fq",
            ],
            "unknown metric `effort_Fq`; did you mean `effort_F_q`?",
        ),
        (
            vec!["--param", "controller.k1=1:2", "--objective", "z_e.iae +"],
            "--objective",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--controller",
                "backstepping",
                "--objective",
                "eso_rms.d_u",
            ],
            "`eso_rms.d_u` is not defined for this controller",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--robust",
                "plant.scale.m99=uniform:0.8:1.2",
                "--runs",
                "4",
            ],
            "--robust plant.scale.m99=uniform:0.8:1.2: unknown key `plant.scale.m99`",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--robust",
                "plant.scale.m33=uniform:1.2:0.8",
                "--runs",
                "4",
            ],
            "LO > HI",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--robust",
                "plant.scale.m33=uniform:0.8:1.2",
            ],
            "--runs: robust mode needs",
        ),
        (
            vec!["--param", "controller.k1=1:2", "--runs", "4"],
            "--runs: only applies to robust mode",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--robust",
                "controller.k1=uniform:1:2",
                "--runs",
                "2",
            ],
            "`controller.k1` is also tuned",
        ),
        (
            vec![
                "--param",
                "controller.k1=1:2",
                "--robust",
                "plant.scale.m33=uniform:0.8:1.2",
                "--runs",
                "2",
                "--aggregate",
                "median",
            ],
            "--aggregate: expected mean, p95 or max",
        ),
        (
            vec!["--param", "controller.k1=1:2", "--controller", "pid"],
            "--controller",
        ),
        (
            vec!["--param", "controller.k1=1:2", "--population", "1"],
            "--population: must be >= 2",
        ),
    ];
    for (extra, needle) in cases {
        let mut args = base.to_vec();
        args.extend(&extra);
        let o = auvpf(&args, tmp.path());
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{extra:?}: {}", stderr(&o));
        assert!(
            !tmp.path().join("out").exists(),
            "{extra:?}: output written"
        );
        assert!(!tmp.path().join("runs").exists());
    }
}

/// `auvpf run DIR/best.toml` repeats the best evaluation: its summary.json metrics are the
/// best row of tune.csv, bit for bit.
#[test]
fn best_toml_reproduces_the_best_run() {
    let tmp = tempfile::tempdir().unwrap();
    // A steady window inside the 2 s run, so that the 20 error statistics have values (the
    // ESO errors start at 5 s and the run may not settle: those are empty on both sides).
    let o = tune(&["--set", "steady_after=1", "--out", "t"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("16 evaluations"), "{out}");
    let def: toml::Table = fs::read_to_string(tmp.path().join("t/tune.toml"))
        .unwrap()
        .parse()
        .unwrap();
    let best = def["result"]["best_evaluation"].as_integer().unwrap();
    let csv = fs::read_to_string(tmp.path().join("t/tune.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines
        .map(|l| l.split(',').collect::<Vec<_>>())
        .find(|r| r[0] == best.to_string())
        .unwrap();
    let o = auvpf(&["run", "t/best.toml", "--out", "again", "-q"], tmp.path());
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("again/summary.json")).unwrap())
            .unwrap();
    let first_metric = header.iter().position(|h| *h == "error").unwrap() + 1;
    let mut compared = 0;
    for (name, cell) in header[first_metric..].iter().zip(&row[first_metric..]) {
        let (group, leaf) = name
            .split_once('.')
            .map_or((*name, None), |(g, l)| (g, Some(l)));
        let v = match leaf {
            Some(l) => &summary["metrics"][group][l],
            None => &summary["metrics"][group],
        };
        match v.as_f64() {
            Some(x) => {
                assert_eq!(
                    cell.parse::<f64>().unwrap().to_bits(),
                    x.to_bits(),
                    "{name}"
                );
                compared += 1;
            }
            None => assert!(cell.is_empty(), "{name}: {cell}"),
        }
    }
    assert!(compared >= 26, "{compared} metrics compared");
    // The objective of the best row is the one in tune.toml.
    let j = row[header.iter().position(|h| *h == "objective").unwrap()];
    assert_eq!(
        j.parse::<f64>().unwrap(),
        def["result"]["best_objective"].as_float().unwrap()
    );
}

#[test]
fn compare_tuned_runs_the_tuned_gains_and_refuses_unfair_tunes() {
    let tmp = tempfile::tempdir().unwrap();
    for (c, dir) in [("eso-ntd-backstepping", "c1"), ("backstepping", "c2")] {
        let o = tune(&["--controller", c, "--out", dir, "-q"], tmp.path());
        assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    }
    let o = auvpf(
        &[
            "compare",
            "uncertain",
            "--set",
            "duration=2",
            "--tuned",
            "c1",
            "c2",
            "--out",
            "cmp",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let cmp: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("cmp/comparison.json")).unwrap())
            .unwrap();
    let names: Vec<&str> = cmp["controllers"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["name"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["eso-ntd-backstepping", "backstepping"]);
    // Each run used its tune's best values.
    for (dir, sub) in [("c1", "eso-ntd-backstepping"), ("c2", "backstepping")] {
        let def: toml::Table = fs::read_to_string(tmp.path().join(dir).join("tune.toml"))
            .unwrap()
            .parse()
            .unwrap();
        let ran: toml::Table =
            fs::read_to_string(tmp.path().join("cmp").join(sub).join("scenario.toml"))
                .unwrap()
                .parse()
                .unwrap();
        let best = def["result"]["best"].as_table().unwrap();
        assert_eq!(ran["controller"]["k1"], best["controller.k1"]);
        assert_eq!(ran["controller"]["delta"], best["controller.delta"]);
        assert_eq!(ran["controller"]["kind"].as_str(), Some(sub));
    }
    // A tune with another budget (or objective) is refused, naming what differs.
    let o = auvpf(
        &[
            "tune",
            "uncertain",
            "--set",
            "duration=2",
            "--param",
            "controller.k1=0.5:10:log",
            "--budget",
            "8",
            "--controller",
            "fuzzy-smc",
            "--out",
            "c3",
            "-q",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = auvpf(
        &[
            "compare",
            "uncertain",
            "--tuned",
            "c1",
            "c3",
            "--out",
            "bad",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("another budget (8 vs 16"),
        "{}",
        stderr(&o)
    );
    let o = auvpf(
        &[
            "compare",
            "uncertain",
            "--set",
            "controller.k1=2",
            "--tuned",
            "c1",
            "--out",
            "bad",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("`controller.k1` is set by the tune"),
        "{}",
        stderr(&o)
    );
    let o = auvpf(
        &[
            "compare",
            "uncertain",
            "--tuned",
            "c1",
            "c1",
            "--out",
            "bad",
        ],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    let o = auvpf(
        &["compare", "uncertain", "--tuned", "cmp", "--out", "bad"],
        tmp.path(),
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("not a tune directory"),
        "{}",
        stderr(&o)
    );
    assert!(!tmp.path().join("bad").exists());
}

/// A closed stdout does not stop or break the tune: exit 0, complete files.
#[test]
fn tune_into_a_closed_pipe_still_writes_complete_files() {
    let tmp = tempfile::tempdir().unwrap();
    let script = r#"
        set -u
        fifo=$1; shift
        mkfifo "$fifo"
        { read -r _ < "$fifo"; exec "$@"; } | { exec 0<&-; echo go > "$fifo"; }
        echo "auvpf exit ${PIPESTATUS[0]}" >&2
    "#;
    let mut args = TUNE.to_vec();
    args.extend(["--out", "t"]);
    let o = Command::new("bash")
        .arg("-c")
        .arg(script)
        .arg("bash")
        .arg(tmp.path().join("go.fifo"))
        .arg(env!("CARGO_BIN_EXE_auvpf"))
        .args(&args)
        .current_dir(tmp.path())
        .output()
        .unwrap();
    let err = stderr(&o);
    assert!(err.contains("auvpf exit 0"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    let m: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(tmp.path().join("t/manifest.json")).unwrap())
            .unwrap();
    assert_eq!(m["state"], "complete");
    assert_eq!(m["kind"], "tune");
}
