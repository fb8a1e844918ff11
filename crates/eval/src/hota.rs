//! HOTA (higher order tracking accuracy) with DetA, AssA and LocA, following TrackEval.
//!
//! TrackEval scores boxes by IoU; positions here are points, so the
//! similarity of a truth and a hypothesis `d` metres apart is
//! `S = max(0, 1 − d / gate)` (1 when they coincide, 0 at and beyond the gate).
//! The rest is TrackEval's algorithm:
//!
//! 1. over all frames, accumulate for each (truth id, hypothesis id) the
//!    similarity normalised per frame, `S / (Σ_row S + Σ_col S − S)`, giving a
//!    global alignment score `A = pot / (n_gt + n_hyp − pot)` per id pair;
//! 2. per frame, the Hungarian assignment maximising `A · S`; for each
//!    `α ∈ {0.05, 0.10, …, 0.95}` the pairs with `S ≥ α` (minus machine
//!    epsilon) are true positives, the others misses and false positives;
//! 3. per α: `DetA = TP / (TP + FN + FP)`; `AssA = Σ_TP c / (n_gt + n_hyp − c) / TP`
//!    with `c` the TP count of the pair's id pair; `LocA` the mean similarity of
//!    the TPs; `HOTA = √(DetA · AssA)`; the reported values are means over α.
//!
//! As in TrackEval: with no hypothesis or no truth in the whole sequence,
//! every score is 0 except LocA, which is 1; a ratio with an empty denominator
//! uses `max(1, ·)` as TrackEval does.

use std::collections::BTreeMap;

use crate::assign::{distance, max_weight_matching};
use crate::tracking::{validate, TrackingFrame};
use crate::EvalError;

/// Number of α thresholds (0.05 to 0.95 by 0.05).
pub const ALPHA_COUNT: usize = 19;

/// The α thresholds: `(k + 1) / 20` for `k` in `0..19`.
pub fn alphas() -> [f64; ALPHA_COUNT] {
    core::array::from_fn(|k| (k + 1) as f64 / 20.0)
}

/// HOTA results: means over α, and the per-α values.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Hota {
    /// Mean over α of `√(DetA · AssA)`.
    pub hota: f64,
    /// Mean detection accuracy.
    pub det_a: f64,
    /// Mean association accuracy.
    pub ass_a: f64,
    /// Mean localisation accuracy (mean similarity of true positives).
    pub loc_a: f64,
    /// Mean detection recall `TP / (TP + FN)`.
    pub det_re: f64,
    /// Mean detection precision `TP / (TP + FP)`.
    pub det_pr: f64,
    /// Mean association recall.
    pub ass_re: f64,
    /// Mean association precision.
    pub ass_pr: f64,
    /// Per-α values, in the order of [`alphas`].
    pub per_alpha: Vec<HotaAlpha>,
}

/// HOTA's values at one α.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct HotaAlpha {
    /// The similarity threshold.
    pub alpha: f64,
    /// True positives.
    pub tp: usize,
    /// False negatives.
    pub fn_: usize,
    /// False positives.
    pub fp: usize,
    /// `√(DetA · AssA)`.
    pub hota: f64,
    /// Detection accuracy.
    pub det_a: f64,
    /// Association accuracy.
    pub ass_a: f64,
    /// Localisation accuracy.
    pub loc_a: f64,
    /// Detection recall.
    pub det_re: f64,
    /// Detection precision.
    pub det_pr: f64,
    /// Association recall.
    pub ass_re: f64,
    /// Association precision.
    pub ass_pr: f64,
}

/// HOTA over frames (strictly increasing), with `S = max(0, 1 − d / gate)`.
///
/// `gate` is in metres, finite and `> 0` (what [`Gate::validate`](crate::Gate::validate) checks).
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
/// use cogrid_eval::{hota, Tracked, TrackingFrame};
/// let f = |frame, d: f64| TrackingFrame {
///     frame,
///     truth: vec![Tracked::new(1, 0.0, 0.0)],
///     hypotheses: vec![Tracked::new(5, d, 0.0)],
/// };
/// // S = 1 then 0.5: matched at all α in frame 0, at α ≤ 0.5 in frame 1
/// let h = hota(&[f(0, 0.0), f(1, 1.0)], 2.0).unwrap();
/// assert!((h.hota - 13.0 / 19.0).abs() < 1e-12);
/// ```
pub fn hota(frames: &[TrackingFrame], gate: f64) -> Result<Hota, EvalError> {
    // one check for HOTA and `Gate::validate`: a validated gate passes here
    crate::Gate::new(gate).validate()?;
    validate(frames)?;
    let sim = |d: f64| (1.0 - d / gate).max(0.0);
    let eps = f64::EPSILON;

    let mut gi: BTreeMap<u64, usize> = BTreeMap::new();
    let mut hi: BTreeMap<u64, usize> = BTreeMap::new();
    for f in frames {
        for t in &f.truth {
            let n = gi.len();
            gi.entry(t.id).or_insert(n);
        }
        for h in &f.hypotheses {
            let n = hi.len();
            hi.entry(h.id).or_insert(n);
        }
    }
    let (ng, nh) = (gi.len(), hi.len());
    let mut gt_count = vec![0usize; ng];
    let mut hy_count = vec![0usize; nh];
    let mut potential: BTreeMap<(usize, usize), f64> = BTreeMap::new();

    // similarity matrices per frame
    let sims: Vec<Vec<f64>> = frames
        .iter()
        .map(|f| {
            f.truth
                .iter()
                .flat_map(|t| {
                    f.hypotheses
                        .iter()
                        .map(move |h| sim(distance(t.pos(), h.pos())))
                })
                .collect()
        })
        .collect();

    let total_gt: usize = frames.iter().map(|f| f.truth.len()).sum();
    let total_hy: usize = frames.iter().map(|f| f.hypotheses.len()).sum();
    let alphas = alphas();
    let mut tp = [0usize; ALPHA_COUNT];
    let mut fnc = [0usize; ALPHA_COUNT];
    let mut fpc = [0usize; ALPHA_COUNT];
    let mut loc = [0.0f64; ALPHA_COUNT];
    let mut matches: Vec<BTreeMap<(usize, usize), usize>> = vec![BTreeMap::new(); ALPHA_COUNT];

    if total_gt == 0 || total_hy == 0 {
        // TrackEval's early return: nothing can match; LocA is 1
        let fnc = [total_gt; ALPHA_COUNT];
        let fpc = [total_hy; ALPHA_COUNT];
        let loc = [1.0; ALPHA_COUNT];
        return Ok(finish(&alphas, tp, fnc, fpc, loc, &matches, &[], &[], true));
    }

    // 1. global alignment
    for (f, s) in frames.iter().zip(&sims) {
        let nhf = f.hypotheses.len();
        let row: Vec<f64> = (0..f.truth.len())
            .map(|i| s[i * nhf..(i + 1) * nhf].iter().sum())
            .collect();
        let col: Vec<f64> = (0..nhf)
            .map(|j| (0..f.truth.len()).map(|i| s[i * nhf + j]).sum())
            .collect();
        for (i, t) in f.truth.iter().enumerate() {
            for (j, h) in f.hypotheses.iter().enumerate() {
                let v = s[i * nhf + j];
                let den = row[i] + col[j] - v;
                if den > eps && v > 0.0 {
                    *potential.entry((gi[&t.id], hi[&h.id])).or_default() += v / den;
                }
            }
        }
        for t in &f.truth {
            gt_count[gi[&t.id]] += 1;
        }
        for h in &f.hypotheses {
            hy_count[hi[&h.id]] += 1;
        }
    }
    let align = |g: usize, h: usize| -> f64 {
        let p = potential.get(&(g, h)).copied().unwrap_or(0.0);
        p / ((gt_count[g] + hy_count[h]) as f64 - p)
    };

    // 2. per-frame matching and counts per α
    for (f, s) in frames.iter().zip(&sims) {
        let (nt, nhf) = (f.truth.len(), f.hypotheses.len());
        if nt == 0 {
            fpc.iter_mut().for_each(|v| *v += nhf);
            continue;
        }
        if nhf == 0 {
            fnc.iter_mut().for_each(|v| *v += nt);
            continue;
        }
        let gids: Vec<usize> = f.truth.iter().map(|t| gi[&t.id]).collect();
        let hids: Vec<usize> = f.hypotheses.iter().map(|h| hi[&h.id]).collect();
        let pairs = max_weight_matching(nt, nhf, |i, j| align(gids[i], hids[j]) * s[i * nhf + j])?;
        for a in 0..ALPHA_COUNT {
            let mut n = 0;
            for &(i, j) in &pairs {
                let v = s[i * nhf + j];
                if v >= alphas[a] - eps {
                    n += 1;
                    loc[a] += v;
                    *matches[a].entry((gids[i], hids[j])).or_default() += 1;
                }
            }
            tp[a] += n;
            fnc[a] += nt - n;
            fpc[a] += nhf - n;
        }
    }
    Ok(finish(
        &alphas, tp, fnc, fpc, loc, &matches, &gt_count, &hy_count, false,
    ))
}

#[allow(clippy::too_many_arguments)]
fn finish(
    alphas: &[f64; ALPHA_COUNT],
    tp: [usize; ALPHA_COUNT],
    fnc: [usize; ALPHA_COUNT],
    fpc: [usize; ALPHA_COUNT],
    loc: [f64; ALPHA_COUNT],
    matches: &[BTreeMap<(usize, usize), usize>],
    gt_count: &[usize],
    hy_count: &[usize],
    loc_is_final: bool,
) -> Hota {
    let m1 = |x: usize| x.max(1) as f64;
    let per_alpha: Vec<HotaAlpha> = (0..ALPHA_COUNT)
        .map(|a| {
            let (mut ass_a, mut ass_re, mut ass_pr) = (0.0, 0.0, 0.0);
            for (&(g, h), &c) in &matches[a] {
                let c_f = c as f64;
                ass_a += c_f * c_f / m1(gt_count[g] + hy_count[h] - c);
                ass_re += c_f * c_f / m1(gt_count[g]);
                ass_pr += c_f * c_f / m1(hy_count[h]);
            }
            let t = m1(tp[a]);
            let (ass_a, ass_re, ass_pr) = (ass_a / t, ass_re / t, ass_pr / t);
            let loc_a = if loc_is_final {
                loc[a]
            } else {
                loc[a].max(1e-10) / (tp[a] as f64).max(1e-10)
            };
            let det_a = tp[a] as f64 / m1(tp[a] + fnc[a] + fpc[a]);
            HotaAlpha {
                alpha: alphas[a],
                tp: tp[a],
                fn_: fnc[a],
                fp: fpc[a],
                hota: (det_a * ass_a).sqrt(),
                det_a,
                ass_a,
                loc_a,
                det_re: tp[a] as f64 / m1(tp[a] + fnc[a]),
                det_pr: tp[a] as f64 / m1(tp[a] + fpc[a]),
                ass_re,
                ass_pr,
            }
        })
        .collect();
    let mean = |f: fn(&HotaAlpha) -> f64| per_alpha.iter().map(f).sum::<f64>() / ALPHA_COUNT as f64;
    Hota {
        hota: mean(|a| a.hota),
        det_a: mean(|a| a.det_a),
        ass_a: mean(|a| a.ass_a),
        loc_a: mean(|a| a.loc_a),
        det_re: mean(|a| a.det_re),
        det_pr: mean(|a| a.det_pr),
        ass_re: mean(|a| a.ass_re),
        ass_pr: mean(|a| a.ass_pr),
        per_alpha,
    }
}
