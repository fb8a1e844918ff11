//! LiDAR scans: point clouds, file formats, sensor models, ground segmentation,
//! and observation grids.
//!
//! Frames: a [`PointCloud`] is in its sensor frame; poses map sensor → ENU
//! (metres, right-handed, yaw from +x).
#![warn(clippy::missing_errors_doc, clippy::missing_panics_doc)]
#![deny(missing_docs)]
#![forbid(unsafe_code)]

pub mod classes;
mod cloud;
pub mod deskew;
mod error;
pub mod formats;
pub mod ground;
pub mod observe;
mod segmentation;
pub mod sensor;

pub use cloud::PointCloud;
pub use error::LidarError;
pub use segmentation::Segmentation;
pub use sensor::SensorModel;

/// The README's examples, compiled (and, unless `no_run`, run) as doc tests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
pub struct ReadmeDoctests;
