//! Combination rules, behind one trait so grids can fuse with any of them.
//!
//! | rule            | struct          | fast function        | conflict K = Σ_{B∩C=∅} m₁(B)m₂(C) goes to |
//! |-----------------|-----------------|----------------------|--------------------------------------------|
//! | conjunctive     | [`Conjunctive`] | [`conjunctive`]      | ∅ (kept, unnormalised)                     |
//! | Dempster        | [`Dempster`]    | [`dempster`]         | nowhere: the rest is scaled by 1/(1 − K)   |
//! | disjunctive     | [`Disjunctive`] | [`disjunctive`]      | (products go to B ∪ C)                     |
//! | Yager           | [`Yager`]       | [`yager`]            | Θ                                          |
//! | Dubois–Prade    | [`DuboisPrade`] | [`dubois_prade`]     | B ∪ C, pair by pair                        |
//! | map priority    | [`MapPriority`] | [`map_priority`]     | B, the first (map) argument's set          |
//! | hit priority    | [`HitPriority`] | (double sum)         | an occupied set beating F; other conflict ∅ |
//!
//! The fast functions compute in the commonality (conjunctive) or implicability
//! (disjunctive) domain with the butterfly kernels of [`crate::mobius`]; they
//! agree with the textbook double sums of [`reference`](mod@reference) within
//! [`COMBINATION_TOLERANCE`]. Binary (categorical) masses have exact byte
//! kernels in [`categorical`]; [`one_set`] has kernels for a dense mass combined
//! with a categorical first argument (a map cell, a binary observation).
//!
//! Every rule has batch methods ([`Rule::combine_slice`],
//! [`Rule::combine_categorical_slice`], ...) whose defaults are the per-cell
//! loop and which the rules with a fast kernel override; grids call them once
//! per row, so a `&dyn Rule` runs the fast kernels too.
//!
//! ```
//! use cogrid_dst_core::{rules::{self, Conjunctive, Rule}, FocalSet, Mass};
//! let m = Conjunctive.combine(&Mass::categorical(FocalSet::O), &Mass::categorical(FocalSet::P)).unwrap();
//! assert_eq!(m.as_categorical(), Some(FocalSet::D));
//! assert_eq!(Conjunctive.combine_categorical(FocalSet::O, FocalSet::P), Ok(FocalSet::D));
//! assert_eq!(rules::conjunctive(&Mass::categorical(FocalSet::O), &Mass::vacuous()), Mass::categorical(FocalSet::O));
//! ```

pub mod categorical;
mod conjunctive;
mod dempster;
mod disjunctive;
mod dubois_prade;
mod fold;
mod hit_priority;
mod map_priority;
pub mod one_set;
pub mod reference;
mod yager;

/// Alias of [`categorical::conjunctive_slice`]: AND of binary masses, byte per cell.
pub use categorical::conjunctive_slice as conjunctive_categorical_slice;
pub use conjunctive::{
    conflict, conjunctive, conjunctive_assign, conjunctive_fold, conjunctive_portable,
    conjunctive_slice, Conjunctive,
};
pub use dempster::{dempster, Dempster, DEMPSTER_EXACT_BELOW};
pub use disjunctive::{disjunctive, Disjunctive};
pub use dubois_prade::{dubois_prade, DuboisPrade};
pub use fold::{fold, fold_from};
pub use hit_priority::HitPriority;
pub use map_priority::{map_priority, MapPriority};
pub use yager::{yager, Yager};

use crate::{FocalSet, Mass, MassError};

/// Largest absolute difference, per focal set, between a fast rule and its
/// textbook double sum on valid masses (f32 rounding of the 16-term
/// alternating Möbius sums; measured worst cases in the tests are a few 1e-7).
pub const COMBINATION_TOLERANCE: f32 = 2e-6;

/// A combination rule on masses of Θ, and on binary (categorical) masses.
///
/// Only masses on Θ ([`Mass`]) can be combined; a map-frame [`crate::MapMass`]
/// must be refined first, so the two frames cannot be mixed by accident:
///
/// ```compile_fail
/// use cogrid_dst_core::{rules::{Conjunctive, Rule}, MapMass, MapSet, Mass};
/// let map = MapMass::categorical(MapSet::P);
/// let _ = Conjunctive.combine(&map, &Mass::vacuous()); // error: expected `&Mass`
/// ```
pub trait Rule: Send + Sync {
    /// Combines two dense masses.
    ///
    /// # Errors
    ///
    /// Whatever the rule rejects: [`MassError::TotalConflict`] for a normalised
    /// rule on totally conflicting masses; the unnormalised rules never fail.
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError>;
    /// Combines two categorical masses (all mass on one set each); the result is categorical.
    ///
    /// # Errors
    ///
    /// As [`Rule::combine`].
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError>;
    /// The result of combining no mass at all, returned by [`fold`] on an empty
    /// sequence: the vacuous mass unless overridden ([`Disjunctive`] returns
    /// m(∅) = 1). It is the rule's neutral element on the right; for Yager and
    /// Dubois–Prade only on masses with m(∅) = 0 (they move an input's own
    /// conflict to Θ), for Dempster up to normalisation.
    fn neutral(&self) -> Mass {
        Mass::vacuous()
    }

    /// Batch combination of dense masses: `out[i] = combine(a[i], b[i])`.
    ///
    /// The default is the per-cell loop over [`Rule::combine`]; rules with a
    /// faster kernel override it ([`Conjunctive`]: one AVX2/SSE2 dispatch for
    /// the whole slice). A default body is compiled once per implementing
    /// type, so even through a `&dyn Rule` only this call is virtual, not the
    /// per-cell ones. Grids call it once per row.
    ///
    /// # Errors
    ///
    /// [`MassError::LengthMismatch`] if the lengths differ; otherwise the first
    /// error of the rule (then `out` may be partly written).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::{rules::{Conjunctive, Rule}, FocalSet, Mass};
    /// let rule: &dyn Rule = &Conjunctive;
    /// let mut out = [Mass::vacuous(); 2];
    /// rule.combine_slice(&[Mass::categorical(FocalSet::O); 2], &[Mass::categorical(FocalSet::P); 2], &mut out).unwrap();
    /// assert_eq!(out, [Mass::categorical(FocalSet::D); 2]);
    /// ```
    fn combine_slice(&self, a: &[Mass], b: &[Mass], out: &mut [Mass]) -> Result<(), MassError> {
        check_lengths(a.len(), b.len(), out.len())?;
        for ((o, x), y) in out.iter_mut().zip(a).zip(b) {
            *o = self.combine(x, y)?;
        }
        Ok(())
    }

    /// In-place batch combination of dense masses: `acc[i] = combine(acc[i], b[i])`.
    ///
    /// Default: the per-cell loop; [`Conjunctive`] overrides it.
    ///
    /// # Errors
    ///
    /// As [`Rule::combine_slice`] (then `acc` may be partly updated).
    fn combine_assign(&self, acc: &mut [Mass], b: &[Mass]) -> Result<(), MassError> {
        check_lengths(acc.len(), b.len(), acc.len())?;
        for (x, y) in acc.iter_mut().zip(b) {
            *x = self.combine(x, y)?;
        }
        Ok(())
    }

    /// Batch combination of categorical masses, one [`FocalSet`] per cell:
    /// `out[i] = combine_categorical(a[i], b[i])`.
    ///
    /// Default: the per-cell loop (statically dispatched inside, see
    /// [`Rule::combine_slice`]); [`Conjunctive`], [`Disjunctive`] and
    /// [`MapPriority`] override it with the byte kernels of [`categorical`].
    ///
    /// # Errors
    ///
    /// [`MassError::LengthMismatch`] if the lengths differ; otherwise the first
    /// error of the rule, e.g. [`MassError::TotalConflict`] for [`Dempster`]
    /// on disjoint sets (then `out` may be partly written).
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::{rules::{MapPriority, Rule}, FocalSet};
    /// let rule: &dyn Rule = &MapPriority;
    /// let mut out = [FocalSet::EMPTY; 2];
    /// rule.combine_categorical_slice(&[FocalSet::P, FocalSet::I], &[FocalSet::O, FocalSet::F], &mut out).unwrap();
    /// assert_eq!(out, [FocalSet::D, FocalSet::I]);
    /// ```
    fn combine_categorical_slice(
        &self,
        a: &[FocalSet],
        b: &[FocalSet],
        out: &mut [FocalSet],
    ) -> Result<(), MassError> {
        check_lengths(a.len(), b.len(), out.len())?;
        for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
            *o = self.combine_categorical(x, y)?;
        }
        Ok(())
    }

    /// In-place batch combination of categorical masses:
    /// `acc[i] = combine_categorical(acc[i], b[i])`.
    ///
    /// Default: the per-cell loop; the rules with byte kernels override it.
    ///
    /// # Errors
    ///
    /// As [`Rule::combine_categorical_slice`] (then `acc` may be partly updated).
    fn combine_categorical_assign(
        &self,
        acc: &mut [FocalSet],
        b: &[FocalSet],
    ) -> Result<(), MassError> {
        check_lengths(acc.len(), b.len(), acc.len())?;
        for (x, &y) in acc.iter_mut().zip(b) {
            *x = self.combine_categorical(*x, y)?;
        }
        Ok(())
    }
}

/// Batch kernels need equal lengths: [`MassError::LengthMismatch`] otherwise.
pub(crate) fn check_lengths(a: usize, b: usize, out: usize) -> Result<(), MassError> {
    if a == b && b == out {
        Ok(())
    } else {
        Err(MassError::LengthMismatch { a, b, out })
    }
}
