//! The rule that fuses the sources of one frame: conjunctive, except that a
//! hit outweighs another source's free space (as it does within one scan).
//!
//! Why: a source's free-space ray is a 2-D projection; a beam that clears a
//! car's roof (a roadside unit on a pole sees over cars) marks the car's cells
//! free, while another source hits the car's side. The plain conjunctive rule
//! turns that into conflict (∅), and the map-priority fusion then gives the
//! map's P: the car vanishes from the final grid. A hit is positive evidence
//! of something at the beam's height; a pass-through only says the beam's own
//! height was clear. So each conflicting product m₁(F)·m₂(B) with B ⊆ O goes
//! to B. Every other conflict (I against M, say) stays on ∅.

use super::{reference, Rule};
use crate::{FocalSet, Mass, MassError};

/// Conjunctive fusion where occupied evidence wins over free evidence.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::{HitPriority, Rule}, FocalSet};
/// assert_eq!(HitPriority.combine_categorical(FocalSet::F, FocalSet::M), Ok(FocalSet::M));
/// assert_eq!(HitPriority.combine_categorical(FocalSet::O, FocalSet::P), Ok(FocalSet::D));
/// assert_eq!(HitPriority.combine_categorical(FocalSet::I, FocalSet::M), Ok(FocalSet::EMPTY));
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct HitPriority;

#[inline]
fn target(a: FocalSet, b: FocalSet) -> FocalSet {
    let z = a & b;
    if !z.is_empty() {
        return z;
    }
    let occupied = |s: FocalSet| !s.is_empty() && s.is_subset_of(FocalSet::O);
    if a == FocalSet::F && occupied(b) {
        b
    } else if b == FocalSet::F && occupied(a) {
        a
    } else {
        FocalSet::EMPTY
    }
}

impl Rule for HitPriority {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        Ok(reference::double_sum(a, b, target))
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        Ok(target(a, b))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::Conjunctive;

    #[test]
    fn agrees_with_conjunctive_off_the_free_occupied_conflicts() {
        for a in FocalSet::subsets() {
            for b in FocalSet::subsets() {
                let h = HitPriority.combine_categorical(a, b).unwrap();
                assert_eq!(
                    h,
                    HitPriority.combine_categorical(b, a).unwrap(),
                    "commutative"
                );
                let c = Conjunctive.combine_categorical(a, b).unwrap();
                let free_vs_hit =
                    (a == FocalSet::F && b.is_subset_of(FocalSet::O) && !b.is_empty())
                        || (b == FocalSet::F && a.is_subset_of(FocalSet::O) && !a.is_empty());
                if free_vs_hit {
                    assert_eq!(h, if a == FocalSet::F { b } else { a });
                } else {
                    assert_eq!(h, c, "{a} ⊕ {b}");
                }
            }
        }
    }

    #[test]
    fn dense_matches_categorical_on_categorical_masses() {
        for a in FocalSet::subsets() {
            for b in FocalSet::subsets() {
                let m = HitPriority
                    .combine(&Mass::categorical(a), &Mass::categorical(b))
                    .unwrap();
                assert_eq!(
                    m.as_categorical(),
                    Some(HitPriority.combine_categorical(a, b).unwrap())
                );
            }
        }
    }
}
