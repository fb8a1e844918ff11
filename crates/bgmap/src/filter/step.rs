//! One filter step over a grid, row by row (the per-set [`StepTables`] for
//! binary cells, the rule for dense ones).

use std::convert::Infallible;

use cogrid_dst_core::rules::one_set::map_priority_dense;
use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::MassGrid;
use rayon::prelude::*;

use super::age::combine;
use super::params::FilterCombination;
use super::step_tables::StepTables;
use crate::extent::Placement;
use crate::{BgmapError, Observation};

/// One filter step from `prev` into `out` (from `out` itself, in place, when
/// `prev` is `None`; otherwise `prev` has `out`'s geometry): every cell is
/// discounted, then combined with `obs` under its window and with the vacuous
/// mass elsewhere. Binary observations and cells outside the window take the
/// per-set steps of [`StepTables`]; dense observations the rule per cell.
pub(crate) fn step_with<O: Observation + ?Sized>(
    tables: &StepTables,
    comb: FilterCombination,
    prev: Option<&MassGrid>,
    out: &mut MassGrid,
    obs: &O,
) -> Result<(), BgmapError> {
    debug_assert!(prev.is_none_or(|g| g.geometry() == out.geometry()));
    let place = Placement::of(out.geometry(), obs.geometry())?;
    let w = out.width().max(1);
    out.cells_mut()
        .par_chunks_mut(w)
        .enumerate()
        .try_for_each_init(
            || RowScratch::new(place.width),
            |scratch, (r, row)| {
                let src = prev.map(|g| g.row(r));
                step_row(tables, comb, &place, obs, r, src, row, scratch)
            },
        )
}

/// Per-task buffers of [`step_row`]: one observation row's sets and masses.
pub(crate) struct RowScratch {
    sets: Vec<FocalSet>,
    masses: Vec<Mass>,
}

impl RowScratch {
    /// Buffers for observation rows of `width` cells.
    pub(crate) fn new(width: usize) -> Self {
        RowScratch {
            sets: vec![FocalSet::THETA; width],
            masses: vec![Mass::vacuous(); width],
        }
    }
}

/// One row `r` of a filter step: `row[i] = step(src[i] or row[i], obs)`.
#[allow(clippy::too_many_arguments)]
#[inline]
pub(crate) fn step_row<O: Observation + ?Sized>(
    tables: &StepTables,
    comb: FilterCombination,
    place: &Placement,
    obs: &O,
    r: usize,
    src: Option<&[Mass]>,
    row: &mut [Mass],
    scratch: &mut RowScratch,
) -> Result<(), BgmapError> {
    let outside = |src: Option<&[Mass]>, cells: &mut [Mass]| {
        map_cells(src, cells, |_, m| tables.step(FocalSet::THETA, m));
    };
    if !place.covers_row(r) {
        outside(src, row);
        return Ok(());
    }
    let (c0, c1) = (place.map_col, place.map_col + place.width);
    outside(src.map(|s| &s[..c0]), &mut row[..c0]);
    outside(src.map(|s| &s[c1..]), &mut row[c1..]);
    let (orow, ocol) = (place.obs_row_of(r), place.obs_col);
    let (src, inside) = (src.map(|s| &s[c0..c1]), &mut row[c0..c1]);
    let RowScratch { sets, masses } = scratch;
    if obs.sets(orow, ocol, sets) {
        map_cells(src, inside, |i, m| tables.step(sets[i], m));
        Ok(())
    } else {
        obs.masses(orow, ocol, masses);
        let ager = tables.ager();
        try_map_cells(src, inside, |i, m| {
            let o = &masses[i];
            // A binary mass in a dense observation takes the table too.
            if let Some(c) = unit_set(o) {
                return Ok(tables.step(c, m));
            }
            let aged = ager.apply(m);
            Ok(match comb {
                FilterCombination::ObservationPriority => map_priority_dense(o, &aged),
                FilterCombination::Conjunctive => combine(comb, &aged, o)?,
            })
        })
    }
}

/// `Some(A)` if `m` is exactly the categorical mass on A (m(A) = 1, all else 0).
#[inline(always)]
fn unit_set(m: &Mass) -> Option<FocalSet> {
    let v = m.as_array();
    let i = v.iter().position(|&x| x != 0.0)?;
    (v[i] == 1.0 && v[i + 1..].iter().all(|&x| x == 0.0))
        .then(|| FocalSet::from_bits_retain(i as u8))
}

/// `dst[i] = f(i, src[i])`, or `dst[i] = f(i, dst[i])` in place.
#[inline(always)]
pub(crate) fn map_cells(
    src: Option<&[Mass]>,
    dst: &mut [Mass],
    mut f: impl FnMut(usize, &Mass) -> Mass,
) {
    // `Infallible`: the `?` of the shared loop compiles away.
    let Ok(()) = try_map_cells::<Infallible>(src, dst, |i, m| Ok(f(i, m)));
}

/// [`map_cells`] with a fallible `f` (stops at the first error).
#[inline(always)]
fn try_map_cells<E>(
    src: Option<&[Mass]>,
    dst: &mut [Mass],
    mut f: impl FnMut(usize, &Mass) -> Result<Mass, E>,
) -> Result<(), E> {
    match src {
        Some(s) => {
            for (i, (o, m)) in dst.iter_mut().zip(s).enumerate() {
                *o = f(i, m)?;
            }
        }
        None => {
            for (i, o) in dst.iter_mut().enumerate() {
                let m = *o;
                *o = f(i, &m)?;
            }
        }
    }
    Ok(())
}
