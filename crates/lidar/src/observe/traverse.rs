//! 2-D lattice traversal of a segment (Amanatides & Woo, 1987): every cell the
//! segment crosses, in order, from the start cell up to (excluding) the end cell.

/// Visits, in order, the cells crossed by the segment from `(x0, y0)` to
/// `(x1, y1)`, from the start cell up to but excluding the end cell.
///
/// Coordinates are in cell units of a `width × height` window (cell
/// `(c, r)` covers `[c, c+1) × [r, r+1)`); cells outside the window are
/// stepped over but not visited. Each step moves to a 4-neighbour, so exactly
/// `|Δcol| + |Δrow|` cells are stepped through; on an exact corner crossing
/// the x step goes first. `visit` receives the cell's row-major index.
///
/// The comparison of the next boundary crossings runs in 2^-16-cell fixed
/// point for segments under 16 384 cells per axis (in `f32` otherwise); the
/// two differ only for a segment passing within about 2^-16 cell of a
/// lattice corner.
///
/// ```
/// use cogrid_lidar::observe::traverse_cells;
/// let mut seen = Vec::new();
/// traverse_cells(0.5, 0.5, 3.5, 1.5, 4, 2, |i| seen.push(i));
/// // (0,0) (1,0) (2,0) then (2,1); the end cell (3,1) is not visited. The
/// // segment passes exactly through the corner (2, 1): x steps first.
/// assert_eq!(seen, vec![0, 1, 2, 6]);
/// ```
pub fn traverse_cells(
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
    width: usize,
    height: usize,
    visit: impl FnMut(usize),
) {
    traverse_span(x0, y0, x1, y1, width, height, visit);
}

/// Fixed-point scale of the integer stepper (2^16 steps per cell).
const FIX: f32 = 65536.0;
/// Segments shorter than this (cells, per axis) use the integer stepper,
/// whose products then stay below 2^61.
const INT_LIMIT: f32 = 16384.0;

/// Which axis the next step takes: the Amanatides–Woo comparison
/// `t_max_x ≤ t_max_y`, in floating point or in fixed point.
trait Stepper {
    fn x_first(&self) -> bool;
    fn step(&mut self, x: bool);
}

/// `t_max` in floating point (any segment).
struct FloatStepper {
    t_x: f32,
    t_y: f32,
    inc_x: f32,
    inc_y: f32,
}

impl Stepper for FloatStepper {
    #[inline(always)]
    fn x_first(&self) -> bool {
        self.t_x <= self.t_y
    }
    #[inline(always)]
    fn step(&mut self, x: bool) {
        self.t_x += if x { self.inc_x } else { 0.0 };
        self.t_y += if x { 0.0 } else { self.inc_y };
    }
}

/// `t_max · |dx| · |dy|` in fixed point: the comparison becomes integer
/// (1-cycle add and compare on the loop-carried chain instead of ~8 cycles).
struct IntStepper {
    t_x: i64,
    t_y: i64,
    inc_x: i64,
    inc_y: i64,
}

impl Stepper for IntStepper {
    #[inline(always)]
    fn x_first(&self) -> bool {
        self.t_x <= self.t_y
    }
    #[inline(always)]
    fn step(&mut self, x: bool) {
        self.t_x += if x { self.inc_x } else { 0 };
        self.t_y += if x { 0 } else { self.inc_y };
    }
}

/// [`traverse_cells`], returning the first and last visited cells (`None` if
/// none). Each axis moves one way only, so the visited cells' bounding box is
/// that of these two.
#[inline(always)]
pub(crate) fn traverse_span(
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
    width: usize,
    height: usize,
    mut visit: impl FnMut(usize),
) -> Option<(usize, usize)> {
    traverse_impl::<false>(x0, y0, x1, y1, width, height, |i, _| visit(i))
}

/// Marks the cells of [`traverse_cells`] for an idempotent marker:
/// `mark(i, true)` for every visited cell, in the same order, and in between
/// possibly `mark(i, false)` for the cell `i` that the next call marks with
/// `true` (so a flag set on every call, or a count added when the second
/// argument is `true`, ends as with [`traverse_cells`]).
///
/// That slack lets the usual case (integer stepper, both ends in the window)
/// run one branch-free iteration per step along the major axis with at most
/// one step along the minor axis in it, instead of one per cell with a
/// decision of the axis each time.
#[inline(always)]
pub(crate) fn traverse_marking(
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
    width: usize,
    height: usize,
    mark: impl FnMut(usize, bool),
) {
    traverse_impl::<true>(x0, y0, x1, y1, width, height, mark);
}

/// The traversal; `MARK`: in the slack of [`traverse_marking`] (the span is
/// then not computed).
#[inline(always)]
fn traverse_impl<const MARK: bool>(
    x0: f32,
    y0: f32,
    x1: f32,
    y1: f32,
    width: usize,
    height: usize,
    mut visit: impl FnMut(usize, bool),
) -> Option<(usize, usize)> {
    if !(x0.is_finite() && y0.is_finite() && x1.is_finite() && y1.is_finite()) {
        return None;
    }
    let (cx, cy) = (x0.floor() as i64, y0.floor() as i64);
    let (ex, ey) = (x1.floor() as i64, y1.floor() as i64);
    let (dx, dy) = (x1 - x0, y1 - y0);
    // Distance (cells) from the start to the first x and y cell boundaries.
    let dist_x = if dx > 0.0 {
        cx as f32 + 1.0 - x0
    } else {
        x0 - cx as f32
    };
    let dist_y = if dy > 0.0 {
        cy as f32 + 1.0 - y0
    } else {
        y0 - cy as f32
    };
    let (adx, ady) = (dx.abs(), dy.abs());
    let ends = Ends {
        cx,
        cy,
        ex,
        ey,
        step_x: if dx > 0.0 { 1 } else { -1 },
        step_y: if dy > 0.0 { 1 } else { -1 },
    };
    if adx < INT_LIMIT && ady < INT_LIMIT {
        // t_max_x · adx · ady = dist_x · ady, incremented by ady per x step.
        let (fdx, fdy) = ((adx * FIX) as i64, (ady * FIX) as i64);
        let st = IntStepper {
            t_x: (dist_x * FIX) as i64 * fdy,
            t_y: (dist_y * FIX) as i64 * fdx,
            inc_x: FIX as i64 * fdy,
            inc_y: FIX as i64 * fdx,
        };
        if MARK && mark_inside(ends, &st, width, height, &mut visit) {
            return None;
        }
        walk(ends, st, width, height, |i| visit(i, true))
    } else {
        let inv_dx = if dx != 0.0 { 1.0 / adx } else { f32::INFINITY };
        let inv_dy = if dy != 0.0 { 1.0 / ady } else { f32::INFINITY };
        let st = FloatStepper {
            t_x: if dx != 0.0 {
                dist_x * inv_dx
            } else {
                f32::INFINITY
            },
            t_y: if dy != 0.0 {
                dist_y * inv_dy
            } else {
                f32::INFINITY
            },
            inc_x: inv_dx,
            inc_y: inv_dy,
        };
        walk(ends, st, width, height, |i| visit(i, true))
    }
}

/// The marking walk of [`traverse_marking`] when both ends are in the window
/// (`false`, nothing marked, otherwise).
///
/// With `inc_y ≥ inc_x` (|Δx| ≥ |Δy| in fixed point) the stepper never takes
/// two y steps in a row while x steps are left: after a y step at
/// `t_y < t_x`, `t_y + inc_y ≥ t_y + inc_x ≥ t_x` because `t_x − inc_x` (the
/// previous x step's time, or ≤ 0 before the first: `t_x0 ≤ inc_x` as the
/// start is at most one cell from its first boundary) was ≤ `t_y` then. So
/// each x step is preceded by at most one y step, decided by the same
/// comparison as [`walk`]'s. With `inc_x > inc_y` the same holds with the
/// axes swapped (strictly: ties go to x). Once the major axis is done, only
/// minor steps are left.
#[inline(always)]
fn mark_inside(
    e: Ends,
    st: &IntStepper,
    width: usize,
    height: usize,
    mark: &mut impl FnMut(usize, bool),
) -> bool {
    let (w, h) = (width as i64, height as i64);
    let inside = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h;
    if !(inside(e.cx, e.cy) && inside(e.ex, e.ey)) {
        return false;
    }
    let mut left_x = (e.ex - e.cx).abs();
    let mut left_y = (e.ey - e.cy).abs();
    let mut idx = (e.cy * w + e.cx) as usize;
    let (sx, sy) = (e.step_x as isize, (e.step_y * w) as isize);
    let (mut t_x, mut t_y) = (st.t_x, st.t_y);
    if st.inc_y >= st.inc_x {
        while left_x > 0 {
            let y = (left_y > 0) & (t_y < t_x);
            mark(idx, y);
            idx = idx.wrapping_add_signed(if y { sy } else { 0 });
            t_y += if y { st.inc_y } else { 0 };
            left_y -= y as i64;
            mark(idx, true);
            idx = idx.wrapping_add_signed(sx);
            t_x += st.inc_x;
            left_x -= 1;
        }
        for _ in 0..left_y {
            mark(idx, true);
            idx = idx.wrapping_add_signed(sy);
        }
    } else {
        while left_y > 0 {
            let x = (left_x > 0) & (t_x <= t_y);
            mark(idx, x);
            idx = idx.wrapping_add_signed(if x { sx } else { 0 });
            t_x += if x { st.inc_x } else { 0 };
            left_x -= x as i64;
            mark(idx, true);
            idx = idx.wrapping_add_signed(sy);
            t_y += st.inc_y;
            left_y -= 1;
        }
        for _ in 0..left_x {
            mark(idx, true);
            idx = idx.wrapping_add_signed(sx);
        }
    }
    true
}

/// Start and end cells and step directions of a traversal.
#[derive(Clone, Copy)]
struct Ends {
    cx: i64,
    cy: i64,
    ex: i64,
    ey: i64,
    step_x: i64,
    step_y: i64,
}

#[inline(always)]
fn walk<S: Stepper>(
    e: Ends,
    mut st: S,
    width: usize,
    height: usize,
    mut visit: impl FnMut(usize),
) -> Option<(usize, usize)> {
    let Ends {
        mut cx,
        mut cy,
        ex,
        ey,
        step_x,
        step_y,
    } = e;
    let (w, h) = (width as i64, height as i64);
    let mut left_x = (ex - cx).abs();
    let mut left_y = (ey - cy).abs();
    if left_x + left_y == 0 {
        return None;
    }
    let inside = |x: i64, y: i64| x >= 0 && y >= 0 && x < w && y < h;
    if inside(cx, cy) && inside(ex, ey) {
        // Fast path: both ends inside, so every cell between them is inside.
        // Branch-free steps: which axis a diagonal ray steps on next is
        // unpredictable, so select instead of branching.
        let mut idx = (cy * w + cx) as usize;
        let first = idx;
        let stride_x = step_x as isize;
        let stride_y = (step_y * w) as isize;
        let mut last_stride = 0isize;
        for _ in 0..left_x + left_y {
            visit(idx);
            let take_x = (left_y == 0) | ((left_x > 0) & st.x_first());
            last_stride = if take_x { stride_x } else { stride_y };
            idx = idx.wrapping_add_signed(last_stride);
            st.step(take_x);
            left_x -= take_x as i64;
            left_y -= (!take_x) as i64;
        }
        let last = idx.wrapping_add_signed(-last_stride);
        return Some((first, last));
    }
    let mut span: Option<(usize, usize)> = None;
    while left_x + left_y > 0 {
        if inside(cx, cy) {
            let idx = (cy * w + cx) as usize;
            visit(idx);
            span = Some(match span {
                Some((f, _)) => (f, idx),
                None => (idx, idx),
            });
        }
        // Step on the axis whose boundary comes first, never past the end cell.
        let take_x = left_y == 0 || (left_x > 0 && st.x_first());
        st.step(take_x);
        if take_x {
            cx += step_x;
            left_x -= 1;
        } else {
            cy += step_y;
            left_y -= 1;
        }
    }
    span
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn cells(x0: f32, y0: f32, x1: f32, y1: f32, w: usize, h: usize) -> Vec<(usize, usize)> {
        let mut v = Vec::new();
        traverse_cells(x0, y0, x1, y1, w, h, |i| v.push((i % w, i / w)));
        v
    }

    #[test]
    fn axis_aligned_and_same_cell() {
        assert_eq!(
            cells(0.5, 0.5, 3.5, 0.5, 5, 1),
            vec![(0, 0), (1, 0), (2, 0)]
        );
        assert_eq!(
            cells(3.5, 0.5, 0.5, 0.5, 5, 1),
            vec![(3, 0), (2, 0), (1, 0)]
        );
        assert!(cells(0.2, 0.2, 0.8, 0.9, 2, 2).is_empty());
        assert_eq!(cells(0.5, 0.5, 0.5, 2.5, 1, 3), vec![(0, 0), (0, 1)]);
    }

    #[test]
    fn outside_cells_are_skipped() {
        // From x = -1.5 to 2.5 in a 2-wide window: (-2,0), (-1,0) skipped.
        assert_eq!(cells(-1.5, 0.5, 2.5, 0.5, 2, 1), vec![(0, 0), (1, 0)]);
    }

    /// Brute-force reference: cells whose closed square the segment meets,
    /// sampled finely. Every traversed cell must be met by the segment.
    fn segment_meets(c: i64, r: i64, x0: f32, y0: f32, x1: f32, y1: f32) -> bool {
        // Liang–Barsky clip against [c, c+1] × [r, r+1] with a small margin.
        let e = 1e-4f32;
        let (mut t0, mut t1) = (0.0f32, 1.0f32);
        let d = [x1 - x0, y1 - y0];
        let p0 = [x0, y0];
        let lo = [c as f32 - e, r as f32 - e];
        let hi = [c as f32 + 1.0 + e, r as f32 + 1.0 + e];
        for k in 0..2 {
            if d[k] == 0.0 {
                if p0[k] < lo[k] || p0[k] > hi[k] {
                    return false;
                }
            } else {
                let (a, b) = ((lo[k] - p0[k]) / d[k], (hi[k] - p0[k]) / d[k]);
                let (a, b) = if a < b { (a, b) } else { (b, a) };
                t0 = t0.max(a);
                t1 = t1.min(b);
            }
        }
        t0 <= t1
    }

    /// The floating-point stepper on its own, for comparison.
    fn float_cells(x0: f32, y0: f32, x1: f32, y1: f32, w: usize, h: usize) -> Vec<usize> {
        let (cx, cy) = (x0.floor() as i64, y0.floor() as i64);
        let (dx, dy) = (x1 - x0, y1 - y0);
        let dist_x = if dx > 0.0 {
            cx as f32 + 1.0 - x0
        } else {
            x0 - cx as f32
        };
        let dist_y = if dy > 0.0 {
            cy as f32 + 1.0 - y0
        } else {
            y0 - cy as f32
        };
        let ends = Ends {
            cx,
            cy,
            ex: x1.floor() as i64,
            ey: y1.floor() as i64,
            step_x: if dx > 0.0 { 1 } else { -1 },
            step_y: if dy > 0.0 { 1 } else { -1 },
        };
        let st = FloatStepper {
            t_x: if dx != 0.0 {
                dist_x / dx.abs()
            } else {
                f32::INFINITY
            },
            t_y: if dy != 0.0 {
                dist_y / dy.abs()
            } else {
                f32::INFINITY
            },
            inc_x: 1.0 / dx.abs(),
            inc_y: 1.0 / dy.abs(),
        };
        let mut v = Vec::new();
        walk(ends, st, w, h, |i| v.push(i));
        v
    }

    /// Does the segment pass within `eps` cells of a lattice corner (where it
    /// crosses a vertical grid line close to a horizontal one)?
    fn near_corner(x0: f32, y0: f32, x1: f32, y1: f32, eps: f64) -> bool {
        let (x0, y0, x1, y1) = (x0 as f64, y0 as f64, x1 as f64, y1 as f64);
        if (x1 - x0).abs() < 1e-12 {
            return (x0 - x0.round()).abs() < eps;
        }
        let (lo, hi) = (x0.min(x1).ceil() as i64, x0.max(x1).floor() as i64);
        (lo..=hi).any(|gx| {
            let y = y0 + (y1 - y0) * (gx as f64 - x0) / (x1 - x0);
            (y - y.round()).abs() < eps
        })
    }

    #[test]
    fn the_corner_case_found_by_proptest_is_near_a_corner() {
        assert!(near_corner(18.8814, 36.90787, 6.873695, 10.525363, 1e-3));
        assert!(!near_corner(0.5, 0.25, 3.5, 0.75, 1e-3));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// Fixed-point and floating-point steppers visit the same cells (random
        /// segments essentially never pass within 2^-16 cell of a corner).
        #[test]
        fn integer_stepper_matches_float(
            x0 in -5.0f32..45.0, y0 in -5.0f32..45.0, x1 in -5.0f32..45.0, y1 in -5.0f32..45.0
        ) {
            // Through (or within 1e-3 cell of) a cell corner the two steppers
            // may break the tie differently; both are right there.
            prop_assume!(!near_corner(x0, y0, x1, y1, 1e-3));
            let mut v = Vec::new();
            traverse_cells(x0, y0, x1, y1, 40, 40, |i| v.push(i));
            prop_assert_eq!(v, float_cells(x0, y0, x1, y1, 40, 40));
        }

        /// The marking walk marks (with `true`) exactly the cells of the
        /// traversal, in order; a `false` mark is always followed by the
        /// `true` mark of the same cell.
        #[test]
        fn marking_matches_the_traversal(
            x0 in -5.0f32..45.0, y0 in -5.0f32..45.0, x1 in -5.0f32..45.0, y1 in -5.0f32..45.0,
            snap in 0u8..4, big in proptest::bool::ANY,
        ) {
            // Ties: coordinates on cell edges, half cells, exact diagonals.
            let q = |v: f32| match snap {
                0 => v,
                1 => v.round(),
                2 => (v * 2.0).round() / 2.0,
                _ => (v * 4.0).round() / 4.0,
            };
            let (x0, y0, x1, y1) = (q(x0), q(y0), q(x1), q(y1));
            // A long segment in a large window, or a short one in a small window.
            let (k, w, h) = if big { (97.0, 4400, 4400) } else { (1.0, 40, 40) };
            let (x0, y0, x1, y1) = (x0 * k, y0 * k, x1 * k, y1 * k);
            let mut want = Vec::new();
            traverse_cells(x0, y0, x1, y1, w, h, |i| want.push(i));
            let mut got = Vec::new();
            traverse_marking(x0, y0, x1, y1, w, h, |i, c| got.push((i, c)));
            let counted: Vec<usize> = got.iter().filter(|m| m.1).map(|m| m.0).collect();
            prop_assert_eq!(&counted, &want);
            for (k, m) in got.iter().enumerate() {
                if !m.1 {
                    prop_assert_eq!(got.get(k + 1), Some(&(m.0, true)));
                }
            }
        }

        /// The span is the first and last visited cell, inside or partly outside the window.
        #[test]
        fn span_is_first_and_last_visit(
            x0 in -5.0f32..25.0, y0 in -5.0f32..25.0, x1 in -5.0f32..25.0, y1 in -5.0f32..25.0
        ) {
            let mut v = Vec::new();
            let span = traverse_span(x0, y0, x1, y1, 20, 20, |i| v.push(i));
            prop_assert_eq!(span, v.first().map(|&f| (f, *v.last().unwrap())));
        }

        #[test]
        fn traversal_is_connected_and_on_the_segment(
            x0 in 0.0f32..20.0, y0 in 0.0f32..20.0, x1 in 0.0f32..20.0, y1 in 0.0f32..20.0
        ) {
            let v = cells(x0, y0, x1, y1, 20, 20);
            let (sx, sy) = (x0.floor() as usize, y0.floor() as usize);
            let (ex, ey) = (x1.floor() as usize, y1.floor() as usize);
            let n = sx.abs_diff(ex) + sy.abs_diff(ey);
            prop_assert_eq!(v.len(), n);
            if n > 0 {
                prop_assert_eq!(v[0], (sx, sy));
                let last = v[n - 1];
                prop_assert_eq!(last.0.abs_diff(ex) + last.1.abs_diff(ey), 1);
            }
            for w in v.windows(2) {
                prop_assert_eq!(w[0].0.abs_diff(w[1].0) + w[0].1.abs_diff(w[1].1), 1);
            }
            for &(c, r) in &v {
                prop_assert!(segment_meets(c as i64, r as i64, x0, y0, x1, y1), "cell {:?} not on segment", (c, r));
            }
        }
    }
}
