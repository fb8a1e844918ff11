//! Decisions (mass → label) and per-class cell counts.
//!
//! The label of a dense mass is a [`FocalSet`], chosen by [`decide`]:
//!
//! 1. a categorical mass (all mass on one set `A`, within
//!    [`MASS_TOLERANCE`](dst::MASS_TOLERANCE)) is labelled `A` — so binary
//!    masses keep their set, compound ones (O, M, P, Θ, ∅) included;
//! 2. otherwise, with the unnormalised pignistic mass of each atom
//!    `b(x) = Σ_{A ∋ x} m(A)/|A|`, the label is ∅ (conflict) if `m(∅)` exceeds
//!    every `b(x)`, else the union of the atoms whose `b(x)` is within
//!    [`DECISION_TIE`] of the largest. Ties keep the mass's own imprecision:
//!    `m(O) = 0.7, m(Θ) = 0.3` is labelled O (I, S, D tie), the vacuous mass Θ.

use dst::{FocalSet, Mass};

use crate::{CategoricalGrid, MassGrid, Raster};

/// Two atoms' pignistic masses closer than this tie in [`decide`].
pub const DECISION_TIE: f32 = 1e-6;

/// Unnormalised pignistic masses `b(x) = Σ_{A ∋ x} m(A)/|A|` of F, I, S, D
/// (divide by `1 − m(∅)` for the pignistic probability BetP).
pub fn pignistic_atoms(m: &Mass) -> [f32; 4] {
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

/// The label of a mass (see the module doc for the exact rule).
///
/// ```
/// use cogrid_dst_core::{FocalSet, Mass};
/// use cogrid_grid::decision::decide;
/// assert_eq!(decide(&Mass::categorical(FocalSet::P)), FocalSet::P);
/// let m = Mass::from_pairs([(FocalSet::F, 0.6), (FocalSet::O, 0.4)]).unwrap();
/// assert_eq!(decide(&m), FocalSet::F);
/// assert_eq!(decide(&Mass::simple_support(FocalSet::O, 0.7).unwrap()), FocalSet::O);
/// ```
pub fn decide(m: &Mass) -> FocalSet {
    if let Some(a) = m.as_categorical() {
        return a;
    }
    let b = pignistic_atoms(m);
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

/// The decision layer of a dense grid: [`decide`] on every cell (parallel).
pub fn decisions(grid: &MassGrid) -> CategoricalGrid {
    grid.map(decide)
}

/// Number of cells holding each of the 16 focal sets.
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{decision::ClassCounts, CategoricalGrid, GridGeometry};
/// let mut g = CategoricalGrid::filled(GridGeometry::new(0.0, 0.0, 1.0, 3, 1).unwrap(), FocalSet::THETA);
/// g[(0, 0)] = FocalSet::D;
/// let c = ClassCounts::of(&g);
/// assert_eq!((c.get(FocalSet::D), c.get(FocalSet::THETA), c.total()), (1, 2, 3));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct ClassCounts {
    counts: [u64; 16],
}

impl ClassCounts {
    /// Counts the cells of a categorical grid by set.
    pub fn of(grid: &CategoricalGrid) -> Self {
        Self::of_sets(grid.cells().iter().copied())
    }

    /// Counts the decisions of a dense grid by set.
    pub fn of_decisions(grid: &MassGrid) -> Self {
        Self::of_sets(grid.cells().iter().map(decide))
    }

    /// Counts a map grid by refined set (P counted as {F, D}).
    pub fn of_map(grid: &Raster<dst::MapSet>) -> Self {
        Self::of_sets(grid.cells().iter().map(|s| s.refine()))
    }

    fn of_sets(sets: impl Iterator<Item = FocalSet>) -> Self {
        let mut counts = [0u64; 16];
        for s in sets {
            counts[s.index()] += 1;
        }
        ClassCounts { counts }
    }

    /// Cells holding exactly `set`.
    pub fn get(&self, set: FocalSet) -> u64 {
        self.counts[set.index()]
    }

    /// All cells counted.
    pub fn total(&self) -> u64 {
        self.counts.iter().sum()
    }

    /// `(set, count)` for the sets present, in bit order.
    pub fn iter(&self) -> impl Iterator<Item = (FocalSet, u64)> + '_ {
        FocalSet::subsets().zip(self.counts).filter(|(_, c)| *c > 0)
    }
}
