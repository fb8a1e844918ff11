//! The pignistic probability BetP: each focal set's mass shared equally among its atoms.

use crate::{FocalSet, Mass, MassError};

/// A probability on the atoms F, I, S, D, from [`pignistic`].
///
/// ```
/// use cogrid_dst_core::{pignistic, FocalSet, Mass};
/// let p = pignistic(&Mass::simple_support(FocalSet::P, 0.5).unwrap()).unwrap();
/// assert_eq!(p.get(FocalSet::F), 0.375); // 0.5 / 2 + 0.5 / 4
/// assert_eq!(p.get(FocalSet::P), 0.75); // F + D
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pignistic {
    p: [f32; 4],
}

impl Pignistic {
    /// BetP(A): the sum of the atoms' probabilities in `a` (0 for ∅, 1 for Θ).
    pub fn get(&self, a: FocalSet) -> f32 {
        FocalSet::ATOMS
            .iter()
            .zip(self.p)
            .filter(|(x, _)| a.contains(**x))
            .map(|(_, v)| v)
            .sum()
    }

    /// The probabilities of F, I, S, D, in that order.
    pub fn as_array(&self) -> &[f32; 4] {
        &self.p
    }

    /// The most probable atom; ties go to the first in the order F, I, S, D.
    pub fn argmax(&self) -> FocalSet {
        let mut best = 0;
        for i in 1..4 {
            if self.p[i] > self.p[best] {
                best = i;
            }
        }
        FocalSet::ATOMS[best]
    }
}

/// The pignistic probability BetP(ω) = 1/(1 − m(∅)) · Σ_{A ∋ ω} m(A)/|A|.
///
/// m(∅) is handled by normalisation: the conflict is removed and the rest
/// rescaled by 1/(1 − m(∅)), computed as 1/Σ_{A≠∅} m(A) so that the result sums
/// to 1. A mass with all its mass on ∅ (m(∅) = 1, nothing left to share) is
/// [`MassError::TotalConflict`].
///
/// # Errors
///
/// [`MassError::TotalConflict`] if m(∅) = 1.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{pignistic, FocalSet, Mass, MassError};
/// let m = Mass::from_pairs([(FocalSet::EMPTY, 0.5), (FocalSet::D, 0.5)]).unwrap();
/// assert_eq!(pignistic(&m).unwrap().get(FocalSet::D), 1.0);
/// assert_eq!(pignistic(&Mass::categorical(FocalSet::EMPTY)), Err(MassError::TotalConflict));
/// ```
pub fn pignistic(m: &Mass) -> Result<Pignistic, MassError> {
    let mut p = pignistic_unnormalised(m);
    let rest: f32 = m.as_array().iter().skip(1).sum();
    if rest <= 0.0 {
        return Err(MassError::TotalConflict);
    }
    for pk in &mut p {
        *pk /= rest;
    }
    Ok(Pignistic { p })
}

/// Unnormalised pignistic masses `b(ω) = Σ_{A ∋ ω} m(A)/|A|` of F, I, S, D, in
/// that order: [`pignistic`] before the division by 1 − m(∅), defined for
/// every mass (all zero when m(∅) = 1). [`crate::decision::label`] compares
/// them with m(∅).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{pignistic_unnormalised, FocalSet, Mass};
/// let m = Mass::from_pairs([(FocalSet::EMPTY, 0.5), (FocalSet::P, 0.5)]).unwrap();
/// assert_eq!(pignistic_unnormalised(&m), [0.25, 0.0, 0.0, 0.25]);
/// ```
pub fn pignistic_unnormalised(m: &Mass) -> [f32; 4] {
    let v = m.as_array();
    let mut b = [0.0f32; 4];
    for (i, &mass) in v.iter().enumerate().skip(1) {
        if mass == 0.0 {
            continue;
        }
        let share = mass / (i as u32).count_ones() as f32;
        for (k, bk) in b.iter_mut().enumerate() {
            if i & (1 << k) != 0 {
                *bk += share;
            }
        }
    }
    b
}
