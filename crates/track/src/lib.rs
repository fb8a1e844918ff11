//! Objects above the evidential grid: the pseudo ground truth as tracked,
//! box-shaped, smoothed objects.
//!
//! Per frame, the dynamic (D) cells of the final grid are clustered, split
//! where the tracks' predictions claim different parts of a cluster (two
//! tracks are never fed one measurement) or where the shape says a cluster
//! holds several objects, and fitted with oriented boxes ([`boxfit`]). A
//! one-sided view is grown to the track's size away from the faces the
//! grid saw (free space right outside them). Measurements are assigned to
//! the tracks' constant-velocity predictions by eval's gated Hungarian
//! ([`Tracker`]); at the end, every track is smoothed offline by a
//! Rauch–Tung–Striebel smoother ([`motion`]) and gaps are bridged.
//!
//! ```
//! use cogrid_dst_core::FocalSet;
//! use cogrid_grid::{CategoricalGrid, GridGeometry};
//! use cogrid_track::{FrameInput, TrackConfig, Tracker};
//! let g = GridGeometry::new(0.0, 0.0, 0.2, 100, 100).unwrap();
//! let mut tracker = Tracker::new(&TrackConfig::default()).unwrap();
//! for k in 0..10 {
//!     let mut grid = CategoricalGrid::filled(g, FocalSet::F);
//!     for (c, r) in [(50, 50), (51, 50), (50, 51), (51, 51)] {
//!         grid[(c, r)] = FocalSet::D; // a pedestrian standing still
//!     }
//!     let frame = FrameInput { frame: k, time: 0.1 * k as f64, grid: &grid, evidence: &[], known: &[] };
//!     tracker.step(&frame).unwrap();
//! }
//! let tracks = tracker.finish().unwrap();
//! assert_eq!(tracks.tracks, 1);
//! let r = &tracks.rows[0];
//! assert!((r.obox.x - 10.2).abs() < 0.05 && (r.obox.y - 10.2).abs() < 0.05);
//! ```
//!
//! Units: metres, ENU (x east, y north), right-handed; headings in radians,
//! yaw of the length axis from +x, counter-clockwise, in (−π, π]; times in seconds.
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod boxfit;
mod config;
mod csv;
mod error;
mod input;
mod measure;
pub mod motion;
mod output;
mod segments;
mod smooth;
mod tracker;
mod traffic;

pub use boxfit::OrientedBox;
pub use config::{MotionKind, SizePriors, TrackConfig};
pub use csv::{read_tracks_csv, read_tracks_file, write_tracks_csv, TRACKS_HEADER};
pub use error::TrackError;
pub use input::{
    collect_evidence, lattice_cell, CellEvidence, FrameInput, KnownObject, LatticeCell,
};
pub use output::{ObjectClass, TrackRow, Tracks};
pub use segments::{split_oversized, static_objects, StaticBox};
pub use tracker::Tracker;
pub use traffic::{demote_traffic, occupied_by_traffic, TRAFFIC_MIN_TRAVEL};

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
