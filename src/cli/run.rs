//! `cogrid run RECORDING --out DIR [--config FILE]`: the pipeline on a
//! recording folder, scored against `RECORDING/truth/` when there is one.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use super::CliError;
use crate::{FrameSource, Pipeline, PipelineConfig, RecordingFrames, Report, Truth, TruthBoxes};

/// Arguments of `cogrid run`.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// The recording folder (one folder per source, optional `truth/`).
    pub recording: PathBuf,
    /// Output folder (created if missing).
    #[arg(long)]
    pub out: PathBuf,
    /// Pipeline configuration (TOML; `cogrid config default` prints one); defaults otherwise.
    #[arg(long)]
    pub config: Option<PathBuf>,
    /// Score against every frame's exact boxes (`truth/boxes.csv`) instead of interpolated key frames.
    #[arg(long)]
    pub exact_truth: bool,
    /// Hide the progress bars.
    #[arg(long)]
    pub quiet: bool,
}

/// The configuration of `path`, or the defaults.
///
/// # Errors
///
/// [`CliError::Pipeline`] if the file cannot be read or parsed
/// ([`PipelineConfig::from_file`]).
pub fn load_config(path: Option<&Path>) -> Result<PipelineConfig, CliError> {
    Ok(match path {
        Some(p) => PipelineConfig::from_file(p)?,
        None => PipelineConfig::default(),
    })
}

/// Runs `cogrid run`; prints the table and returns the report.
///
/// # Errors
///
/// As [`load_config`], then as [`run_recording`].
pub fn run(args: &RunArgs) -> Result<Report, CliError> {
    let config = load_config(args.config.as_deref())?;
    let which = if args.exact_truth {
        TruthBoxes::Exact
    } else {
        TruthBoxes::Keyframes
    };
    run_recording(&args.recording, config, which, &args.out, !args.quiet)
}

/// The pipeline on a recording folder, scored against its `truth/` folder if any;
/// prints the table and where the outputs went.
///
/// # Errors
///
/// [`CliError::Input`] if `dir` is not a folder; [`CliError::Pipeline`] if
/// the recording or its truth cannot be read, the configuration is invalid,
/// or the run fails ([`crate::Pipeline::run`]).
pub fn run_recording(
    dir: &Path,
    config: PipelineConfig,
    which: TruthBoxes,
    out: &Path,
    progress: bool,
) -> Result<Report, CliError> {
    let t = Instant::now();
    if !dir.is_dir() {
        return Err(CliError::Input(format!(
            "{}: no such recording folder",
            dir.display()
        )));
    }
    let frames = RecordingFrames::open(dir, &config.frames)?;
    let truth_dir = dir.join("truth");
    let truth = if truth_dir.is_dir() {
        let times: Vec<(u64, f64)> = (0..frames.frame_count())
            .map(|k| (k as u64, frames.frame_time(k)))
            .collect();
        Some(Truth::from_dir(&truth_dir, &times, which)?)
    } else {
        eprintln!("{}: no truth folder, nothing is scored", dir.display());
        None
    };
    let report =
        Pipeline::new(config)?
            .with_progress(progress)
            .run(&frames, truth.as_ref(), out)?;
    println!("{}", report.table());
    println!(
        "pipeline: {:.1} s; outputs in {}",
        t.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(report)
}
