//! The check only these grids make possible: a tracker's objects against
//! the run's per-frame final grids (`frame_masks.*`). Per frame, a tracker
//! object whose box cells are *mostly* free in the final grid lies *on free
//! space* (likely a false positive); one mostly on cells no source observed
//! that frame is *unverifiable* (neither true nor false); a pseudo-GT object
//! that no tracker object covers (boxes overlapping, or centres within the
//! gate) is *uncovered*. "Mostly" is a fraction, default more than half.

use std::collections::BTreeMap;

use cogrid_eval::formats::LabelBox;
use cogrid_track::OrientedBox;
use serde::Serialize;

use super::CliError;
use crate::{FrameMask, FrameMasks, MaskCode};

/// Samples at most this many cells of one box (a larger box is sampled on a coarser step).
const MAX_SAMPLES: usize = 10_000;

/// One tracker object the check flags.
#[derive(Debug, Clone, Serialize)]
pub struct Flag {
    /// Frame.
    pub frame: u64,
    /// Tracker id.
    pub id: u64,
    /// `on_free_space` or `unverifiable`.
    pub kind: &'static str,
    /// Fraction of its cells free in the final grid.
    pub free_fraction: f64,
    /// Fraction of its cells not observed (or outside the saved window).
    pub unobserved_fraction: f64,
}

/// The grid check's counts.
#[derive(Debug, Clone, Serialize)]
pub struct GridCheck {
    /// The "mostly" fraction (a box is flagged when more than this fraction of its cells are free, or unobserved).
    pub mostly: f64,
    /// Frames with a saved mask.
    pub frames_checked: usize,
    /// Tracker objects in those frames.
    pub tracker_objects: usize,
    /// Mostly on free cells: likely false positives.
    pub on_free_space: usize,
    /// Mostly on cells no source observed (or outside the saved window): unverifiable.
    pub unverifiable: usize,
    /// Of the unverifiable: entirely outside the saved window.
    pub outside_window: usize,
    /// Pseudo-GT objects in those frames.
    pub reference_objects: usize,
    /// Pseudo-GT objects no tracker object covers.
    pub uncovered_reference: usize,
    /// The flagged tracker objects.
    pub flagged: Vec<Flag>,
    /// The uncovered pseudo-GT objects, `(frame, id)`.
    pub uncovered: Vec<(u64, u64)>,
}

fn obox(b: &LabelBox) -> OrientedBox {
    OrientedBox::new(b.x, b.y, b.heading, b.length, b.width)
}

/// Fractions (free, unobserved, all outside the window) of the cells under `b`.
fn footprint(m: &FrameMask<'_>, res: f64, b: &LabelBox) -> (f64, f64, bool) {
    let ob = obox(b);
    let [x0, y0, x1, y1] = b.aabb();
    let cells = ((x1 - x0) / res).ceil().max(1.0) * ((y1 - y0) / res).ceil().max(1.0);
    let step = res * (cells / MAX_SAMPLES as f64).sqrt().ceil().max(1.0);
    let mut codes: Vec<Option<MaskCode>> = Vec::new();
    let mut y = (y0 / res).floor() * res + res / 2.0;
    while y <= y1 {
        let mut x = (x0 / res).floor() * res + res / 2.0;
        while x <= x1 {
            if ob.contains(x, y) {
                codes.push(m.code(x, y));
            }
            x += step;
        }
        y += step;
    }
    if codes.is_empty() {
        codes.push(m.code(b.x, b.y));
    }
    let n = codes.len();
    let free = codes.iter().filter(|c| **c == Some(MaskCode::Free)).count();
    let unobs = codes
        .iter()
        .filter(|c| matches!(c, None | Some(MaskCode::Unobserved)))
        .count();
    let inside = codes.iter().filter(|c| c.is_some()).count();
    (free as f64 / n as f64, unobs as f64 / n as f64, inside == 0)
}

/// Checks the tracker's objects `hyps` against the reference's masks and objects,
/// on the frames `first..=last`.
///
/// # Errors
///
/// [`CliError::Input`] if `mostly` is not a fraction in [0, 1);
/// [`CliError::Pipeline`] if a frame's mask is malformed
/// ([`FrameMasks::frame`](crate::FrameMasks::frame)).
pub fn check(
    masks: &FrameMasks,
    reference: &BTreeMap<u64, Vec<LabelBox>>,
    hyps: &BTreeMap<u64, Vec<LabelBox>>,
    (first, last): (u64, u64),
    gate: f64,
    mostly: f64,
) -> Result<GridCheck, CliError> {
    if !(mostly.is_finite() && (0.0..1.0).contains(&mostly)) {
        return Err(CliError::Input(format!(
            "--mostly {mostly}: must be a fraction in [0, 1)"
        )));
    }
    let res = masks.geometry.resolution;
    let mut g = GridCheck {
        mostly,
        frames_checked: 0,
        tracker_objects: 0,
        on_free_space: 0,
        unverifiable: 0,
        outside_window: 0,
        reference_objects: 0,
        uncovered_reference: 0,
        flagged: Vec::new(),
        uncovered: Vec::new(),
    };
    let none = Vec::new();
    for k in first..=last {
        let Some(m) = masks.frame(k as usize)? else {
            continue;
        };
        g.frames_checked += 1;
        let hs = hyps.get(&k).unwrap_or(&none);
        for h in hs {
            g.tracker_objects += 1;
            let (free, unobs, outside) = footprint(&m, res, h);
            let kind = if free > mostly {
                g.on_free_space += 1;
                "on_free_space"
            } else if unobs > mostly {
                g.unverifiable += 1;
                g.outside_window += outside as usize;
                "unverifiable"
            } else {
                continue;
            };
            g.flagged.push(Flag {
                frame: k,
                id: h.id,
                kind,
                free_fraction: free,
                unobserved_fraction: unobs,
            });
        }
        for r in reference.get(&k).unwrap_or(&none) {
            g.reference_objects += 1;
            let rb = obox(r);
            let covered = hs
                .iter()
                .any(|h| (h.x - r.x).hypot(h.y - r.y) <= gate || rb.iou(&obox(h)) > 0.0);
            if !covered {
                g.uncovered_reference += 1;
                g.uncovered.push((k, r.id));
            }
        }
    }
    Ok(g)
}

impl GridCheck {
    /// The counts as plain text.
    pub fn table(&self) -> String {
        format!(
            "grid check   {} frames; \"mostly\" = more than {:.0} % of a box's cells\n\
             \x20 tracker objects {}: on free space {} (likely false positives), unverifiable {} \
             (in space no sensor observed; {} outside the saved window)\n\
             \x20 pseudo-GT objects {}: {} covered by no tracker object\n",
            self.frames_checked,
            self.mostly * 100.0,
            self.tracker_objects,
            self.on_free_space,
            self.unverifiable,
            self.outside_window,
            self.reference_objects,
            self.uncovered_reference
        )
    }
}
