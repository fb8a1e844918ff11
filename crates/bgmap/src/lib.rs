//! The background map of a sequence, and its fusion with each instant's
//! observations into final grids (the paper's sections 4.1 and 5).
//!
//! Three passes over observation grids (anything implementing
//! [`Observation`]: [`CategoricalGrid`](cogrid_grid::CategoricalGrid),
//! [`MassGrid`](cogrid_grid::MassGrid), …), all on one ENU lattice:
//!
//! 1. **map size deduction** — [`MapExtent`] / [`map_geometry`]: the union of
//!    all observation windows;
//! 2. **accumulation** — [`RunAccumulator`]: per cell, 16 bytes of run
//!    counters ([`CellRuns`]; rules in [`runs`]) fed one observation at a
//!    time, then **classification** by the paper's equation
//!    ([`classify_cell`], thresholds t_f and t_o in [`MapParams`]) into a
//!    background map [`MapGrid`](cogrid_grid::MapGrid) (`Raster<MapSet>`) on
//!    Θ_M = {P, I, S};
//! 3. **final grids** — [`MapFusion`]: the refined map combined with each
//!    frame's observation by the map-priority rule (O on P → D).
//!
//! Optionally, observation grids are filtered through time first
//! ([`ForwardFilter`], [`filter_sequence`] with [`FilterMode`]).
//!
//! ```
//! use cogrid_bgmap::{accumulate_sequence, MapFusion, MapParams};
//! use cogrid_dst_core::{FocalSet, MapSet};
//! use cogrid_grid::{CategoricalGrid, GridGeometry};
//! let g = GridGeometry::new(0.0, 0.0, 0.2, 2, 1).unwrap();
//! // Cell 0 is road, cell 1 a wall, both seen 40 times.
//! let mut obs = CategoricalGrid::filled(g, FocalSet::F);
//! obs[(1, 0)] = FocalSet::I;
//! let acc = accumulate_sequence(&MapParams::default(), || (0..40).map(|_| Ok(&obs))).unwrap();
//! let map = acc.classify();
//! assert_eq!(map.cells(), &[MapSet::P, MapSet::I]);
//! // A car (occupancy) drives over both cells: on the road it is dynamic.
//! let car = CategoricalGrid::filled(g, FocalSet::O);
//! let fin = MapFusion::new(&map).fuse_categorical(&car).unwrap();
//! assert_eq!(fin.cells(), &[FocalSet::D, FocalSet::I]);
//! ```
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

mod accumulator;
mod background;
mod border;
mod category;
mod checkpoints;
mod classify;
mod error;
mod extent;
pub mod filter;
mod final_grid;
mod motion;
mod observation;
mod params;
pub mod runs;
pub mod smoother;
mod swept;

pub use accumulator::RunAccumulator;
pub use background::accumulate_sequence;
pub use border::uncertain_borders;
pub use category::Category;
pub use classify::{classify_cell, map_masses};
/// Moved to [`cogrid_dst_core::rules::one_set::map_priority`] (a one-set rule kernel); kept here for existing callers.
pub use cogrid_dst_core::rules::one_set::map_priority as map_priority_categorical_map;
pub use error::BgmapError;
pub use extent::{map_geometry, MapExtent};
pub use filter::{
    discount_dynamic, DynamicDecay, FilterCombination, FilterMode, FilterParams, ForwardFilter,
};
pub use final_grid::MapFusion;
pub(crate) use motion::{Departures, OccupiedSpan};
pub use observation::Observation;
pub use params::{BgmapParams, MapParams, PassableRule, UnclassifiedOccupancy};
pub use runs::{CellRuns, RunKind};
pub use smoother::{filter_sequence, filter_sequence_spilled, SPILLED_BLOCK_MAX};

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
