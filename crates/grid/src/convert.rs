//! Conversions between categorical, dense and map grids.
//!
//! - categorical → dense: [`to_dense`], each set `A` becomes the categorical
//!   mass m(A) = 1 (lossless);
//! - dense → categorical: either exact, [`to_categorical`], which fails with
//!   [`GridError::NotCategorical`] on the first cell that is not categorical,
//!   or by decision, [`decisions`](crate::decision::decisions) (never fails,
//!   loses the gradation);
//! - map ↔ Θ: [`refine_map`] (P ↦ {F, D}), and [`coarsen_to_map`], which fails
//!   with [`GridError::NotMapSet`] on a set that is not a refined map set.

use dst::{FocalSet, MapSet, Mass};

use crate::{CategoricalGrid, GridError, MapGrid, MassGrid};

/// Categorical → dense, losslessly.
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{convert, CategoricalGrid, GridGeometry};
/// let g = CategoricalGrid::filled(GridGeometry::new(0.0, 0.0, 1.0, 2, 2).unwrap(), FocalSet::O);
/// let d = convert::to_dense(&g);
/// assert_eq!(convert::to_categorical(&d).unwrap(), g);
/// ```
pub fn to_dense(grid: &CategoricalGrid) -> MassGrid {
    grid.map(|s| Mass::categorical(*s))
}

/// Dense → categorical, exactly. Use [`decisions`](crate::decision::decisions)
/// to label graded masses instead.
///
/// # Errors
///
/// [`GridError::NotCategorical`] naming the first (row-major) cell that is not
/// categorical.
pub fn to_categorical(grid: &MassGrid) -> Result<CategoricalGrid, GridError> {
    let w = grid.width().max(1);
    if let Some(i) = grid
        .cells()
        .iter()
        .position(|m| m.as_categorical().is_none())
    {
        return Err(GridError::NotCategorical {
            col: i % w,
            row: i / w,
        });
    }
    Ok(grid.map(|m| m.as_categorical().unwrap_or(FocalSet::THETA)))
}

/// A map grid on Θ_M refined to Θ (P ↦ {F, D}, I ↦ I, S ↦ S, Θ_M ↦ {F,I,S,D}).
pub fn refine_map(grid: &MapGrid) -> CategoricalGrid {
    grid.map(|s| s.refine())
}

/// The map set whose refinement is `set`, if any.
pub fn coarsen_set(set: FocalSet) -> Option<MapSet> {
    // With F and D both in or both out, the outer reduction is exact.
    (set.contains(FocalSet::F) == set.contains(FocalSet::D)).then(|| MapSet::coarsen_outer(set))
}

/// A categorical grid on Θ back to Θ_M.
///
/// # Errors
///
/// [`GridError::NotMapSet`] naming the first (row-major) cell whose set is not a
/// refined map set (F without D, or D without F).
pub fn coarsen_to_map(grid: &CategoricalGrid) -> Result<MapGrid, GridError> {
    let w = grid.width().max(1);
    if let Some(i) = grid.cells().iter().position(|s| coarsen_set(*s).is_none()) {
        return Err(GridError::NotMapSet {
            col: i % w,
            row: i / w,
            set: grid.cells()[i],
        });
    }
    Ok(grid.map(|s| coarsen_set(*s).unwrap_or(MapSet::THETA)))
}
