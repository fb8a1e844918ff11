//! Identity metrics IDF1, IDP, IDR (Ristani et al.), following py-motmetrics.
//!
//! For every pair (truth id, hypothesis id), count the frames where both are
//! present and within the gate (independently of the per-frame matching).
//! A one-to-one assignment of truth ids to hypothesis ids maximising the sum
//! of these counts gives IDTP; `IDFN = Σ truth occurrences − IDTP`,
//! `IDFP = Σ hypothesis occurrences − IDTP`; `IDP = IDTP / (IDTP + IDFP)`,
//! `IDR = IDTP / (IDTP + IDFN)`, `IDF1 = 2 IDTP / (2 IDTP + IDFP + IDFN)`,
//! `None` when a denominator is 0 (py-motmetrics: NaN).

use std::collections::BTreeMap;

use crate::assign::{distance, max_weight_matching, Gate};
use crate::tracking::{quiet_div, validate, TrackingFrame};
use crate::EvalError;

/// Identity metrics over a sequence.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Identity {
    /// Identity true positives.
    pub idtp: usize,
    /// Identity false positives.
    pub idfp: usize,
    /// Identity false negatives.
    pub idfn: usize,
    /// Identity precision.
    pub idp: Option<f64>,
    /// Identity recall.
    pub idr: Option<f64>,
    /// Identity F1.
    pub idf1: Option<f64>,
    /// The optimal (truth id, hypothesis id) pairs, sorted by truth id.
    pub pairs: Vec<(u64, u64)>,
}

/// IDF1, IDP, IDR over frames (strictly increasing frame indices).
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
/// use cogrid_eval::{identity, Gate, Tracked, TrackingFrame};
/// let f = |frame, h: u64| TrackingFrame {
///     frame,
///     truth: vec![Tracked::new(1, 0.0, 0.0)],
///     hypotheses: vec![Tracked::new(h, 0.0, 0.0)],
/// };
/// // 3 frames with hypothesis 10, 1 with 20: IDTP = 3, IDFP = IDFN = 1
/// let m = identity(&[f(0, 10), f(1, 10), f(2, 10), f(3, 20)], Gate::default()).unwrap();
/// assert_eq!((m.idtp, m.idfp, m.idfn), (3, 1, 1));
/// assert_eq!(m.idf1, Some(0.75));
/// ```
pub fn identity(frames: &[TrackingFrame], gate: Gate) -> Result<Identity, EvalError> {
    gate.validate_matching()?;
    validate(frames)?;
    let mut gt: BTreeMap<u64, usize> = BTreeMap::new();
    let mut hy: BTreeMap<u64, usize> = BTreeMap::new();
    for f in frames {
        for t in &f.truth {
            *gt.entry(t.id).or_default() += 1;
        }
        for h in &f.hypotheses {
            *hy.entry(h.id).or_default() += 1;
        }
    }
    let gi: BTreeMap<u64, usize> = gt.keys().enumerate().map(|(i, &k)| (k, i)).collect();
    let hi: BTreeMap<u64, usize> = hy.keys().enumerate().map(|(i, &k)| (k, i)).collect();
    let (ng, nh) = (gt.len(), hy.len());
    let mut co: BTreeMap<(usize, usize), usize> = BTreeMap::new();
    for f in frames {
        for t in &f.truth {
            for h in &f.hypotheses {
                if gate.allows(distance(t.pos(), h.pos())) {
                    *co.entry((gi[&t.id], hi[&h.id])).or_default() += 1;
                }
            }
        }
    }
    let pairs = max_weight_matching(ng, nh, |i, j| co.get(&(i, j)).copied().unwrap_or(0) as f64)?;
    let idtp: usize = pairs.iter().map(|p| co[p]).sum();
    let total_gt: usize = gt.values().sum();
    let total_hy: usize = hy.values().sum();
    let (idfn, idfp) = (total_gt - idtp, total_hy - idtp);
    let gids: Vec<u64> = gt.keys().copied().collect();
    let hids: Vec<u64> = hy.keys().copied().collect();
    Ok(Identity {
        idtp,
        idfp,
        idfn,
        idp: quiet_div(idtp as f64, (idtp + idfp) as f64),
        idr: quiet_div(idtp as f64, (idtp + idfn) as f64),
        idf1: quiet_div(2.0 * idtp as f64, (2 * idtp + idfp + idfn) as f64),
        pairs: pairs.into_iter().map(|(i, j)| (gids[i], hids[j])).collect(),
    })
}
