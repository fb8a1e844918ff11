//! KITTI `times.txt`: one timestamp (seconds) per line.

use std::path::Path;

use crate::LidarError;

/// Reads timestamps (s), one per non-empty line.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be read; [`LidarError::Malformed`],
/// naming the file and line, on a line that is not a finite number.
pub fn read_times(path: impl AsRef<Path>) -> Result<Vec<f64>, LidarError> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path).map_err(|e| LidarError::io(path, e))?;
    let mut out = Vec::new();
    for (i, line) in text.lines().enumerate() {
        let t = line.trim();
        if t.is_empty() {
            continue;
        }
        let v: f64 = t
            .parse()
            .map_err(|e| LidarError::malformed(path, format!("line {}: {e}", i + 1)))?;
        if !v.is_finite() {
            return Err(LidarError::malformed(
                path,
                format!("line {}: not finite", i + 1),
            ));
        }
        out.push(v);
    }
    Ok(out)
}

/// Writes timestamps (s), one per line, full precision.
///
/// # Errors
///
/// [`LidarError::Io`] if the file cannot be written.
pub fn write_times(path: impl AsRef<Path>, times: &[f64]) -> Result<(), LidarError> {
    let path = path.as_ref();
    let s: String = times.iter().map(|t| format!("{t:e}\n")).collect();
    std::fs::write(path, s).map_err(|e| LidarError::io(path, e))
}
