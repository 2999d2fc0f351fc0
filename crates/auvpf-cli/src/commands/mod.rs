//! One module per subcommand.

mod compare;
mod load;
mod plot;
#[cfg(feature = "ros2")]
mod ros2;
mod run;
mod scenarios;
mod serve;
mod serve_web;
pub mod sweep;
mod table;
mod tune;

use crate::cli::{Cli, Command};
use crate::report::Report;
use std::process::ExitCode;

pub fn dispatch(cli: Cli) -> Result<ExitCode, Report> {
    match cli.command {
        Command::Run(a) => run::run(a),
        Command::Compare(a) => compare::compare(a),
        Command::Plot(a) => plot::plot(a),
        Command::Report(a) => plot::report(a),
        Command::Scenarios(a) => scenarios::scenarios(a),
        Command::Sweep(a) => sweep::sweep(a),
        Command::Merge(a) => sweep::merge(a),
        Command::Tune(a) => tune::tune(a),
        Command::Serve(a) => serve::serve(a),
        Command::ServeWeb(a) => serve_web::serve_web(a),
        #[cfg(feature = "ros2")]
        Command::Ros2(a) => ros2::node(a),
        #[cfg(feature = "ros2")]
        Command::SimServe(a) => ros2::sim_serve(a),
    }
}
