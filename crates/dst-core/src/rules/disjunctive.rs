//! The disjunctive rule: m₁₂(A) = Σ_{B∪C=A} m₁(B)·m₂(C).
//!
//! Computed as b₁₂ = b₁·b₂ on implicabilities (subset zeta), then back with the
//! subset Möbius transform; the dual of the conjunctive kernel.

use super::Rule;
use crate::{mobius, FocalSet, Mass, MassError};

/// The disjunctive rule (at least one source is right). Its neutral element is
/// m(∅) = 1; the vacuous mass absorbs everything.
///
/// ```
/// use cogrid_dst_core::{rules::{Disjunctive, Rule}, FocalSet, Mass};
/// let m = Disjunctive.combine(&Mass::categorical(FocalSet::F), &Mass::categorical(FocalSet::D)).unwrap();
/// assert_eq!(m.as_categorical(), Some(FocalSet::P));
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Disjunctive;

impl Rule for Disjunctive {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        Ok(disjunctive(a, b))
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        Ok(a | b)
    }
    fn combine_categorical_slice(
        &self,
        a: &[FocalSet],
        b: &[FocalSet],
        out: &mut [FocalSet],
    ) -> Result<(), MassError> {
        super::categorical::disjunctive_slice(a, b, out)
    }
    fn neutral(&self) -> Mass {
        Mass::categorical(FocalSet::EMPTY)
    }
}

/// Fast disjunctive combination (see [`Disjunctive`]); agrees with
/// [`super::reference::disjunctive`] within [`super::COMBINATION_TOLERANCE`].
#[inline]
pub fn disjunctive(a: &Mass, b: &Mass) -> Mass {
    mobius::disjunctive_mass(a, b)
}
