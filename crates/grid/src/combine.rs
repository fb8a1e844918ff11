//! Cell-by-cell fusion of grids over their lattice overlap, in parallel over rows.
//!
//! [`combine`], [`combine_in_place`] and [`combine_into`] fuse two grids with
//! any [`Rule`]; [`fold`] fuses many onto a target geometry; [`zip_overlap`]
//! and [`try_zip_overlap`] run any per-cell function over an overlap (for
//! accumulators of another cell type). Work is split over rows with rayon
//! (feature `parallel`, on by default)
//! when the overlap has at least [`PARALLEL_MIN_CELLS`] cells, and runs
//! sequentially below that. The rule's first argument is always the grid being
//! written (`a`, or the fold's accumulator), which matters for asymmetric rules
//! such as [`MapPriority`](dst::rules::MapPriority) (the map goes first).
//!
//! Whole rows go to the rule's batch methods ([`Rule::combine_slice`],
//! [`Rule::combine_categorical_slice`] and their `_assign` forms): dst-core's
//! fast kernels for the rules that have them, the per-cell loop otherwise. A
//! `&dyn Rule` costs one virtual call per row, so it runs at the speed of the
//! concrete type; the rule may borrow its parameters (no `'static` bound).

use dst::rules::Rule;
use dst::{FocalSet, Mass, MassError};
#[cfg(feature = "parallel")]
use rayon::prelude::*;

use crate::{GridError, GridGeometry, Overlap, Raster};

/// Overlaps with fewer cells than this are processed on the calling thread.
pub const PARALLEL_MIN_CELLS: usize = 1 << 15;

/// A cell type a [`Rule`] can fuse: [`FocalSet`] (categorical) or [`Mass`] (dense).
///
/// Each method forwards to the rule's own (batch) method for this cell type,
/// so the rule's fast kernels run whether it is passed by concrete type or as
/// a `&dyn Rule`.
pub trait Fusable: Copy + Send + Sync {
    /// Total ignorance: Θ, or the vacuous mass.
    const VACUOUS: Self;
    /// `rule(a, b)` on one cell.
    ///
    /// # Errors
    ///
    /// The rule's error.
    fn fuse<R: Rule + ?Sized>(rule: &R, a: &Self, b: &Self) -> Result<Self, MassError>;
    /// `out[i] = rule(a[i], b[i])` over a row ([`Rule::combine_slice`] or
    /// [`Rule::combine_categorical_slice`]).
    ///
    /// # Errors
    ///
    /// [`MassError::LengthMismatch`] or the rule's first error.
    fn fuse_slice<R: Rule + ?Sized>(
        rule: &R,
        a: &[Self],
        b: &[Self],
        out: &mut [Self],
    ) -> Result<(), MassError>;
    /// `acc[i] = rule(acc[i], b[i])` over a row ([`Rule::combine_assign`] or
    /// [`Rule::combine_categorical_assign`]).
    ///
    /// # Errors
    ///
    /// [`MassError::LengthMismatch`] or the rule's first error.
    fn fuse_assign<R: Rule + ?Sized>(
        rule: &R,
        acc: &mut [Self],
        b: &[Self],
    ) -> Result<(), MassError>;
}

impl Fusable for FocalSet {
    const VACUOUS: Self = FocalSet::THETA;
    #[inline(always)]
    fn fuse<R: Rule + ?Sized>(rule: &R, a: &Self, b: &Self) -> Result<Self, MassError> {
        rule.combine_categorical(*a, *b)
    }
    #[inline(always)]
    fn fuse_slice<R: Rule + ?Sized>(
        rule: &R,
        a: &[Self],
        b: &[Self],
        out: &mut [Self],
    ) -> Result<(), MassError> {
        rule.combine_categorical_slice(a, b, out)
    }
    #[inline(always)]
    fn fuse_assign<R: Rule + ?Sized>(
        rule: &R,
        acc: &mut [Self],
        b: &[Self],
    ) -> Result<(), MassError> {
        rule.combine_categorical_assign(acc, b)
    }
}

impl Fusable for Mass {
    const VACUOUS: Self = Mass::vacuous();
    #[inline(always)]
    fn fuse<R: Rule + ?Sized>(rule: &R, a: &Self, b: &Self) -> Result<Self, MassError> {
        rule.combine(a, b)
    }
    #[inline(always)]
    fn fuse_slice<R: Rule + ?Sized>(
        rule: &R,
        a: &[Self],
        b: &[Self],
        out: &mut [Self],
    ) -> Result<(), MassError> {
        rule.combine_slice(a, b, out)
    }
    #[inline(always)]
    fn fuse_assign<R: Rule + ?Sized>(
        rule: &R,
        acc: &mut [Self],
        b: &[Self],
    ) -> Result<(), MassError> {
        rule.combine_assign(acc, b)
    }
}

/// Runs `job(state, (i, row))` on every `width`-cell row of `rows`: on the
/// calling thread when `work` (cells to process) is below
/// [`PARALLEL_MIN_CELLS`], else with rayon, each task taking at least
/// `PARALLEL_MIN_CELLS / 4` cells of `row_work` cells a row. `init` makes the
/// scratch state (once, or once per rayon task). Stops at the first error.
fn for_each_row<T, S, E, I, J>(
    rows: &mut [T],
    width: usize,
    work: usize,
    row_work: usize,
    init: I,
    job: J,
) -> Result<(), E>
where
    T: Send,
    E: Send,
    I: Fn() -> S + Sync + Send,
    J: Fn(&mut S, (usize, &mut [T])) -> Result<(), E> + Sync + Send,
{
    #[cfg(feature = "parallel")]
    if work >= PARALLEL_MIN_CELLS {
        return rows
            .par_chunks_mut(width)
            .enumerate()
            .with_min_len((PARALLEL_MIN_CELLS / 4 / row_work).max(1))
            .try_for_each_init(init, job);
    }
    #[cfg(not(feature = "parallel"))]
    let _ = (work, row_work);
    let mut state = init();
    rows.chunks_mut(width)
        .enumerate()
        .try_for_each(|r| job(&mut state, r))
}

/// Runs `job(state, row_of_a, row_of_b)` on every row of the overlap of `a`
/// and `b` (the two slices are the overlap's stretch of that row in each
/// grid), through [`for_each_row`], and returns the overlap.
fn zip_overlap_rows<A, B, S, E, I, J>(
    a: &mut Raster<A>,
    b: &Raster<B>,
    init: I,
    job: J,
) -> Result<Overlap, GridError>
where
    A: Send,
    B: Sync,
    E: Send + Into<GridError>,
    I: Fn() -> S + Sync + Send,
    J: Fn(&mut S, &mut [A], &[B]) -> Result<(), E> + Sync + Send,
{
    let ov = a.geometry().overlap(b.geometry())?;
    if ov.is_empty() {
        return Ok(ov);
    }
    let (wa, wb) = (ov.in_a, ov.in_b);
    let (aw, bw) = (a.width(), b.width());
    let bcells = b.cells();
    let rows = &mut a.cells_mut()[wa.row * aw..(wa.row + wa.height) * aw];
    for_each_row(rows, aw, wa.len(), wa.width, init, |s, (i, arow)| {
        let bs = (wb.row + i) * bw + wb.col;
        job(
            s,
            &mut arow[wa.col..wa.col + wa.width],
            &bcells[bs..bs + wb.width],
        )
    })
    .map_err(Into::into)?;
    Ok(ov)
}

/// Runs `f(cell_of_a, cell_of_b)` on every cell of the overlap of `a` and `b`
/// (cells of `a` outside it are untouched) and returns the overlap.
///
/// # Errors
///
/// [`GridError::LatticeMismatch`] if the grids are not on one lattice;
/// the first error of `f` (then `a` may be partly updated).
pub fn try_zip_overlap<A, B, E, F>(
    a: &mut Raster<A>,
    b: &Raster<B>,
    f: F,
) -> Result<Overlap, GridError>
where
    A: Send,
    B: Sync,
    E: Send + Into<GridError>,
    F: Fn(&mut A, &B) -> Result<(), E> + Sync,
{
    zip_overlap_rows(
        a,
        b,
        || (),
        |_, arow, brow| -> Result<(), E> {
            for (x, y) in arow.iter_mut().zip(brow) {
                f(x, y)?;
            }
            Ok(())
        },
    )
}

/// Infallible [`try_zip_overlap`]: `f(cell_of_a, cell_of_b)` over the overlap.
///
/// # Errors
///
/// [`GridError::LatticeMismatch`] if the grids are not on one lattice.
///
/// # Examples
///
/// ```
/// use cogrid_grid::{combine::zip_overlap, GridGeometry, Raster};
/// let a_geo = GridGeometry::new(0.0, 0.0, 1.0, 3, 1).unwrap();
/// let b_geo = GridGeometry::new(1.0, 0.0, 1.0, 5, 1).unwrap();
/// let mut counts = Raster::filled(a_geo, 0u32);
/// let obs = Raster::filled(b_geo, 1u32);
/// zip_overlap(&mut counts, &obs, |c, o| *c += o).unwrap();
/// assert_eq!(counts.cells(), &[0, 1, 1]);
/// ```
pub fn zip_overlap<A, B, F>(a: &mut Raster<A>, b: &Raster<B>, f: F) -> Result<Overlap, GridError>
where
    A: Send,
    B: Sync,
    F: Fn(&mut A, &B) + Sync,
{
    try_zip_overlap(a, b, |x, y| {
        f(x, y);
        Ok::<(), GridError>(())
    })
}

/// Fuses `b` into `a` in place: every cell of `a` inside `b` becomes
/// `rule(a, b)`; cells of `a` outside `b` are unchanged; `a` keeps its
/// geometry.
///
/// # Errors
///
/// [`GridError::LatticeMismatch`] if the grids are not on one lattice, or the
/// rule's error (then `a` may be partly fused).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::MapPriority, FocalSet};
/// use cogrid_grid::{combine::combine_in_place, CategoricalGrid, GridGeometry};
/// let map_geo = GridGeometry::new(0.0, 0.0, 1.0, 2, 1).unwrap();
/// let mut map = CategoricalGrid::filled(map_geo, FocalSet::P);
/// let obs = CategoricalGrid::filled(GridGeometry::new(1.0, 0.0, 1.0, 1, 1).unwrap(), FocalSet::O);
/// combine_in_place(&mut map, &obs, &MapPriority).unwrap();
/// assert_eq!(map.cells(), &[FocalSet::P, FocalSet::D]); // O on P → D
/// ```
pub fn combine_in_place<T: Fusable, R: Rule + ?Sized>(
    a: &mut Raster<T>,
    b: &Raster<T>,
    rule: &R,
) -> Result<(), GridError> {
    zip_overlap_rows(a, b, || (), |_, seg, brow| T::fuse_assign(rule, seg, brow))?;
    Ok(())
}

/// `rule(a, b)` as a new grid of `a`'s geometry (cells of `a` outside `b` are
/// copied). Same as cloning `a` and [`combine_in_place`].
///
/// # Errors
///
/// As [`combine_in_place`]: a lattice mismatch or the rule's error.
pub fn combine<T: Fusable, R: Rule + ?Sized>(
    a: &Raster<T>,
    b: &Raster<T>,
    rule: &R,
) -> Result<Raster<T>, GridError> {
    let mut out = a.clone();
    combine_in_place(&mut out, b, rule)?;
    Ok(out)
}

/// Writes `rule(a, b)` into `out`, which must have `a`'s size (its geometry is
/// set to `a`'s); reuses `out`'s buffer, streaming `a` and `b` once. Cells of
/// `a` outside `b` are copied.
///
/// # Errors
///
/// [`GridError::SizeMismatch`] if `out` and `a` differ in size, [`GridError::LatticeMismatch`] if the grids are not on one lattice,
/// or the rule's error.
pub fn combine_into<T: Fusable, R: Rule + ?Sized>(
    out: &mut Raster<T>,
    a: &Raster<T>,
    b: &Raster<T>,
    rule: &R,
) -> Result<(), GridError> {
    if out.width() != a.width() || out.height() != a.height() {
        return Err(GridError::SizeMismatch {
            expected: format!("{}×{}", a.width(), a.height()),
            found: format!("{}×{}", out.width(), out.height()),
        });
    }
    let ov = a.geometry().overlap(b.geometry())?;
    out.set_geometry(*a.geometry());
    let (wa, wb) = (ov.in_a, ov.in_b);
    let (aw, bw) = (a.width(), b.width());
    let (acells, bcells) = (a.cells(), b.cells());
    let row_job = |(r, orow): (usize, &mut [T])| -> Result<(), MassError> {
        let arow = &acells[r * aw..(r + 1) * aw];
        if ov.is_empty() || r < wa.row || r >= wa.row + wa.height {
            orow.copy_from_slice(arow);
            return Ok(());
        }
        let bs = (wb.row + r - wa.row) * bw + wb.col;
        let brow = &bcells[bs..bs + wb.width];
        let (c0, c1) = (wa.col, wa.col + wa.width);
        orow[..c0].copy_from_slice(&arow[..c0]);
        orow[c1..].copy_from_slice(&arow[c1..]);
        T::fuse_slice(rule, &arow[c0..c1], brow, &mut orow[c0..c1])
    };
    if aw == 0 {
        return Ok(());
    }
    for_each_row(
        out.cells_mut(),
        aw,
        acells.len(),
        aw,
        || (),
        |_, r| row_job(r),
    )
    .map_err(GridError::from)
}

/// Folds many grids onto `target`: each target cell is the left fold
/// `rule(…rule(rule(g₁, g₂), g₃)…)` of the grids covering it, in order; cells
/// no grid covers are vacuous. Correct for any rule (vacuous need not be its
/// neutral element: the first covering grid's cell is copied, not combined).
/// Every grid must be on `target`'s lattice.
///
/// # Errors
///
/// [`GridError::LatticeMismatch`] if a grid is not on `target`'s lattice, or
/// the rule's error.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::{rules::Conjunctive, FocalSet};
/// use cogrid_grid::{combine::fold, CategoricalGrid, GridGeometry, Lattice};
/// let a = CategoricalGrid::filled(GridGeometry::new(0.0, 0.0, 1.0, 2, 1).unwrap(), FocalSet::O);
/// let b = CategoricalGrid::filled(GridGeometry::new(1.0, 0.0, 1.0, 2, 1).unwrap(), FocalSet::P);
/// let target = Lattice::new(1.0).unwrap().map_size([a.geometry(), b.geometry()]).unwrap().unwrap();
/// let fused = fold(target, [&a, &b], &Conjunctive).unwrap();
/// assert_eq!(fused.cells(), &[FocalSet::O, FocalSet::D, FocalSet::P]);
/// ```
pub fn fold<'a, T, R, I>(target: GridGeometry, grids: I, rule: &R) -> Result<Raster<T>, GridError>
where
    T: Fusable + 'a,
    R: Rule + ?Sized,
    I: IntoIterator<Item = &'a Raster<T>>,
{
    let mut acc: Raster<T> = Raster::filled(target, T::VACUOUS);
    // "Covered yet" flag per target cell, beside the accumulator.
    let mut seen = vec![false; target.len()];
    let w = target.width;
    for g in grids {
        let ov = target.overlap(g.geometry())?;
        if ov.is_empty() {
            continue;
        }
        let (wa, wb, gw) = (ov.in_a, ov.in_b, g.width());
        let gcells = g.cells();
        let span = wa.row * w..(wa.row + wa.height) * w;
        let row_job = |(i, (arow, srow)): (usize, (&mut [T], &mut [bool]))| {
            let bs = (wb.row + i) * gw + wb.col;
            let brow = &gcells[bs..bs + wb.width];
            let cols = wa.col..wa.col + wa.width;
            let (seg, sseg) = (&mut arow[cols.clone()], &mut srow[cols]);
            if sseg.iter().all(|&s| !s) {
                // First grid on this stretch: copy.
                seg.copy_from_slice(brow);
                sseg.fill(true);
                return Ok(());
            }
            if sseg.iter().all(|&s| s) {
                return T::fuse_assign(rule, seg, brow);
            }
            for ((x, s), y) in seg.iter_mut().zip(sseg).zip(brow) {
                if *s {
                    *x = T::fuse(rule, x, y)?;
                } else {
                    *x = *y;
                    *s = true;
                }
            }
            Ok::<(), MassError>(())
        };
        let acc_rows = &mut acc.cells_mut()[span.clone()];
        let seen_rows = &mut seen[span];
        #[cfg(feature = "parallel")]
        if wa.len() >= PARALLEL_MIN_CELLS {
            acc_rows
                .par_chunks_mut(w)
                .zip(seen_rows.par_chunks_mut(w))
                .enumerate()
                .with_min_len((PARALLEL_MIN_CELLS / 4 / wa.width).max(1))
                .try_for_each(row_job)?;
            continue;
        }
        acc_rows
            .chunks_mut(w)
            .zip(seen_rows.chunks_mut(w))
            .enumerate()
            .try_for_each(row_job)?;
    }
    Ok(acc)
}
