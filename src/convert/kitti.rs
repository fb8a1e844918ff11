//! KITTI odometry / SemanticKITTI sequence → recording folder.

use std::path::Path;

use cogrid_lidar::formats::kitti_sequence::{open_kitti_sequence, KittiSequenceOptions};
use cogrid_lidar::formats::recording::{SourceInfo, VehicleBody};
use cogrid_lidar::SensorModel;

use super::{limit, ConvertError, ConvertOptions, ConvertReport, Output};

/// KITTI's car: 4.5 m × 1.8 m × 1.6 m, the HDL-64E 1.73 m above the ground and
/// 0.27 m ahead of the box centre.
pub const KITTI_BODY: VehicleBody = VehicleBody {
    length: 4.5,
    width: 1.8,
    height: 1.6,
    mount: [0.27, 0.0, 1.73],
};

/// Converts a KITTI odometry sequence folder (`velodyne/`, `poses.txt` in the
/// camera-0 frame with `calib.txt`, `times.txt`, optional SemanticKITTI
/// `labels/`) into `<out>/<name>`: LiDAR-frame poses (`Tr⁻¹ · T · Tr`), the
/// scans and labels as they are, renumbered from 0.
///
/// # Errors
///
/// [`ConvertError::Read`] if the sequence cannot be opened or a scan read
/// ([`cogrid_lidar::formats::kitti_sequence::open_kitti_sequence`]);
/// [`ConvertError::OutputExists`] if `<out>/<name>` already holds scans;
/// [`ConvertError::Write`] if the recording cannot be written.
///
/// # Examples
///
/// ```no_run
/// let r = cogrid::convert::kitti("sequences/00".as_ref(), "rec".as_ref(), &Default::default())?;
/// println!("{} scans, {} warnings", r.scans, r.warnings.len());
/// # Ok::<(), cogrid::convert::ConvertError>(())
/// ```
pub fn kitti(
    input: &Path,
    out: &Path,
    options: &ConvertOptions,
) -> Result<ConvertReport, ConvertError> {
    let seq = open_kitti_sequence(
        input,
        &KittiSequenceOptions {
            checks: options.checks,
            ..Default::default()
        },
    )
    .map_err(ConvertError::Read)?;
    let name = options
        .source_name
        .clone()
        .unwrap_or_else(|| "kitti".into());
    let info = SourceInfo::vehicle(name, SensorModel::Hdl64e, KITTI_BODY);
    let mut o = Output::create(out, info, seq.warnings.clone())?;
    for k in 0..limit(seq.len(), options) {
        let cloud = seq.read_scan(k).map_err(ConvertError::Read)?;
        // Dropped points: the file's record count less the kept ones.
        let len = std::fs::metadata(&seq.scans[k]).map_or(0, |m| m.len() as usize / 16);
        o.write(
            &cloud,
            &seq.poses[k],
            seq.times[k],
            len.saturating_sub(cloud.len()),
            None,
        )?;
    }
    o.finish()
}
