//! Classification: the paper's equation from a cell's longest runs to a map set
//! of Θ_M = {P, I, S}, and the conversions of a background map.
//!
//! With w_f, w_i, w_s the longest passable, immovable and static runs and w_o
//! the longest occupied run (the paper's |w_i + w_s|):
//!
//! ```text
//! s_c = P    if w_f ≥ t_f
//!       I    else if w_o ≥ t_o and w_i ≥ w_s
//!       S    else if w_o ≥ t_o and w_s > w_i
//!       Θ_M  otherwise
//! ```
//!
//! When w_i = w_s = 0 (occupancy never seen with a class) the tie gives I,
//! or {I, S} with [`UnclassifiedOccupancy::ImmovableOrStatic`].
//!
//! With [`PassableRule::MotionEvidence`] the first line reads
//! "P if w_f ≥ t_f or departures ≥ min_departures" (see [`crate::Departures`]).

use cogrid_dst_core::{MapMass, MapSet};
use cogrid_grid::{GridGeometry, MapGrid, Raster};
use rayon::prelude::*;

use crate::{CellRuns, Departures, MapParams, PassableRule, UnclassifiedOccupancy};

/// The map set of one cell from its run counters (the paper's equation).
///
/// ```
/// use cogrid_bgmap::{classify_cell, Category, CellRuns, MapParams};
/// use cogrid_dst_core::MapSet;
/// let mut c = CellRuns::default();
/// for _ in 0..5 { c.push(Category::Static, false); }
/// assert_eq!(classify_cell(&c, &MapParams::default()), MapSet::S);
/// for _ in 0..30 { c.push(Category::Passable, false); }
/// assert_eq!(classify_cell(&c, &MapParams::default()), MapSet::P);
/// ```
#[inline]
pub fn classify_cell(c: &CellRuns, p: &MapParams) -> MapSet {
    let (w_f, w_i, w_s, w_o) = (
        u32::from(c.w_f()),
        u32::from(c.w_i()),
        u32::from(c.w_s()),
        u32::from(c.w_o()),
    );
    if w_f >= p.t_f {
        MapSet::P
    } else if w_o >= p.t_o {
        if w_i == 0 && w_s == 0 && p.unclassified == UnclassifiedOccupancy::ImmovableOrStatic {
            MapSet::I | MapSet::S
        } else if w_i >= w_s {
            MapSet::I
        } else {
            MapSet::S
        }
    } else {
        MapSet::THETA
    }
}

/// The map set of one cell from its run counters and its departures: the
/// paper's equation, and under [`PassableRule::MotionEvidence`] also P when
/// `d.count() ≥ p.min_departures`.
#[inline]
pub(crate) fn classify_cell_with_motion(c: &CellRuns, d: Departures, p: &MapParams) -> MapSet {
    if p.passable == PassableRule::MotionEvidence && u32::from(d.count()) >= p.min_departures {
        MapSet::P
    } else {
        classify_cell(c, p)
    }
}

/// Classifies every cell (rows in parallel); `departures` is empty when the
/// accumulation did not count them (then the paper's rule applies).
pub(crate) fn classify_cells(
    g: &GridGeometry,
    cells: &[CellRuns],
    departures: &[Departures],
    p: &MapParams,
) -> MapGrid {
    let mut out = vec![MapSet::THETA; cells.len()];
    if departures.len() == cells.len() {
        out.par_iter_mut()
            .zip(cells.par_iter().zip(departures.par_iter()))
            .with_min_len(4096)
            .for_each(|(o, (c, &d))| *o = classify_cell_with_motion(c, d, p));
    } else {
        out.par_iter_mut()
            .zip(cells.par_iter())
            .with_min_len(4096)
            .for_each(|(o, c)| *o = classify_cell(c, p));
    }
    Raster::from_vec(*g, out).expect("one map set per cell")
}

/// The background map as map masses (categorical: m(s_c) = 1).
#[allow(
    clippy::missing_panics_doc,
    reason = "one mass is collected per cell of the map's geometry"
)]
pub fn map_masses(map: &MapGrid) -> Raster<MapMass> {
    let cells: Vec<MapMass> = map
        .cells()
        .par_iter()
        .map(|&s| MapMass::categorical(s))
        .collect();
    Raster::from_vec(*map.geometry(), cells).expect("one mass per cell")
}

#[cfg(test)]
mod tests {
    #[test]
    fn busy_lane_is_passable_by_motion_only() {
        use crate::{
            classify::classify_cell_with_motion, Category, CellRuns, Departures, MapParams,
            PassableRule, RunKind,
        };
        use cogrid_dst_core::MapSet;
        let (mut c, mut d) = (CellRuns::default(), Departures::default());
        // A busy lane seen from a fixed sensor: cars stand 6 frames, gaps of 8.
        for _ in 0..4 {
            for cat in [[Category::Static; 6], [Category::Passable; 6]].concat() {
                c.push(cat, false);
                d.push(cat, c.current(RunKind::Passable), 5);
            }
        }
        let paper = MapParams::default();
        let motion = MapParams {
            passable: PassableRule::MotionEvidence,
            ..paper
        };
        assert_eq!(classify_cell_with_motion(&c, d, &paper), MapSet::S);
        assert_eq!(classify_cell_with_motion(&c, d, &motion), MapSet::P);
    }
}
