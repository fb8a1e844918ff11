//! CLEAR MOT metrics (MOTA, MOTP, ID switches, fragmentations, mostly
//! tracked / partly tracked / mostly lost), following py-motmetrics.
//!
//! Per frame, as py-motmetrics' accumulator does:
//! 1. *continuity*: every truth object already mapped to a hypothesis keeps it
//!    if that hypothesis is present and within the gate (a `MATCH`);
//! 2. the remaining truth and hypotheses are matched by the gated Hungarian
//!    assignment of [`crate::assign`] (most matches, then least distance); a
//!    pair whose truth object was last mapped to another hypothesis is a
//!    `SWITCH`, otherwise a `MATCH`; the mapping is updated;
//! 3. unmatched truth are misses, unmatched hypotheses false positives.
//!
//! Then, with `N` the number of truth occurrences (summed over frames):
//! `MOTA = 1 − (misses + switches + FP) / N`; `MOTP` = mean distance (metres,
//! lower is better) of `MATCH` and `SWITCH` pairs. A fragmentation is a run of
//! misses of an object between two frames where it is tracked (frames where
//! the object is absent from the truth are skipped, not misses). An object is
//! mostly tracked when tracked in `≥ 80 %` of its frames, mostly lost when in
//! `< 20 %`, partly tracked otherwise.
//!
//! Where conventions differ: TrackEval's CLEAR uses `> 80 %` for mostly
//! tracked (py-motmetrics, followed here, `≥ 80 %`), counts a fragmentation
//! also across frames where the object is absent, and reports MOTP as a
//! similarity (higher is better) rather than a distance. py-motmetrics'
//! `max_switch_time` is infinite here (every re-identification with another
//! hypothesis is a switch). py-motmetrics reports NaN where a ratio is 0/0;
//! here that is `None`.

use std::collections::HashMap;

use crate::assign::{distance, gated_matching, Gate};
use crate::tracking::{quiet_div, validate, TrackingFrame};
use crate::EvalError;

/// CLEAR MOT results over a sequence.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ClearMot {
    /// Frames evaluated.
    pub num_frames: usize,
    /// Truth occurrences, summed over frames (`N`).
    pub num_objects: usize,
    /// Distinct truth ids.
    pub num_unique_objects: usize,
    /// Hypothesis occurrences, summed over frames.
    pub num_predictions: usize,
    /// Pairs matched without a switch.
    pub num_matches: usize,
    /// Pairs matched with an id switch.
    pub num_switches: usize,
    /// Unmatched hypotheses.
    pub num_false_positives: usize,
    /// Unmatched truth.
    pub num_misses: usize,
    /// Tracked → missed → tracked interruptions.
    pub num_fragmentations: usize,
    /// Objects tracked in ≥ 80 % of their frames.
    pub mostly_tracked: usize,
    /// Objects tracked in [20 %, 80 %) of their frames.
    pub partially_tracked: usize,
    /// Objects tracked in < 20 % of their frames.
    pub mostly_lost: usize,
    /// Sum of matched distances (m).
    pub distance_sum: f64,
    /// `1 − (misses + switches + FP) / N`; `None` when `N = 0`.
    pub mota: Option<f64>,
    /// Mean matched distance (m); `None` without matches.
    pub motp: Option<f64>,
}

#[derive(Default)]
struct ObjectHistory {
    frames: usize,
    tracked: usize,
    seen_tracked: bool,
    in_gap: bool,
}

/// CLEAR MOT over frames (strictly increasing frame indices).
///
/// # Errors
///
/// [`EvalError::InvalidParameter`] if frame indices are not strictly increasing
/// or the gate is bad, [`EvalError::NonFinite`] on a non-finite position,
/// [`EvalError::DuplicateId`] if an id appears twice on one side of a frame.
///
/// # Examples
///
/// ```
/// use cogrid_eval::{clear_mot, Gate, Tracked, TrackingFrame};
/// let f = |frame, h: u64| TrackingFrame {
///     frame,
///     truth: vec![Tracked::new(1, 0.0, 0.0)],
///     hypotheses: vec![Tracked::new(h, 0.5, 0.0)],
/// };
/// // hypothesis 10, then 20 takes over: one switch
/// let m = clear_mot(&[f(0, 10), f(1, 10), f(2, 20)], Gate::default()).unwrap();
/// assert_eq!(m.num_switches, 1);
/// assert_eq!(m.mota, Some(1.0 - 1.0 / 3.0));
/// assert_eq!(m.motp, Some(0.5));
/// ```
#[allow(
    clippy::missing_panics_doc,
    reason = "the `expect` reads the cost of a pair the assignment allowed"
)]
pub fn clear_mot(frames: &[TrackingFrame], gate: Gate) -> Result<ClearMot, EvalError> {
    gate.validate_matching()?;
    validate(frames)?;
    let mut mapping: HashMap<u64, u64> = HashMap::new();
    let mut history: HashMap<u64, ObjectHistory> = HashMap::new();
    let mut r = ClearMot {
        num_frames: frames.len(),
        num_objects: 0,
        num_unique_objects: 0,
        num_predictions: 0,
        num_matches: 0,
        num_switches: 0,
        num_false_positives: 0,
        num_misses: 0,
        num_fragmentations: 0,
        mostly_tracked: 0,
        partially_tracked: 0,
        mostly_lost: 0,
        distance_sum: 0.0,
        mota: None,
        motp: None,
    };
    for f in frames {
        let (nt, nh) = (f.truth.len(), f.hypotheses.len());
        r.num_objects += nt;
        r.num_predictions += nh;
        let dist = |i: usize, j: usize| {
            let d = distance(f.truth[i].pos(), f.hypotheses[j].pos());
            gate.allows(d).then_some(d)
        };
        let mut t_done = vec![false; nt];
        let mut h_done = vec![false; nh];
        // 1. continuity
        for (i, t) in f.truth.iter().enumerate() {
            let Some(&hprev) = mapping.get(&t.id) else {
                continue;
            };
            let Some(j) = (0..nh).find(|&j| !h_done[j] && f.hypotheses[j].id == hprev) else {
                continue;
            };
            if let Some(d) = dist(i, j) {
                t_done[i] = true;
                h_done[j] = true;
                r.num_matches += 1;
                r.distance_sum += d;
            }
        }
        // 2. gated Hungarian on the rest
        let pairs = gated_matching(nt, nh, |i, j| {
            if t_done[i] || h_done[j] {
                None
            } else {
                dist(i, j)
            }
        })?;
        for (i, j) in pairs {
            let (o, h) = (f.truth[i].id, f.hypotheses[j].id);
            match mapping.insert(o, h) {
                Some(prev) if prev != h => r.num_switches += 1,
                _ => r.num_matches += 1,
            }
            r.distance_sum += dist(i, j).expect("allowed pair");
            t_done[i] = true;
            h_done[j] = true;
        }
        // 3. misses, false positives, per-object history
        r.num_misses += t_done.iter().filter(|&&d| !d).count();
        r.num_false_positives += h_done.iter().filter(|&&d| !d).count();
        for (i, t) in f.truth.iter().enumerate() {
            let h = history.entry(t.id).or_default();
            h.frames += 1;
            if t_done[i] {
                h.tracked += 1;
                if h.in_gap {
                    r.num_fragmentations += 1;
                    h.in_gap = false;
                }
                h.seen_tracked = true;
            } else if h.seen_tracked {
                h.in_gap = true;
            }
        }
    }
    r.num_unique_objects = history.len();
    for h in history.values() {
        // exact integer forms of ratio ≥ 0.8 and ratio < 0.2
        if 5 * h.tracked >= 4 * h.frames {
            r.mostly_tracked += 1;
        } else if 5 * h.tracked < h.frames {
            r.mostly_lost += 1;
        } else {
            r.partially_tracked += 1;
        }
    }
    r.mota = quiet_div(
        (r.num_misses + r.num_switches + r.num_false_positives) as f64,
        r.num_objects as f64,
    )
    .map(|x| 1.0 - x);
    r.motp = quiet_div(r.distance_sum, (r.num_matches + r.num_switches) as f64);
    Ok(r)
}
