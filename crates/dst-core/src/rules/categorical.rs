//! Binary (categorical) masses, one byte per cell: exact kernels on focal sets.
//!
//! A categorical mass puts all its mass on one set, so combining two of them
//! is a set operation on their bytes: the conjunctive rule is a bitwise AND.
//! The slice kernels below are plain loops that the compiler vectorises (32 or
//! 64 cells per instruction); grids of [`FocalSet`] combine at memory speed.
//!
//! ```
//! use cogrid_dst_core::{rules::categorical, FocalSet};
//! let obs = [FocalSet::O, FocalSet::F, FocalSet::THETA];
//! let map = [FocalSet::P, FocalSet::P, FocalSet::I];
//! let mut out = [FocalSet::EMPTY; 3];
//! categorical::conjunctive_slice(&obs, &map, &mut out).unwrap();
//! assert_eq!(out, [FocalSet::D, FocalSet::F, FocalSet::I]);
//! ```

use super::map_priority::map_priority_target;
use super::{check_lengths, Rule};
use crate::{FocalSet, MassError};

/// `out[i] = a[i] ∩ b[i]`: conjunctive combination of binary masses.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
pub fn conjunctive_slice(
    a: &[FocalSet],
    b: &[FocalSet],
    out: &mut [FocalSet],
) -> Result<(), MassError> {
    check_lengths(a.len(), b.len(), out.len())?;
    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
        *o = x & y;
    }
    Ok(())
}

/// `acc[i] = acc[i] ∩ b[i]`: fuse one more binary grid into an accumulator.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
pub fn conjunctive_assign(acc: &mut [FocalSet], b: &[FocalSet]) -> Result<(), MassError> {
    check_lengths(acc.len(), b.len(), acc.len())?;
    for (o, &y) in acc.iter_mut().zip(b) {
        *o &= y;
    }
    Ok(())
}

/// `out[i] = a[i] ∪ b[i]`: disjunctive combination of binary masses.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
pub fn disjunctive_slice(
    a: &[FocalSet],
    b: &[FocalSet],
    out: &mut [FocalSet],
) -> Result<(), MassError> {
    check_lengths(a.len(), b.len(), out.len())?;
    for ((o, &x), &y) in out.iter_mut().zip(a).zip(b) {
        *o = x | y;
    }
    Ok(())
}

/// `out[i]` = map-priority combination of the map's `map[i]` with the
/// observation `obs[i]`: `map[i] ∩ obs[i]`, or `map[i]` where they are disjoint.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::categorical, FocalSet};
/// let map = [FocalSet::P, FocalSet::I, FocalSet::THETA];
/// let obs = [FocalSet::O, FocalSet::F, FocalSet::F];
/// let mut out = [FocalSet::EMPTY; 3];
/// categorical::map_priority_slice(&map, &obs, &mut out).unwrap();
/// assert_eq!(out, [FocalSet::D, FocalSet::I, FocalSet::F]);
/// ```
pub fn map_priority_slice(
    map: &[FocalSet],
    obs: &[FocalSet],
    out: &mut [FocalSet],
) -> Result<(), MassError> {
    check_lengths(map.len(), obs.len(), out.len())?;
    for ((o, &x), &y) in out.iter_mut().zip(map).zip(obs) {
        *o = map_priority_target(x, y);
    }
    Ok(())
}

/// `out[i] = rule.combine_categorical(a[i], b[i])` for any rule: the rule's
/// [`Rule::combine_categorical_slice`] (its byte kernel where it has one).
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if lengths differ; the rule's first error
/// otherwise (e.g. [`MassError::TotalConflict`] for Dempster on disjoint sets).
pub fn combine_slice<R: Rule + ?Sized>(
    rule: &R,
    a: &[FocalSet],
    b: &[FocalSet],
    out: &mut [FocalSet],
) -> Result<(), MassError> {
    rule.combine_categorical_slice(a, b, out)
}
