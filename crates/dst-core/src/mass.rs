//! Dense mass functions on Θ: 16 × f32, one cache line.

use crate::{FocalSet, MassError};

/// Tolerance on the sum of masses: |Σ m − 1| ≤ 1e-4.
pub const MASS_TOLERANCE: f32 = 1e-4;

/// A mass function on Θ = {F, I, S, D}, stored densely: `m[A.index()]` is m(A).
///
/// 64 bytes, aligned to a cache line. m(∅) is allowed (unnormalised
/// conjunctive results keep conflict there).
///
/// ```
/// use cogrid_dst_core::{FocalSet, Mass};
/// let m = Mass::simple_support(FocalSet::O, 0.7).unwrap();
/// assert_eq!(m.get(FocalSet::O), 0.7);
/// assert!((m.get(FocalSet::THETA) - 0.3).abs() < 1e-6);
/// ```
#[derive(Clone, Copy, PartialEq)]
#[repr(C, align(64))]
pub struct Mass {
    m: [f32; 16],
}

impl Default for Mass {
    fn default() -> Self {
        Mass::vacuous()
    }
}

impl Mass {
    /// The vacuous mass: m(Θ) = 1 (total ignorance).
    pub const fn vacuous() -> Mass {
        Mass::categorical(FocalSet::THETA)
    }

    /// The categorical mass m(A) = 1. Bits outside Θ (possible only through
    /// `FocalSet::from_bits_retain`) name no hypothesis and are ignored.
    pub const fn categorical(a: FocalSet) -> Mass {
        let mut m = [0.0; 16];
        m[(a.bits() & 0x0F) as usize] = 1.0;
        Mass { m }
    }

    /// Simple support: m(A) = w, m(Θ) = 1 − w.
    ///
    /// # Errors
    ///
    /// [`MassError::FactorOutOfRange`] if `w ∉ [0, 1]`; [`MassError::InvalidFocalSet`]
    /// if `a` has bits outside Θ.
    pub fn simple_support(a: FocalSet, w: f32) -> Result<Mass, MassError> {
        if !(0.0..=1.0).contains(&w) {
            return Err(MassError::FactorOutOfRange(w));
        }
        check_in_theta(0, a)?;
        let mut m = [0.0; 16];
        m[a.index()] += w;
        m[FocalSet::THETA.index()] += 1.0 - w;
        Ok(Mass { m })
    }

    /// Builds a mass from `(set, mass)` pairs (repeated sets add up), validated:
    /// every value finite ([`MassError::NotFinite`]) and ≥ 0
    /// ([`MassError::Negative`]), every set inside Θ ([`MassError::InvalidFocalSet`],
    /// naming the pair's position), and the sum 1 ± [`MASS_TOLERANCE`]
    /// ([`MassError::NotNormalised`]). Nothing is rescaled: normalising is
    /// the caller's explicit choice ([`Mass::normalised`]).
    ///
    /// # Errors
    ///
    /// [`MassError::NotFinite`], [`MassError::Negative`] for a bad value (naming its
    /// set), [`MassError::InvalidFocalSet`] for a set outside Θ (naming the pair's
    /// position), [`MassError::NotNormalised`] if the sum is not 1 ± [`MASS_TOLERANCE`].
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, Mass, MassError};
    /// assert!(Mass::from_pairs([(FocalSet::F, 0.5), (FocalSet::THETA, 0.5)]).is_ok());
    /// assert!(matches!(
    ///     Mass::from_pairs([(FocalSet::F, 0.5)]),
    ///     Err(MassError::NotNormalised { .. })
    /// ));
    /// assert!(matches!(
    ///     Mass::from_pairs([(FocalSet::F, f32::NAN)]),
    ///     Err(MassError::NotFinite { .. })
    /// ));
    /// ```
    pub fn from_pairs<I: IntoIterator<Item = (FocalSet, f32)>>(
        pairs: I,
    ) -> Result<Mass, MassError> {
        let mut m = [0.0; 16];
        for (k, (a, v)) in pairs.into_iter().enumerate() {
            check_in_theta(k, a)?;
            check_value(a, v)?;
            m[a.index()] += v;
        }
        Mass::from_array(m)
    }

    /// Builds a mass from its 16 dense values, validated (finite, ≥ 0, Σ = 1 ± [`MASS_TOLERANCE`]).
    ///
    /// # Errors
    ///
    /// As [`Mass::from_pairs`]: [`MassError::NotFinite`], [`MassError::Negative`],
    /// [`MassError::NotNormalised`].
    pub fn from_array(m: [f32; 16]) -> Result<Mass, MassError> {
        let mut sum = 0.0f32;
        for (i, &v) in m.iter().enumerate() {
            check_value(FocalSet::from_bits_retain(i as u8), v)?;
            sum += v;
        }
        check_sum(sum)?;
        Ok(Mass { m })
    }

    /// Wraps 16 values without validation. For kernels whose output is a mass by
    /// construction (e.g. the product of two masses); debug builds still assert.
    pub fn from_array_unchecked(m: [f32; 16]) -> Mass {
        debug_assert!(m.iter().all(|v| v.is_finite()));
        Mass { m }
    }

    /// m(A). Bits outside Θ are ignored (as in [`Mass::categorical`]).
    #[inline]
    pub fn get(&self, a: FocalSet) -> f32 {
        self.m[a.index() & 0x0F]
    }

    /// Σ_A m(A) (1 for a valid mass, up to [`MASS_TOLERANCE`]).
    pub fn sum(&self) -> f32 {
        self.m.iter().sum()
    }

    /// max_A |m(A) − other(A)|, for comparisons within a tolerance.
    ///
    /// ```
    /// use cogrid_dst_core::{rules, FocalSet, Mass};
    /// let a = Mass::simple_support(FocalSet::O, 0.3).unwrap();
    /// let b = Mass::simple_support(FocalSet::P, 0.6).unwrap();
    /// let fast = rules::conjunctive(&a, &b);
    /// let exact = rules::reference::conjunctive(&a, &b);
    /// assert!(fast.max_abs_diff(&exact) <= rules::COMBINATION_TOLERANCE);
    /// ```
    pub fn max_abs_diff(&self, other: &Mass) -> f32 {
        self.m
            .iter()
            .zip(&other.m)
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f32::max)
    }

    /// Explicit normalisation: m(∅) removed and the rest rescaled by
    /// 1 / Σ_{A≠∅} m(A) (= 1/(1 − m(∅)) for a valid mass). All mass on ∅ is
    /// [`MassError::TotalConflict`].
    ///
    /// # Errors
    ///
    /// [`MassError::TotalConflict`] if all the mass is on ∅.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, Mass};
    /// let m = Mass::from_pairs([(FocalSet::EMPTY, 0.5), (FocalSet::D, 0.5)]).unwrap();
    /// assert_eq!(m.normalised().unwrap(), Mass::categorical(FocalSet::D));
    /// assert!(Mass::categorical(FocalSet::EMPTY).normalised().is_err());
    /// ```
    pub fn normalised(&self) -> Result<Mass, MassError> {
        let rest: f32 = self.m[1..].iter().sum();
        if rest <= 0.0 {
            return Err(MassError::TotalConflict);
        }
        let mut m = self.m;
        m[0] = 0.0;
        for x in &mut m[1..] {
            *x /= rest;
        }
        Ok(Mass { m })
    }

    /// The 16 dense values, indexed by focal-set bits.
    #[inline]
    pub fn as_array(&self) -> &[f32; 16] {
        &self.m
    }

    /// The conflict m(∅).
    #[inline]
    pub fn conflict(&self) -> f32 {
        self.m[0]
    }

    /// Focal sets (m > 0) with their masses, in index order.
    pub fn focal_elements(&self) -> impl Iterator<Item = (FocalSet, f32)> + '_ {
        self.m
            .iter()
            .enumerate()
            .filter(|(_, &v)| v > 0.0)
            .map(|(i, &v)| (FocalSet::from_bits_retain(i as u8), v))
    }

    /// If all mass is on one set, that set.
    pub fn as_categorical(&self) -> Option<FocalSet> {
        let mut it = self.focal_elements();
        match (it.next(), it.next()) {
            (Some((a, v)), None) if (v - 1.0).abs() <= MASS_TOLERANCE => Some(a),
            _ => None,
        }
    }
}

/// A set with bits outside Θ is rejected, `k` being its position in the input.
pub(crate) fn check_in_theta(k: usize, a: FocalSet) -> Result<(), MassError> {
    if a.bits() >= 16 {
        Err(MassError::InvalidFocalSet {
            index: k,
            value: a.bits(),
        })
    } else {
        Ok(())
    }
}

/// A mass value must be finite and non-negative; `a` is its set on Θ (a map
/// set's refinement), named in the error.
pub(crate) fn check_value(a: FocalSet, v: f32) -> Result<(), MassError> {
    if !v.is_finite() {
        return Err(MassError::NotFinite { set: a, value: v });
    }
    if v < 0.0 {
        return Err(MassError::Negative { set: a, value: v });
    }
    Ok(())
}

/// The masses' sum must be 1 within [`MASS_TOLERANCE`].
pub(crate) fn check_sum(sum: f32) -> Result<(), MassError> {
    if (sum - 1.0).abs() > MASS_TOLERANCE {
        Err(MassError::NotNormalised {
            sum,
            tolerance: MASS_TOLERANCE,
        })
    } else {
        Ok(())
    }
}

impl core::fmt::Debug for Mass {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let mut l = f.debug_map();
        for (a, v) in self.focal_elements() {
            l.entry(&a, &v);
        }
        l.finish()
    }
}
