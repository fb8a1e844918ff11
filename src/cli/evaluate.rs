//! `cogrid evaluate --reference DIR --tracker FILE [--format kitti|mot|csv]
//! [--gate M] [--roi FILE]`: a tracker's output scored against the pseudo
//! ground truth of a run (its `tracks.csv`) or against exact truth (a truth
//! folder): P/R/F1, CLEAR MOT, IDF1, HOTA, and — against a run that saved
//! its per-frame masks — the grid check ([`super::grid_check`]).
//!
//! Frames scored: those of the reference (a run's `0..frames`, from its
//! `metrics.json`; a truth folder's first to last frame). Tracker objects
//! outside them are counted and not scored. With `--roi`, objects of both
//! sides are kept when their centre lies inside the polygon.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use cogrid_eval::formats::LabelBox;
use cogrid_eval::{Roi, Tracked, TrackingFrame};
use serde::Serialize;

use super::grid_check::{check, GridCheck};
use super::reference::{Reference, ReferenceKind};
use super::scores::{score, Scores};
use super::tracker_file::{read, Format};
use super::CliError;

/// Arguments of `cogrid evaluate`.
#[derive(Debug, Clone, Args)]
pub struct EvaluateArgs {
    /// A run's output folder (pseudo ground truth: its tracks.csv), or a truth folder.
    #[arg(long)]
    pub reference: PathBuf,
    /// The tracker's output.
    #[arg(long)]
    pub tracker: PathBuf,
    /// Its format; guessed from the content otherwise.
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Association gate (m, inclusive); HOTA's similarity is 1 − d / gate.
    #[arg(long, default_value_t = 2.0)]
    pub gate: f64,
    /// Region of interest (`{"polygon": [[x, y], ...]}`, as `truth/roi.json`).
    #[arg(long)]
    pub roi: Option<PathBuf>,
    /// Grid check: a box is flagged when more than this fraction of its cells are free (or unobserved).
    #[arg(long, default_value_t = 0.5)]
    pub mostly: f64,
    /// Also write the JSON there (`-`: print the JSON instead of the table).
    #[arg(long)]
    pub json: Option<PathBuf>,
}

/// The reference side of an evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct ReferenceSide {
    /// The file read.
    pub path: PathBuf,
    /// Pseudo ground truth or truth.
    pub kind: ReferenceKind,
    /// Objects scored (summed over frames).
    pub objects: usize,
    /// First and last frame scored.
    pub frames: Option<[u64; 2]>,
}

/// The tracker side of an evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct TrackerSide {
    /// The file read.
    pub path: PathBuf,
    /// Its format.
    pub format: Format,
    /// Objects scored (summed over frames).
    pub objects: usize,
    /// Objects outside the reference's frames (not scored).
    pub outside_frames: usize,
    /// Objects outside the ROI (not scored).
    pub outside_roi: usize,
}

/// What `cogrid evaluate` measured (its JSON).
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// The reference.
    pub reference: ReferenceSide,
    /// The tracker.
    pub tracker: TrackerSide,
    /// The gate (m).
    pub gate_m: f64,
    /// The ROI file, if any.
    pub roi: Option<PathBuf>,
    /// The scores.
    #[serde(flatten)]
    pub scores: Scores,
    /// The grid check (`None` with the reason in `grid_check_unavailable`).
    pub grid_check: Option<GridCheck>,
    /// Why there is no grid check.
    pub grid_check_unavailable: Option<String>,
}

fn group(boxes: Vec<LabelBox>) -> BTreeMap<u64, Vec<LabelBox>> {
    let mut m: BTreeMap<u64, Vec<LabelBox>> = BTreeMap::new();
    for b in boxes {
        m.entry(b.frame).or_default().push(b);
    }
    m
}

/// Runs the evaluation.
///
/// # Errors
///
/// [`CliError::Input`] if the reference is neither a run's output nor a
/// truth folder, or `--mostly` is not in [0, 1); [`CliError::File`] if the
/// tracker file cannot be read; [`CliError::Eval`] or [`CliError::Track`] if
/// a tracker, truth, tracks or ROI file is malformed or the gate is invalid;
/// [`CliError::Pipeline`] if the reference's frame masks are malformed.
pub fn evaluate(args: &EvaluateArgs) -> Result<Evaluation, CliError> {
    let reference = Reference::open(&args.reference)?;
    let (format, boxes) = read(&args.tracker, args.format)?;
    let roi = args.roi.as_ref().map(Roi::read).transpose()?;
    let inside = |b: &LabelBox| roi.as_ref().is_none_or(|r| r.contains(b.x, b.y));
    let span = reference.span;
    let in_span = |f: u64| span.is_some_and(|(a, b)| (a..=b).contains(&f));
    let n_all = boxes.len();
    let outside_frames = boxes.iter().filter(|b| !in_span(b.frame)).count();
    let hyps = group(
        boxes
            .into_iter()
            .filter(|b| in_span(b.frame) && inside(b))
            .collect(),
    );
    let n_hyp: usize = hyps.values().map(Vec::len).sum();
    let refs: BTreeMap<u64, Vec<LabelBox>> = reference
        .frames
        .iter()
        .map(|(&k, v)| (k, v.iter().filter(|b| inside(b)).cloned().collect()))
        .collect();
    let none = Vec::new();
    let tracked = |v: &Vec<LabelBox>| v.iter().map(|b| Tracked::new(b.id, b.x, b.y)).collect();
    let frames: Vec<TrackingFrame> = span
        .map(|(a, b)| a..=b)
        .into_iter()
        .flatten()
        .map(|k| TrackingFrame {
            frame: k,
            truth: tracked(refs.get(&k).unwrap_or(&none)),
            hypotheses: tracked(hyps.get(&k).unwrap_or(&none)),
        })
        .collect();
    let scores = score(&frames, args.gate)?;
    let (grid_check, unavailable) = match (&reference.masks, span) {
        (Some(m), Some(s)) => (
            Some(check(m, &refs, &hyps, s, args.gate, args.mostly)?),
            None,
        ),
        (Some(_), None) => (None, Some("the reference has no frame".to_string())),
        (None, _) => (
            None,
            Some(match reference.kind {
                ReferenceKind::Truth => "a truth folder has no grids (evaluate against a run's output for the grid check)".to_string(),
                ReferenceKind::PseudoGroundTruth => "the run wrote no frame_masks.bin (runs before this output existed): re-run `cogrid run`".to_string(),
            }),
        ),
    };
    Ok(Evaluation {
        reference: ReferenceSide {
            path: reference.path.clone(),
            kind: reference.kind,
            objects: refs.values().map(Vec::len).sum(),
            frames: span.map(|(a, b)| [a, b]),
        },
        tracker: TrackerSide {
            path: args.tracker.clone(),
            format,
            objects: n_hyp,
            outside_frames,
            outside_roi: n_all - outside_frames - n_hyp,
        },
        gate_m: args.gate,
        roi: args.roi.clone(),
        scores,
        grid_check,
        grid_check_unavailable: unavailable,
    })
}

impl Evaluation {
    /// The evaluation as a plain-text table.
    pub fn table(&self) -> String {
        let r = &self.reference;
        let t = &self.tracker;
        let kind = match r.kind {
            ReferenceKind::PseudoGroundTruth => "pseudo ground truth",
            ReferenceKind::Truth => "truth",
        };
        let mut s = format!(
            "reference    {} ({kind}): {} objects, frames {}\n",
            r.path.display(),
            r.objects,
            r.frames.map_or("none".into(), |[a, b]| format!("{a}–{b}"))
        );
        s += &format!(
            "tracker      {} ({:?}): {} objects scored, {} outside the reference's frames, {} outside the ROI\n",
            t.path.display(),
            t.format,
            t.objects,
            t.outside_frames,
            t.outside_roi
        );
        s += &format!(
            "gate {} m{}\n\n",
            self.gate_m,
            self.roi
                .as_ref()
                .map_or(", no ROI".into(), |p| format!(", ROI {}", p.display()))
        );
        s += &self.scores.table();
        s += "\n";
        match (&self.grid_check, &self.grid_check_unavailable) {
            (Some(g), _) => s += &g.table(),
            (None, Some(why)) => s += &format!("grid check   — unavailable: {why}\n"),
            (None, None) => {}
        }
        s
    }
}

/// Runs `cogrid evaluate`: the table on standard output, the JSON where `--json` says.
///
/// # Errors
///
/// As [`evaluate`], and [`CliError::File`] if the JSON cannot be written.
#[allow(
    clippy::missing_panics_doc,
    reason = "the evaluation holds only numbers, strings and maps with string keys"
)]
pub fn evaluate_command(args: &EvaluateArgs) -> Result<(), CliError> {
    let e = evaluate(args)?;
    let json = serde_json::to_string_pretty(&e).expect("the evaluation serialises");
    match args.json.as_deref() {
        Some(p) if p.as_os_str() == "-" => println!("{json}"),
        Some(p) => {
            std::fs::write(p, json + "\n").map_err(|err| CliError::write(p, err))?;
            print!("{}", e.table());
        }
        None => print!("{}", e.table()),
    }
    Ok(())
}
