//! Conditioning a mass on a set: what is believed once the truth is known to lie in B.

use crate::{FocalSet, Mass, MassError};

/// Dempster conditioning: m(A | B) = Σ_{C ∩ B = A} m(C) / Pl(B) for A ≠ ∅,
/// m(∅ | B) = 0. The same as Dempster's rule with the categorical mass on B.
///
/// # Errors
///
/// [`MassError::ZeroPlausibility`] if Pl(B) = 0 (nothing is compatible with B).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{condition, FocalSet, Mass};
/// let m = Mass::from_pairs([(FocalSet::O, 0.5), (FocalSet::F, 0.25), (FocalSet::I, 0.25)]).unwrap();
/// let on_p = condition(&m, FocalSet::P).unwrap(); // known to be passable
/// assert_eq!(on_p.get(FocalSet::D), 2.0 / 3.0);
/// assert_eq!(on_p.get(FocalSet::F), 1.0 / 3.0);
/// assert!(condition(&Mass::categorical(FocalSet::I), FocalSet::P).is_err());
/// ```
pub fn condition(m: &Mass, b: FocalSet) -> Result<Mass, MassError> {
    // The mass left off ∅ is Pl(B); normalising by it fails only when it is 0.
    condition_unnormalised(m, b)
        .normalised()
        .map_err(|_| MassError::ZeroPlausibility(b))
}

/// Unnormalised conditioning: m(A ‖ B) = Σ_{C ∩ B = A} m(C), the mass
/// incompatible with B kept on ∅ (the conjunctive rule with the categorical
/// mass on B). Exact: each value is a sum of input masses.
pub fn condition_unnormalised(m: &Mass, b: FocalSet) -> Mass {
    let v = m.as_array();
    let mut out = [0.0f32; 16];
    for (i, &x) in v.iter().enumerate() {
        out[i & b.index()] += x;
    }
    Mass::from_array_unchecked(out)
}
