//! `cogrid convert FORMAT INPUT --out RECORDING`: a public dataset's layout
//! (KITTI odometry, nuScenes, Argoverse 2) written as a recording folder that
//! `cogrid run` reads; the pose and time checks' warnings are printed.

use std::path::PathBuf;

use clap::{Args, ValueEnum};

use super::CliError;
use crate::convert::{ConvertOptions, ConvertReport};

/// The input layouts `cogrid convert` reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum InputFormat {
    /// KITTI odometry / SemanticKITTI: `velodyne/`, `poses.txt`, `calib.txt`, `times.txt`.
    Kitti,
    /// nuScenes v1.0 tables (or one `.pcd.bin` with its `sample_info.json`).
    Nuscenes,
    /// An Argoverse 2 sensor log (Arrow IPC files).
    #[cfg(feature = "av2")]
    Av2,
}

/// Arguments of `cogrid convert`.
#[derive(Debug, Clone, Args)]
pub struct ConvertArgs {
    /// The input's layout.
    #[arg(value_enum)]
    pub format: InputFormat,
    /// The input folder (a sequence, a dataroot or a log).
    pub input: PathBuf,
    /// The recording folder to write (one source folder inside it).
    #[arg(long)]
    pub out: PathBuf,
    /// Name of the source folder (default: the format's name).
    #[arg(long)]
    pub source: Option<String>,
    /// Convert at most this many scans.
    #[arg(long)]
    pub max_scans: Option<usize>,
    /// Keep points where they were measured (no motion compensation).
    #[arg(long)]
    pub no_deskew: bool,
    /// nuScenes: the scene (name or token) when the tables hold several.
    #[arg(long)]
    pub scene: Option<String>,
}

/// Runs `cogrid convert`; prints what was written and every warning.
///
/// ```no_run
/// use cogrid::cli::convert::{convert, ConvertArgs, InputFormat};
/// let report = convert(&ConvertArgs {
///     format: InputFormat::Kitti,
///     input: "kitti/sequences/00".into(),
///     out: "rec".into(),
///     source: None,
///     max_scans: Some(10),
///     no_deskew: false,
///     scene: None,
/// })
/// .unwrap();
/// println!("{} scans", report.scans);
/// ```
pub fn convert(a: &ConvertArgs) -> Result<ConvertReport, CliError> {
    let options = ConvertOptions {
        source_name: a.source.clone(),
        deskew: !a.no_deskew,
        max_scans: a.max_scans,
        nuscenes_scene: a.scene.clone(),
        ..ConvertOptions::default()
    };
    let report = match a.format {
        InputFormat::Kitti => crate::convert::kitti(&a.input, &a.out, &options),
        InputFormat::Nuscenes => crate::convert::nuscenes(&a.input, &a.out, &options),
        #[cfg(feature = "av2")]
        InputFormat::Av2 => crate::convert::av2(&a.input, &a.out, &options),
    }
    .map_err(|e| CliError::Convert {
        input: a.input.clone(),
        source: e,
    })?;
    println!(
        "{}: {} scans, {} points ({} non-finite dropped, {} scans with labels)",
        report.source_dir.display(),
        report.scans,
        report.points,
        report.non_finite_dropped,
        report.labelled_scans
    );
    if let Some(d) = &report.deskew {
        println!(
            "deskew: {} points moved, mean {:.4} m, max {:.4} m ({} outside the pose track)",
            d.points, d.mean_m, d.max_m, d.outside_track
        );
    }
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    Ok(report)
}
