//! LiDAR scans: point clouds, file formats, sensor models, ground segmentation,
//! and observation grids.
//!
//! Frames: a [`PointCloud`] is in its sensor frame; poses map sensor → ENU
//! (metres, right-handed, yaw from +x).
#![deny(missing_docs)]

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
