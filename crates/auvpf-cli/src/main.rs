//! `auvpf`: run, compare, plot and sweep the paper's path-following scenarios.

// The doc comments of the clap structs are `--help` text (`<scenario name>`,
// `seq:START[:STEP]`), not rustdoc markup.
#![allow(rustdoc::broken_intra_doc_links, rustdoc::invalid_html_tags)]

/// `println!` for results on stdout that never panics: a closed stdout (`| head -1`) ends
/// the printing quietly while the command still finishes its work and output files.
macro_rules! outln {
    ($($t:tt)*) => {
        $crate::report::write_stdout(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `eprintln!` for progress, warnings and errors that never panics (issue 20, item 2:
/// `2>/dev/full` or a closed stderr pipe made every diagnostic a panic, exit 101): a
/// failed write is ignored and the exit code is what it would have been.
macro_rules! errln {
    ($($t:tt)*) => {
        $crate::report::write_stderr(format_args!("{}\n", format_args!($($t)*)))
    };
}

/// `print!` counterpart of [`outln!`].
macro_rules! out {
    ($($t:tt)*) => {
        $crate::report::write_stdout(format_args!($($t)*))
    };
}

mod cli;
mod commands;
mod examples;
mod report;

use clap::Parser;
use std::process::ExitCode;

/// On SIGINT, SIGTERM and SIGHUP (a closed terminal: issue 20, item 8): remove this
/// process's temporary files, then exit 128 + signal. Directories being written keep
/// their "writing" manifest (visibly incomplete); a sweep keeps its finished rows for
/// `--resume`. The message says so only when a directory was being written.
fn clean_up_on_signals() {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            let writing = auvpf_campaign::integrity::writing();
            let removed = auvpf_campaign::integrity::interrupt();
            let name = match sig {
                SIGINT => "SIGINT",
                SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            if writing {
                errln!(
                    "interrupted by {name}: removed {removed} temporary file(s); the output \
                     directory is marked incomplete (a sweep continues with --resume)"
                );
            } else {
                errln!("interrupted by {name}");
            }
            std::process::exit(128 + sig);
        }
    });
}

fn main() -> ExitCode {
    let cli = match cli::Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version go to stdout, errors to stderr: neither may panic.
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(report::EXIT_INPUT));
        }
    };
    clean_up_on_signals();
    match commands::dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            errln!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
