//! Helpers shared by the integration tests on the shared data folder.

use std::path::PathBuf;

/// The nuScenes sweep's file inside `nuscenes-mini-single-sweep`.
#[allow(dead_code)] // not every test binary reads it
pub const NUSCENES_SWEEP: &str =
    "n015-2018-07-24-11-22-45+0800__LIDAR_TOP__1532402927647951.pcd.bin";

/// The shared data folder: `$COGRID_SHARED_DATA` when set, else
/// `<project root>/../shared/data`.
pub fn data_root() -> PathBuf {
    std::env::var_os("COGRID_SHARED_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"))
        })
}

/// `<shared data>/<sub>`, or `None` (with a printed reason) when it is absent.
pub fn data(sub: &str) -> Option<PathBuf> {
    let p = data_root().join(sub);
    if p.exists() {
        Some(p)
    } else {
        println!("skipped: {} is absent", p.display());
        None
    }
}
