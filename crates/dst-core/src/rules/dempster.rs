//! Dempster's rule: the conjunctive rule normalised by 1 − K.

use super::{conjunctive, reference, Rule};
use crate::{FocalSet, Mass, MassError};

/// Below this non-conflicting mass 1 − K, [`dempster`] recomputes the
/// conjunctive part with the exact double sum, so that dividing by a small
/// 1 − K does not magnify the fast kernel's rounding noise.
pub const DEMPSTER_EXACT_BELOW: f32 = 1e-2;

/// Dempster's rule of combination: m(A) = m₁∩₂(A) / (1 − K) for A ≠ ∅, m(∅) = 0.
///
/// Total conflict (every product lands on ∅) is [`MassError::TotalConflict`].
///
/// ```
/// use cogrid_dst_core::{rules::{Dempster, Rule}, FocalSet, Mass, MassError};
/// let a = Mass::simple_support(FocalSet::O, 0.5).unwrap();
/// let b = Mass::categorical(FocalSet::F);
/// let m = Dempster.combine(&a, &b).unwrap();
/// assert_eq!(m.as_categorical(), Some(FocalSet::F));
/// assert_eq!(
///     Dempster.combine(&Mass::categorical(FocalSet::I), &b),
///     Err(MassError::TotalConflict)
/// );
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Dempster;

impl Rule for Dempster {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        dempster(a, b)
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        let z = a & b;
        if z.is_empty() {
            Err(MassError::TotalConflict)
        } else {
            Ok(z)
        }
    }
}

/// Dempster's rule (see [`Dempster`]). The divisor is the computed
/// non-conflicting mass Σ_{A≠∅} m₁∩₂(A), so the result sums to 1 up to rounding.
///
/// # Errors
///
/// [`MassError::TotalConflict`] if the masses are totally conflicting (no
/// non-conflicting mass is left to normalise by).
pub fn dempster(a: &Mass, b: &Mass) -> Result<Mass, MassError> {
    let mut m = *conjunctive(a, b).as_array();
    let mut rest = sum_non_empty(&m);
    if rest < DEMPSTER_EXACT_BELOW {
        m = *reference::conjunctive(a, b).as_array();
        rest = sum_non_empty(&m);
        if rest <= 0.0 {
            return Err(MassError::TotalConflict);
        }
    }
    let inv = 1.0 / rest;
    let mut out = [0.0f32; 16];
    for i in 0..16 {
        out[i] = if i == 0 { 0.0 } else { m[i] * inv };
    }
    Ok(Mass::from_array_unchecked(out))
}

/// Σ_{A≠∅} m(A) as a fixed pairwise tree (vectorises; a sequential f32 sum
/// is one long dependency chain).
#[inline(always)]
fn sum_non_empty(m: &[f32; 16]) -> f32 {
    let mut v = *m;
    v[0] = 0.0;
    let mut w = 8;
    while w > 0 {
        for i in 0..w {
            v[i] += v[i + w];
        }
        w /= 2;
    }
    v[0]
}
