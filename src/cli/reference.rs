//! What `cogrid evaluate` scores against: the pseudo ground truth of a run
//! (its `tracks.csv`, with `frame_masks.*` when the run wrote them) or the
//! exact truth of a truth folder (`boxes.csv`, else `keyframes.csv`
//! interpolated to every frame between the first and last key frame).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use cogrid_eval::formats::LabelBox;
use cogrid_eval::truth::TruthBox;

use super::CliError;
use crate::FrameMasks;

/// Which kind of reference a folder holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceKind {
    /// A run's `tracks.csv`.
    PseudoGroundTruth,
    /// A truth folder's boxes.
    Truth,
}

/// The reference objects, by frame.
pub struct Reference {
    /// What the folder held.
    pub kind: ReferenceKind,
    /// The file the objects came from.
    pub path: PathBuf,
    /// Objects per frame.
    pub frames: BTreeMap<u64, Vec<LabelBox>>,
    /// The frames scored, first and last (`None`: the reference has no frame).
    pub span: Option<(u64, u64)>,
    /// The run's per-frame masks, when it wrote them.
    pub masks: Option<FrameMasks>,
}

fn from_truth_box(b: &TruthBox) -> LabelBox {
    LabelBox::new(
        b.frame, b.id, &b.class, b.x, b.y, b.heading, b.length, b.width,
    )
}

/// A run's tracks as exchange boxes.
pub fn track_boxes(path: &Path) -> Result<Vec<LabelBox>, CliError> {
    let (rows, _) = cogrid_track::read_tracks_file(path)?;
    Ok(rows.iter().map(track_row_box).collect())
}

/// One `tracks.csv` row as an exchange box.
pub(crate) fn track_row_box(r: &cogrid_track::TrackRow) -> LabelBox {
    let b = &r.obox;
    LabelBox::new(
        r.frame as u64,
        r.id,
        r.class.name(),
        b.x,
        b.y,
        b.heading,
        b.length,
        b.width,
    )
}

/// The boxes of a truth folder (`boxes.csv`, else `keyframes.csv` interpolated).
pub fn truth_boxes(dir: &Path) -> Result<Vec<LabelBox>, CliError> {
    let boxes = dir.join("boxes.csv");
    if boxes.is_file() {
        return Ok(cogrid_eval::truth::read_csv(&boxes)?
            .iter()
            .map(from_truth_box)
            .collect());
    }
    let keys = cogrid_eval::truth::read_csv(dir.join("keyframes.csv"))?;
    let mut kf: Vec<(u64, f64)> = keys.iter().map(|b| (b.frame, b.time)).collect();
    kf.sort_by_key(|p| p.0);
    kf.dedup_by_key(|p| p.0);
    let mut frames = Vec::new();
    for w in kf.windows(2) {
        let ((f0, t0), (f1, t1)) = (w[0], w[1]);
        for f in f0..f1 {
            frames.push((f, t0 + (t1 - t0) * (f - f0) as f64 / (f1 - f0) as f64));
        }
    }
    frames.extend(kf.last().copied());
    let seq = cogrid_eval::interpolate::interpolate_times(&keys, &frames)?;
    Ok(seq
        .frames()
        .flat_map(|(_, v)| v.iter().map(from_truth_box))
        .collect())
}

/// Where a reference folder keeps its objects.
fn locate(dir: &Path) -> Option<(ReferenceKind, PathBuf)> {
    if dir.is_file() {
        return Some((ReferenceKind::PseudoGroundTruth, dir.to_path_buf()));
    }
    if dir.join("tracks.csv").is_file() {
        return Some((ReferenceKind::PseudoGroundTruth, dir.join("tracks.csv")));
    }
    for d in [dir.to_path_buf(), dir.join("truth")] {
        if d.join("boxes.csv").is_file() || d.join("keyframes.csv").is_file() {
            return Some((ReferenceKind::Truth, d));
        }
    }
    None
}

/// The frame count of a run, from its `metrics.json`.
fn run_frames(dir: &Path) -> Option<u64> {
    let text = std::fs::read_to_string(dir.join("metrics.json")).ok()?;
    let v: serde_json::Value = serde_json::from_str(&text).ok()?;
    v.get("frames")?.as_u64()
}

impl Reference {
    /// Opens a run's output folder (or its `tracks.csv`) or a truth folder (or a recording with `truth/`).
    ///
    /// # Errors
    ///
    /// [`CliError::Input`] if `dir` is neither; [`CliError::Track`] if
    /// `tracks.csv` cannot be read or is malformed; [`CliError::Eval`] if a
    /// truth file cannot be read, is malformed or cannot be interpolated;
    /// [`CliError::Pipeline`] if the run's frame masks cannot be read.
    pub fn open(dir: &Path) -> Result<Reference, CliError> {
        let (kind, path) = locate(dir).ok_or_else(|| {
            CliError::Input(format!(
                "{}: neither a run's output (tracks.csv) nor a truth folder (boxes.csv or keyframes.csv)",
                dir.display()
            ))
        })?;
        let boxes = match kind {
            ReferenceKind::PseudoGroundTruth => track_boxes(&path)?,
            ReferenceKind::Truth => truth_boxes(&path)?,
        };
        let mut frames: BTreeMap<u64, Vec<LabelBox>> = BTreeMap::new();
        for b in boxes {
            frames.entry(b.frame).or_default().push(b);
        }
        let folder = if dir.is_file() {
            dir.parent().unwrap_or(Path::new(".")).to_path_buf()
        } else {
            dir.to_path_buf()
        };
        let mut span = match (frames.keys().next(), frames.keys().next_back()) {
            (Some(&a), Some(&b)) => Some((a, b)),
            _ => None,
        };
        let mut masks = None;
        if kind == ReferenceKind::PseudoGroundTruth {
            if let Some(n) = run_frames(&folder).filter(|&n| n > 0) {
                span = Some((0, n - 1));
            }
            if folder.join("frame_masks.json").is_file() {
                masks = Some(FrameMasks::read(&folder)?);
            }
        }
        Ok(Reference {
            kind,
            path,
            frames,
            span,
            masks,
        })
    }

    /// The objects at `frame`.
    pub fn at(&self, frame: u64) -> &[LabelBox] {
        self.frames.get(&frame).map_or(&[], Vec::as_slice)
    }
}
