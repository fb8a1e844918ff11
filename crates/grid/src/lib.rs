//! Evidential rasters on one East-North-Up lattice.
//!
//! [`GridGeometry`] places a grid (metres, ENU, lower-left origin, row 0 south);
//! [`Lattice`] keeps every grid of a run on one set of cell lines, so grids
//! overlap by integer [`Window`]s; [`Raster`] holds cells; [`CategoricalGrid`]
//! stores binary masses as one [`FocalSet`](dst::FocalSet) byte per cell,
//! [`MassGrid`] one dense mass per cell, [`MapGrid`] one map-frame set.
//!
//! - [`combine`]: fuse grids with any rule (in parallel over rows), fold many;
//! - [`decision`]: mass → label, per-class counts; [`convert`]: between kinds;
//! - `render` (feature `render`): PNG pictures in the paper's colours, with a legend;
//! - `io` (feature `io`): `.npy` + JSON sidecar, ROS map_server export, atomic writes.
//!
//! Features, all on by default: `render` (the `image` crate), `io` (serde,
//! serde_json, tempfile; also the serde derives of [`GridGeometry`] and
//! [`Extent`]), `parallel` (rayon: fusion and [`Raster::map`] split rows over
//! threads; without it they run on the calling thread, with the same
//! results). With `default-features = false` the crate needs only dst-core,
//! re-exported as [`dst`] so one dependency is enough:
//!
//! ```
//! use cogrid_grid::dst::{rules::Conjunctive, FocalSet};
//! use cogrid_grid::{combine, CategoricalGrid, GridGeometry};
//! let g = GridGeometry::new(0.0, 0.0, 1.0, 2, 1).unwrap();
//! let fused = combine::combine(&CategoricalGrid::filled(g, FocalSet::O), &CategoricalGrid::filled(g, FocalSet::P), &Conjunctive).unwrap();
//! assert_eq!(fused.cells(), &[FocalSet::D; 2]);
//! ```
//!
//! ```
//! use cogrid_dst_core::{rules::Conjunctive, FocalSet};
//! use cogrid_grid::{combine, CategoricalGrid, GridGeometry};
//! let g = GridGeometry::new(0.0, 0.0, 0.5, 4, 4).unwrap();
//! let a = CategoricalGrid::filled(g, FocalSet::O);
//! let b = CategoricalGrid::filled(g, FocalSet::P);
//! let fused = combine::combine(&a, &b, &Conjunctive).unwrap();
//! assert!(fused.cells().iter().all(|&s| s == FocalSet::D));
//! ```
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

/// The DST core this crate is built on (`cogrid-dst-core`): masses, rules, decisions.
pub extern crate cogrid_dst_core as dst;

mod cell_rect;
pub mod combine;
pub mod convert;
pub mod decision;
mod error;
mod geometry;
#[cfg(any(feature = "io", feature = "render"))]
pub mod io;
mod lattice;
mod raster;
#[cfg(feature = "render")]
pub mod render;
mod window;

pub use cell_rect::CellRect;
pub use error::{GeometryFault, GridError};
pub use geometry::{Extent, GridGeometry};
pub use lattice::{Lattice, Overlap, LATTICE_TOLERANCE, RESOLUTION_TOLERANCE};
pub use raster::{CategoricalGrid, MapGrid, MassGrid, Raster};
pub use window::Window;

/// The picture type of [`render`] (`image::RgbImage`), so callers need no `image` dependency.
#[cfg(feature = "render")]
pub use image::RgbImage;

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
