//! `cogrid export DIR --format kitti|mot [--out FILE]`: a run's pseudo
//! ground truth (`tracks.csv`) — or a truth folder's boxes — as KITTI
//! tracking labels or MOTChallenge CSV (axes and conventions in
//! `docs/formats.md` and [`cogrid_eval::formats`]).

use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use cogrid_eval::formats::{kitti, mot, LabelBox};

use super::reference::Reference;
use super::CliError;

/// An export format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ExportFormat {
    /// KITTI tracking labels (`tracks_kitti.txt`).
    Kitti,
    /// MOTChallenge CSV (`tracks_mot.txt`).
    Mot,
}

/// Arguments of `cogrid export`.
#[derive(Debug, Clone, Args)]
pub struct ExportArgs {
    /// A run's output folder (its tracks.csv), or a truth folder.
    pub dir: PathBuf,
    /// The format.
    #[arg(long, value_enum)]
    pub format: ExportFormat,
    /// Where to write; default `DIR/tracks_kitti.txt` or `DIR/tracks_mot.txt`
    /// (`truth_kitti.txt` / `truth_mot.txt` for a truth folder).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Writes `boxes` to `path` in `format`.
///
/// # Errors
///
/// [`CliError::File`] if the file cannot be written; [`CliError::Input`] if
/// the boxes cannot be written in `format`.
pub fn write_boxes(path: &Path, boxes: &[LabelBox], format: ExportFormat) -> Result<(), CliError> {
    cogrid_grid::io::atomic::write_atomic(path, |w| match format {
        ExportFormat::Kitti => kitti::write(w, boxes),
        ExportFormat::Mot => mot::write(w, boxes),
    })
    .map_err(|e| match e {
        cogrid_grid::GridError::Io { source, .. } => CliError::write(path, source),
        other => CliError::Input(format!("{}: {other}", path.display())),
    })
}

/// Runs `cogrid export`; returns the file written.
///
/// # Errors
///
/// As [`Reference::open`](super::reference::Reference::open) for `--dir`,
/// then as [`write_boxes`].
pub fn export(args: &ExportArgs) -> Result<PathBuf, CliError> {
    let r = Reference::open(&args.dir)?;
    let stem = match r.kind {
        super::ReferenceKind::PseudoGroundTruth => "tracks",
        super::ReferenceKind::Truth => "truth",
    };
    let suffix = match args.format {
        ExportFormat::Kitti => "kitti",
        ExportFormat::Mot => "mot",
    };
    let folder = if args.dir.is_file() {
        args.dir.parent().unwrap_or(Path::new(".")).to_path_buf()
    } else {
        args.dir.clone()
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| folder.join(format!("{stem}_{suffix}.txt")));
    let boxes: Vec<LabelBox> = r.frames.values().flatten().cloned().collect();
    write_boxes(&out, &boxes, args.format)?;
    eprintln!(
        "{} objects ({} frames) from {} written to {}",
        boxes.len(),
        r.frames.len(),
        r.path.display(),
        out.display()
    );
    println!("{}", out.display());
    Ok(out)
}
