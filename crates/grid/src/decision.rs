//! Decisions on grids (mass → label, cell by cell) and per-class cell counts.
//!
//! The decision rules on one mass live in
//! [`cogrid_dst_core::decision`](dst::decision); grids label each cell with
//! [`label`] (a categorical mass keeps its set; otherwise ∅ or the union of
//! the most probable atoms, see there).

use dst::{FocalSet, Mass};

use crate::{CategoricalGrid, MassGrid, Raster};

pub use dst::decision::{label, DECISION_TIE};

/// Old home of [`dst::pignistic_unnormalised`] (same values).
#[deprecated(
    since = "0.1.1",
    note = "moved to `cogrid_dst_core::pignistic_unnormalised`"
)]
pub fn pignistic_atoms(m: &Mass) -> [f32; 4] {
    dst::pignistic_unnormalised(m)
}

/// Old name of [`label`] (same rule).
#[deprecated(
    since = "0.1.1",
    note = "moved to `cogrid_dst_core::decision::label` (re-exported here as `label`)"
)]
pub fn decide(m: &Mass) -> FocalSet {
    label(m)
}

/// The decision layer of a dense grid: [`label`] on every cell (parallel).
pub fn decisions(grid: &MassGrid) -> CategoricalGrid {
    grid.map(label)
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
        Self::of_sets(grid.cells().iter().map(label))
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
