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
//!
//! The fast functions compute in the commonality (conjunctive) or implicability
//! (disjunctive) domain with the butterfly kernels of [`crate::mobius`]; they
//! agree with the textbook double sums of [`reference`](mod@reference) within
//! [`COMBINATION_TOLERANCE`]. Binary (categorical) masses have exact byte
//! kernels in [`categorical`].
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
mod map_priority;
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
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError>;
    /// Combines two categorical masses (all mass on one set each); the result is categorical.
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError>;
    /// The result of combining no mass at all, returned by [`fold`] on an empty
    /// sequence: the vacuous mass unless overridden ([`Disjunctive`] returns
    /// m(∅) = 1). It is the rule's neutral element on the right; for Yager and
    /// Dubois–Prade only on masses with m(∅) = 0 (they move an input's own
    /// conflict to Θ), for Dempster up to normalisation.
    fn neutral(&self) -> Mass {
        Mass::vacuous()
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
