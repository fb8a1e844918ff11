//! Decoded Ouster scans: KITTI-style `.bin` points plus a `.ring.u8` sidecar of
//! one beam index per point (beam 0 = the highest beam, Ouster's convention).

use std::path::Path;

use crate::{LidarError, PointCloud};

/// Reads a `.ring.u8` sidecar: one byte per point, the beam index as stored.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read.
pub fn read_ring_u8(path: impl AsRef<Path>) -> Result<Vec<u8>, LidarError> {
    let path = path.as_ref();
    std::fs::read(path).map_err(|e| LidarError::io(path, e))
}

/// Writes a `.ring.u8` sidecar from `cloud.ring` in the file convention
/// (`first_is_top`: beam 0 = highest).
///
/// # Errors
///
/// [`LidarError::Malformed`] if the cloud has points but no rings, or a ring
/// is not below `beams` or `beams` > 256 (it would not fit in a byte);
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_ring_u8(
    path: impl AsRef<Path>,
    cloud: &PointCloud,
    beams: usize,
    first_is_top: bool,
) -> Result<(), LidarError> {
    let path = path.as_ref();
    if !cloud.has_rings() && !cloud.is_empty() {
        return Err(LidarError::malformed(
            path,
            "the cloud has no rings to write",
        ));
    }
    let mut out = Vec::with_capacity(cloud.len());
    for &r in &cloud.ring {
        let r = r as usize;
        if r >= beams || beams > 256 {
            return Err(LidarError::malformed(
                path,
                format!("ring {r} does not fit {beams} beams in one byte"),
            ));
        }
        out.push(if first_is_top { beams - 1 - r } else { r } as u8);
    }
    std::fs::write(path, out).map_err(|e| LidarError::io(path, e))
}

/// Reads a `.ring.u8` sidecar into `cloud.ring`, converting to the crate's
/// convention (ring 0 = lowest beam) when the file's beam 0 is the top one
/// (`first_is_top`, Ouster).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file, if its count differs from the cloud's or a beam index is
/// not below `beams`.
///
/// # Examples
///
/// ```no_run
/// use cogrid_lidar::formats::{kitti::read_bin, ouster::attach_ring_u8};
/// let (mut c, _) = read_bin("000000.bin")?;
/// attach_ring_u8(&mut c, "000000.ring.u8", 128, true)?;
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn attach_ring_u8(
    cloud: &mut PointCloud,
    path: impl AsRef<Path>,
    beams: usize,
    first_is_top: bool,
) -> Result<(), LidarError> {
    let path = path.as_ref();
    let raw = read_ring_u8(path)?;
    if raw.len() != cloud.len() {
        return Err(LidarError::malformed(
            path,
            format!(
                "{} rings but the scan has {} points",
                raw.len(),
                cloud.len()
            ),
        ));
    }
    let mut ring = Vec::with_capacity(raw.len());
    for (i, &b) in raw.iter().enumerate() {
        let b = b as usize;
        if b >= beams {
            return Err(LidarError::malformed(
                path,
                format!("point {i}: beam {b} is not below {beams}"),
            ));
        }
        ring.push(if first_is_top { beams - 1 - b } else { b } as u16);
    }
    cloud.ring = ring;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec3;

    #[test]
    fn ring_sidecar_round_trip_and_errors() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.ring.u8");
        let mut c = PointCloud::default();
        for _ in 0..3 {
            c.push(Vec3::X, 0.0);
        }
        c.ring = vec![0, 5, 127];
        write_ring_u8(&p, &c, 128, true).unwrap();
        assert_eq!(read_ring_u8(&p).unwrap(), vec![127, 122, 0]);
        let mut d = c.clone();
        d.ring.clear();
        attach_ring_u8(&mut d, &p, 128, true).unwrap();
        assert_eq!(d.ring, c.ring);
        let e = attach_ring_u8(&mut d, &p, 64, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("a.ring.u8") && e.contains("beam 127"), "{e}");
        d.push(Vec3::Y, 0.0);
        let e = attach_ring_u8(&mut d, &p, 128, true)
            .unwrap_err()
            .to_string();
        assert!(e.contains("3 rings") && e.contains("4 points"), "{e}");
    }
}
