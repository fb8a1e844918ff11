//! Scoring inside the pipeline: per-frame object association, cell scores
//! summed over sampled frames (on the ROI's window), and the background map's static objects.
//!
//! Truth of dynamic objects at frame t: every road user (moving or stopped,
//! equipped vehicles included). A parked car that is present at t but not
//! over the whole sequence (it leaves or arrives) is "don't care" while it is
//! there: whether the map learnt its place as passable (then the final grid
//! calls it dynamic) depends on how long the place was seen empty, so
//! detecting it is neither a true nor a false positive, and missing it no
//! false negative. Frames outside the truth's time span
//! ([`Truth::span`]) are not scored. Truth of static objects (background
//! map): parked cars present over the whole sequence.

use cogrid_dst_core::MapSet;
use cogrid_eval::cells::{decide_focal, decide_map, score_background_map, score_cells, CellScores};
use cogrid_eval::interpolate::TIME_TOLERANCE;
use cogrid_eval::truth::TruthBox;
use cogrid_eval::{
    assign, clear_mot, hota, identity, DetectionAccumulator, Protocol, RoiMode, Tracked,
    TrackingFrame, Visibility,
};
use cogrid_grid::{CategoricalGrid, GridGeometry, Lattice, MapGrid, Raster};

use crate::report::{CellSummary, FilterScores, ObservableScores, TrackingScores};
use crate::tracker::TrackedObject;
use crate::truth::{RasterFn, StaticTruth};
use crate::{FrameSource, PipelineError, Truth};

/// `true` if the static object is present from the first frame to the last.
fn whole_sequence(s: &StaticTruth, frames: &dyn FrameSource) -> bool {
    let n = frames.frame_count();
    s.from <= frames.frame_time(0) + TIME_TOLERANCE
        && s.to > frames.frame_time(n - 1) - TIME_TOLERANCE
}

/// Accumulates per-frame scores of one filter mode.
pub struct FrameScorer<'p, 't, 'f> {
    protocol: &'p Protocol,
    truth: Option<&'t Truth<'t>>,
    frames: &'f dyn FrameSource,
    detections: Option<DetectionAccumulator>,
    cell_every: usize,
    cell_window: GridGeometry,
    confusion: [[u64; 5]; 4],
    cell_frames: usize,
    scored_frames: usize,
    tracking: Vec<TrackingFrame>,
    observable: Option<Observable<'t>>,
}

/// The observable-truth protocol of a scorer: truth that no source saw
/// within ±`window_s` is don't care.
struct Observable<'v> {
    visibility: &'v Visibility,
    min_returns: u64,
    window_s: f64,
    detections: DetectionAccumulator,
    ignored: usize,
}

impl<'p, 't, 'f> FrameScorer<'p, 't, 'f> {
    /// A scorer; without truth it only counts objects.
    pub fn new(
        protocol: &'p Protocol,
        truth: Option<&'t Truth<'t>>,
        frames: &'f dyn FrameSource,
        cell_every: usize,
        cell_window: GridGeometry,
    ) -> Result<Self, PipelineError> {
        let detections = match truth {
            Some(_) => Some(protocol.accumulator()?),
            None => None,
        };
        Ok(FrameScorer {
            protocol,
            truth,
            frames,
            detections,
            cell_every,
            cell_window,
            confusion: [[0; 5]; 4],
            cell_frames: 0,
            scored_frames: 0,
            tracking: Vec::new(),
            observable: None,
        })
    }

    /// Also scores against observable truth only (see [`Visibility`]).
    pub fn with_observable(
        mut self,
        visibility: Option<&'t Visibility>,
        min_returns: u64,
        window_s: f64,
    ) -> Result<Self, PipelineError> {
        if let (Some(v), Some(_)) = (visibility, self.truth) {
            self.observable = Some(Observable {
                visibility: v,
                min_returns,
                window_s,
                detections: self.protocol.accumulator()?,
                ignored: 0,
            });
        }
        Ok(self)
    }

    /// The dynamic truth of frame `k` and its don't-care part (see the module doc).
    fn dynamic_truth(&self, truth: &Truth<'_>, k: usize) -> (Vec<TruthBox>, Vec<TruthBox>) {
        let t = self.frames.frame_time(k);
        let boxes = truth.road_users.at(k as u64).to_vec();
        let ignored = truth
            .statics
            .iter()
            .enumerate()
            .filter(|(_, s)| !whole_sequence(s, self.frames) && s.from <= t && t < s.to)
            .map(|(i, s)| static_box(k as u64, t, 1_000_000 + i as u64, s))
            .collect();
        (boxes, ignored)
    }

    /// The truth of frame `k` and its don't-care part; `None` without truth
    /// or outside the truth's time span.
    pub fn truth_of(&self, k: usize) -> Option<(Vec<TruthBox>, Vec<TruthBox>)> {
        let truth = self.truth?;
        let t = self.frames.frame_time(k);
        if let Some([from, to]) = truth.span {
            if t < from - TIME_TOLERANCE || t > to + TIME_TOLERANCE {
                return None;
            }
        }
        Some(self.dynamic_truth(truth, k))
    }

    /// Adds frame `k`: its dynamic objects and its final grid (decided; `None`: no cell scores).
    pub fn add(
        &mut self,
        k: usize,
        tracked: &[TrackedObject],
        final_grid: Option<&CategoricalGrid>,
    ) -> Result<(), PipelineError> {
        let (Some(truth), Some((boxes, ignored))) = (self.truth, self.truth_of(k)) else {
            return Ok(());
        };
        self.scored_frames += 1;
        let objects: Vec<cogrid_eval::Object> = tracked.iter().map(|t| t.object).collect();
        let acc = self.detections.as_mut().expect("present with truth");
        self.protocol
            .add_frame_ignoring(acc, k as u64, &objects, &boxes, &ignored)?;
        if let Some(o) = self.observable.as_mut() {
            let (seen, unseen): (Vec<TruthBox>, Vec<TruthBox>) = boxes
                .iter()
                .cloned()
                .partition(|b| o.visibility.observable(k, b.id, o.min_returns, o.window_s));
            o.ignored += unseen.len();
            let mut dont_care = ignored.clone();
            dont_care.extend(unseen);
            self.protocol.add_frame_ignoring(
                &mut o.detections,
                k as u64,
                &objects,
                &seen,
                &dont_care,
            )?;
        }
        self.tracking
            .push(self.tracking_frame(k, tracked, &boxes, &ignored)?);
        if let (Some(raster), Some(final_grid)) = (&truth.raster, final_grid) {
            if self.cell_every > 0 && k.is_multiple_of(self.cell_every) {
                let ov = Lattice::new(self.cell_window.resolution)?
                    .overlap(final_grid.geometry(), &self.cell_window)?;
                let grid = final_grid.window(ov.in_a)?;
                let tr = raster(grid.geometry(), self.frames.frame_time(k));
                let s = score_cells(&tr, &grid, decide_focal)?;
                add_confusion(&mut self.confusion, &s);
                self.cell_frames += 1;
            }
        }
        Ok(())
    }

    /// Frame `k` for the tracking metrics, with the detection protocol's ROI:
    /// truth with its ids; the tracked objects, less those the joint gated
    /// assignment gives to don't-care truth.
    fn tracking_frame(
        &self,
        k: usize,
        tracked: &[TrackedObject],
        boxes: &[TruthBox],
        ignored: &[TruthBox],
    ) -> Result<TrackingFrame, PipelineError> {
        let p = self.protocol;
        let inside = |x: f64, y: f64| p.roi.as_ref().is_none_or(|r| r.contains(x, y));
        let truth_inside = |b: &&TruthBox| p.roi_mode == RoiMode::ObjectsOnly || inside(b.x, b.y);
        let truth: Vec<&TruthBox> = boxes.iter().filter(truth_inside).collect();
        let ignored: Vec<&TruthBox> = ignored.iter().filter(truth_inside).collect();
        let hyps: Vec<&TrackedObject> = tracked
            .iter()
            .filter(|t| inside(t.object.x, t.object.y))
            .collect();
        let all: Vec<[f64; 2]> = truth.iter().chain(&ignored).map(|b| [b.x, b.y]).collect();
        let centres: Vec<[f64; 2]> = hyps.iter().map(|t| [t.object.x, t.object.y]).collect();
        let a = assign(&all, &centres, p.gate)?;
        let mut dont_care = vec![false; hyps.len()];
        for m in a.matches.iter().filter(|m| m.truth >= truth.len()) {
            dont_care[m.detection] = true;
        }
        Ok(TrackingFrame {
            frame: k as u64,
            truth: truth.iter().map(|b| Tracked::new(b.id, b.x, b.y)).collect(),
            hypotheses: hyps
                .iter()
                .zip(dont_care)
                .filter(|(_, d)| !d)
                .map(|(t, _)| Tracked::new(t.id, t.object.x, t.object.y))
                .collect(),
        })
    }

    /// The scores of this mode.
    pub fn finish(self, mode: cogrid_bgmap::FilterMode) -> Result<FilterScores, PipelineError> {
        let tracking = if self.tracking.is_empty() {
            None
        } else {
            let gate = self.protocol.gate;
            let m = clear_mot(&self.tracking, gate)?;
            let id = identity(&self.tracking, gate)?;
            let h = hota(&self.tracking, gate.distance)?;
            Some(TrackingScores {
                mota: m.mota,
                motp: m.motp,
                id_switches: m.num_switches,
                switches: m.num_switches,
                fragmentations: m.num_fragmentations,
                mostly_tracked: m.mostly_tracked,
                mostly_lost: m.mostly_lost,
                idf1: id.idf1,
                hota: h.hota,
                det_a: h.det_a,
                ass_a: h.ass_a,
            })
        };
        let observable = self.observable.map(|o| ObservableScores {
            dynamic_objects: Some(o.detections.finish()),
            truth_not_observable: o.ignored,
        });
        Ok(FilterScores {
            tracking,
            mode,
            observable,
            scored_frames: self.scored_frames,
            dynamic_objects: self.detections.map(|a| a.finish()),
            cells: (self.cell_frames > 0)
                .then(|| CellSummary::from_confusion(self.confusion, self.cell_frames)),
        })
    }
}

fn add_confusion(total: &mut [[u64; 5]; 4], s: &CellScores) {
    for (t, row) in total.iter_mut().zip(&s.confusion) {
        for (a, b) in t.iter_mut().zip(row) {
            *a += b;
        }
    }
}

/// A static truth object as a box at frame `frame` (centre only: the protocol matches centres).
fn static_box(frame: u64, time: f64, id: u64, s: &StaticTruth) -> TruthBox {
    TruthBox {
        frame,
        time,
        id,
        class: "parked_car".into(),
        x: s.center[0],
        y: s.center[1],
        heading: 0.0,
        length: 0.0,
        width: 0.0,
        moving: false,
    }
}

/// Static objects of the background map against parked cars present over the whole sequence.
pub fn score_statics(
    protocol: &Protocol,
    statics: &[cogrid_eval::Object],
    truth: &Truth<'_>,
    frames: &dyn FrameSource,
) -> Result<cogrid_eval::DetectionReport, PipelineError> {
    let t0 = frames.frame_time(0);
    let boxes: Vec<TruthBox> = truth
        .statics
        .iter()
        .enumerate()
        .filter(|(_, s)| whole_sequence(s, frames))
        .map(|(i, s)| static_box(0, t0, i as u64, s))
        .collect();
    let mut acc = protocol.accumulator()?;
    protocol.add_frame(&mut acc, 0, statics, &boxes)?;
    Ok(acc.finish())
}

/// Cell scores of the background map against the truth at the middle frame
/// (dynamic truth counts as passable: a map holds no moving object): on every
/// cell, and on the cells `seen` marks (observed at least once).
pub fn score_map(
    map: &MapGrid,
    seen: &Raster<bool>,
    raster: &RasterFn<'_>,
    frames: &dyn FrameSource,
) -> Result<(CellSummary, CellSummary), PipelineError> {
    let tr: Raster<u8> = raster(map.geometry(), frames.frame_time(frames.frame_count() / 2));
    let all = score_background_map(&tr, map, |m: &MapSet| decide_map(m))?;
    let mut masked = tr.clone();
    for (code, &s) in masked.cells_mut().iter_mut().zip(seen.cells()) {
        if !s {
            *code = 0;
        }
    }
    let observed = score_background_map(&masked, map, |m: &MapSet| decide_map(m))?;
    Ok((
        CellSummary::from_confusion(all.confusion, 1),
        CellSummary::from_confusion(observed.confusion, 1),
    ))
}
