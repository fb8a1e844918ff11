//! KITTI pose files: one 3×4 row-major matrix per line (12 numbers).

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};

use crate::LidarError;

/// Reads a KITTI `poses.txt`: one pose per line, 12 numbers, row-major 3×4 `[R | t]`.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file and the 1-based line, on a number that does not parse, a
/// line without exactly 12 numbers, a non-finite number, or a 3×3 part that is
/// not a rotation ([`check_rotation`]).
pub fn read_poses(path: impl AsRef<Path>) -> Result<Vec<Isometry3<f64>>, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let mut poses = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let v: Result<Vec<f64>, _> = line.split_whitespace().map(str::parse::<f64>).collect();
        let v = v.map_err(|e| LidarError::malformed(path, format!("line {}: {e}", i + 1)))?;
        let bad = |what: String| LidarError::malformed(path, format!("line {}: {what}", i + 1));
        if v.len() != 12 {
            return Err(bad(format!(
                "expected 12 numbers (a row-major 3×4 [R | t]), found {} numbers",
                v.len()
            )));
        }
        if let Some(k) = v.iter().position(|x| !x.is_finite()) {
            return Err(bad(format!("number {} is {}", k + 1, v[k])));
        }
        check_rotation(&v).map_err(bad)?;
        poses.push(isometry_from_row_major(&v));
    }
    Ok(poses)
}

/// Largest deviation of RᵀR from the identity that still counts as a rotation
/// (poses written with 6 significant digits stay far below it).
pub const ROTATION_TOLERANCE: f64 = 1e-2;

/// Checks that the 3×3 part of 12 row-major numbers `[R | t]` is a rotation:
/// RᵀR within [`ROTATION_TOLERANCE`] of the identity and det R > 0.
///
/// # Errors
///
/// A message saying what is wrong, in words (a zero matrix, a reflection, a
/// scaled matrix), if R is not a rotation.
///
/// # Panics
///
/// If `v` has fewer than 11 numbers.
///
/// # Examples
///
/// ```
/// use cogrid_lidar::formats::poses::check_rotation;
/// let id = [1.0, 0.0, 0.0, 5.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0];
/// assert!(check_rotation(&id).is_ok());
/// assert!(check_rotation(&[0.0; 12]).unwrap_err().contains("not a rotation"));
/// ```
pub fn check_rotation(v: &[f64]) -> Result<(), String> {
    let r = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
    let off = (r.transpose() * r - Matrix3::identity()).abs().max();
    let det = r.determinant();
    if off > ROTATION_TOLERANCE || det <= 0.0 {
        return Err(format!(
            "the 3×3 part is not a rotation (RᵀR differs from I by {off:.3}, det {det:.3})"
        ));
    }
    Ok(())
}

/// Builds an isometry from 12 row-major numbers `[R | t]`, re-orthonormalising R.
pub fn isometry_from_row_major(v: &[f64]) -> Isometry3<f64> {
    let r = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r));
    Isometry3::from_parts(Translation3::new(v[3], v[7], v[11]), rot)
}

/// Writes poses as KITTI `poses.txt` (12 numbers per line, full precision).
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_poses(path: impl AsRef<Path>, poses: &[Isometry3<f64>]) -> Result<(), LidarError> {
    let path = path.as_ref();
    let mut s = String::new();
    for p in poses {
        let m = p.to_homogeneous();
        let row: Vec<String> = (0..3)
            .flat_map(|r| (0..4).map(move |c| (r, c)))
            .map(|(r, c)| format!("{:e}", m[(r, c)]))
            .collect();
        s.push_str(&row.join(" "));
        s.push('\n');
    }
    std::fs::write(path, s).map_err(|e| LidarError::io(path, e))
}

/// Builds an isometry from a unit quaternion `[w, x, y, z]` (nuScenes, AV2) and a
/// translation; a nearly unit quaternion is normalised.
///
/// # Errors
///
/// A message saying what is wrong (the caller names the file and row): a
/// non-finite number, or a quaternion whose norm is off 1 by more than 1e-3.
///
/// # Examples
///
/// ```
/// use cogrid_lidar::formats::poses::isometry_from_quaternion;
/// let p = isometry_from_quaternion([1.0, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0]).unwrap();
/// assert_eq!(p.translation.vector.y, 2.0);
/// assert!(isometry_from_quaternion([2.0, 0.0, 0.0, 0.0], [0.0; 3]).is_err());
/// ```
pub fn isometry_from_quaternion(wxyz: [f64; 4], t: [f64; 3]) -> Result<Isometry3<f64>, String> {
    if wxyz.iter().chain(&t).any(|v| !v.is_finite()) {
        return Err("non-finite rotation or translation".into());
    }
    let q = nalgebra::Quaternion::new(wxyz[0], wxyz[1], wxyz[2], wxyz[3]);
    let n = q.norm();
    if (n - 1.0).abs() > 1e-3 {
        return Err(format!("rotation quaternion has norm {n}, not 1"));
    }
    Ok(Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_quaternion(q),
    ))
}
