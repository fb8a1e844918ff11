//! A single nuScenes LiDAR sweep's `sample_info.json`, as the shared test data
//! holds it (converted from an mmdetection3d info file): `token`, `timestamp`
//! (s), `ego2global` and `lidar2ego` (4×4 row-major). Boxes and other fields
//! are ignored here.

use std::path::Path;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion};
use serde::Deserialize;

use crate::LidarError;

/// What `sample_info.json` says about the sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SampleInfo {
    /// The sample token.
    pub token: String,
    /// Sweep time (s).
    pub timestamp: f64,
    /// Ego → global pose.
    pub ego_to_global: Isometry3<f64>,
    /// LiDAR → ego mount.
    pub lidar_to_ego: Isometry3<f64>,
}

impl SampleInfo {
    /// LiDAR → global: `ego_to_global · lidar_to_ego`.
    pub fn lidar_to_global(&self) -> Isometry3<f64> {
        self.ego_to_global * self.lidar_to_ego
    }
}

#[derive(Deserialize)]
struct Raw {
    token: String,
    timestamp: f64,
    ego2global: [[f64; 4]; 4],
    lidar2ego: [[f64; 4]; 4],
}

fn isometry(m: &[[f64; 4]; 4], what: &str) -> Result<Isometry3<f64>, String> {
    if m.iter().flatten().any(|v| !v.is_finite()) {
        return Err(format!("`{what}` has a non-finite number"));
    }
    if m[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(format!("`{what}`: last row is not 0 0 0 1"));
    }
    let r = Matrix3::from_fn(|i, j| m[i][j]);
    if (r.transpose() * r - Matrix3::identity()).abs().max() > 1e-4 {
        return Err(format!("`{what}`: not a rotation"));
    }
    let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix(&r));
    Ok(Isometry3::from_parts(
        Translation3::new(m[0][3], m[1][3], m[2][3]),
        rot,
    ))
}

/// Python's `json` writes `NaN`, `Infinity` and `-Infinity` (the fixture's
/// unknown box velocities); JSON has no such numbers. They become `null`
/// (outside strings), so the document parses; the fields read here must still
/// be finite numbers.
fn python_json_to_json(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let (mut in_string, mut escaped) = (false, false);
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            (escaped, in_string) = (c == '\\' && !escaped, c != '"' || escaped);
        } else if c == '"' {
            in_string = true;
        } else if let Some(word) = ["-Infinity", "Infinity", "NaN"]
            .iter()
            .find(|w| rest.starts_with(**w))
        {
            out.push_str("null");
            rest = &rest[word.len()..];
            continue;
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

/// Reads `sample_info.json`.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file, on bad JSON or missing fields (with the line and column),
/// a non-finite `timestamp`, or an `ego2global` / `lidar2ego` that is not a
/// rigid 4×4 transform (naming which).
///
/// # Examples
///
/// ```no_run
/// let info = cogrid_lidar::formats::nuscenes_info::read_sample_info("sample_info.json")?;
/// println!("{} at {} s", info.token, info.timestamp);
/// # Ok::<(), cogrid_lidar::LidarError>(())
/// ```
pub fn read_sample_info(path: impl AsRef<Path>) -> Result<SampleInfo, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let raw: Raw = serde_json::from_str(&python_json_to_json(&text))
        .map_err(|e| LidarError::malformed(path, e.to_string()))?;
    if !raw.timestamp.is_finite() {
        return Err(LidarError::malformed(path, "`timestamp` is not finite"));
    }
    let bad = |e: String| LidarError::malformed(path, e);
    Ok(SampleInfo {
        token: raw.token,
        timestamp: raw.timestamp,
        ego_to_global: isometry(&raw.ego2global, "ego2global").map_err(bad)?,
        lidar_to_ego: isometry(&raw.lidar2ego, "lidar2ego").map_err(bad)?,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_file_and_the_matrix() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sample_info.json");
        let id = "[[1,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
        let scaled = "[[2,0,0,0],[0,1,0,0],[0,0,1,0],[0,0,0,1]]";
        std::fs::write(
            &p,
            format!(r#"{{"token":"a","timestamp":1.5,"ego2global":{id},"lidar2ego":{scaled}}}"#),
        )
        .unwrap();
        let e = read_sample_info(&p).unwrap_err().to_string();
        assert!(
            e.contains("sample_info.json") && e.contains("lidar2ego"),
            "{e}"
        );
        std::fs::write(&p, "{\"token\":\n\"a\",}").unwrap();
        let e = read_sample_info(&p).unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
        std::fs::write(
            &p,
            format!(r#"{{"token":"a","timestamp":1.5,"ego2global":{id},"lidar2ego":{id}}}"#),
        )
        .unwrap();
        assert_eq!(read_sample_info(&p).unwrap().timestamp, 1.5);
        assert_eq!(
            python_json_to_json(r#"[NaN, "NaN \"x", -Infinity]"#),
            r#"[null, "NaN \"x", null]"#
        );
    }
}
