//! KITTI odometry `calib.txt` (`P0`..`P3` projections and `Tr` = velodyne → camera 0)
//! and the conversion of camera-frame `poses.txt` into LiDAR-frame poses.

use std::path::Path;

use nalgebra::Isometry3;

use super::poses::isometry_from_row_major;
use crate::LidarError;

/// The content of a KITTI odometry `calib.txt`.
#[derive(Debug, Clone, PartialEq)]
pub struct KittiCalib {
    /// `Tr`: maps a point from the Velodyne frame to the camera-0 frame
    /// (`p_cam = Tr · p_velo`).
    pub velo_to_cam: Isometry3<f64>,
    /// The other lines (`P0`..`P3`, ...), by key, as the 12 numbers given.
    pub others: Vec<(String, Vec<f64>)>,
}

/// Reads a KITTI odometry `calib.txt`: lines `KEY: 12 numbers`.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file and line, on a line without a `KEY:` prefix, with a number
/// that does not parse or is not finite, or a `Tr` (`Tr_velo_to_cam`) line
/// without exactly 12 numbers, and if there is no `Tr` line.
pub fn read_calib(path: impl AsRef<Path>) -> Result<KittiCalib, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let mut tr = None;
    let mut others = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let (key, rest) = line.split_once(':').ok_or_else(|| {
            LidarError::malformed(path, format!("line {}: no `KEY:` prefix", i + 1))
        })?;
        let v: Result<Vec<f64>, _> = rest.split_whitespace().map(str::parse::<f64>).collect();
        let v = v.map_err(|e| LidarError::malformed(path, format!("line {}: {e}", i + 1)))?;
        if v.iter().any(|x| !x.is_finite()) {
            return Err(LidarError::malformed(
                path,
                format!("line {}: non-finite number", i + 1),
            ));
        }
        let key = key.trim();
        if key == "Tr" || key == "Tr_velo_to_cam" {
            if v.len() != 12 {
                return Err(LidarError::malformed(
                    path,
                    format!(
                        "line {}: `{key}` needs 12 numbers, found {}",
                        i + 1,
                        v.len()
                    ),
                ));
            }
            tr = Some(isometry_from_row_major(&v));
        } else {
            others.push((key.to_string(), v));
        }
    }
    let velo_to_cam = tr.ok_or_else(|| LidarError::malformed(path, "no `Tr` line"))?;
    Ok(KittiCalib {
        velo_to_cam,
        others,
    })
}

/// Converts KITTI ground-truth poses (`T_world_cam0`, camera-0 frame) into LiDAR
/// poses `T_world_velo = Tr⁻¹ · T_world_cam0 · Tr`, whose world is the Velodyne
/// frame of the first scan (x forward, y left, z up) when the first camera pose is
/// the identity, as in KITTI.
///
/// ```
/// use cogrid_lidar::formats::calib::lidar_poses_from_camera;
/// use nalgebra::{Isometry3, Vector3};
/// let tr = Isometry3::new(Vector3::new(0.1, 0.0, -0.3), Vector3::new(0.0, 0.0, 1.0));
/// let lidar = lidar_poses_from_camera(&[Isometry3::identity()], &tr);
/// assert!((lidar[0].translation.vector.norm()) < 1e-12);
/// ```
pub fn lidar_poses_from_camera(
    camera_poses: &[Isometry3<f64>],
    velo_to_cam: &Isometry3<f64>,
) -> Vec<Isometry3<f64>> {
    let inv = velo_to_cam.inverse();
    camera_poses.iter().map(|t| inv * t * velo_to_cam).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn calib_errors_name_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("calib.txt");
        std::fs::write(&p, "P0: 1 2 3\nTr: 1 0 0\n").unwrap();
        let e = read_calib(&p).unwrap_err().to_string();
        assert!(e.contains("calib.txt") && e.contains("line 2"), "{e}");
        std::fs::write(&p, "P0: 1 2 x\n").unwrap();
        let e = read_calib(&p).unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
        std::fs::write(&p, "P0: 1 2 3\n").unwrap();
        let e = read_calib(&p).unwrap_err().to_string();
        assert!(e.contains("no `Tr`"), "{e}");
    }
}
