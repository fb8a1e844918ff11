//! The unnormalised conjunctive rule: m₁₂(A) = Σ_{B∩C=A} m₁(B)·m₂(C), conflict on ∅.
//!
//! Computed as q₁₂ = q₁·q₂ in the commonality domain (q = superset zeta of m),
//! then back with the superset Möbius transform: 4 + 4 + 4 butterfly stages and
//! 16 products instead of 256 products and scatters. Results below zero by
//! rounding noise are clamped to 0; see [`super::COMBINATION_TOLERANCE`].

use super::{check_lengths, Rule};
use crate::{mobius, FocalSet, Mass, MassError};

/// The unnormalised conjunctive rule (conflict stays on ∅).
///
/// ```
/// use cogrid_dst_core::{rules::{Conjunctive, Rule}, FocalSet, Mass};
/// let a = Mass::simple_support(FocalSet::O, 0.8).unwrap();
/// let b = Mass::simple_support(FocalSet::F, 0.5).unwrap();
/// let m = Conjunctive.combine(&a, &b).unwrap();
/// assert!((m.conflict() - 0.4).abs() < 1e-6); // O ∩ F = ∅
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct Conjunctive;

impl Rule for Conjunctive {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        Ok(conjunctive(a, b))
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        Ok(a & b)
    }
    fn combine_slice(&self, a: &[Mass], b: &[Mass], out: &mut [Mass]) -> Result<(), MassError> {
        conjunctive_slice(a, b, out)
    }
    fn combine_assign(&self, acc: &mut [Mass], b: &[Mass]) -> Result<(), MassError> {
        conjunctive_assign(acc, b)
    }
    fn combine_categorical_slice(
        &self,
        a: &[FocalSet],
        b: &[FocalSet],
        out: &mut [FocalSet],
    ) -> Result<(), MassError> {
        super::categorical::conjunctive_slice(a, b, out)
    }
    fn combine_categorical_assign(
        &self,
        acc: &mut [FocalSet],
        b: &[FocalSet],
    ) -> Result<(), MassError> {
        super::categorical::conjunctive_assign(acc, b)
    }
}

/// Fast conjunctive combination of two dense masses (the hot path of grid fusion).
///
/// Agrees with the double sum [`super::reference::conjunctive`] within
/// [`super::COMBINATION_TOLERANCE`] per focal set; exact whenever no
/// intermediate sum rounds, e.g. on categorical masses (O ∩ P = D exactly) and
/// simple supports with short binary fractions (0.5, 0.25, ...).
///
/// ```
/// use cogrid_dst_core::{rules, FocalSet, Mass};
/// let m = rules::conjunctive(&Mass::categorical(FocalSet::O), &Mass::categorical(FocalSet::P));
/// assert_eq!(m, Mass::categorical(FocalSet::D));
/// ```
#[inline]
pub fn conjunctive(a: &Mass, b: &Mass) -> Mass {
    mobius::conjunctive_mass(a, b)
}

/// The portable conjunctive kernel (plain Rust, no `std::arch`, no run-time
/// dispatch): bit-identical to [`conjunctive`], which uses AVX2 or SSE2 kernels.
/// Exposed so its speed can be measured and its results compared.
#[inline]
pub fn conjunctive_portable(a: &Mass, b: &Mass) -> Mass {
    Mass::from_array_unchecked(mobius::portable::conjunctive(a.as_array(), b.as_array()))
}

/// Batch conjunctive combination: `out[i] = a[i] ∩ b[i]` (one AVX2 dispatch for
/// the whole slice). Errors with [`MassError::LengthMismatch`] if lengths differ.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules, FocalSet, Mass};
/// let a = [Mass::categorical(FocalSet::O); 4];
/// let b = [Mass::categorical(FocalSet::P); 4];
/// let mut out = [Mass::vacuous(); 4];
/// rules::conjunctive_slice(&a, &b, &mut out).unwrap();
/// assert!(out.iter().all(|m| m.as_categorical() == Some(FocalSet::D)));
/// ```
pub fn conjunctive_slice(a: &[Mass], b: &[Mass], out: &mut [Mass]) -> Result<(), MassError> {
    check_lengths(a.len(), b.len(), out.len())?;
    mobius::conjunctive_slice(a, b, out);
    Ok(())
}

/// In-place batch conjunctive combination: `acc[i] = acc[i] ∩ b[i]`.
///
/// # Errors
///
/// [`MassError::LengthMismatch`] if the slices' lengths differ.
pub fn conjunctive_assign(acc: &mut [Mass], b: &[Mass]) -> Result<(), MassError> {
    check_lengths(acc.len(), b.len(), acc.len())?;
    mobius::conjunctive_assign(acc, b);
    Ok(())
}

/// Conjunctive combination of many masses at once: the product of all their
/// commonalities, transformed back once (more accurate and faster than
/// combining pairwise). No mass gives the vacuous mass.
///
/// ```
/// use cogrid_dst_core::{rules, FocalSet, Mass};
/// let ms = [Mass::categorical(FocalSet::O), Mass::categorical(FocalSet::P), Mass::vacuous()];
/// assert_eq!(rules::conjunctive_fold(&ms), Mass::categorical(FocalSet::D));
/// ```
pub fn conjunctive_fold<'a, I: IntoIterator<Item = &'a Mass>>(masses: I) -> Mass {
    let mut q = [1.0f32; 16];
    for m in masses {
        let qm = mobius::superset_zeta(m.as_array());
        for (x, y) in q.iter_mut().zip(qm) {
            *x *= y;
        }
    }
    let mut m = mobius::superset_mobius(&q);
    mobius::portable::clamp_negative(&mut m);
    Mass::from_array_unchecked(m)
}

/// The degree of conflict K = Σ_{B∩C=∅} a(B)·b(C) between two masses, i.e. the
/// mass their conjunctive combination puts on ∅.
///
/// Computed as Σ_B a(B)·β(Θ∖B), with β the implicability (subset zeta) of `b`:
/// sums of non-negative terms only, so no cancellation noise.
///
/// ```
/// use cogrid_dst_core::{rules, FocalSet, Mass};
/// let k = rules::conflict(&Mass::categorical(FocalSet::F), &Mass::categorical(FocalSet::O));
/// assert_eq!(k, 1.0);
/// ```
pub fn conflict(a: &Mass, b: &Mass) -> f32 {
    let beta = mobius::subset_zeta(b.as_array());
    let a = a.as_array();
    (0..16).map(|i| a[i] * beta[!i & 15]).sum()
}
