//! Readers and writers of scan, label, pose, time and calibration files.

#[cfg(feature = "av2")]
pub mod av2;
#[cfg(feature = "av2")]
mod av2_sweep;
pub mod calib;
pub mod checks;
pub mod kitti;
pub mod kitti_raw;
pub mod kitti_sequence;
#[cfg(feature = "mcap")]
pub mod mcap;
pub mod nuscenes;
pub mod nuscenes_info;
pub mod nuscenes_tables;
pub mod ouster;
pub mod pcd;
pub mod poses;
pub mod recording;
pub mod times;
