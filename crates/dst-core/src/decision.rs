//! Decisions on masses (mass → set), the one home of every decision rule:
//!
//! | function | what it decides | ties |
//! |---|---|---|
//! | [`mostly`], [`mostly_with`] | "mostly X": Bel(X) above a threshold (the background map's categories) | — |
//! | [`label`] | the label of a grid cell: a categorical mass keeps its set; else ∅ if the conflict outweighs every atom's pignistic mass, else the most probable atoms | united (the mass's own imprecision is kept) |
//! | [`most_probable_atom`] | the one atom of highest pignistic probability | first of F, I, S, D |
//!
//! Grids apply [`label`] cell by cell (`cogrid_grid::decision::decisions`).

use crate::{pignistic, pignistic_unnormalised, FocalSet, Mass, MassError};

/// Two atoms' pignistic masses closer than this tie in [`label`].
pub const DECISION_TIE: f32 = 1e-6;

/// Default threshold of [`mostly`]: a mass is "mostly X" when Bel(X) > 0.5.
pub const MOSTLY_THRESHOLD: f32 = 0.5;

/// Belief Bel(A) = Σ_{∅ ≠ B ⊆ A} m(B).
pub fn belief(m: &Mass, a: FocalSet) -> f32 {
    FocalSet::subsets()
        .filter(|b| !b.is_empty() && b.is_subset_of(a))
        .map(|b| m.get(b))
        .sum()
}

/// `true` if Bel(A) > [`MOSTLY_THRESHOLD`] (strictly): more than half the
/// mass commits to A. With the threshold at one half, at most one of two
/// disjoint sets can be "mostly" at a time.
///
/// ```
/// use cogrid_dst_core::{decision::mostly, FocalSet, Mass};
/// let m = Mass::simple_support(FocalSet::I, 0.8).unwrap();
/// assert!(mostly(&m, FocalSet::O));
/// assert!(!mostly(&m, FocalSet::F));
/// assert!(!mostly(&Mass::simple_support(FocalSet::I, 0.5).unwrap(), FocalSet::I)); // strict
/// ```
pub fn mostly(m: &Mass, a: FocalSet) -> bool {
    mostly_with(m, a, MOSTLY_THRESHOLD)
}

/// `true` if Bel(A) > `threshold`.
pub fn mostly_with(m: &Mass, a: FocalSet, threshold: f32) -> bool {
    belief(m, a) > threshold
}

/// The atom of highest pignistic probability (ties: first of F, I, S, D).
///
/// # Errors
///
/// [`MassError::TotalConflict`] if m(∅) = 1 (see [`crate::pignistic()`]).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{decision::most_probable_atom, FocalSet, Mass};
/// let m = Mass::from_pairs([(FocalSet::M, 0.5), (FocalSet::D, 0.25), (FocalSet::F, 0.25)]).unwrap();
/// assert_eq!(most_probable_atom(&m), Ok(FocalSet::D)); // D: 0.25 + 0.5/2
/// ```
pub fn most_probable_atom(m: &Mass) -> Result<FocalSet, MassError> {
    Ok(pignistic(m)?.argmax())
}

/// Old name of [`most_probable_atom`].
///
/// # Errors
///
/// As [`most_probable_atom`].
#[deprecated(
    since = "0.1.1",
    note = "renamed `most_probable_atom` (one atom, ties → first)"
)]
pub fn argmax_pignistic(m: &Mass) -> Result<FocalSet, MassError> {
    most_probable_atom(m)
}

/// The label of a mass, as grids show and count it:
///
/// 1. a categorical mass (all mass on one set `A`, within
///    [`MASS_TOLERANCE`](crate::MASS_TOLERANCE)) is labelled `A` — so binary
///    masses keep their set, compound ones (O, M, P, Θ, ∅) included;
/// 2. otherwise, with the unnormalised pignistic mass of each atom
///    `b(x) = Σ_{A ∋ x} m(A)/|A|` ([`pignistic_unnormalised`]), the label is ∅
///    (conflict) if `m(∅)` exceeds every `b(x)`, else the union of the atoms
///    whose `b(x)` is within [`DECISION_TIE`] of the largest. Ties keep the
///    mass's own imprecision: `m(O) = 0.7, m(Θ) = 0.3` is labelled O (I, S, D
///    tie), the vacuous mass Θ.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{decision::label, FocalSet, Mass};
/// assert_eq!(label(&Mass::categorical(FocalSet::P)), FocalSet::P);
/// let m = Mass::from_pairs([(FocalSet::F, 0.6), (FocalSet::O, 0.4)]).unwrap();
/// assert_eq!(label(&m), FocalSet::F);
/// assert_eq!(label(&Mass::simple_support(FocalSet::O, 0.7).unwrap()), FocalSet::O);
/// ```
pub fn label(m: &Mass) -> FocalSet {
    if let Some(a) = m.as_categorical() {
        return a;
    }
    let b = pignistic_unnormalised(m);
    let best = b.iter().copied().fold(f32::NEG_INFINITY, f32::max);
    if m.conflict() > best {
        return FocalSet::EMPTY;
    }
    FocalSet::ATOMS
        .iter()
        .zip(b)
        .filter(|(_, v)| best - v <= DECISION_TIE)
        .fold(FocalSet::EMPTY, |acc, (a, _)| acc | *a)
}
