//! Folding a sequence of masses with any rule.

use super::Rule;
use crate::{Mass, MassError};

/// Left fold of `masses` with `rule`: ((m₁ ⊕ m₂) ⊕ m₃) ⊕ …
///
/// One mass is returned as is (not combined with a neutral element, which for
/// the fast rules would add rounding); no mass gives [`Rule::neutral`]. The
/// first error stops the fold. For rules that are not associative (Yager,
/// Dubois–Prade, map priority) the order matters. For the conjunctive rule,
/// [`super::conjunctive_fold`] is faster and more accurate.
///
/// # Errors
///
/// The first error of `rule` (e.g. [`MassError::TotalConflict`] for Dempster's).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::{fold, Conjunctive, Dempster}, FocalSet, Mass};
/// let ms = [Mass::categorical(FocalSet::O), Mass::categorical(FocalSet::P)];
/// assert_eq!(fold(&Conjunctive, &ms).unwrap(), Mass::categorical(FocalSet::D));
/// assert_eq!(fold(&Conjunctive, &[]).unwrap(), Mass::vacuous());
/// assert!(fold(&Dempster, &[Mass::categorical(FocalSet::F), Mass::categorical(FocalSet::I)]).is_err());
/// ```
pub fn fold<'a, R, I>(rule: &R, masses: I) -> Result<Mass, MassError>
where
    R: Rule + ?Sized,
    I: IntoIterator<Item = &'a Mass>,
{
    let mut it = masses.into_iter();
    match it.next() {
        None => Ok(rule.neutral()),
        Some(first) => it.try_fold(*first, |acc, m| rule.combine(&acc, m)),
    }
}

/// Left fold starting from `init`: ((init ⊕ m₁) ⊕ m₂) ⊕ …
///
/// # Errors
///
/// The first error of `rule`, as [`fold`].
pub fn fold_from<'a, R, I>(rule: &R, init: Mass, masses: I) -> Result<Mass, MassError>
where
    R: Rule + ?Sized,
    I: IntoIterator<Item = &'a Mass>,
{
    masses
        .into_iter()
        .try_fold(init, |acc, m| rule.combine(&acc, m))
}
