//! The two map passes over a whole sequence: map size deduction, then
//! accumulation, from a source that can be replayed.

use crate::{BgmapError, MapExtent, MapParams, Observation, RunAccumulator};

/// Runs pass 1 (map size) and pass 2 (accumulation) over the observations
/// that `source()` yields, in time order; `source` is called twice, once per
/// pass, so observations can be streamed from disk and never held together.
/// Returns the accumulator: classify it with [`RunAccumulator::classify`] or
/// other thresholds with [`RunAccumulator::classify_with`].
///
/// # Errors
///
/// [`BgmapError::BadParams`] if `params` are invalid; the first error an
/// item of `source()` yields, as is; [`BgmapError::LatticeMismatch`] if the
/// observations are not all on one lattice; [`BgmapError::NoObservations`] if
/// the first pass yields no observation with a cell.
///
/// # Examples
///
/// ```
/// use cogrid_bgmap::{accumulate_sequence, MapParams};
/// use cogrid_dst_core::{FocalSet, MapSet};
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// // A vehicle drives east; its 4×1 window sees road, and a pole at x = 1.0 m.
/// let frames: Vec<CategoricalGrid> = (0..40)
///     .map(|t| {
///         let x0 = 0.2 * (t / 10) as f64;
///         let mut g = CategoricalGrid::filled(GridGeometry::new(x0, 0.0, 0.2, 4, 1).unwrap(), FocalSet::F);
///         let pole = ((1.0 - x0) / 0.2).round() as i64;
///         if (0..4).contains(&pole) { g[(pole as usize, 0)] = FocalSet::I; }
///         g
///     })
///     .collect();
/// let acc = accumulate_sequence(&MapParams { t_f: 10, ..MapParams::default() }, || frames.iter().map(Ok)).unwrap();
/// let map = acc.classify();
/// assert_eq!(map.width(), 7);
/// assert_eq!(map[(0, 0)], MapSet::P);
/// assert_eq!(map[(5, 0)], MapSet::I);
/// ```
pub fn accumulate_sequence<O, I, S>(
    params: &MapParams,
    mut source: S,
) -> Result<RunAccumulator, BgmapError>
where
    O: Observation,
    I: IntoIterator<Item = Result<O, BgmapError>>,
    S: FnMut() -> I,
{
    params.validate()?;
    let mut ext = MapExtent::new();
    for obs in source() {
        ext.add(obs?.geometry())?;
    }
    let mut acc = RunAccumulator::new(ext.geometry()?, *params)?;
    for obs in source() {
        acc.add(&obs?)?;
    }
    Ok(acc)
}
