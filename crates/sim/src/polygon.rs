//! Planar polygons (ENU metres): containment and bounds.

use cogrid_grid::Extent;

/// `true` if `(x, y)` is inside the polygon (even–odd rule; vertices in any order,
/// closing edge implied). Points exactly on an edge may fall either side.
pub fn contains(poly: &[[f64; 2]], x: f64, y: f64) -> bool {
    let n = poly.len();
    let mut inside = false;
    let mut j = n.wrapping_sub(1);
    for i in 0..n {
        let [xi, yi] = poly[i];
        let [xj, yj] = poly[j];
        if (yi > y) != (yj > y) && x < (xj - xi) * (y - yi) / (yj - yi) + xi {
            inside = !inside;
        }
        j = i;
    }
    inside
}

/// Axis-aligned bounds `[min_x, min_y, max_x, max_y]` of a polygon.
pub fn bounds(poly: &[[f64; 2]]) -> [f64; 4] {
    points_bounds(poly)
}

/// Axis-aligned bounds `[min_x, min_y, max_x, max_y]` of any points
/// (infinite and empty, `min > max`, if there are none).
pub(crate) fn points_bounds<'a>(points: impl IntoIterator<Item = &'a [f64; 2]>) -> [f64; 4] {
    Extent::from_points(points.into_iter().copied()).map_or(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |e| [e.min_x, e.min_y, e.max_x, e.max_y],
    )
}

/// The four corners of an oriented rectangle (centre, heading from +x, length along heading).
pub fn rectangle(cx: f64, cy: f64, heading: f64, length: f64, width: f64) -> [[f64; 2]; 4] {
    let (s, c) = heading.sin_cos();
    let (hl, hw) = (length / 2.0, width / 2.0);
    let corner = |a: f64, b: f64| [cx + a * c - b * s, cy + a * s + b * c];
    [
        corner(hl, hw),
        corner(-hl, hw),
        corner(-hl, -hw),
        corner(hl, -hw),
    ]
}

/// An axis-aligned rectangle polygon `[x0, x1] × [y0, y1]`.
pub fn aabb(x0: f64, y0: f64, x1: f64, y1: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn square_and_rotated_rectangle() {
        let sq = aabb(0.0, 0.0, 2.0, 1.0);
        assert!(contains(&sq, 1.0, 0.5));
        assert!(!contains(&sq, 2.5, 0.5));
        assert!(!contains(&sq, 1.0, -0.1));
        let r = rectangle(0.0, 0.0, std::f64::consts::FRAC_PI_2, 4.0, 2.0);
        assert!(contains(&r, 0.0, 1.9));
        assert!(!contains(&r, 1.5, 0.0));
        assert_eq!(bounds(&sq), [0.0, 0.0, 2.0, 1.0]);
    }
}
