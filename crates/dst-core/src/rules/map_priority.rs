//! The map-priority rule of the final grids: conjunctive, but conflict keeps the map's set.

use super::{conjunctive, Rule};
use crate::{mobius, FocalSet, Mass, MassError};

/// The map-priority rule: conjunctive, except that each conflicting product
/// m_a(B)·m_b(C) with B ∩ C = ∅ goes to the first argument's set B.
///
/// The first argument is the (refined) background map, the second the
/// observation: "in the case of incoherent information ... we use the
/// information from the map". O on P gives D, F on I gives I. If the map has no
/// mass on ∅, neither has the result. Not commutative.
///
/// ```
/// use cogrid_dst_core::{rules::{MapPriority, Rule}, FocalSet, Mass};
/// let map_p = Mass::categorical(FocalSet::P);
/// let map_i = Mass::categorical(FocalSet::I);
/// let obs_o = Mass::categorical(FocalSet::O);
/// let obs_f = Mass::categorical(FocalSet::F);
/// assert_eq!(MapPriority.combine(&map_p, &obs_o).unwrap().as_categorical(), Some(FocalSet::D));
/// assert_eq!(MapPriority.combine(&map_i, &obs_f).unwrap().as_categorical(), Some(FocalSet::I));
/// assert_eq!(MapPriority.combine_categorical(FocalSet::I, FocalSet::F), Ok(FocalSet::I));
/// ```
#[derive(Debug, Clone, Copy, Default)]
pub struct MapPriority;

impl Rule for MapPriority {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        Ok(map_priority(a, b))
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        Ok(map_priority_target(a, b))
    }
    fn combine_categorical_slice(
        &self,
        map: &[FocalSet],
        obs: &[FocalSet],
        out: &mut [FocalSet],
    ) -> Result<(), MassError> {
        super::categorical::map_priority_slice(map, obs, out)
    }
}

/// Map-priority combination (see [`MapPriority`]), fast: the conjunctive part
/// without ∅, plus m_map(B)·β_obs(Θ∖B) on each B, where β_obs(Θ∖B) =
/// Σ_{C ⊆ Θ∖B} m_obs(C) is the observation mass disjoint from B.
#[inline]
pub fn map_priority(map: &Mass, obs: &Mass) -> Mass {
    let c = conjunctive(map, obs);
    let c = c.as_array();
    let beta = mobius::subset_zeta(obs.as_array());
    let a = map.as_array();
    let mut m = [0.0f32; 16];
    // Written without a scalar store into `c` (m(∅) = 0 is a lane select), so
    // the loop vectorises and avoids a store-forwarding stall.
    for i in 0..16 {
        let keep = if i == 0 { 0.0 } else { c[i] };
        m[i] = keep + a[i] * beta[15 - i];
    }
    Mass::from_array_unchecked(m)
}

/// Where the map-priority rule sends the product of B (map) and C (observation).
#[inline]
pub(crate) fn map_priority_target(x: FocalSet, y: FocalSet) -> FocalSet {
    let z = x & y;
    if z.is_empty() {
        x
    } else {
        z
    }
}
