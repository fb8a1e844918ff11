//! Scoring of the object level: the tracks' rows scored frame by frame with
//! the same protocol, ROI and don't-care truth as the clusters (detection,
//! tracking, observable truth), and their boxes against the truth boxes
//! that the same gated assignment matches.

use cogrid_eval::truth::TruthBox;
use cogrid_eval::{assign, Object, Protocol, RoiMode, Visibility};
use cogrid_grid::Extent;
use cogrid_track::{OrientedBox, TrackRow, Tracks};

use crate::report::{BoxScores, BoxStats, TrackScores};
use crate::scoring::FrameScorer;
use crate::{FrameSource, PipelineConfig, PipelineError, TrackedObject, Truth};

/// A track row as the scorers' object (centre, cells, axis-aligned extent of its box).
pub fn row_object(r: &TrackRow) -> TrackedObject {
    let c = r.obox.corners();
    let fold = |f: fn(f64, f64) -> f64, i: usize, init: f64| c.iter().map(|p| p[i]).fold(init, f);
    TrackedObject {
        frame: r.frame,
        id: r.id,
        object: Object {
            x: r.obox.x,
            y: r.obox.y,
            cells: r.cells,
            extent: Extent {
                min_x: fold(f64::min, 0, f64::INFINITY),
                min_y: fold(f64::min, 1, f64::INFINITY),
                max_x: fold(f64::max, 0, f64::NEG_INFINITY),
                max_y: fold(f64::max, 1, f64::NEG_INFINITY),
            },
        },
    }
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    })
}

#[derive(Default)]
struct Errors {
    centre: Vec<f64>,
    heading: Vec<f64>,
    iou: Vec<f64>,
}

impl Errors {
    fn stats(self) -> BoxStats {
        BoxStats {
            matched: self.centre.len(),
            centre_error_median_m: median(self.centre),
            heading_error_median_deg: median(self.heading),
            bev_iou_median: median(self.iou),
        }
    }
}

/// Heading difference modulo π (a box's orientation), in degrees, in [0, 90].
fn heading_error_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(std::f64::consts::PI);
    d.min(std::f64::consts::PI - d).to_degrees()
}

/// Scores the tracks on the frames `scored` (those the pipeline observed).
#[allow(clippy::too_many_arguments)]
pub fn score_tracks(
    cfg: &PipelineConfig,
    protocol: &Protocol,
    truth: Option<&Truth<'_>>,
    frames: &dyn FrameSource,
    tracks: &Tracks,
    visibility: Option<&Visibility>,
    scored: &[usize],
    window: cogrid_grid::GridGeometry,
) -> Result<TrackScores, PipelineError> {
    let mut scorer = FrameScorer::new(protocol, truth, frames, 0, window)?.with_observable(
        visibility,
        cfg.eval.observable_min_returns,
        cfg.track.bridge_max_s,
    )?;
    let (mut all, mut cars, mut peds) = (Errors::default(), Errors::default(), Errors::default());
    let inside = |x: f64, y: f64| protocol.roi.as_ref().is_none_or(|r| r.contains(x, y));
    for &k in scored {
        let rows = tracks.at(k);
        let objects: Vec<TrackedObject> = rows.iter().map(row_object).collect();
        scorer.add(k, &objects, None)?;
        let Some((boxes, _)) = scorer.truth_of(k) else {
            continue;
        };
        let truth: Vec<&TruthBox> = boxes
            .iter()
            .filter(|b| protocol.roi_mode == RoiMode::ObjectsOnly || inside(b.x, b.y))
            .collect();
        let hyps: Vec<&TrackRow> = rows.iter().filter(|r| inside(r.obox.x, r.obox.y)).collect();
        let tc: Vec<[f64; 2]> = truth.iter().map(|b| [b.x, b.y]).collect();
        let hc: Vec<[f64; 2]> = hyps.iter().map(|r| [r.obox.x, r.obox.y]).collect();
        for m in assign(&tc, &hc, protocol.gate)?.matches {
            let (t, r) = (truth[m.truth], hyps[m.detection]);
            if !(t.length > 0.0 && t.width > 0.0) {
                continue;
            }
            let tb = OrientedBox::new(t.x, t.y, t.heading, t.length, t.width);
            let e = (
                m.distance,
                heading_error_deg(t.heading, r.obox.heading),
                tb.iou(&r.obox),
            );
            for errs in [
                Some(&mut all),
                (t.class == "car").then_some(&mut cars),
                (t.class == "pedestrian").then_some(&mut peds),
            ]
            .into_iter()
            .flatten()
            {
                errs.centre.push(e.0);
                errs.heading.push(e.1);
                errs.iou.push(e.2);
            }
        }
    }
    let f = scorer.finish(cfg.filter.mode)?;
    let all = all.stats();
    let boxes = (all.matched > 0).then(|| BoxScores {
        matched: all.matched,
        centre_error_median_m: all.centre_error_median_m,
        heading_error_median_deg: all.heading_error_median_deg,
        bev_iou_median: all.bev_iou_median,
        cars: cars.stats(),
        pedestrians: peds.stats(),
    });
    Ok(TrackScores {
        mode: f.mode,
        scored_frames: f.scored_frames,
        dynamic_objects: f.dynamic_objects,
        tracking: f.tracking,
        observable: f.observable,
        boxes: truth.and(boxes),
        tracks: tracks.tracks,
        dropped_tracks: tracks.dropped,
        bridged_frames: tracks.bridged_frames,
    })
}
