//! Issue 9, messages: a newcomer is not left guessing. Typos get a suggestion, conflicting
//! flags are refused naming both, `--help` explains the tool with examples, and a long
//! run shows its progress on a terminal only.

use auvpf_testkit::auvpf;
use std::process::{Command, Output};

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
    let o = auvpf!(&all);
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
    let o = auvpf!(&[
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

/// The command names a help text lists under "Commands:" (but `help`).
fn commands_of(help: &str) -> Vec<String> {
    let Some(list) = help.split("Commands:\n").nth(1) else {
        return Vec::new();
    };
    list.lines()
        .take_while(|l| !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(str::to_owned)
        .collect()
}

/// The commands of a help text's "Examples" section, as `src/examples.rs` writes them: a
/// command starts with `auvpf `, ends at two spaces (its description) or at the end of the
/// line, and a trailing ` \` continues it on the next line.
fn examples_of(help: &str) -> Vec<String> {
    let Some(section) = help.split("\nExamples").nth(1) else {
        return Vec::new();
    };
    let mut out = Vec::new();
    let mut open: Option<String> = None;
    for line in section.lines().skip(1) {
        let text = line.trim_start();
        let command = text.split("  ").next().unwrap_or("").trim_end();
        let part = match open.take() {
            Some(start) => format!("{start} {command}"),
            None if command.starts_with("auvpf ") => command.to_owned(),
            None => continue,
        };
        match part.strip_suffix('\\') {
            Some(head) => open = Some(head.trim_end().to_owned()),
            None => out.push(part),
        }
    }
    assert!(open.is_none(), "an example ends in a continuation:\n{help}");
    out
}

/// `auvpf <path> --help`.
fn help_of(path: &[String]) -> String {
    let mut args: Vec<&str> = path.iter().map(String::as_str).collect();
    args.push("--help");
    let o = auvpf!(&args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Every help text in the order of the sequence: `auvpf --help`, then each command it lists,
/// a command's own subcommands right after it. Each with its command path.
fn every_help() -> Vec<(Vec<String>, String)> {
    fn walk(path: Vec<String>, out: &mut Vec<(Vec<String>, String)>) {
        let help = help_of(&path);
        let commands = commands_of(&help);
        out.push((path.clone(), help));
        for c in commands {
            let mut sub = path.clone();
            sub.push(c);
            walk(sub, out);
        }
    }
    let mut out = Vec::new();
    walk(Vec::new(), &mut out);
    out
}

#[test]
fn help_explains_the_tool_with_an_example_per_command() {
    let o = auvpf!(&["--help"]);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(
        text.contains("path-following control of underactuated AUVs"),
        "{text}"
    );
    // Every command the help lists (but `help`) has an example, so a new command cannot
    // ship without one.
    let commands = commands_of(&text);
    let mut expected = vec![
        "run",
        "compare",
        "plot",
        "report",
        "scenarios",
        "sweep",
        "merge",
        "tune",
        "serve",
        "serve-web",
    ];
    if cfg!(feature = "ros2") {
        expected.extend(["ros2", "sim-serve"]);
    }
    assert_eq!(commands, expected, "{text}");
    let top = examples_of(&text);
    for command in &commands {
        assert!(
            top.iter()
                .any(|e| e.starts_with(&format!("auvpf {command} "))),
            "no example of `{command}` in\n{text}"
        );
    }
    // So does every command's own help, and every subcommand's (`scenarios show`).
    for (path, help) in every_help().into_iter().skip(1) {
        let prefix = format!("auvpf {} ", path.join(" "));
        assert!(
            examples_of(&help).iter().any(|e| e.starts_with(&prefix)),
            "no example of `{}` in its --help:\n{help}",
            prefix.trim_end()
        );
    }
    // plot and report say which directories they take.
    for command in ["plot", "report"] {
        let help = help_of(&[command.to_owned()]);
        assert!(help.contains("`sweep`, `merge` or `tune`"), "{help}");
    }
    let plot = String::from_utf8_lossy(&auvpf!(&["plot", "--help"]).stdout).into_owned();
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

/// Issue 30, item 1: the examples of every help text, in the order of the help, run in an
/// empty directory as a newcomer would type them (in a shell: globs, redirections): each
/// exits 0, using only what the examples before it wrote.
#[test]
fn the_help_examples_work_top_to_bottom() {
    let tmp = tempfile::tempdir().unwrap();
    let bin = std::path::Path::new(env!("CARGO_BIN_EXE_auvpf"));
    let path = std::env::join_paths(std::iter::once(bin.parent().unwrap().to_path_buf()).chain(
        std::env::split_paths(&std::env::var_os("PATH").unwrap_or_default()),
    ))
    .unwrap();
    let mut ran = 0;
    for (_, help) in every_help() {
        for example in examples_of(&help) {
            if example.starts_with("auvpf serve-web") {
                serve_web_example(&example, tmp.path(), &path);
                ran += 1;
                continue;
            }
            let o = Command::new("sh")
                .args(["-c", &example])
                .current_dir(tmp.path())
                .env("PATH", &path)
                .output()
                .expect("sh runs");
            assert!(
                o.status.success(),
                "`{example}` failed ({}):\n{}",
                o.status,
                stderr(&o)
            );
            ran += 1;
        }
    }
    assert!(ran >= 30, "only {ran} examples");
}

/// A `serve-web` example serves until stopped: with the page its help says to build
/// (`web/dist/index.html`, a stand-in here: the wasm build takes minutes) it must print its
/// address, answer a GET of `/` with that page, and still be running; then it is stopped.
fn serve_web_example(example: &str, dir: &std::path::Path, path: &std::ffi::OsStr) {
    use std::io::{BufRead, Read, Write};
    let dist = dir.join("web/dist");
    std::fs::create_dir_all(&dist).unwrap();
    std::fs::write(
        dist.join("index.html"),
        "<!doctype html><title>auvpf</title>",
    )
    .unwrap();
    let mut child = Command::new("sh")
        .args(["-c", &format!("exec {example}")])
        .current_dir(dir)
        .env("PATH", path)
        .stdout(std::process::Stdio::piped())
        .spawn()
        .expect("sh runs");
    let mut line = String::new();
    std::io::BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line
        .split("http://")
        .nth(1)
        .and_then(|a| a.split('/').next())
        .unwrap_or_else(|| panic!("`{example}` printed no address: {line:?}"))
        .to_string();
    let mut stream = std::net::TcpStream::connect(&addr).unwrap();
    stream
        .write_all(b"GET / HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut reply = String::new();
    stream.read_to_string(&mut reply).unwrap();
    assert!(
        reply.starts_with("HTTP/1.1 200") && reply.contains("<title>auvpf</title>"),
        "{reply}"
    );
    assert!(
        child.try_wait().unwrap().is_none(),
        "`{example}` stopped by itself"
    );
    child.kill().unwrap();
    child.wait().unwrap();
}

/// `plot` and `report` of a directory that is not there say so, not "not a directory".
#[test]
fn plot_and_report_name_a_missing_directory_as_missing() {
    let tmp = tempfile::tempdir().unwrap();
    let missing = tmp.path().join("runs/nothing");
    let file = tmp.path().join("file");
    std::fs::write(&file, "x").unwrap();
    for command in ["plot", "report"] {
        let o = auvpf!(&[command, missing.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("no such directory"), "{}", stderr(&o));
        let o = auvpf!(&[command, file.to_str().unwrap()]);
        assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
        assert!(stderr(&o).contains("not a directory"), "{}", stderr(&o));
    }
    assert!(!missing.exists());
}

/// A run of at least 10⁴ simulated seconds shows a bar on a terminal, and nothing when
/// stderr is not a terminal or with -q. The terminal is a pseudo-terminal made by
/// Python's `pty` (python3 runs the reference tests too; without it the test fails under
/// `CI=true` and skips visibly elsewhere: `auvpf_testkit::require_tool!`).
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
    let piped = auvpf!(&args);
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
    let tty = Command::new("python3").args(["-c", &script]).output();
    auvpf_testkit::require_tool!(
        "long_runs_show_progress_on_a_terminal_only",
        "python3 (apt-get install -y python3)",
        tty.is_ok()
    );
    let tty = tty.unwrap();
    let seen = String::from_utf8_lossy(&tty.stdout);
    assert!(tty.status.success(), "{seen}");
    assert!(
        seen.contains("s simulated"),
        "no progress bar on a terminal:\n{seen}"
    );
}
