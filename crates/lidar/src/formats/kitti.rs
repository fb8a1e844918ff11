//! KITTI `.bin` scans (f32 x, y, z, intensity) and SemanticKITTI `.label` files
//! (u32 per point: class in the low 16 bits, instance in the high 16).

use std::path::Path;

use glam::Vec3;

use crate::{LidarError, PointCloud};

/// What a read dropped: non-finite points are removed and counted, never a panic.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct ReadReport {
    /// Points in the file.
    pub points_in_file: usize,
    /// Points dropped for a non-finite coordinate.
    pub non_finite_dropped: usize,
}

fn read_file(path: &Path) -> Result<Vec<u8>, LidarError> {
    std::fs::read(path).map_err(|e| LidarError::io(path, e))
}

#[inline]
fn f32_at(rec: &[u8], i: usize) -> f32 {
    f32::from_le_bytes([rec[i], rec[i + 1], rec[i + 2], rec[i + 3]])
}

/// Decodes records of `stride` bytes whose first four f32 are x, y, z, intensity;
/// `extra` is called with the index and bytes of each kept record (for further fields).
pub(crate) fn decode_xyzi(
    bytes: &[u8],
    stride: usize,
    mut extra: impl FnMut(usize, &[u8]),
) -> (PointCloud, ReadReport) {
    let n = bytes.len() / stride;
    let mut cloud = PointCloud {
        xyz: Vec::with_capacity(n),
        intensity: Vec::with_capacity(n),
        ..Default::default()
    };
    let mut report = ReadReport {
        points_in_file: n,
        non_finite_dropped: 0,
    };
    for (i, rec) in bytes.chunks_exact(stride).enumerate() {
        let p = Vec3::new(f32_at(rec, 0), f32_at(rec, 4), f32_at(rec, 8));
        if p.is_finite() {
            cloud.xyz.push(p);
            cloud.intensity.push(f32_at(rec, 12));
            extra(i, rec);
        } else {
            report.non_finite_dropped += 1;
        }
    }
    (cloud, report)
}

fn check_bin_size(path: &Path, len: usize) -> Result<(), LidarError> {
    if !len.is_multiple_of(16) {
        return Err(LidarError::malformed(
            path,
            format!("size {len} bytes is not a multiple of 16 (4 f32 per point)"),
        ));
    }
    Ok(())
}

/// Reads a KITTI `.bin` scan. Non-finite points are dropped and counted in
/// the report.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`]
/// if its size is not a multiple of 16 bytes.
///
/// # Examples
///
/// ```no_run
/// let (cloud, report) = cogrid_lidar::formats::kitti::read_bin("000000.bin")?;
/// println!("{} points, {} dropped", cloud.len(), report.non_finite_dropped);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_bin(path: impl AsRef<Path>) -> Result<(PointCloud, ReadReport), LidarError> {
    let path = path.as_ref();
    let bytes = read_file(path)?;
    check_bin_size(path, bytes.len())?;
    Ok(decode_xyzi(&bytes, 16, |_, _| {}))
}

/// Writes a KITTI `.bin` scan (positions and intensity; missing intensity is 0).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_bin(path: impl AsRef<Path>, cloud: &PointCloud) -> Result<(), LidarError> {
    let path = path.as_ref();
    let mut out = Vec::with_capacity(cloud.len() * 16);
    for (i, p) in cloud.xyz.iter().enumerate() {
        let it = cloud.intensity.get(i).copied().unwrap_or(0.0);
        for v in [p.x, p.y, p.z, it] {
            out.extend_from_slice(&v.to_le_bytes());
        }
    }
    std::fs::write(path, out).map_err(|e| LidarError::io(path, e))
}

fn decode_labels(path: &Path, bytes: &[u8]) -> Result<(Vec<u16>, Vec<u16>), LidarError> {
    if !bytes.len().is_multiple_of(4) {
        return Err(LidarError::malformed(
            path,
            format!("size {} bytes is not a multiple of 4", bytes.len()),
        ));
    }
    let n = bytes.len() / 4;
    let (mut class, mut inst) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for w in bytes.chunks_exact(4) {
        let v = u32::from_le_bytes([w[0], w[1], w[2], w[3]]);
        class.push((v & 0xFFFF) as u16);
        inst.push((v >> 16) as u16);
    }
    Ok((class, inst))
}

/// Reads a SemanticKITTI `.label` file: per point (class = low 16 bits, instance = high 16).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`]
/// if its size is not a multiple of 4 bytes.
pub fn read_labels(path: impl AsRef<Path>) -> Result<(Vec<u16>, Vec<u16>), LidarError> {
    let path = path.as_ref();
    decode_labels(path, &read_file(path)?)
}

/// Reads a `.label` file into `cloud.label` and `cloud.instance`.
///
/// Use [`read_bin_labelled`] when the scan may hold non-finite points: a cloud read
/// alone has them dropped, so its points no longer line up with the file's labels.
///
/// # Errors
///
/// As [`read_labels`], and [`LidarError::Malformed`], naming the file, if its
/// label count differs from the cloud's point count.
pub fn attach_labels(cloud: &mut PointCloud, path: impl AsRef<Path>) -> Result<(), LidarError> {
    let path = path.as_ref();
    let (class, inst) = read_labels(path)?;
    if class.len() != cloud.len() {
        return Err(LidarError::malformed(
            path,
            format!(
                "{} labels but the scan has {} points",
                class.len(),
                cloud.len()
            ),
        ));
    }
    cloud.label = class;
    cloud.instance = inst;
    Ok(())
}

/// Reads a `.bin` scan and its `.label` file together, keeping them aligned: a
/// non-finite point is dropped with its label.
///
/// # Errors
///
/// As [`read_bin`] for `bin` and [`read_labels`] for `label`, and
/// [`LidarError::Malformed`], naming the label file, if the label count
/// differs from the number of points in the `.bin`.
///
/// # Examples
///
/// ```no_run
/// use cogrid_lidar::formats::kitti::read_bin_labelled;
/// let (cloud, _) = read_bin_labelled("velodyne/000000.bin", "labels/000000.label")?;
/// assert!(cloud.has_labels());
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_bin_labelled(
    bin: impl AsRef<Path>,
    label: impl AsRef<Path>,
) -> Result<(PointCloud, ReadReport), LidarError> {
    let (bin, label) = (bin.as_ref(), label.as_ref());
    let bytes = read_file(bin)?;
    check_bin_size(bin, bytes.len())?;
    let (class, inst) = read_labels(label)?;
    let n = bytes.len() / 16;
    if class.len() != n {
        return Err(LidarError::malformed(
            label,
            format!(
                "{} labels but {} has {n} points",
                class.len(),
                bin.display()
            ),
        ));
    }
    let (mut cloud, report) = decode_xyzi(&bytes, 16, |_, _| {});
    if report.non_finite_dropped == 0 {
        cloud.label = class;
        cloud.instance = inst;
    } else {
        // Rare: find the kept records again and keep their labels.
        let keep = bytes
            .chunks_exact(16)
            .map(|rec| (0..3).all(|k| f32_at(rec, 4 * k).is_finite()));
        let (mut lc, mut li) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for ((k, c), i) in keep.zip(class).zip(inst) {
            if k {
                lc.push(c);
                li.push(i);
            }
        }
        cloud.label = lc;
        cloud.instance = li;
    }
    Ok((cloud, report))
}

/// Writes a SemanticKITTI `.label` file from classes and instances of equal length.
///
/// # Errors
///
/// [`LidarError::Malformed`] if `class` and `instance` differ in length;
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_labels(
    path: impl AsRef<Path>,
    class: &[u16],
    instance: &[u16],
) -> Result<(), LidarError> {
    let path = path.as_ref();
    if class.len() != instance.len() {
        return Err(LidarError::malformed(
            path,
            format!("{} classes but {} instances", class.len(), instance.len()),
        ));
    }
    let mut out = Vec::with_capacity(class.len() * 4);
    for (&c, &i) in class.iter().zip(instance) {
        out.extend_from_slice(&((c as u32) | ((i as u32) << 16)).to_le_bytes());
    }
    std::fs::write(path, out).map_err(|e| LidarError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn non_finite_points_are_dropped_with_their_labels() {
        let dir = tempfile::tempdir().unwrap();
        let (bin, lab) = (dir.path().join("a.bin"), dir.path().join("a.label"));
        let mut bytes = Vec::new();
        for (i, x) in [1.0f32, f32::NAN, 3.0, f32::INFINITY].iter().enumerate() {
            for v in [*x, 0.0, 0.0, i as f32] {
                bytes.extend_from_slice(&v.to_le_bytes());
            }
        }
        std::fs::write(&bin, &bytes).unwrap();
        write_labels(&lab, &[10, 11, 12, 13], &[0, 1, 2, 3]).unwrap();
        let (c, r) = read_bin_labelled(&bin, &lab).unwrap();
        assert_eq!(r.points_in_file, 4);
        assert_eq!(r.non_finite_dropped, 2);
        assert_eq!(c.label, vec![10, 12]);
        assert_eq!(c.instance, vec![0, 2]);
        assert_eq!(c.intensity, vec![0.0, 2.0]);
        // Reading the bin alone then attaching: counts differ, the error names the label file.
        let (mut c, _) = read_bin(&bin).unwrap();
        let e = attach_labels(&mut c, &lab).unwrap_err().to_string();
        assert!(e.contains("a.label") && e.contains("4 labels"), "{e}");
    }

    #[test]
    fn bad_sizes_are_typed_errors_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let bin = dir.path().join("odd.bin");
        std::fs::write(&bin, [0u8; 17]).unwrap();
        let e = read_bin(&bin).unwrap_err().to_string();
        assert!(e.contains("odd.bin") && e.contains("multiple of 16"), "{e}");
        let lab = dir.path().join("odd.label");
        std::fs::write(&lab, [0u8; 6]).unwrap();
        let e = read_labels(&lab).unwrap_err().to_string();
        assert!(e.contains("odd.label"), "{e}");
        let e = read_bin(dir.path().join("missing.bin")).unwrap_err();
        assert!(matches!(e, LidarError::Io { .. }));
    }
}
