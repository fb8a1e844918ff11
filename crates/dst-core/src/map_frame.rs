//! The map frame Θ_M = {P, I, S}, a coarsening of Θ, with explicit refine/coarsen.

use bitflags::bitflags;

use crate::focal::write_set;
use crate::mass::{check_sum, check_value};
use crate::{FocalSet, Mass, MassError, MASS_TOLERANCE};

bitflags! {
    /// A subset of the map frame Θ_M = {P, I, S} (passable, immovable, static).
    ///
    /// Refining maps P ↦ {F, D}, I ↦ {I}, S ↦ {S}.
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, MapSet};
    /// assert_eq!(MapSet::P.refine(), FocalSet::P);
    /// assert_eq!((MapSet::I | MapSet::S).refine(), FocalSet::I | FocalSet::S);
    /// ```
    #[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default, Debug)]
    pub struct MapSet: u8 {
        /// Passable space (refines to {F, D}).
        const P = 1;
        /// Immovable occupancy.
        const I = 2;
        /// Static object.
        const S = 4;
    }
}

impl MapSet {
    /// The empty map set ∅.
    pub const EMPTY: MapSet = MapSet::empty();
    /// Θ_M, map ignorance.
    pub const THETA: MapSet = MapSet::all();
    /// The three atoms of Θ_M in index order: P, I, S.
    pub const ATOMS: [MapSet; 3] = [MapSet::P, MapSet::I, MapSet::S];

    /// All 8 subsets of Θ_M, in index order (∅ first, Θ_M last).
    pub fn subsets() -> impl Iterator<Item = MapSet> + Clone {
        (0u8..8).map(MapSet::from_bits_retain)
    }

    /// `true` if `self ⊆ other`.
    pub const fn is_subset_of(self, other: MapSet) -> bool {
        self.bits() & !other.bits() == 0
    }

    /// Index of this set in a dense [`MapMass`] (its bits as `usize`).
    pub const fn index(self) -> usize {
        self.bits() as usize
    }

    /// The refinement of this set in Θ: P ↦ {F, D}, I ↦ {I}, S ↦ {S}, unions
    /// to unions. Bits outside Θ_M are ignored.
    pub const fn refine(self) -> FocalSet {
        let mut bits = 0u8;
        if self.bits() & 1 != 0 {
            bits |= FocalSet::P.bits();
        }
        if self.bits() & 2 != 0 {
            bits |= FocalSet::I.bits();
        }
        if self.bits() & 4 != 0 {
            bits |= FocalSet::S.bits();
        }
        FocalSet::from_bits_retain(bits)
    }

    /// Outer reduction of a set of Θ: the smallest map set whose refinement
    /// contains `b` (F or D ↦ P, I ↦ I, S ↦ S). `coarsen_outer(A.refine()) = A`.
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, MapSet};
    /// assert_eq!(MapSet::coarsen_outer(FocalSet::D), MapSet::P);
    /// assert_eq!(MapSet::coarsen_outer(FocalSet::O), MapSet::THETA);
    /// assert_eq!(MapSet::coarsen_outer(FocalSet::M), MapSet::P | MapSet::S);
    /// ```
    pub const fn coarsen_outer(b: FocalSet) -> MapSet {
        let x = b.bits();
        let mut bits = 0u8;
        if x & (FocalSet::F.bits() | FocalSet::D.bits()) != 0 {
            bits |= 1;
        }
        if x & FocalSet::I.bits() != 0 {
            bits |= 2;
        }
        if x & FocalSet::S.bits() != 0 {
            bits |= 4;
        }
        MapSet::from_bits_retain(bits)
    }

    /// Inner reduction of a set of Θ: the largest map set whose refinement is
    /// contained in `b` (P only if both F and D are in `b`). May be ∅.
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, MapSet};
    /// assert_eq!(MapSet::coarsen_inner(FocalSet::D), MapSet::EMPTY);
    /// assert_eq!(MapSet::coarsen_inner(FocalSet::O), MapSet::I | MapSet::S);
    /// ```
    pub const fn coarsen_inner(b: FocalSet) -> MapSet {
        let x = b.bits();
        let mut bits = 0u8;
        if x & FocalSet::P.bits() == FocalSet::P.bits() {
            bits |= 1;
        }
        if x & FocalSet::I.bits() != 0 {
            bits |= 2;
        }
        if x & FocalSet::S.bits() != 0 {
            bits |= 4;
        }
        MapSet::from_bits_retain(bits)
    }

    /// The set's conventional name where it has one ("P", "Θ_M", "∅", ...).
    pub fn name(self) -> Option<&'static str> {
        Some(match self.bits() {
            0 => "∅",
            1 => "P",
            2 => "I",
            4 => "S",
            7 => "Θ_M",
            _ => return None,
        })
    }
}

impl core::fmt::Display for MapSet {
    /// Writes the set's name where it has one, else its atoms: `{I,S}`.
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let atoms = MapSet::ATOMS.into_iter().filter(|a| self.contains(*a));
        write_set(f, self.name(), atoms.filter_map(MapSet::name))
    }
}

/// A mass function on the map frame Θ_M (8 subsets, dense: `m[A.index()]`).
///
/// A distinct type from [`Mass`]: the rules only take masses on Θ, so a map
/// mass must be [refined](MapMass::refine) before it meets an observation.
/// [`MapMass::fuse_observation`] does that with the map-priority rule.
///
/// Laws (tested): `m.refine().coarsen() == m` exactly; `n.coarsen().refine()`
/// is a weakening of `n` (each focal set B moves to refine(coarsen_outer(B)) ⊇ B,
/// so Bel does not increase and Pl does not decrease): what is lost is the split
/// between F and D inside P.
///
/// ```
/// use cogrid_dst_core::{FocalSet, MapMass, MapSet, Mass};
/// let map = MapMass::from_pairs([(MapSet::P, 0.75), (MapSet::THETA, 0.25)]).unwrap();
/// assert_eq!(map.refine().get(FocalSet::P), 0.75);
/// assert_eq!(map.refine().coarsen(), map);
/// let obs = Mass::categorical(FocalSet::O);
/// assert_eq!(map.fuse_observation(&obs).get(FocalSet::D), 0.75);
/// ```
#[derive(Clone, Copy, PartialEq, Debug)]
pub struct MapMass {
    m: [f32; 8],
}

impl Default for MapMass {
    fn default() -> Self {
        MapMass::vacuous()
    }
}

impl MapMass {
    /// The vacuous map mass m(Θ_M) = 1.
    pub const fn vacuous() -> MapMass {
        MapMass::categorical(MapSet::THETA)
    }

    /// Categorical map mass m(A) = 1 (bits outside Θ_M are ignored).
    pub const fn categorical(a: MapSet) -> MapMass {
        let mut m = [0.0; 8];
        m[(a.bits() & 7) as usize] = 1.0;
        MapMass { m }
    }

    /// From `(set, mass)` pairs (repeated sets add up), validated like
    /// [`Mass::from_pairs`]: finite, ≥ 0, sets inside Θ_M, Σ = 1 ± [`MASS_TOLERANCE`].
    ///
    /// # Errors
    ///
    /// [`MassError::InvalidFocalSet`] for a set outside Θ_M (naming the pair's
    /// position); [`MassError::NotFinite`], [`MassError::Negative`] for a bad value
    /// (naming its set's refinement on Θ); [`MassError::NotNormalised`] if the sum
    /// is not 1.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_dst_core::{MapMass, MapSet, MassError};
    /// assert!(MapMass::from_pairs([(MapSet::I, 0.5), (MapSet::S, 0.5)]).is_ok());
    /// assert!(matches!(MapMass::from_pairs([(MapSet::I, -0.5), (MapSet::S, 1.5)]), Err(MassError::Negative { .. })));
    /// ```
    pub fn from_pairs<I: IntoIterator<Item = (MapSet, f32)>>(
        pairs: I,
    ) -> Result<MapMass, MassError> {
        let mut m = [0.0f32; 8];
        for (k, (a, v)) in pairs.into_iter().enumerate() {
            if a.bits() >= 8 {
                return Err(MassError::InvalidFocalSet {
                    index: k,
                    value: a.bits(),
                });
            }
            check_value(a.refine(), v)?;
            m[a.index()] += v;
        }
        MapMass::from_array(m)
    }

    /// From the 8 dense values, validated (finite, ≥ 0, Σ = 1 ± [`MASS_TOLERANCE`]).
    ///
    /// # Errors
    ///
    /// [`MassError::NotFinite`], [`MassError::Negative`] for a bad value (naming
    /// its set's refinement on Θ); [`MassError::NotNormalised`] if the sum is not 1.
    pub fn from_array(m: [f32; 8]) -> Result<MapMass, MassError> {
        let mut sum = 0.0f32;
        for (i, &v) in m.iter().enumerate() {
            check_value(MapSet::from_bits_retain(i as u8).refine(), v)?;
            sum += v;
        }
        check_sum(sum)?;
        Ok(MapMass { m })
    }

    /// m(A) (bits outside Θ_M are ignored).
    pub fn get(&self, a: MapSet) -> f32 {
        self.m[a.index() & 7]
    }

    /// The 8 dense values, indexed by map-set bits.
    pub fn as_array(&self) -> &[f32; 8] {
        &self.m
    }

    /// Focal sets (m > 0) with their masses, in index order.
    pub fn focal_elements(&self) -> impl Iterator<Item = (MapSet, f32)> + '_ {
        self.m
            .iter()
            .enumerate()
            .filter(|(_, &v)| v > 0.0)
            .map(|(i, &v)| (MapSet::from_bits_retain(i as u8), v))
    }

    /// If all mass is on one set, that set.
    pub fn as_categorical(&self) -> Option<MapSet> {
        let mut it = self.focal_elements();
        match (it.next(), it.next()) {
            (Some((a, v)), None) if (v - 1.0).abs() <= MASS_TOLERANCE => Some(a),
            _ => None,
        }
    }

    /// Refines to a mass on Θ: m_Θ(refine(A)) = m_M(A), 0 elsewhere.
    pub fn refine(&self) -> Mass {
        let mut out = [0.0f32; 16];
        for (i, &v) in self.m.iter().enumerate() {
            out[MapSet::from_bits_retain(i as u8).refine().index()] += v;
        }
        Mass::from_array_unchecked(out)
    }

    /// The final-grid fusion of this map cell with an observation on Θ: the
    /// map-priority rule applied to (refined map, observation).
    pub fn fuse_observation(&self, obs: &Mass) -> Mass {
        crate::rules::map_priority(&self.refine(), obs)
    }
}

impl Mass {
    /// Coarsens to the map frame by **outer reduction**: each focal set B's mass
    /// goes to [`MapSet::coarsen_outer`]`(B)`, the smallest map set whose
    /// refinement contains B (F, D, P ↦ P; O ↦ Θ_M; M ↦ {P,S}). Masses are only
    /// moved, so the sum is preserved; m(∅) stays on ∅.
    ///
    /// ```
    /// use cogrid_dst_core::{FocalSet, MapSet, Mass};
    /// assert_eq!(Mass::categorical(FocalSet::F).coarsen().as_categorical(), Some(MapSet::P));
    /// assert_eq!(Mass::categorical(FocalSet::I).coarsen().as_categorical(), Some(MapSet::I));
    /// ```
    pub fn coarsen(&self) -> MapMass {
        self.coarsen_with(MapSet::coarsen_outer)
    }

    /// Coarsens by **inner reduction**: each B's mass goes to
    /// [`MapSet::coarsen_inner`]`(B)`, the largest map set whose refinement is
    /// inside B (so {F} or {D} alone go to ∅: they say nothing certain about P).
    pub fn coarsen_inner(&self) -> MapMass {
        self.coarsen_with(MapSet::coarsen_inner)
    }

    fn coarsen_with(&self, to: fn(FocalSet) -> MapSet) -> MapMass {
        let mut m = [0.0f32; 8];
        for (i, &v) in self.as_array().iter().enumerate() {
            m[to(FocalSet::from_bits_retain(i as u8)).index()] += v;
        }
        MapMass { m }
    }
}
