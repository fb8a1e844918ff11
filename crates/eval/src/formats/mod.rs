//! Exchange formats of tracker output and ground truth: KITTI tracking
//! labels ([`kitti`]) and MOTChallenge-style CSV ([`mot`]), both read into
//! and written from one bird's-eye box type, [`LabelBox`].
//!
//! Axes (also in `docs/formats.md`): cogrid works in ENU metres (x east,
//! y north), headings in radians from +x counter-clockwise. KITTI's camera
//! frame is taken as x = ENU x, y = down (−z), z = ENU y, so a KITTI
//! `location (x, y, z)` is `(x_enu, 0, y_enu)` and `rotation_y = −heading`.
//! MOTChallenge's image axes are taken as ENU x (left → right) and ENU y
//! (`top` is the smallest y), in metres; frames there count from 1.

pub mod kitti;
pub mod mot;

use std::path::Path;

use crate::EvalError;

/// One object at one frame, as the exchange formats carry it.
///
/// ```
/// use cogrid_eval::formats::LabelBox;
/// let b = LabelBox::new(0, 7, "vehicle", 10.0, 5.0, 0.0, 4.5, 1.8);
/// assert_eq!(b.aabb(), [7.75, 4.1, 12.25, 5.9]);
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LabelBox {
    /// Frame index, from 0 (the recording's frame numbering).
    pub frame: u64,
    /// Track id, stable over frames.
    pub id: u64,
    /// Class: `vehicle`, `two_wheeler`, `pedestrian` or any other word.
    pub class: String,
    /// ENU x of the centre (m).
    pub x: f64,
    /// ENU y of the centre (m).
    pub y: f64,
    /// Heading of the length axis, radians from +x, counter-clockwise.
    pub heading: f64,
    /// Length along the heading (m, ≥ 0).
    pub length: f64,
    /// Width across the heading (m, ≥ 0).
    pub width: f64,
    /// Confidence, when the format carries one.
    pub score: Option<f64>,
}

impl LabelBox {
    /// A box without a score.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        frame: u64,
        id: u64,
        class: &str,
        x: f64,
        y: f64,
        heading: f64,
        length: f64,
        width: f64,
    ) -> LabelBox {
        LabelBox {
            frame,
            id,
            class: class.to_string(),
            x,
            y,
            heading,
            length,
            width,
            score: None,
        }
    }

    /// Axis-aligned bird's-eye bounds `[min_x, min_y, max_x, max_y]` of the oriented box.
    pub fn aabb(&self) -> [f64; 4] {
        let (s, c) = self.heading.sin_cos();
        let hx = (c * self.length).abs() / 2.0 + (s * self.width).abs() / 2.0;
        let hy = (s * self.length).abs() / 2.0 + (c * self.width).abs() / 2.0;
        [self.x - hx, self.y - hy, self.x + hx, self.y + hy]
    }
}

/// A parse error naming the file and line.
pub(crate) fn bad(path: &Path, line: usize, message: impl Into<String>) -> EvalError {
    EvalError::Parse {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// A finite number from field `name`, or an error naming it.
pub(crate) fn number(path: &Path, line: usize, name: &str, s: &str) -> Result<f64, EvalError> {
    let v: f64 = s
        .parse()
        .map_err(|_| bad(path, line, format!("{name} `{s}` is not a number")))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(bad(path, line, format!("{name} `{s}` is not finite")))
    }
}

/// A whole number (possibly written `12.0`, as some tools do) from field `name`.
pub(crate) fn whole(path: &Path, line: usize, name: &str, s: &str) -> Result<i64, EvalError> {
    if let Ok(v) = s.parse::<i64>() {
        return Ok(v);
    }
    match s.parse::<f64>() {
        Ok(v) if v.is_finite() && v.fract() == 0.0 && v.abs() < 9.0e15 => Ok(v as i64),
        _ => Err(bad(
            path,
            line,
            format!("{name} `{s}` is not a whole number"),
        )),
    }
}

/// Wraps an angle to (−π, π].
pub(crate) fn wrap(a: f64) -> f64 {
    let pi = std::f64::consts::PI;
    if a > -pi && a <= pi {
        return a;
    }
    let w = (a + pi).rem_euclid(2.0 * pi) - pi;
    if w <= -pi {
        w + 2.0 * pi
    } else {
        w
    }
}
