//! Temporal filtering over a whole sequence: off, forward, or forward +
//! backward (offline smoothing), behind one switch ([`FilterParams::mode`]).
//!
//! # Forward + backward, exactly
//!
//! With o_0 … o_{n−1} the frames, Dis the discount step of [`crate::filter`]
//! (steps 1–2) and C its combination (step 3):
//!
//! - forward: f_{−1} = vacuous, f_t = C(Dis(f_{t−1}), o_t);
//! - backward (the same filter run with time reversed): b_n = vacuous,
//!   b_t = C(Dis(b_{t+1}), o_t);
//! - smoothed: s_t = C_s(f_t, Dis(b_{t+1})), where b_{t+1} holds only the
//!   *future* frames t+1 … n−1, so o_t counts once. C_s is the conjunctive
//!   rule for [`FilterCombination::Conjunctive`], and for
//!   [`FilterCombination::ObservationPriority`] the rule where conflicts go to
//!   the forward estimate f_t (it holds the frame's own observation):
//!   `MapPriority.combine(f_t, Dis(b_{t+1}))`. At t = n−1, s_t = f_t.
//!
//! # Memory and reads
//!
//! The backward estimates are needed in forward order, so they are rebuilt
//! from checkpoints instead of being stored for every frame: a first backward
//! sweep keeps b_t every k frames; then, block by block, the k backward states
//! of the block are recomputed from the checkpoint above it, and the forward
//! filter runs through the block. Each backward state of a block is computed
//! straight from the next one into its own slot (no copies), and the forward
//! step and the smoothing share one pass per row, s_t overwriting the slot of
//! b_{t+1} (which is not needed again). Memory: about (⌈n/k⌉ + k + 1) dense
//! grids of 64 bytes per cell (k = ⌈√n⌉ by default: 2√n + 1 grids; for 500
//! frames of a 1000 × 1000 grid, 45 grids ≈ 2.9 GB — restrict the filter
//! geometry to a region of interest for big maps). Each observation is read
//! about three times, through the caller's `observation(t)` closure, which may reload it
//! from disk. Forward mode holds one grid and reads each frame once.
//! [`filter_sequence_spilled`] puts the checkpoints on disk and caps the
//! block at [`SPILLED_BLOCK_MAX`] frames: at most 18 grids in memory for any n.

use cogrid_dst_core::rules::{Conjunctive, Rule};
use cogrid_dst_core::Mass;
use cogrid_grid::{GridGeometry, MassGrid, Raster};
use rayon::prelude::*;

use super::age::Ager;
use super::step::{step_row, step_with, RowScratch};
use super::step_tables::StepTables;
use crate::checkpoints::Checkpoints;
use crate::extent::Placement;
use crate::{BgmapError, FilterCombination, FilterMode, FilterParams, Observation};
use cogrid_dst_core::rules::one_set::map_priority_dense;

/// Filters frames `0..frames` as [`FilterParams::mode`] says and hands each
/// filtered grid (over `geometry`) to `emit(t, grid)`, in time order.
///
/// `observation(t)` returns frame t's observation (any [`Observation`]; a
/// reference works). Forward + backward calls it several times per frame,
/// out of order; the other modes once per frame, in order.
///
/// The callbacks may fail with the caller's own error type `X` (any type a
/// [`BgmapError`] converts into, `BgmapError` itself included); the filter's
/// own errors are converted with `X::from`.
///
/// # Errors
///
/// [`BgmapError::BadParams`] on rates outside [0, 1], a lattice or geometry
/// mismatch of an observation, a rule error, or the first error of a callback
/// (returned as is).
///
/// # Examples
///
/// ```
/// use cogrid_bgmap::{filter_sequence, BgmapError, FilterMode, FilterParams};
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 3, 3).unwrap();
/// let frames = [FocalSet::F, FocalSet::THETA, FocalSet::F];
/// let grids: Vec<_> = frames.iter().map(|&a| CategoricalGrid::filled(g, a)).collect();
/// let params = FilterParams { mode: FilterMode::ForwardBackward, ..FilterParams::default() };
/// let mut free = vec![];
/// filter_sequence(g, &params, 3, |t| Ok::<_, BgmapError>(&grids[t]), |_, s| {
///     free.push(s[(1, 1)].get(FocalSet::F));
///     Ok(())
/// }).unwrap();
/// // The unobserved middle frame is filled in from both sides.
/// assert!(free[1] > 0.9);
/// ```
pub fn filter_sequence<O, F, E, X>(
    geometry: GridGeometry,
    params: &FilterParams,
    frames: usize,
    observation: F,
    emit: E,
) -> Result<(), X>
where
    O: Observation,
    F: FnMut(usize) -> Result<O, X>,
    E: FnMut(usize, &MassGrid) -> Result<(), X>,
    X: From<BgmapError>,
{
    filter_sequence_spilled(geometry, params, frames, None, observation, emit)
}

/// Most grids forward + backward holds in memory when its checkpoints go to
/// disk: the block of recomputed backward states is at most this long
/// (unless [`FilterParams::backward_checkpoint`] sets it).
pub const SPILLED_BLOCK_MAX: usize = 16;

/// [`filter_sequence`], with forward + backward's checkpoints written into a
/// folder inside `spill` (removed at the end) when given: memory then holds
/// at most [`SPILLED_BLOCK_MAX`] + 2 grids whatever the sequence's length,
/// instead of about 2√n. The grids emitted are the same, bit for bit.
///
/// # Errors
///
/// As [`filter_sequence`], and [`BgmapError::Checkpoint`] when a checkpoint
/// cannot be written or read back (it names the file).
pub fn filter_sequence_spilled<O, F, E, X>(
    geometry: GridGeometry,
    params: &FilterParams,
    frames: usize,
    spill: Option<&std::path::Path>,
    mut observation: F,
    mut emit: E,
) -> Result<(), X>
where
    O: Observation,
    F: FnMut(usize) -> Result<O, X>,
    E: FnMut(usize, &MassGrid) -> Result<(), X>,
    X: From<BgmapError>,
{
    params.validate()?;
    let mut state = Raster::filled(geometry, Mass::vacuous());
    match params.mode {
        FilterMode::Off => {
            for t in 0..frames {
                promote_into(&observation(t)?, &mut state)?;
                emit(t, &state)?;
            }
            Ok(())
        }
        FilterMode::Forward => {
            let tables = StepTables::new(Ager::of(params)?, params.combination);
            for t in 0..frames {
                step_with(
                    &tables,
                    params.combination,
                    None,
                    &mut state,
                    &observation(t)?,
                )?;
                emit(t, &state)?;
            }
            Ok(())
        }
        FilterMode::ForwardBackward => smooth(geometry, params, frames, spill, observation, emit),
    }
}

/// The smallest k with k² ≥ n (at least 1).
fn ceil_sqrt(n: usize) -> usize {
    let mut k = (n as f64).sqrt() as usize;
    while k * k < n {
        k += 1;
    }
    k.max(1)
}

fn smooth<O, F, E, X>(
    geometry: GridGeometry,
    params: &FilterParams,
    n: usize,
    spill: Option<&std::path::Path>,
    mut observation: F,
    mut emit: E,
) -> Result<(), X>
where
    O: Observation,
    F: FnMut(usize) -> Result<O, X>,
    E: FnMut(usize, &MassGrid) -> Result<(), X>,
    X: From<BgmapError>,
{
    if n == 0 {
        return Ok(());
    }
    let k = match (params.backward_checkpoint, spill) {
        (0, None) => ceil_sqrt(n),
        (0, Some(_)) => ceil_sqrt(n).min(SPILLED_BLOCK_MAX),
        (k, _) => k,
    };
    let comb = params.combination;
    let tables = StepTables::new(Ager::of(params)?, comb);
    // Sweep 1: checkpoints b_t for t = k, 2k, … < n (b_0 is never needed).
    // Pushed latest first: checkpoint p holds b_{(m − p)·k}, m = ⌊(n − 1)/k⌋.
    let mut checkpoints = Checkpoints::new(spill)?;
    let m = (n - 1) / k;
    let mut b = Raster::filled(geometry, Mass::vacuous());
    for t in (1..n).rev() {
        step_with(&tables, comb, None, &mut b, &observation(t)?)?;
        if t % k == 0 {
            checkpoints.push(&b)?;
        }
    }
    let mut f = Raster::filled(geometry, Mass::vacuous());
    // block[i] = b_{start + 1 + i}, i < end − start; then s_{start + i}.
    let mut block: Vec<MassGrid> = Vec::with_capacity(k);
    block.push(b);
    for start in (0..n).step_by(k) {
        let end = (start + k).min(n);
        let len = end - start;
        while block.len() < len {
            block.push(Raster::filled(geometry, Mass::vacuous()));
        }
        if end == n {
            block[len - 1].cells_mut().fill(Mass::vacuous());
        } else {
            checkpoints.load_into(m - end / k, &mut block[len - 1])?;
        }
        // Each backward state straight from the next one: no copies.
        for t in (start + 1..end).rev() {
            let (lo, hi) = block.split_at_mut(t - start);
            let prev = &hi[0];
            step_with(
                &tables,
                comb,
                Some(prev),
                &mut lo[t - start - 1],
                &observation(t)?,
            )?;
        }
        for t in start..end {
            let slot = &mut block[t - start];
            forward_and_smooth(&tables, comb, &mut f, slot, &observation(t)?)?;
            emit(t, slot)?;
        }
    }
    Ok(())
}

/// One pass per row: the forward step f ← C(Dis(f), o), then, in place on
/// `bs` (holding b_{t+1}), s = C_s(f, Dis(b_{t+1})).
fn forward_and_smooth<O: Observation + ?Sized>(
    tables: &StepTables,
    comb: FilterCombination,
    f: &mut MassGrid,
    bs: &mut MassGrid,
    obs: &O,
) -> Result<(), BgmapError> {
    let place = Placement::of(f.geometry(), obs.geometry())?;
    let w = f.width().max(1);
    let ager = tables.ager();
    f.cells_mut()
        .par_chunks_mut(w)
        .zip(bs.cells_mut().par_chunks_mut(w))
        .enumerate()
        .try_for_each_init(
            || RowScratch::new(place.width),
            |scratch, (r, (frow, brow))| -> Result<(), BgmapError> {
                step_row(tables, comb, &place, obs, r, None, frow, scratch)?;
                for (fm, bm) in frow.iter().zip(brow.iter_mut()) {
                    let pred = ager.apply(bm);
                    *bm = smooth_cell(comb, fm, &pred)?;
                }
                Ok(())
            },
        )
}

/// C_s on one cell: conflicts go to the forward estimate (see the module doc).
#[inline]
fn smooth_cell(comb: FilterCombination, f: &Mass, pred: &Mass) -> Result<Mass, BgmapError> {
    Ok(match comb {
        FilterCombination::ObservationPriority => map_priority_dense(f, pred),
        FilterCombination::Conjunctive => Conjunctive.combine(f, pred)?,
    })
}

/// Writes `obs` into `state` (vacuous outside its window).
fn promote_into<O: Observation + ?Sized>(obs: &O, state: &mut MassGrid) -> Result<(), BgmapError> {
    let p = Placement::of(state.geometry(), obs.geometry())?;
    let w = state.width().max(1);
    state
        .cells_mut()
        .par_chunks_mut(w)
        .enumerate()
        .for_each(|(r, row)| {
            row.fill(Mass::vacuous());
            if p.covers_row(r) {
                obs.masses(
                    p.obs_row_of(r),
                    p.obs_col,
                    &mut row[p.map_col..p.map_col + p.width],
                );
            }
        });
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ceil_sqrt_is_right() {
        for (n, k) in [(0, 1), (1, 1), (2, 2), (4, 2), (5, 3), (500, 23)] {
            assert_eq!(ceil_sqrt(n), k, "{n}");
        }
    }
}
