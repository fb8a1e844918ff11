//! Discounting: weakening a mass by the unreliability of its source.
//!
//! Discounting at rate α keeps (1 − α) of every mass and moves the removed
//! part to Θ: m^α(A) = (1 − α)·m(A) for A ≠ Θ, m^α(Θ) = (1 − α)·m(Θ) + α.
//! α = 0 is the identity, α = 1 gives the vacuous mass. The temporal filter of
//! the background map ages the previous grid this way, with evidence on sets
//! containing D (moving objects) fading faster than the rest
//! ([`DiscountRates::dynamic`]).

use crate::{FocalSet, Mass, MassError};

/// Validated per-set discount rates α(A) ∈ [0, 1]: `apply` keeps
/// (1 − α(A))·m(A) on each A and moves the rest to Θ (α(Θ) has no effect).
///
/// ```
/// use cogrid_dst_core::{discount::DiscountRates, FocalSet, Mass};
/// let rates = DiscountRates::dynamic(0.1, 0.5).unwrap();
/// let m = Mass::from_pairs([(FocalSet::I, 0.5), (FocalSet::D, 0.5)]).unwrap();
/// let aged = rates.apply(&m);
/// assert!((aged.get(FocalSet::I) - 0.45).abs() < 1e-6);
/// assert!((aged.get(FocalSet::D) - 0.25).abs() < 1e-6);
/// assert!((aged.get(FocalSet::THETA) - 0.30).abs() < 1e-6);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscountRates {
    rates: [f32; 16],
    keep: [f32; 16],
}

fn check_rate(alpha: f32) -> Result<f32, MassError> {
    if (0.0..=1.0).contains(&alpha) {
        Ok(alpha)
    } else {
        Err(MassError::FactorOutOfRange(alpha))
    }
}

impl DiscountRates {
    /// The same rate α for every set (classical discounting).
    ///
    /// # Errors
    ///
    /// [`MassError::FactorOutOfRange`] unless α ∈ [0, 1] (NaN included).
    pub fn uniform(alpha: f32) -> Result<DiscountRates, MassError> {
        Self::per_set([check_rate(alpha)?; 16])
    }

    /// Rate `alpha_dynamic` on every set A ≠ Θ that contains D (D, M, O, P,
    /// {F,D}, …), `alpha` on the others: evidence of moving objects ages faster.
    ///
    /// # Errors
    ///
    /// [`MassError::FactorOutOfRange`] unless both rates are in [0, 1].
    pub fn dynamic(alpha: f32, alpha_dynamic: f32) -> Result<DiscountRates, MassError> {
        let (a, d) = (check_rate(alpha)?, check_rate(alpha_dynamic)?);
        let mut rates = [a; 16];
        for (i, r) in rates.iter_mut().enumerate() {
            if i & FocalSet::D.index() != 0 {
                *r = d;
            }
        }
        Self::per_set(rates)
    }

    /// Any rates, `rates[A.index()]` = α(A).
    ///
    /// # Errors
    ///
    /// [`MassError::FactorOutOfRange`], naming the first rate outside [0, 1].
    pub fn per_set(rates: [f32; 16]) -> Result<DiscountRates, MassError> {
        let mut keep = [0.0f32; 16];
        for (k, &r) in keep.iter_mut().zip(&rates) {
            *k = 1.0 - check_rate(r)?;
        }
        let mut rates = rates;
        rates[15] = 0.0;
        keep[15] = 1.0;
        Ok(DiscountRates { rates, keep })
    }

    /// The rate applied to set `a` (0 for Θ, whose mass stays).
    pub fn rate(&self, a: FocalSet) -> f32 {
        self.rates[a.index() & 15]
    }

    /// Discounts `m`; the total mass is unchanged.
    #[inline]
    pub fn apply(&self, m: &Mass) -> Mass {
        let v = m.as_array();
        let mut out = [0.0f32; 16];
        let mut moved = 0.0f32;
        for i in 0..16 {
            out[i] = self.keep[i] * v[i];
            moved += v[i] - out[i];
        }
        out[15] += moved;
        Mass::from_array_unchecked(out)
    }
}

/// Classical discounting at rate α (see the module doc).
///
/// # Errors
///
/// [`MassError::FactorOutOfRange`] unless α ∈ [0, 1].
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{discount, FocalSet, Mass};
/// let m = Mass::categorical(FocalSet::O);
/// assert_eq!(discount(&m, 0.0).unwrap(), m);
/// assert_eq!(discount(&m, 1.0).unwrap(), Mass::vacuous());
/// assert!(discount(&m, 1.5).is_err());
/// ```
pub fn discount(m: &Mass, alpha: f32) -> Result<Mass, MassError> {
    Ok(DiscountRates::uniform(alpha)?.apply(m))
}
