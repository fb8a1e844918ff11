//! nuScenes LiDAR sweeps (`.pcd.bin`): five little-endian f32 per point,
//! x, y, z, intensity (0–255), ring (0 = lowest beam of the HDL-32E).

use std::path::Path;

use super::kitti::{decode_xyzi, ReadReport};
use crate::{LidarError, PointCloud};

/// Reads a nuScenes `.pcd.bin` sweep (20 bytes per point). The ring field fills
/// `cloud.ring`; non-finite points are dropped and counted.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file, if the size is not a multiple of 20 or a ring is not a
/// whole number in `0..=65535`.
///
/// # Examples
///
/// ```no_run
/// let (c, _) = cogrid_lidar::formats::nuscenes::read_pcd_bin("sweep.pcd.bin")?;
/// assert!(c.has_rings());
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_pcd_bin(path: impl AsRef<Path>) -> Result<(PointCloud, ReadReport), LidarError> {
    let path = path.as_ref();
    let bytes = std::fs::read(path).map_err(|e| LidarError::io(path, e))?;
    if bytes.len() % 20 != 0 {
        return Err(LidarError::malformed(
            path,
            format!(
                "size {} bytes is not a multiple of 20 (5 f32 per point)",
                bytes.len()
            ),
        ));
    }
    let mut rings = Vec::with_capacity(bytes.len() / 20);
    let mut bad = None;
    let (mut cloud, report) = decode_xyzi(&bytes, 20, |i, rec| {
        let r = f32::from_le_bytes([rec[16], rec[17], rec[18], rec[19]]);
        if r.fract() != 0.0 || !(0.0..=65535.0).contains(&r) {
            bad.get_or_insert((i, r));
        }
        rings.push(r as u16);
    });
    if let Some((i, r)) = bad {
        return Err(LidarError::malformed(
            path,
            format!("point {i}: ring {r} is not a whole number in 0..=65535"),
        ));
    }
    cloud.ring = rings;
    Ok((cloud, report))
}

/// Writes a nuScenes `.pcd.bin` sweep; missing intensity or ring are written as 0.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_pcd_bin(path: impl AsRef<Path>, cloud: &PointCloud) -> Result<(), LidarError> {
    let path = path.as_ref();
    let mut out = Vec::with_capacity(cloud.len() * 20);
    for (i, p) in cloud.xyz.iter().enumerate() {
        let it = cloud.intensity.get(i).copied().unwrap_or(0.0);
        let ring = cloud.ring.get(i).copied().unwrap_or(0) as f32;
        for v in [p.x, p.y, p.z, it, ring] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(path, out).map_err(|e| LidarError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn round_trip_and_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.pcd.bin");
        let mut c = PointCloud::default();
        c.push(Vec3::new(1.0, 2.0, 3.0), 7.0);
        c.push(Vec3::new(-1.0, 0.5, -2.0), 255.0);
        c.ring = vec![0, 31];
        write_pcd_bin(&p, &c).unwrap();
        let (d, r) = read_pcd_bin(&p).unwrap();
        assert_eq!(d, c);
        assert_eq!(r.non_finite_dropped, 0);
        std::fs::write(&p, [0u8; 21]).unwrap();
        assert!(read_pcd_bin(&p)
            .unwrap_err()
            .to_string()
            .contains("s.pcd.bin"));
        let mut bytes = Vec::new();
        for v in [1.0f32, 2.0, 3.0, 4.0, 2.5] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        std::fs::write(&p, &bytes).unwrap();
        assert!(read_pcd_bin(&p)
            .unwrap_err()
            .to_string()
            .contains("ring 2.5"));
    }
}
