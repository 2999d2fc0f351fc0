//! Issue 9, messages: a newcomer is not left guessing. Typos get a suggestion, conflicting
//! flags are refused naming both, `--help` explains the tool with examples, and a long
//! run shows its progress on a terminal only.

use std::process::{Command, Output};

fn auvpf(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_auvpf"))
        .args(args)
        .output()
        .expect("binary runs")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn refused_with(args: &[&str], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let mut all = args.to_vec();
    if args[0] == "run" {
        all.extend(["--out", out.to_str().unwrap()]);
    }
    let o = auvpf(&all);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
    for n in needles {
        assert!(
            stderr(&o).contains(n),
            "{args:?}: no `{n}` in\n{}",
            stderr(&o)
        );
    }
    assert!(!out.exists());
}

#[test]
fn typos_get_a_did_you_mean() {
    refused_with(
        &["run", "uncertain", "--set", "k1=3"],
        &["`k1`", "did you mean `controller.k1`?"],
    );
    refused_with(
        &["run", "uncertain", "--set", "controller.k5=3"],
        &["did you mean `k1`?"],
    );
    refused_with(&["run", "uncertian"], &["did you mean `uncertain`?"]);
    refused_with(
        &["run", "uncertain", "--controller", "fuzy-smc"],
        &["did you mean `fuzzy-smc`?"],
    );
    refused_with(
        &["run", "uncertain", "--set", "path.kind=sin"],
        &["did you mean `sine`?"],
    );
    refused_with(
        &["run", "uncertain", "--set", "disturbance.kind=cas1"],
        &["did you mean `case1`?"],
    );
    refused_with(
        &["run", "uncertain", "--set", "vehicle.preset=remus"],
        &["did you mean `remus100`?"],
    );
    refused_with(
        &["compare", "uncertain", "--controllers", "backstepping,pid"],
        &["did you mean `pid-depth`?"],
    );
}

#[test]
fn a_controller_given_twice_is_refused_naming_both() {
    refused_with(
        &[
            "run",
            "uncertain",
            "--controller",
            "backstepping",
            "--set",
            "controller.kind=fuzzy-smc",
        ],
        &[
            "--controller backstepping",
            "--set controller.kind=fuzzy-smc",
        ],
    );
    // The same controller both ways is no conflict.
    let tmp = tempfile::tempdir().unwrap();
    let o = auvpf(&[
        "run",
        "uncertain",
        "-q",
        "--set",
        "duration=0.1",
        "--controller",
        "backstepping",
        "--set",
        "controller.kind=backstepping",
        "--out",
        tmp.path().join("o").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn help_explains_the_tool_with_an_example_per_command() {
    let o = auvpf(&["--help"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("path-following control of underactuated AUVs"),
        "{text}"
    );
    // Every command the help lists (but `help`) has an example, so a new command cannot
    // ship without one.
    let commands: Vec<&str> = text
        .split("Commands:\n")
        .nth(1)
        .expect("a command list")
        .lines()
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .collect();
    assert_eq!(
        commands,
        [
            "run",
            "compare",
            "plot",
            "report",
            "scenarios",
            "sweep",
            "merge",
            "tune",
            "serve-web"
        ],
        "{text}"
    );
    for command in commands {
        let example = format!("  auvpf {command} ");
        assert!(
            text.contains(&example),
            "no example of `{command}` in\n{text}"
        );
    }
    let plot = String::from_utf8_lossy(&auvpf(&["plot", "--help"]).stdout).into_owned();
    assert!(plot.contains("[possible values: png, svg]"), "{plot}");
    refused_with(
        &["run", "uncertain", "--every", "0"],
        &["--every", "must be at least 1"],
    );
    refused_with(
        &["plot", "somewhere", "--format", "jpg"],
        &["jpg", "png", "svg"],
    );
}

/// A run of at least 10⁴ simulated seconds shows a bar on a terminal, and nothing when
/// stderr is not a terminal or with -q. The terminal is a pseudo-terminal made by
/// Python's `pty` (python3 runs the reference tests too; without it the test fails under
/// CI and says so elsewhere).
#[test]
fn long_runs_show_progress_on_a_terminal_only() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("long");
    let args = [
        "run",
        "uncertain",
        "--set",
        "duration=10000",
        "--set",
        "sample_time=0.01",
        "--every",
        "1000",
        "--out",
        out.to_str().unwrap(),
    ];
    let piped = auvpf(&args);
    assert!(piped.status.success(), "{}", stderr(&piped));
    assert!(
        !stderr(&piped).contains("simulated"),
        "a bar on a pipe: {}",
        stderr(&piped)
    );
    let script = format!(
        "import pty, sys\nsys.exit(pty.spawn({:?}) >> 8)",
        std::iter::once(env!("CARGO_BIN_EXE_auvpf"))
            .chain(args)
            .collect::<Vec<_>>()
    );
    let Ok(tty) = Command::new("python3").args(["-c", &script]).output() else {
        if std::env::var_os("CI").is_some() {
            panic!("python3 is missing: apt-get install -y python3");
        }
        use std::io::Write;
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED long_runs_show_progress_on_a_terminal_only: no python3"
        );
        return;
    };
    let seen = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{seen}");
    assert!(
        seen.contains("s simulated"),
        "no progress bar on a terminal:\n{seen}"
    );
}
