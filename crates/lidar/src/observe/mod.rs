//! Observation grids: one scan + pose → evidence on the common ENU lattice;
//! several sources at one instant → one fused observation grid.
//!
//! * [`ObservationLattice`] — the run's lattice and each scan's window;
//! * [`SensorConfig`] — per-source settings (serde, documented defaults);
//! * [`Projector`] — a scan ([`ScanInput`]) → an [`Observation`];
//! * [`free_space`] — how free space along the rays is rasterised (polar
//!   approximation vs the per-return reference), [`traverse_cells`] the 2-D
//!   lattice traversal;
//! * [`group_frames`] — scans of all sources → frames by timestamp;
//! * [`fuse`] / [`observe_frame`] — a frame's observations → a
//!   [`FusedObservation`] (conjunctive, conflict kept on ∅).
//!
//! Frames: points in the sensor frame, poses sensor → ENU (metres,
//! right-handed, yaw from +x in radians).
//!
//! Consumers (the background map, the pipeline) read an observation's grid
//! as a [`cogrid_grid::CategoricalGrid`] (binary masses, the default) or a
//! [`cogrid_grid::MassGrid`] (graded), through [`ObservationGrid`].
//!
//! ```
//! use cogrid_lidar::observe::{ObservationLattice, Projector, ScanInput, SensorConfig, SourceId};
//! use cogrid_lidar::{PointCloud, Segmentation};
//! use nalgebra::Isometry3;
//! let cloud = PointCloud::default(); // a real scan and its segmentation in practice
//! let seg = Segmentation::default();
//! let lattice = ObservationLattice::new(0.2).unwrap();
//! let projector = Projector::new(SensorConfig::default(), lattice).unwrap();
//! let obs = projector
//!     .project(&ScanInput::new(0.0, SourceId(0), &cloud, &seg, Isometry3::identity()))
//!     .unwrap();
//! // No points: only the ego footprint (D), at the pose.
//! assert_eq!(obs.grid.mass_at(0.0, 0.0).as_categorical(), Some(cogrid_dst_core::FocalSet::D));
//! ```

mod config;
mod error;
mod footprint;
mod frames;
pub mod free_space;
mod fuse;
mod lattice;
mod observation;
mod project;
mod traverse;

pub use config::{CropBox, FreeSpaceMode, HeightBand, MassModel, SensorConfig, VehicleBox};
pub use error::ObserveError;
pub use frames::{
    group_frames, Frame, FrameClock, Framing, ScanStamp, Unassigned, UnassignedReason,
};
pub use fuse::{fuse, fuse_with, observe_frame, MAX_FUSED_CELLS};
pub use lattice::{ObservationLattice, MAX_WINDOW_CELLS};

/// How far (in cells) an origin may sit from a lattice line and still be on
/// it: the grid crate's [`cogrid_grid::LATTICE_TOLERANCE`], its one home.
#[deprecated(
    since = "0.1.0",
    note = "the lattice has one home: use `cogrid_grid::LATTICE_TOLERANCE`"
)]
pub const ON_LATTICE_TOLERANCE: f64 = cogrid_grid::LATTICE_TOLERANCE;
pub use observation::{FusedObservation, Observation, ObservationGrid, ObservationStats, SourceId};
pub use project::{Projector, ScanInput};
pub use traverse::traverse_cells;
