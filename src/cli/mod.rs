//! The `cogrid` command: one module per subcommand (`run`, `simulate`,
//! `evaluate`, `export`, and the printed defaults), with typed errors in
//! plain words ([`CliError`], printed by [`report_error`]).
//!
//! The binary (`src/bin/cogrid.rs`) only parses the arguments and calls
//! [`main_with`]; the examples call the same functions.
//!
//! ```
//! use clap::Parser;
//! let cli = cogrid::cli::Cli::try_parse_from(["cogrid", "config", "default"]).unwrap();
//! assert!(matches!(cli.command, cogrid::cli::Command::Config { .. }));
//! ```

pub mod convert;
pub mod defaults;
pub mod evaluate;
pub mod export;
pub mod grid_check;
mod reference;
pub mod run;
pub mod scores;
pub mod simulate;
pub mod tracker_file;

use std::path::PathBuf;

use clap::{Parser, Subcommand};

pub use evaluate::{EvaluateArgs, Evaluation};
pub use export::ExportArgs;
pub use reference::{Reference, ReferenceKind};
pub use run::RunArgs;
pub use simulate::SimulateArgs;
pub use tracker_file::Format;

/// Pseudo ground truth from collaborative LiDAR recordings, and tracker evaluation against it.
#[derive(Debug, Parser)]
#[command(name = "cogrid", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Pseudo ground truth from a recording folder (scored when it has `truth/`).
    Run(RunArgs),
    /// Simulate a recording with its truth (`DIR/truth/`).
    Simulate(SimulateArgs),
    /// Write a KITTI sequence, a nuScenes dataroot or an Argoverse 2 log as a recording folder.
    Convert(convert::ConvertArgs),
    /// Score a tracker's output against pseudo ground truth or exact truth.
    Evaluate(EvaluateArgs),
    /// Write a run's tracks.csv (or a truth folder's boxes) as KITTI or MOTChallenge labels.
    Export(ExportArgs),
    /// The embedded scenario.
    Scenario {
        /// `default`: print the embedded default scenario (TOML).
        #[command(subcommand)]
        what: defaults::Which,
    },
    /// The pipeline configuration.
    Config {
        /// `default`: print the default configuration (TOML).
        #[command(subcommand)]
        what: defaults::Which,
    },
}

/// What stopped a command: each names the file, line or frame and the cause.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The pipeline failed (configuration, recording, frame, output).
    #[error(transparent)]
    Pipeline(#[from] crate::PipelineError),
    /// A truth, tracker or ROI file is malformed.
    #[error(transparent)]
    Eval(#[from] cogrid_eval::EvalError),
    /// A tracks file is malformed.
    #[error(transparent)]
    Track(#[from] cogrid_track::TrackError),
    /// The simulation failed.
    #[error(transparent)]
    Sim(#[from] cogrid_sim::SimError),
    /// A scenario file that does not parse or validate.
    #[error("scenario {path}")]
    Scenario {
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: cogrid_sim::SimError,
    },
    /// A file that cannot be read or written.
    #[error("cannot {action} {path}")]
    File {
        /// `read` or `write`.
        action: &'static str,
        /// The file.
        path: PathBuf,
        /// Why.
        #[source]
        source: std::io::Error,
    },
    /// A dataset could not be converted.
    #[error("cannot convert {input}")]
    Convert {
        /// The input folder.
        input: PathBuf,
        /// Why.
        #[source]
        source: crate::convert::ConvertError,
    },
    /// Input the command cannot use (the message says which and why).
    #[error("{0}")]
    Input(String),
}

impl CliError {
    pub(crate) fn read(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CliError::File {
            action: "read",
            path: path.into(),
            source,
        }
    }
    pub(crate) fn write(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        CliError::File {
            action: "write",
            path: path.into(),
            source,
        }
    }
}

/// Runs one parsed command.
///
/// # Errors
///
/// The command's [`CliError`]: a file that cannot be read or written
/// ([`CliError::File`]), a malformed input, scenario or truth file, a failed
/// conversion or pipeline run.
pub fn main_with(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Run(a) => run::run(&a).map(|_| ()),
        Command::Simulate(a) => simulate::simulate(&a).map(|_| ()),
        Command::Convert(a) => convert::convert(&a).map(|_| ()),
        Command::Evaluate(a) => evaluate::evaluate_command(&a),
        Command::Export(a) => export::export(&a).map(|_| ()),
        Command::Scenario { what } => defaults::print_scenario(what),
        Command::Config { what } => defaults::print_config(what),
    }
}

/// An error as `error: …` then one `caused by: …` line per cause not
/// already said (a cause whose words the line above already holds is not repeated).
///
/// ```
/// let e = cogrid::cli::CliError::File {
///     action: "read",
///     path: "a.csv".into(),
///     source: std::io::Error::other("gone"),
/// };
/// assert_eq!(cogrid::cli::report_error(&e), "error: cannot read a.csv\ncaused by: gone\n");
/// ```
pub fn report_error(e: &dyn std::error::Error) -> String {
    let mut out = format!("error: {e}\n");
    let mut said = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        let m = c.to_string();
        if !said.contains(&m) {
            out += &format!("caused by: {m}\n");
            said += &m;
        }
        cause = c.source();
    }
    out
}
