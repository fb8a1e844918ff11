//! Textbook double sums over focal sets: slow, exact up to one rounding per
//! product and sum, and the oracle the fast rules are tested and benchmarked
//! against.

use super::map_priority::map_priority_target;
use crate::{FocalSet, Mass, MassError};

/// The plain double sum: m(A) = Σ_{target(B,C)=A} a(B)·b(C) over the focal
/// elements (m > 0) of both masses.
///
/// ```
/// use cogrid_dst_core::{rules::reference, FocalSet, Mass};
/// let m = reference::double_sum(&Mass::categorical(FocalSet::O), &Mass::categorical(FocalSet::P), |b, c| b & c);
/// assert_eq!(m, Mass::categorical(FocalSet::D));
/// ```
pub fn double_sum(a: &Mass, b: &Mass, target: impl Fn(FocalSet, FocalSet) -> FocalSet) -> Mass {
    let mut out = [0.0f32; 16];
    for (x, va) in a.focal_elements() {
        for (y, vb) in b.focal_elements() {
            out[target(x, y).index()] += va * vb;
        }
    }
    Mass::from_array_unchecked(out)
}

/// The plain 256-term conjunctive double loop over all pairs of subsets (no
/// skipping of zeros): the speed reference of the benches.
pub fn conjunctive_double_loop(a: &Mass, b: &Mass) -> Mass {
    let (a, b) = (a.as_array(), b.as_array());
    let mut out = [0.0f32; 16];
    for (i, &va) in a.iter().enumerate() {
        for (j, &vb) in b.iter().enumerate() {
            out[i & j] += va * vb;
        }
    }
    Mass::from_array_unchecked(out)
}

/// Conjunctive rule as a double sum: target B ∩ C.
pub fn conjunctive(a: &Mass, b: &Mass) -> Mass {
    double_sum(a, b, |x, y| x & y)
}

/// Disjunctive rule as a double sum: target B ∪ C.
pub fn disjunctive(a: &Mass, b: &Mass) -> Mass {
    double_sum(a, b, |x, y| x | y)
}

/// Yager's rule as a double sum: target B ∩ C, or Θ if empty.
pub fn yager(a: &Mass, b: &Mass) -> Mass {
    double_sum(a, b, |x, y| {
        let z = x & y;
        if z.is_empty() {
            FocalSet::THETA
        } else {
            z
        }
    })
}

/// Dubois–Prade as a double sum: target B ∩ C, or B ∪ C if empty.
pub fn dubois_prade(a: &Mass, b: &Mass) -> Mass {
    double_sum(a, b, |x, y| {
        let z = x & y;
        if z.is_empty() {
            x | y
        } else {
            z
        }
    })
}

/// Map priority as a double sum: target B ∩ C, or B (the map's set) if empty.
pub fn map_priority(a: &Mass, b: &Mass) -> Mass {
    double_sum(a, b, map_priority_target)
}

/// Dempster's rule as a double sum, normalised by the non-conflicting mass
/// ([`Mass::normalised`]); [`MassError::TotalConflict`] if it is zero.
///
/// # Errors
///
/// [`MassError::TotalConflict`] if the non-conflicting mass is zero.
pub fn dempster(a: &Mass, b: &Mass) -> Result<Mass, MassError> {
    conjunctive(a, b).normalised()
}
