//! One frame's observations → one fused observation grid: combined cell by
//! cell (conjunctively by default) on the union of their windows, conflict
//! kept on ∅; projection and fusion run in parallel (rayon).
//!
//! Cells a source did not observe are vacuous (Θ) for it, the neutral element
//! of the conjunctive rule, so each source only changes the cells it touched.
//! Categorical observations fuse to a categorical grid (conjunctive: bitwise
//! AND of focal sets); if any observation is dense, the result is dense.

use cogrid_dst_core::rules::{Conjunctive, Rule};
use cogrid_dst_core::{FocalSet, Mass, MassError};
use cogrid_grid::{CategoricalGrid, MassGrid};
use rayon::prelude::*;

use crate::observe::lattice::CellRect;
use crate::observe::{
    FusedObservation, Observation, ObservationGrid, ObservationLattice, ObserveError, Projector,
    ScanInput,
};

/// Largest fused window (cells); sources farther apart than that are an error.
pub const MAX_FUSED_CELLS: usize = 1 << 30;

/// Rows per parallel task.
const ROWS_PER_TASK: usize = 32;

/// Fuses observations conjunctively (unnormalised: conflict stays on ∅).
///
/// # Errors
///
/// [`ObserveError::BadConfig`] if there is no observation (or their union is over
/// [`MAX_FUSED_CELLS`]), [`ObserveError::LatticeMismatch`] if they are not on one
/// lattice.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// use cogrid_lidar::observe::{fuse, Observation, ObservationGrid, ObservationStats, SourceId};
/// let obs = |id, x0: f64, set| {
///     let g = GridGeometry::new(x0, 0.0, 1.0, 2, 1).unwrap();
///     Observation { time: 0.0, source: SourceId(id), extent: g.extent(), stats: ObservationStats::default(),
///                   grid: ObservationGrid::Categorical(CategoricalGrid::filled(g, set)) }
/// };
/// // Source 0 sees x ∈ [0, 2) occupied, source 1 sees x ∈ [1, 3) free.
/// let f = fuse(0.0, &[obs(0, 0.0, FocalSet::O), obs(1, 1.0, FocalSet::F)]).unwrap();
/// let g = f.grid.as_categorical().unwrap();
/// assert_eq!(g.cells(), &[FocalSet::O, FocalSet::EMPTY, FocalSet::F]); // conflict where they overlap
/// ```
pub fn fuse(time: f64, observations: &[Observation]) -> Result<FusedObservation, ObserveError> {
    fuse_with(time, observations, &Conjunctive)
}

/// Fuses observations with `rule`, folding them in the given order onto a
/// vacuous grid (for a non-commutative rule, order matters).
///
/// # Errors
///
/// As [`fuse`], and [`ObserveError::Mass`] if `rule` fails on a cell.
#[allow(
    clippy::missing_panics_doc,
    reason = "the fused cells are allocated for the union's geometry"
)]
pub fn fuse_with<R: Rule>(
    time: f64,
    observations: &[Observation],
    rule: &R,
) -> Result<FusedObservation, ObserveError> {
    let first = observations
        .first()
        .ok_or_else(|| ObserveError::BadConfig("no observation to fuse".into()))?;
    let lattice = ObservationLattice::new(first.grid.geometry().resolution)?;
    let rects: Vec<CellRect> = observations
        .iter()
        .map(|o| lattice.rect_of(o.grid.geometry()))
        .collect::<Result<_, _>>()?;
    let sources = observations.iter().map(|o| o.source).collect();
    let union = rects
        .iter()
        .filter(|r| !r.is_empty())
        .fold(None::<CellRect>, |acc, r| {
            Some(acc.map_or(*r, |a| a.union(r)))
        });
    let Some(union) = union else {
        // Every observation is empty: the fused grid is the first's empty grid.
        return Ok(FusedObservation {
            time,
            sources,
            grid: first.grid.clone(),
            extent: first.extent,
        });
    };
    let cells = (union.width as u128) * (union.height as u128);
    if cells > MAX_FUSED_CELLS as u128 {
        return Err(ObserveError::BadConfig(format!(
            "the union window of this frame is {}×{} cells, over {MAX_FUSED_CELLS}: are the poses right?",
            union.width, union.height
        )));
    }
    let geo = lattice.geometry_of(&union);
    let (w, h) = (geo.width, geo.height);
    let all_categorical = observations
        .iter()
        .all(|o| matches!(o.grid, ObservationGrid::Categorical(_)));

    let grid = if all_categorical {
        let cells = fold_bands(
            &union,
            observations,
            &rects,
            w,
            h,
            FocalSet::THETA,
            |o, row, dst| {
                let ObservationGrid::Categorical(g) = &o.grid else {
                    unreachable!()
                };
                let src = &g.row(row)[..dst.len()];
                for (d, &s) in dst.iter_mut().zip(src) {
                    *d = rule.combine_categorical(*d, s)?;
                }
                Ok(())
            },
        )?;
        ObservationGrid::Categorical(CategoricalGrid::from_vec(geo, cells).expect("sized"))
    } else {
        let cells = fold_bands(
            &union,
            observations,
            &rects,
            w,
            h,
            Mass::vacuous(),
            |o, row, dst| {
                match &o.grid {
                    ObservationGrid::Categorical(g) => {
                        let src = &g.row(row)[..dst.len()];
                        for (d, &s) in dst.iter_mut().zip(src) {
                            *d = rule.combine(d, &Mass::categorical(s))?;
                        }
                    }
                    ObservationGrid::Dense(g) => {
                        let src = &g.row(row)[..dst.len()];
                        for (d, s) in dst.iter_mut().zip(src) {
                            *d = rule.combine(d, s)?;
                        }
                    }
                }
                Ok(())
            },
        )?;
        ObservationGrid::Dense(MassGrid::from_vec(geo, cells).expect("sized"))
    };
    Ok(FusedObservation {
        time,
        sources,
        extent: geo.extent(),
        grid,
    })
}

/// A `w × h` grid of `init` cells on the union window into which every
/// observation's overlapping rows are folded, one band of rows per parallel
/// task: `fold_row(o, src_row, dst)` folds the first `dst.len()` cells of row
/// `src_row` of `o` into `dst`.
fn fold_bands<T: Clone + Send>(
    union: &CellRect,
    observations: &[Observation],
    rects: &[CellRect],
    w: usize,
    h: usize,
    init: T,
    fold_row: impl Fn(&Observation, usize, &mut [T]) -> Result<(), MassError> + Sync,
) -> Result<Vec<T>, MassError> {
    let mut cells = vec![init; w * h];
    cells
        .par_chunks_mut(w * ROWS_PER_TASK)
        .enumerate()
        .try_for_each(|(band, out)| {
            let row0 = union.row0 + (band * ROWS_PER_TASK) as i64;
            for (o, r) in observations.iter().zip(rects) {
                for_overlap_rows(
                    union,
                    r,
                    row0,
                    out.len() / w,
                    |out_row, src_row, c_out, len| {
                        let start = out_row * w + c_out;
                        fold_row(o, src_row, &mut out[start..start + len])
                    },
                )?;
            }
            Ok(())
        })?;
    Ok(cells)
}

/// For output rows `band_row0 .. band_row0 + band_rows` (lattice rows) of the
/// union, calls `f(out_row_in_band, src_row, out_col, len)` for each row
/// where source rect `src` overlaps (from the source's first column).
fn for_overlap_rows<E>(
    union: &CellRect,
    src: &CellRect,
    band_row0: i64,
    band_rows: usize,
    mut f: impl FnMut(usize, usize, usize, usize) -> Result<(), E>,
) -> Result<(), E> {
    if src.is_empty() {
        return Ok(());
    }
    let r0 = band_row0.max(src.row0);
    let r1 = (band_row0 + band_rows as i64).min(src.row0 + src.height);
    let c_out = (src.col0 - union.col0) as usize;
    let len = src.width as usize;
    for row in r0..r1 {
        f(
            (row - band_row0) as usize,
            (row - src.row0) as usize,
            c_out,
            len,
        )?;
    }
    Ok(())
}

/// Projects one frame's scans — one per source, in parallel over sources —
/// and fuses them conjunctively. Returns the per-source observations (input
/// order) and the fused observation at `time`.
///
/// # Errors
///
/// The first projection error in input order ([`Projector::project`]), or a
/// fusion error ([`fuse`]: different lattices, no scan).
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::FocalSet;
/// use cogrid_lidar::observe::{observe_frame, ObservationLattice, Projector, ScanInput, SensorConfig, SourceId};
/// use cogrid_lidar::{PointCloud, Segmentation};
/// use nalgebra::{Isometry3, Translation3, UnitQuaternion};
/// // Two roadside units 10 m apart, each with one wall return 5 m east.
/// let mut cloud = PointCloud::default();
/// cloud.push(glam::Vec3::new(5.0, 0.0, -0.5), 0.0);
/// let seg = Segmentation { ground: vec![false], ground_z: vec![-2.0] };
/// let p = Projector::new(SensorConfig::roadside(), ObservationLattice::new(0.5).unwrap()).unwrap();
/// let at = |x| Isometry3::from_parts(Translation3::new(x, 0.0, 0.0), UnitQuaternion::identity());
/// let scans = [(&p, ScanInput::new(0.0, SourceId(0), &cloud, &seg, at(0.0))),
///              (&p, ScanInput::new(0.0, SourceId(1), &cloud, &seg, at(10.0)))];
/// let (obs, fused) = observe_frame(0.0, &scans).unwrap();
/// assert_eq!(obs.len(), 2);
/// assert_eq!(fused.grid.mass_at(5.1, 0.1).as_categorical(), Some(FocalSet::O));  // source 0's hit
/// assert_eq!(fused.grid.mass_at(10.1, 0.1).as_categorical(), Some(FocalSet::THETA)); // source 1's own cell, unobserved
/// assert_eq!(fused.grid.mass_at(13.0, 0.1).as_categorical(), Some(FocalSet::F));  // source 1's ray
/// ```
pub fn observe_frame(
    time: f64,
    scans: &[(&Projector, ScanInput<'_>)],
) -> Result<(Vec<Observation>, FusedObservation), ObserveError> {
    let observations: Vec<Observation> = scans
        .par_iter()
        .map(|(p, s)| p.project(s))
        .collect::<Vec<_>>()
        .into_iter()
        .collect::<Result<_, _>>()?;
    let fused = fuse(time, &observations)?;
    Ok((observations, fused))
}
