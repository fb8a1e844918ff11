//! The `cogrid` command (`cogrid --help`); the work is in [`cogrid::cli`].

use std::process::ExitCode;

use clap::Parser;

fn main() -> ExitCode {
    match cogrid::cli::main_with(cogrid::cli::Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprint!("{}", cogrid::cli::report_error(&e));
            ExitCode::FAILURE
        }
    }
}
