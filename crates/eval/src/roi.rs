//! Region of interest: a polygon in ENU metres, point-in-polygon, and the
//! filter that keeps objects and ground truth inside it.
//!
//! File format (JSON): `{"polygon": [[x, y], [x, y], ...]}`, at least three
//! distinct vertices enclosing some area, not closed (the last vertex joins
//! the first; a repeated first vertex at the end is accepted and dropped). The
//! polygon may be concave; it must not cross itself (not checked: the
//! even–odd rule is used). A leading UTF-8 byte-order mark is skipped.
//! Points on an edge or a vertex (within [`BOUNDARY_TOLERANCE`] metres)
//! count as inside.

use std::path::Path;

use crate::EvalError;

/// Distance (m) within which a point on the polygon's boundary counts as inside.
pub const BOUNDARY_TOLERANCE: f64 = 1e-9;

/// A region of interest: a simple polygon in ENU metres.
///
/// ```
/// use cogrid_eval::Roi;
/// let roi = Roi::new(vec![[0.0, 0.0], [10.0, 0.0], [10.0, 10.0], [0.0, 10.0]]).unwrap();
/// assert!(roi.contains(5.0, 5.0));
/// assert!(roi.contains(10.0, 3.0)); // on an edge
/// assert!(!roi.contains(11.0, 5.0));
/// ```
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Roi {
    polygon: Vec<[f64; 2]>,
}

#[derive(serde::Deserialize)]
struct RoiFile {
    polygon: Vec<[f64; 2]>,
}

/// Which side of the evaluation the region of interest filters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RoiMode {
    /// Keep objects and ground truth inside the region (default).
    #[default]
    Both,
    /// Keep objects inside the region, all ground truth (the paper's wording:
    /// "objects of O that fall within R are compared to G").
    ObjectsOnly,
}

impl Roi {
    /// A polygon; a closing vertex equal to the first is dropped, other repeated
    /// vertices are kept. It must have an area (not all vertices on one line,
    /// within the rounding of their coordinates).
    ///
    /// # Errors
    ///
    /// [`EvalError::BadRoi`] on a non-finite coordinate, fewer than three distinct
    /// vertices, or no area.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_eval::Roi;
    /// let (a, b) = ([0.0, 0.0], [1.0, 0.0]);
    /// assert!(Roi::new(vec![a, b, a, b]).is_err()); // two distinct vertices
    /// assert!(Roi::new(vec![a, b, [2.0, 0.0]]).is_err()); // no area
    /// assert!(Roi::new(vec![a, b, [1.0, 1.0]]).is_ok());
    /// ```
    pub fn new(mut polygon: Vec<[f64; 2]>) -> Result<Roi, EvalError> {
        let bad = |reason: String| EvalError::BadRoi { path: None, reason };
        for (i, p) in polygon.iter().enumerate() {
            if !(p[0].is_finite() && p[1].is_finite()) {
                return Err(bad(format!(
                    "vertex {i} is not finite ({}, {})",
                    p[0], p[1]
                )));
            }
        }
        if polygon.len() > 1 && polygon.first() == polygon.last() {
            polygon.pop();
        }
        if polygon.len() < 3 {
            return Err(bad(format!(
                "{} vertices, a polygon needs at least 3 distinct ones",
                polygon.len()
            )));
        }
        let distinct = distinct_vertices(&polygon);
        if distinct < 3 {
            return Err(bad(format!(
                "{} distinct vertices among {}, a polygon needs at least 3",
                distinct,
                polygon.len()
            )));
        }
        if !has_area(&polygon) {
            return Err(bad(format!(
                "the {} vertices enclose no area (they lie on one line)",
                polygon.len()
            )));
        }
        Ok(Roi { polygon })
    }

    /// Reads `{"polygon": [[x, y], ...]}` from a JSON file.
    ///
    /// # Errors
    ///
    /// [`EvalError::Io`] if the file cannot be read, then as [`Roi::parse`] (with the file named).
    pub fn read(path: impl AsRef<Path>) -> Result<Roi, EvalError> {
        let path = path.as_ref();
        let text = crate::error::read_text(path)?;
        Roi::parse(&text).map_err(|e| match e {
            EvalError::BadRoi { reason, .. } => EvalError::BadRoi {
                path: Some(path.to_path_buf()),
                reason,
            },
            other => other,
        })
    }

    /// Parses `{"polygon": [[x, y], ...]}` (a leading byte-order mark is skipped).
    ///
    /// # Errors
    ///
    /// [`EvalError::BadRoi`] on malformed JSON or a polygon [`Roi::new`] rejects.
    pub fn parse(text: &str) -> Result<Roi, EvalError> {
        let text = crate::error::strip_bom(text);
        let f: RoiFile = serde_json::from_str(text).map_err(|e| EvalError::BadRoi {
            path: None,
            reason: e.to_string(),
        })?;
        Roi::new(f.polygon)
    }

    /// The vertices.
    pub fn polygon(&self) -> &[[f64; 2]] {
        &self.polygon
    }

    /// `true` if (x, y) is inside or on the boundary. NaN is never inside.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        if !(x.is_finite() && y.is_finite()) {
            return false;
        }
        let n = self.polygon.len();
        let mut inside = false;
        for i in 0..n {
            let [ax, ay] = self.polygon[i];
            let [bx, by] = self.polygon[(i + 1) % n];
            if segment_distance(x, y, ax, ay, bx, by) <= BOUNDARY_TOLERANCE {
                return true;
            }
            // even–odd crossing of the ray towards +x
            if (ay > y) != (by > y) {
                let xc = ax + (y - ay) * (bx - ax) / (by - ay);
                if x < xc {
                    inside = !inside;
                }
            }
        }
        inside
    }

    /// Keeps the items whose position (given by `pos`) is inside.
    pub fn filter<'a, T>(
        &'a self,
        items: impl IntoIterator<Item = T> + 'a,
        pos: impl Fn(&T) -> (f64, f64) + 'a,
    ) -> impl Iterator<Item = T> + 'a {
        items.into_iter().filter(move |t| {
            let (x, y) = pos(t);
            self.contains(x, y)
        })
    }
}

fn segment_distance(px: f64, py: f64, ax: f64, ay: f64, bx: f64, by: f64) -> f64 {
    let (dx, dy) = (bx - ax, by - ay);
    let len2 = dx * dx + dy * dy;
    let t = if len2 > 0.0 {
        (((px - ax) * dx + (py - ay) * dy) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    ((px - ax - t * dx).powi(2) + (py - ay - t * dy).powi(2)).sqrt()
}

/// Number of distinct vertices (`-0.0` and `0.0` are one coordinate).
fn distinct_vertices(polygon: &[[f64; 2]]) -> usize {
    let mut v: Vec<[u64; 2]> = polygon
        .iter()
        .map(|p| p.map(|c| (c + 0.0).to_bits()))
        .collect();
    v.sort_unstable();
    v.dedup();
    v.len()
}

/// `true` if the shoelace area is above the rounding of the coordinates.
///
/// Computed on coordinates scaled by the largest magnitude `m` (so nothing
/// overflows) relative to the first vertex. With `e` the larger side of the
/// bounding box, twice the area must exceed `64 ε · e · m` (the area a
/// rounding of each coordinate can create) and `1e-12 · e²` (a sliver).
/// A self-crossing polygon whose lobes cancel has no area by this measure.
fn has_area(polygon: &[[f64; 2]]) -> bool {
    let m = polygon
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()));
    let s = |p: &[f64; 2]| [p[0] / m, p[1] / m];
    let o = s(&polygon[0]);
    let rel = |p: &[f64; 2]| {
        let q = s(p);
        [q[0] - o[0], q[1] - o[1]]
    };
    let mut twice = 0.0;
    let (mut lo, mut hi) = ([0.0f64; 2], [0.0f64; 2]);
    for i in 0..polygon.len() {
        let a = rel(&polygon[i]);
        let b = rel(&polygon[(i + 1) % polygon.len()]);
        twice += a[0] * b[1] - a[1] * b[0];
        for k in 0..2 {
            lo[k] = lo[k].min(a[k]);
            hi[k] = hi[k].max(a[k]);
        }
    }
    let e = (hi[0] - lo[0]).max(hi[1] - lo[1]);
    twice.abs() > (64.0 * f64::EPSILON * e).max(1e-12 * e * e)
}
