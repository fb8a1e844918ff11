//! The run's report: what was processed, how long each pass took, and the
//! scores, printed as a table beside the paper's figures and saved as JSON.

use cogrid_bgmap::FilterMode;
use cogrid_eval::DetectionReport;
use cogrid_grid::{GridGeometry, MapGrid};
use serde::Serialize;

use crate::observe_pass::SkippedFrame;
use crate::PipelineConfig;

/// The paper's object-wise figures (precision, recall, F1), Table 2.
pub const PAPER_SCORES: (f64, f64, f64) = (0.95, 0.97, 0.96);

/// Wall time of each pass (s).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PassTimes {
    /// Pass 1: reading, ground segmentation, projection, fusion per frame.
    pub observe_s: f64,
    /// Pass 2: run accumulation and classification.
    pub accumulate_s: f64,
    /// Pass 3: final grids, objects and scores (all filter modes).
    pub final_s: f64,
    /// Everything, outputs included.
    pub total_s: f64,
}

/// Cell-level scores summed over the frames sampled.
#[derive(Debug, Clone, Serialize)]
pub struct CellSummary {
    /// Frames whose cells were scored.
    pub frames: usize,
    /// `confusion[truth][predicted]`: passable, immovable, static, dynamic (+ undecided column).
    pub confusion: [[u64; 5]; 4],
    /// Per-class IoU (passable, immovable, static, dynamic); `None` if absent on both sides.
    pub iou: [Option<f64>; 4],
    /// Correct cells / cells scored.
    pub accuracy: Option<f64>,
    /// Correct cells / decided cells (cells the grid did not leave unknown).
    pub accuracy_decided: Option<f64>,
}

impl CellSummary {
    /// Scores from a summed confusion matrix.
    pub fn from_confusion(confusion: [[u64; 5]; 4], frames: usize) -> Self {
        let s = cogrid_eval::cells::CellScores::from_confusion(confusion);
        let correct: u64 = (0..4).map(|c| confusion[c][c]).sum();
        let decided = s.cells - (0..4).map(|t| confusion[t][4]).sum::<u64>();
        CellSummary {
            frames,
            confusion,
            iou: s.iou,
            accuracy: s.accuracy,
            accuracy_decided: (decided > 0).then(|| correct as f64 / decided as f64),
        }
    }
}

/// Scores of one temporal-filter mode.
#[derive(Debug, Clone, Serialize)]
pub struct FilterScores {
    /// The mode.
    pub mode: FilterMode,
    /// Frames scored (those inside the truth's time span).
    pub scored_frames: usize,
    /// Dynamic objects of the final grids against the truth (paper protocol).
    pub dynamic_objects: Option<DetectionReport>,
    /// Final-grid cells against the truth raster.
    pub cells: Option<CellSummary>,
    /// Tracking metrics of the dynamic objects with their track ids
    /// ([`crate::ObjectTracker`]) against the truth's ids.
    pub tracking: Option<TrackingScores>,
    /// The same objects against observable truth only (truth that some
    /// source hit within the bridgeable gap; the rest is don't care).
    /// `None` without instance labels in the scans.
    pub observable: Option<ObservableScores>,
}

/// Scores against observable truth.
#[derive(Debug, Clone, Serialize)]
pub struct ObservableScores {
    /// Dynamic objects against observable truth (paper protocol otherwise).
    pub dynamic_objects: Option<DetectionReport>,
    /// Truth boxes (summed over frames) left out as not observable.
    pub truth_not_observable: usize,
}

/// Scores of the object level: tracked, box-shaped, smoothed objects
/// (`metrics.json` → `tracks`, shaped like a `filters[]` entry).
#[derive(Debug, Clone, Serialize)]
pub struct TrackScores {
    /// The filter mode whose final grids were tracked.
    pub mode: FilterMode,
    /// Frames scored.
    pub scored_frames: usize,
    /// Track centres against the truth (paper protocol).
    pub dynamic_objects: Option<DetectionReport>,
    /// Tracking metrics with the tracks' ids.
    pub tracking: Option<TrackingScores>,
    /// Against observable truth only.
    pub observable: Option<ObservableScores>,
    /// Box accuracy against the truth boxes matched by the same assignment.
    pub boxes: Option<BoxScores>,
    /// Tracks kept.
    pub tracks: usize,
    /// Tracks dropped as too short or too weakly supported.
    pub dropped_tracks: usize,
    /// Rows bridged by the smoother through occlusions (`interpolated`).
    pub bridged_frames: usize,
}

/// Box accuracy of matched pairs (track row ↔ truth box of size > 0).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct BoxScores {
    /// Matched pairs with a truth box.
    pub matched: usize,
    /// Median centre distance (m).
    pub centre_error_median_m: Option<f64>,
    /// Median heading error (degrees, modulo 180°: a box's orientation).
    pub heading_error_median_deg: Option<f64>,
    /// Median bird's-eye IoU.
    pub bev_iou_median: Option<f64>,
    /// The same three on cars only.
    pub cars: BoxStats,
    /// The same three on pedestrians only.
    pub pedestrians: BoxStats,
}

/// Medians of one class of matched pairs.
#[derive(Debug, Clone, Copy, Serialize, Default)]
pub struct BoxStats {
    /// Matched pairs of that class.
    pub matched: usize,
    /// Median centre distance (m).
    pub centre_error_median_m: Option<f64>,
    /// Median heading error (degrees, modulo 180°).
    pub heading_error_median_deg: Option<f64>,
    /// Median bird's-eye IoU.
    pub bev_iou_median: Option<f64>,
}

/// Tracking metrics of one filter mode (same ROI and gate as the detection scores).
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TrackingScores {
    /// CLEAR MOT accuracy, `1 − (misses + switches + FP) / truth`.
    pub mota: Option<f64>,
    /// Mean matched distance (m).
    pub motp: Option<f64>,
    /// Identity switches.
    pub id_switches: usize,
    /// Identity switches (the same number, under the name tracker benchmarks use).
    pub switches: usize,
    /// Fragmentations (tracked → missed → tracked).
    pub fragmentations: usize,
    /// Truth objects tracked in ≥ 80 % of their frames.
    pub mostly_tracked: usize,
    /// Truth objects tracked in < 20 % of their frames.
    pub mostly_lost: usize,
    /// Identity F1.
    pub idf1: Option<f64>,
    /// HOTA (similarity 1 − d / gate).
    pub hota: f64,
    /// HOTA's detection accuracy.
    pub det_a: f64,
    /// HOTA's association accuracy.
    pub ass_a: f64,
}

/// Cell counts of the background map per class.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct MapCounts {
    /// Passable cells.
    pub passable: u64,
    /// Immovable cells.
    pub immovable: u64,
    /// Static-object cells.
    pub static_object: u64,
    /// {I, S} cells (unclassified occupancy, with that option).
    pub immovable_or_static: u64,
    /// Unknown cells.
    pub unknown: u64,
}

/// Counts the background map's classes.
pub fn map_counts(map: &MapGrid) -> MapCounts {
    use cogrid_dst_core::MapSet;
    let mut c = MapCounts {
        passable: 0,
        immovable: 0,
        static_object: 0,
        immovable_or_static: 0,
        unknown: 0,
    };
    for &s in map.cells() {
        match s {
            MapSet::P => c.passable += 1,
            MapSet::I => c.immovable += 1,
            MapSet::S => c.static_object += 1,
            s if s == MapSet::I | MapSet::S => c.immovable_or_static += 1,
            _ => c.unknown += 1,
        }
    }
    c
}

/// Everything a run measured; `metrics.json` is this, serialised.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// Frames in the sequence.
    pub frames: usize,
    /// Source names.
    pub sources: Vec<String>,
    /// Scans processed.
    pub scans: usize,
    /// Points processed.
    pub points: usize,
    /// Frames reported and skipped.
    pub skipped: Vec<SkippedFrame>,
    /// What the run found doubtful in its input or its length, in words
    /// (the recording's pose and time checks, a run too short for the map).
    pub warnings: Vec<String>,
    /// Scans left out of every frame by the timestamp grouping.
    pub unassigned_scans: usize,
    /// The background map's geometry.
    pub map_geometry: GridGeometry,
    /// Its classes.
    pub map_counts: MapCounts,
    /// Time per pass.
    pub times: PassTimes,
    /// Peak resident memory (bytes), where known.
    pub peak_rss_bytes: Option<u64>,
    /// Static objects of the background map against the truth.
    pub static_objects: Option<DetectionReport>,
    /// Static objects extracted from the background map.
    pub static_object_count: usize,
    /// Background-map cells against the truth raster (dynamic truth counted as passable).
    pub map_cells: Option<CellSummary>,
    /// The same, on the cells the sources observed at least once (a building's
    /// inside is never seen: no map can know it). Unknown there counts as wrong.
    pub map_cells_observed: Option<CellSummary>,
    /// Scores per temporal-filter mode (the configured mode first).
    pub filters: Vec<FilterScores>,
    /// The object level's scores (tracks above the configured mode's final grids).
    pub tracks: Option<TrackScores>,
    /// The configuration used.
    pub config: PipelineConfig,
}

fn f(x: Option<f64>) -> String {
    x.map_or("-".into(), |v| format!("{v:.3}"))
}

/// Precision, recall and F1 in the table's columns; an undefined one (0/0) is "—".
fn prf(t: &cogrid_eval::Scores) -> String {
    let c = t.counts();
    let g = |x: Option<f64>| x.map_or("  —  ".to_string(), |v| format!("{v:.3}"));
    format!(
        "{}      {}    {}",
        g(c.checked_precision()),
        g(c.checked_recall()),
        g(c.checked_f1())
    )
}

impl Report {
    /// A plain-text summary: processing figures, then the scores beside the paper's.
    pub fn table(&self) -> String {
        let g = &self.map_geometry;
        let mut s = String::new();
        s += &format!(
            "frames {}  sources {} ({})  scans {}  points {}  skipped {}  unassigned scans {}\n",
            self.frames,
            self.sources.len(),
            self.sources.join(", "),
            self.scans,
            self.points,
            self.skipped.len(),
            self.unassigned_scans
        );
        for w in &self.warnings {
            s += &format!("warning: {w}\n");
        }
        s += &format!(
            "map {} × {} cells at {} m ({:.0} m × {:.0} m): P {}  I {}  S {}  unknown {}\n",
            g.width,
            g.height,
            g.resolution,
            g.width as f64 * g.resolution,
            g.height as f64 * g.resolution,
            self.map_counts.passable,
            self.map_counts.immovable,
            self.map_counts.static_object,
            self.map_counts.unknown
        );
        let t = &self.times;
        s += &format!(
            "time: observe {:.2} s  accumulate {:.2} s  final {:.2} s  total {:.2} s  ({:.1} frames/s)  peak RSS {}\n\n",
            t.observe_s,
            t.accumulate_s,
            t.final_s,
            t.total_s,
            self.frames as f64 / t.total_s.max(1e-9),
            self.peak_rss_bytes.map_or("-".into(), |b| format!("{:.0} MiB", b as f64 / (1 << 20) as f64))
        );
        let (pp, pr, pf) = PAPER_SCORES;
        s += "objects (ROI, gate 2 m, summed over frames)   precision  recall   F1      TP     FP     FN\n";
        s += &format!(
            "  paper, dynamic objects                        {pp:.2}       {pr:.2}     {pf:.2}\n"
        );
        for fs in &self.filters {
            if let Some(d) = &fs.dynamic_objects {
                let t = &d.total;
                s += &format!(
                    "  cogrid, dynamic, filter {:<16}      {}  {:>6} {:>6} {:>6}\n",
                    format!("{:?}", fs.mode),
                    prf(t),
                    t.tp,
                    t.fp,
                    t.fn_
                );
            }
        }
        if let Some(d) = self
            .tracks
            .as_ref()
            .and_then(|t| t.dynamic_objects.as_ref())
        {
            let t = &d.total;
            s += &format!(
                "  cogrid, dynamic, tracks (smoothed)            {}  {:>6} {:>6} {:>6}\n",
                prf(t),
                t.tp,
                t.fp,
                t.fn_
            );
        }
        let observable: Vec<(String, &DetectionReport)> = self
            .filters
            .iter()
            .filter_map(|fs| {
                let d = fs.observable.as_ref()?.dynamic_objects.as_ref()?;
                Some((format!("filter {:?}", fs.mode), d))
            })
            .chain(self.tracks.iter().filter_map(|t| {
                let d = t.observable.as_ref()?.dynamic_objects.as_ref()?;
                Some(("tracks (smoothed)".to_string(), d))
            }))
            .collect();
        for (name, d) in observable {
            let t = &d.total;
            s += &format!(
                "  observable truth, {:<27} {}  {:>6} {:>6} {:>6}\n",
                name,
                prf(t),
                t.tp,
                t.fp,
                t.fn_
            );
        }
        if let Some(d) = &self.static_objects {
            let t = &d.total;
            s += &format!(
                "  cogrid, static (background map)               {}  {:>6} {:>6} {:>6}\n",
                prf(t),
                t.tp,
                t.fp,
                t.fn_
            );
        }
        if self.filters.iter().any(|f| f.tracking.is_some()) {
            s += "\ntracking (track ids by frame-to-frame association)   MOTA    MOTP   IDF1    HOTA   switches\n";
            for fs in &self.filters {
                if let Some(t) = &fs.tracking {
                    s += &format!(
                        "  cogrid, dynamic, filter {:<16}         {:>6}  {:>6}  {:>6}  {:.3}  {:>6}\n",
                        format!("{:?}", fs.mode),
                        f(t.mota),
                        f(t.motp),
                        f(t.idf1),
                        t.hota,
                        t.id_switches
                    );
                }
            }
        }
        if let Some(t) = self.tracks.as_ref().and_then(|t| t.tracking.as_ref()) {
            s += &format!(
                "  cogrid, dynamic, tracks (smoothed)                 {:>6}  {:>6}  {:>6}  {:.3}  {:>6}\n",
                f(t.mota),
                f(t.motp),
                f(t.idf1),
                t.hota,
                t.id_switches
            );
        }
        if let Some(tr) = &self.tracks {
            s += &format!(
                "\ntracks: {} kept, {} dropped, {} rows bridged",
                tr.tracks, tr.dropped_tracks, tr.bridged_frames
            );
            if let Some(b) = &tr.boxes {
                let fm = |x: Option<f64>, p: usize| x.map_or("-".into(), |v| format!("{v:.p$}"));
                s += &format!(
                    "; boxes ({} matched): centre error {} m, heading error {}°, BEV IoU {} (medians); cars: {} m, {}°, IoU {}",
                    b.matched,
                    fm(b.centre_error_median_m, 3),
                    fm(b.heading_error_median_deg, 2),
                    fm(b.bev_iou_median, 3),
                    fm(b.cars.centre_error_median_m, 3),
                    fm(b.cars.heading_error_median_deg, 2),
                    fm(b.cars.bev_iou_median, 3),
                );
            }
            s += "\n";
        }
        let cells: Vec<(String, &CellSummary)> = self
            .map_cells
            .iter()
            .map(|c| ("background map".to_string(), c))
            .chain(
                self.map_cells_observed
                    .iter()
                    .map(|c| ("background map, observed".to_string(), c)),
            )
            .chain(self.filters.iter().filter_map(|fs| {
                fs.cells
                    .as_ref()
                    .map(|c| (format!("final, {:?}", fs.mode), c))
            }))
            .collect();
        if !cells.is_empty() {
            s += "\ncells vs truth                  IoU P   IoU I   IoU S   IoU D   accuracy  acc. (decided)\n";
            for (name, c) in cells {
                s += &format!(
                    "  {:<28} {:>6}  {:>6}  {:>6}  {:>6}  {:>8}  {:>8}\n",
                    name,
                    f(c.iou[0]),
                    f(c.iou[1]),
                    f(c.iou[2]),
                    f(c.iou[3]),
                    f(c.accuracy),
                    f(c.accuracy_decided)
                );
            }
        }
        s
    }
}
