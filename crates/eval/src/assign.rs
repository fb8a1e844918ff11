//! Gated Hungarian assignment between ground-truth and detected positions.
//!
//! Pairs farther apart than the gate are forbidden *inside* the assignment:
//! among all matchings that use allowed pairs only, the one with the most
//! pairs is chosen, and among those the one with the smallest sum of
//! distances. (Matching everything first and dropping the pairs beyond the
//! gate afterwards can lose true positives: see the tests.)
//!
//! How: the bipartite graph of allowed pairs is split into connected
//! components (a component with one pair is matched directly); each larger
//! component is solved by `lsap` (Jonker–Volgenant, as in SciPy) on its cost
//! matrix where a forbidden pair costs `BIG = k · d_max + 1`, `k` the
//! component's smaller side and `d_max` its largest allowed cost. A matching
//! with one more forbidden pair then always costs more than any matching with
//! fewer, so the solver maximises the number of allowed pairs first and
//! minimises their distance second; forbidden pairs in its answer are dropped.
//! This is the same trick py-motmetrics uses for its NaN (forbidden) entries.

use crate::error::finite;
use crate::EvalError;

/// The association gate: the largest distance (m) at which a pair may match.
///
/// ```
/// use cogrid_eval::Gate;
/// let g = Gate::default();
/// assert_eq!(g.distance, 2.0);
/// assert!(g.allows(2.0));
/// assert!(!Gate { inclusive: false, ..g }.allows(2.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Gate {
    /// Gate distance in metres: finite and `> 0` for every metric
    /// ([`Gate::validate`]); the assignment alone also takes `0` and
    /// `f64::INFINITY` (no gate).
    pub distance: f64,
    /// `true`: pairs at exactly `distance` are allowed (`d ≤ gate`); `false`: `d < gate`.
    pub inclusive: bool,
}

impl Default for Gate {
    /// The paper protocol: 2 m, inclusive.
    fn default() -> Self {
        Gate {
            distance: 2.0,
            inclusive: true,
        }
    }
}

impl Gate {
    /// A gate of `distance` metres, inclusive.
    pub fn new(distance: f64) -> Gate {
        Gate {
            distance,
            inclusive: true,
        }
    }

    /// Checks that every metric of this crate takes the gate: the distance
    /// must be finite and `> 0`. [`hota()`](crate::hota) needs it (its
    /// similarity is `1 − d / gate`), so a gate checked here at the start of
    /// a run cannot fail at its end. The assignment alone ([`assign`],
    /// [`clear_mot()`](crate::clear_mot), [`identity()`](crate::identity),
    /// [`DetectionAccumulator`](crate::DetectionAccumulator)) also takes `0`
    /// and `+∞` (no gate).
    ///
    /// # Errors
    ///
    /// [`EvalError::InvalidParameter`] unless the distance is finite and `> 0`.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_eval::Gate;
    /// assert!(Gate::new(2.0).validate().is_ok());
    /// for bad in [0.0, f64::INFINITY, f64::NAN, -1.0] {
    ///     assert!(Gate::new(bad).validate().is_err());
    /// }
    /// ```
    pub fn validate(&self) -> Result<(), EvalError> {
        if !(self.distance.is_finite() && self.distance > 0.0) {
            return Err(EvalError::param(
                "gate",
                format!(
                    "{} m (must be finite and > 0 metres: HOTA's similarity 1 − d / gate needs it)",
                    self.distance
                ),
            ));
        }
        Ok(())
    }

    /// The assignment's own check: not NaN, `≥ 0` (`+∞` is no gate).
    pub(crate) fn validate_matching(&self) -> Result<(), EvalError> {
        if self.distance.is_nan() || self.distance < 0.0 {
            return Err(EvalError::param(
                "gate",
                format!("{} m (must be ≥ 0 metres, or infinite)", self.distance),
            ));
        }
        Ok(())
    }

    /// `true` if a pair `d` metres apart may match.
    #[inline]
    pub fn allows(&self, d: f64) -> bool {
        if self.inclusive {
            d <= self.distance
        } else {
            d < self.distance
        }
    }
}

/// One matched pair of a frame.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Match {
    /// Index into the truth positions.
    pub truth: usize,
    /// Index into the detected positions.
    pub detection: usize,
    /// Euclidean distance (m).
    pub distance: f64,
}

/// The assignment of one frame.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct Assignment {
    /// Matched pairs (true positives), sorted by truth index.
    pub matches: Vec<Match>,
    /// Truth indices left unmatched (false negatives), increasing.
    pub unmatched_truth: Vec<usize>,
    /// Detection indices left unmatched (false positives), increasing.
    pub unmatched_detections: Vec<usize>,
}

/// Checks that every position is finite; `side` and `frame` name it in the error.
pub(crate) fn check_points(
    points: &[[f64; 2]],
    side: &str,
    frame: Option<u64>,
) -> Result<(), EvalError> {
    for (i, p) in points.iter().enumerate() {
        for (axis, v) in [("x", p[0]), ("y", p[1])] {
            finite(v, || match frame {
                Some(f) => format!("{axis} of {side} {i} in frame {f}"),
                None => format!("{axis} of {side} {i}"),
            })?;
        }
    }
    Ok(())
}

/// Euclidean distance.
#[inline]
pub fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Gated assignment of `truth` to `detections` (ENU metres), as described in the module doc.
///
/// # Errors
///
/// [`EvalError::NonFinite`] on a non-finite position (naming it),
/// [`EvalError::InvalidParameter`] on a bad gate (NaN or negative).
///
/// # Examples
///
/// ```
/// use cogrid_eval::{assign, Gate};
/// // Gate 2 m. t1–d1 (2.79 m) is forbidden. The unconstrained minimum sum pairs
/// // t0–d0 + t1–d1 (0.2 + 2.79 < 1.95 + 1.8); dropping t1–d1 afterwards would
/// // leave one match. Forbidding it inside the assignment keeps two.
/// let truth = [[0.0, 0.0], [2.0, 0.0]];
/// let dets = [[0.2, 0.0], [0.0, 1.95]];
/// let a = assign(&truth, &dets, Gate::default()).unwrap();
/// assert_eq!(a.matches.len(), 2);
/// ```
pub fn assign(
    truth: &[[f64; 2]],
    detections: &[[f64; 2]],
    gate: Gate,
) -> Result<Assignment, EvalError> {
    gate.validate_matching()?;
    check_points(truth, "truth", None)?;
    check_points(detections, "detection", None)?;
    let pairs = gated_matching(truth.len(), detections.len(), |i, j| {
        let d = distance(truth[i], detections[j]);
        gate.allows(d).then_some(d)
    })?;
    Ok(assignment_from_pairs(
        truth.len(),
        detections.len(),
        pairs
            .into_iter()
            .map(|(i, j)| Match {
                truth: i,
                detection: j,
                distance: distance(truth[i], detections[j]),
            })
            .collect(),
    ))
}

/// Gated assignment on any cost: `cost(i, j)` is `Some(c)` (finite, `≥ 0`) for
/// an allowed pair of row `i` and column `j`, `None` for a forbidden one.
/// Among the matchings of allowed pairs only, the one with the most pairs is
/// chosen, then the one with the smallest total cost (as [`assign`], which is
/// this with Euclidean distance and a gate). Returns `(row, column)` pairs
/// sorted by row.
///
/// # Errors
///
/// [`EvalError::NonFinite`] or [`EvalError::InvalidParameter`] on a cost that is
/// not finite or is negative.
///
/// # Examples
///
/// ```
/// use cogrid_eval::assign_costs;
/// // Two tracks, two measurements; the cross pairs are cheaper in sum.
/// let c = [[1.0, 0.5], [0.4, 3.0]];
/// let pairs = assign_costs(2, 2, |i, j| Some(c[i][j])).unwrap();
/// assert_eq!(pairs, vec![(0, 1), (1, 0)]);
/// // Forbidding (0, 1): the most pairs come first, so (0, 0) and (1, 1), dearer in sum.
/// let pairs = assign_costs(2, 2, |i, j| ((i, j) != (0, 1)).then_some(c[i][j])).unwrap();
/// assert_eq!(pairs, vec![(0, 0), (1, 1)]);
/// ```
pub fn assign_costs(
    rows: usize,
    cols: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
) -> Result<Vec<(usize, usize)>, EvalError> {
    for i in 0..rows {
        for j in 0..cols {
            if let Some(c) = cost(i, j) {
                if !(c.is_finite() && c >= 0.0) {
                    return Err(EvalError::param(
                        "cost",
                        format!("cost({i}, {j}) = {c} (must be finite and ≥ 0)"),
                    ));
                }
            }
        }
    }
    gated_matching(rows, cols, cost)
}

pub(crate) fn assignment_from_pairs(
    n_truth: usize,
    n_det: usize,
    mut matches: Vec<Match>,
) -> Assignment {
    matches.sort_by_key(|m| m.truth);
    let mut t_used = vec![false; n_truth];
    let mut d_used = vec![false; n_det];
    for m in &matches {
        t_used[m.truth] = true;
        d_used[m.detection] = true;
    }
    Assignment {
        matches,
        unmatched_truth: (0..n_truth).filter(|&i| !t_used[i]).collect(),
        unmatched_detections: (0..n_det).filter(|&j| !d_used[j]).collect(),
    }
}

fn find(parent: &mut [usize], mut x: usize) -> usize {
    while parent[x] != x {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    x
}

/// Connected components of the bipartite graph `rows + cols` with the given edges:
/// for each component with at least one edge, its rows and its columns (increasing).
fn components(
    nr: usize,
    nc: usize,
    edges: &[(usize, usize, f64)],
) -> Vec<(Vec<usize>, Vec<usize>)> {
    let mut parent: Vec<usize> = (0..nr + nc).collect();
    for &(i, j, _) in edges {
        let (a, b) = (find(&mut parent, i), find(&mut parent, nr + j));
        if a != b {
            parent[a.max(b)] = a.min(b);
        }
    }
    let mut index = vec![usize::MAX; nr + nc];
    let mut out: Vec<(Vec<usize>, Vec<usize>)> = Vec::new();
    let mut touched = vec![false; nr + nc];
    for &(i, j, _) in edges {
        touched[i] = true;
        touched[nr + j] = true;
    }
    for (v, _) in touched.iter().enumerate().filter(|(_, &t)| t) {
        let root = find(&mut parent, v);
        if index[root] == usize::MAX {
            index[root] = out.len();
            out.push((Vec::new(), Vec::new()));
        }
        let c = &mut out[index[root]];
        if v < nr {
            c.0.push(v);
        } else {
            c.1.push(v - nr);
        }
    }
    out
}

fn lsap_solve(
    nr: usize,
    nc: usize,
    cost: &Vec<f64>,
    maximize: bool,
) -> Result<(Vec<usize>, Vec<usize>), EvalError> {
    lsap::solve(nr, nc, cost, maximize).map_err(|e| {
        EvalError::param(
            "cost matrix",
            format!("assignment solver failed ({e:?}) on a {nr}×{nc} matrix"),
        )
    })
}

/// Maximum-cardinality, then minimum-cost matching over allowed pairs.
///
/// `cost(i, j)` is `Some(c)` (finite, `≥ 0`) for an allowed pair, `None` for a
/// forbidden one. Returns `(row, col)` pairs sorted by row.
pub(crate) fn gated_matching(
    nr: usize,
    nc: usize,
    cost: impl Fn(usize, usize) -> Option<f64>,
) -> Result<Vec<(usize, usize)>, EvalError> {
    let mut edges = Vec::new();
    for i in 0..nr {
        for j in 0..nc {
            if let Some(c) = cost(i, j) {
                edges.push((i, j, c));
            }
        }
    }
    let mut out = Vec::new();
    if edges.is_empty() {
        return Ok(out);
    }
    // dense lookup of allowed costs for the components' sub-matrices
    let mut dense = vec![f64::NAN; nr * nc];
    for &(i, j, c) in &edges {
        dense[i * nc + j] = c;
    }
    for (rows, cols) in components(nr, nc, &edges) {
        if rows.len() == 1 && cols.len() == 1 {
            out.push((rows[0], cols[0]));
            continue;
        }
        let (sr, sc) = (rows.len(), cols.len());
        let mut dmax = 0.0f64;
        for &i in &rows {
            for &j in &cols {
                let c = dense[i * nc + j];
                if !c.is_nan() {
                    dmax = dmax.max(c);
                }
            }
        }
        let big = sr.min(sc) as f64 * dmax + 1.0;
        let mut sub = Vec::with_capacity(sr * sc);
        for &i in &rows {
            for &j in &cols {
                let c = dense[i * nc + j];
                sub.push(if c.is_nan() { big } else { c });
            }
        }
        let (ri, ci) = lsap_solve(sr, sc, &sub, false)?;
        for (a, b) in ri.into_iter().zip(ci) {
            if !dense[rows[a] * nc + cols[b]].is_nan() {
                out.push((rows[a], cols[b]));
            }
        }
    }
    out.sort_unstable();
    Ok(out)
}

/// Maximum-weight matching (weights `≥ 0`; zero-weight pairs are never returned).
pub(crate) fn max_weight_matching(
    nr: usize,
    nc: usize,
    weight: impl Fn(usize, usize) -> f64,
) -> Result<Vec<(usize, usize)>, EvalError> {
    let mut edges = Vec::new();
    for i in 0..nr {
        for j in 0..nc {
            let w = weight(i, j);
            if w > 0.0 {
                edges.push((i, j, w));
            }
        }
    }
    let mut out = Vec::new();
    if edges.is_empty() {
        return Ok(out);
    }
    let mut dense = vec![0.0; nr * nc];
    for &(i, j, w) in &edges {
        dense[i * nc + j] = w;
    }
    for (rows, cols) in components(nr, nc, &edges) {
        if rows.len() == 1 && cols.len() == 1 {
            out.push((rows[0], cols[0]));
            continue;
        }
        let sub: Vec<f64> = rows
            .iter()
            .flat_map(|&i| cols.iter().map(move |&j| (i, j)))
            .map(|(i, j)| dense[i * nc + j])
            .collect();
        let (ri, ci) = lsap_solve(rows.len(), cols.len(), &sub, true)?;
        for (a, b) in ri.into_iter().zip(ci) {
            if dense[rows[a] * nc + cols[b]] > 0.0 {
                out.push((rows[a], cols[b]));
            }
        }
    }
    out.sort_unstable();
    Ok(out)
}
