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

/// On SIGINT/SIGTERM: remove this process's temporary files, then exit 128 + signal.
/// Directories being written keep their "writing" manifest (visibly incomplete); a sweep
/// keeps its finished rows for `--resume`.
fn clean_up_on_signals() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) else {
        return;
    };
    std::thread::spawn(move || {
        if let Some(sig) = signals.forever().next() {
            let removed = auvpf_campaign::integrity::interrupt();
            let name = if sig == SIGINT { "SIGINT" } else { "SIGTERM" };
            eprintln!(
                "interrupted by {name}: removed {removed} temporary file(s); the output \
                 directory is marked incomplete (a sweep continues with --resume)"
            );
            std::process::exit(128 + sig);
        }
    });
}

fn main() -> ExitCode {
    let cli = cli::Cli::parse();
    clean_up_on_signals();
    match commands::dispatch(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("error: {}", e.message);
            ExitCode::from(e.code)
        }
    }
}
