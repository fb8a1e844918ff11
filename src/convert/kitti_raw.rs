//! KITTI raw drive (OXTS GNSS/INS poses) → recording folder.

use std::path::Path;

use cogrid_lidar::formats::kitti_raw::{open_kitti_raw, KittiRawOptions};
use cogrid_lidar::formats::recording::SourceInfo;
use cogrid_lidar::SensorModel;

use super::kitti::KITTI_BODY;
use super::{limit, ConvertError, ConvertOptions, ConvertReport, Output};

/// Converts a KITTI raw drive folder (`oxts/data/`, `velodyne_points/data/`,
/// their `timestamps.txt`, `calib_imu_to_velo.txt` beside or above it) into
/// `<out>/<name>` (default `kitti_raw`): LiDAR poses in a local ENU at the
/// first OXTS record (see [`cogrid_lidar::formats::kitti_raw`]), times in
/// seconds since the Unix epoch, scans as they are, renumbered from 0.
///
/// # Errors
///
/// [`ConvertError::Read`] if the drive cannot be opened or a scan read
/// ([`cogrid_lidar::formats::kitti_raw::open_kitti_raw`]);
/// [`ConvertError::OutputExists`] if `<out>/<name>` already holds scans;
/// [`ConvertError::Write`] if the recording cannot be written.
///
/// # Examples
///
/// ```no_run
/// let r = cogrid::convert::kitti_raw(
///     "2011_09_26/2011_09_26_drive_0005_sync".as_ref(),
///     "rec".as_ref(),
///     &Default::default(),
/// )?;
/// println!("{} scans", r.scans);
/// # Ok::<(), cogrid::convert::ConvertError>(())
/// ```
pub fn kitti_raw(
    input: &Path,
    out: &Path,
    options: &ConvertOptions,
) -> Result<ConvertReport, ConvertError> {
    let d = open_kitti_raw(
        input,
        &KittiRawOptions {
            checks: options.checks,
            ..Default::default()
        },
    )
    .map_err(ConvertError::Read)?;
    let name = options
        .source_name
        .clone()
        .unwrap_or_else(|| "kitti_raw".into());
    let info = SourceInfo::vehicle(name, SensorModel::Hdl64e, KITTI_BODY);
    let mut o = Output::create(out, info, d.warnings.clone())?;
    for k in 0..limit(d.len(), options) {
        let (cloud, dropped) = d.read_scan(k).map_err(ConvertError::Read)?;
        o.write(&cloud, &d.poses[k], d.times[k], dropped, None)?;
    }
    o.finish()
}
