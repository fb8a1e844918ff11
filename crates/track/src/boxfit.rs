//! Oriented bird's-eye boxes and fitting them to occupied cells.
//!
//! - [`OrientedBox`]: centre, heading, length ≥ width in ENU metres; corners,
//!   containment, distance, exact BEV IoU (Sutherland–Hodgman clipping), and
//!   growing a one-sided fit to a known size from its visible corner.
//! - [`fit_box`]: the search-based L-shape rectangle fitting of X. Zhang, W. Xu,
//!   C. Dong, J. M. Dolan, "Efficient L-Shape Fitting for Vehicle Detection Using
//!   Laser Scanners", IEEE Intelligent Vehicles Symposium (IV), 2017, with its
//!   three criteria ([`Criterion`]) and a local refinement of the best heading.

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Wraps an angle (rad) to (−π, π] (`cogrid_eval::interpolate::wrap_angle`);
/// non-finite input is returned unchanged.
///
/// ```
/// use std::f64::consts::PI;
/// use cogrid_track::boxfit::wrap_angle;
/// assert_eq!(wrap_angle(-PI), PI);
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    if !a.is_finite() {
        return a;
    }
    cogrid_eval::interpolate::wrap_angle(a)
}

/// Oriented bird's-eye box (ENU m, heading rad in (−π, π], length ≥ width).
///
/// The box frame has `u` along the heading (length axis) and `v` to its left.
/// Build it with [`OrientedBox::new`], which normalises; the fields are public
/// for reading and serialisation.
///
/// ```
/// use cogrid_track::OrientedBox;
/// let b = OrientedBox::new(1.0, 2.0, 0.0, 1.8, 4.5); // width > length: swapped
/// assert_eq!((b.length, b.width), (4.5, 1.8));
/// assert!((b.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
/// assert!(b.contains(1.0, 4.2) && !b.contains(2.0, 2.0));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct OrientedBox {
    /// Centre east (m).
    pub x: f64,
    /// Centre north (m).
    pub y: f64,
    /// Yaw of the length axis from +x, counter-clockwise (rad, in (−π, π]).
    pub heading: f64,
    /// Extent along the heading (m), ≥ `width`.
    pub length: f64,
    /// Extent across the heading (m).
    pub width: f64,
}

impl OrientedBox {
    /// A normalised box: negative extents are taken by magnitude; if
    /// `width > length` they are swapped and the heading turned by π/2 (the
    /// same rectangle); the heading is wrapped to (−π, π].
    pub fn new(x: f64, y: f64, heading: f64, length: f64, width: f64) -> OrientedBox {
        let (mut h, mut l, mut w) = (heading, length.abs(), width.abs());
        if w > l {
            std::mem::swap(&mut l, &mut w);
            h += FRAC_PI_2;
        }
        OrientedBox {
            x,
            y,
            heading: wrap_angle(h),
            length: l,
            width: w,
        }
    }

    /// Corners counter-clockwise from front-left: (+l/2, +w/2), (−l/2, +w/2),
    /// (−l/2, −w/2), (+l/2, −w/2) in the box frame, returned in ENU.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// let c = OrientedBox::new(0.0, 0.0, 0.0, 4.0, 2.0).corners();
    /// assert_eq!(c[0], [2.0, 1.0]);
    /// assert_eq!(c[2], [-2.0, -1.0]);
    /// ```
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (hl, hw) = (self.length / 2.0, self.width / 2.0);
        [
            self.from_local(hl, hw),
            self.from_local(-hl, hw),
            self.from_local(-hl, -hw),
            self.from_local(hl, -hw),
        ]
    }

    /// Whether (x, y) lies in the box, boundary included.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let [u, v] = self.to_local(x, y);
        u.abs() <= self.length / 2.0 && v.abs() <= self.width / 2.0
    }

    /// Area (m²).
    pub fn area(&self) -> f64 {
        self.length * self.width
    }

    /// Euclidean distance from (x, y) to the rectangle; 0 inside.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// let b = OrientedBox::new(0.0, 0.0, 0.0, 4.0, 2.0);
    /// assert_eq!(b.distance_to(0.5, 0.5), 0.0);
    /// assert!((b.distance_to(5.0, 5.0) - 5.0).abs() < 1e-12); // (3, 4) off the corner
    /// ```
    pub fn distance_to(&self, x: f64, y: f64) -> f64 {
        let [u, v] = self.to_local(x, y);
        let du = (u.abs() - self.length / 2.0).max(0.0);
        let dv = (v.abs() - self.width / 2.0).max(0.0);
        du.hypot(dv)
    }

    /// ENU point → box frame [u along the heading, v to the left].
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// let b = OrientedBox::new(1.0, 1.0, 0.7, 4.0, 2.0);
    /// let [u, v] = b.to_local(3.0, -2.0);
    /// let p = b.from_local(u, v);
    /// assert!((p[0] - 3.0).abs() < 1e-12 && (p[1] + 2.0).abs() < 1e-12);
    /// ```
    pub fn to_local(&self, x: f64, y: f64) -> [f64; 2] {
        let (s, c) = self.heading.sin_cos();
        let (dx, dy) = (x - self.x, y - self.y);
        [c * dx + s * dy, -s * dx + c * dy]
    }

    /// Box frame [u, v] → ENU point (inverse of [`OrientedBox::to_local`]).
    pub fn from_local(&self, u: f64, v: f64) -> [f64; 2] {
        let (s, c) = self.heading.sin_cos();
        [self.x + c * u - s * v, self.y + s * u + c * v]
    }

    /// Exact bird's-eye IoU: `other` is clipped (Sutherland–Hodgman) by this
    /// box, which is axis-aligned in its own frame. 0 for disjoint boxes and
    /// for a degenerate (zero-area or non-finite) box.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// let a = OrientedBox::new(0.0, 0.0, 0.3, 4.0, 2.0);
    /// let b = OrientedBox::new(a.from_local(2.0, 0.0)[0], a.from_local(2.0, 0.0)[1], 0.3, 4.0, 2.0);
    /// assert!((a.iou(&b) - 1.0 / 3.0).abs() < 1e-12);
    /// ```
    pub fn iou(&self, other: &OrientedBox) -> f64 {
        let (a, b) = (self.area().abs(), other.area().abs());
        if !(a > 0.0 && b > 0.0 && a.is_finite() && b.is_finite()) {
            return 0.0;
        }
        let reach = 0.5 * (self.length.hypot(self.width) + other.length.hypot(other.width));
        if (self.x - other.x).hypot(self.y - other.y) > reach {
            return 0.0;
        }
        let mut poly = [[0.0; 2]; 8];
        for (p, c) in poly.iter_mut().zip(other.corners()) {
            *p = self.to_local(c[0], c[1]);
        }
        let mut n = 4;
        let (hl, hw) = (self.length.abs() / 2.0, self.width.abs() / 2.0);
        // Half-planes sign·p[axis] ≤ bound.
        for (axis, sign, bound) in [(0, 1.0, hl), (0, -1.0, hl), (1, 1.0, hw), (1, -1.0, hw)] {
            n = clip_half_plane(&mut poly, n, axis, sign, bound);
            if n < 3 {
                return 0.0;
            }
        }
        let inter = shoelace(&poly[..n]);
        let union = a + b - inter;
        if union > 0.0 {
            (inter / union).clamp(0.0, 1.0)
        } else {
            0.0
        }
    }

    /// Grows this box to at least `length` × `width`, keeping its axes and the
    /// corner nearest to `anchor` fixed; extents grow away from that corner and
    /// never shrink. `length` goes on the box axis that is currently longer
    /// (the heading axis). A non-finite anchor leaves the box unchanged; a
    /// non-finite or smaller target leaves that axis unchanged.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// // A thin one-face fit along y = 0, seen from the south: grow north.
    /// let face = OrientedBox::new(0.0, 0.0, 0.0, 4.5, 0.2);
    /// let b = face.grow_from_corner([2.0, -10.0], 4.5, 1.8);
    /// assert!((b.y - 0.8).abs() < 1e-12 && (b.width - 1.8).abs() < 1e-12);
    /// ```
    pub fn grow_from_corner(&self, anchor: [f64; 2], length: f64, width: f64) -> OrientedBox {
        self.grow_axes(anchor, length, width)
    }

    /// Like [`OrientedBox::grow_from_corner`], but `length` goes on the box
    /// axis closest (mod π) to `length_axis_heading` (rad) and `width` on the
    /// other; a non-finite hint falls back to `grow_from_corner`.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// use std::f64::consts::FRAC_PI_2;
    /// // Only the 1.8 m rear face (along y) was seen, from the west; the car points east.
    /// let face = OrientedBox::new(0.0, 0.0, FRAC_PI_2, 1.8, 0.2);
    /// let b = face.grow_from_corner_along([-10.0, 0.0], 4.5, 1.8, 0.0);
    /// assert!((b.length - 4.5).abs() < 1e-12 && (b.width - 1.8).abs() < 1e-12);
    /// assert!((b.x - 2.15).abs() < 1e-12 && b.y.abs() < 1e-12);
    /// ```
    pub fn grow_from_corner_along(
        &self,
        anchor: [f64; 2],
        length: f64,
        width: f64,
        length_axis_heading: f64,
    ) -> OrientedBox {
        if !length_axis_heading.is_finite() {
            return self.grow_axes(anchor, length, width);
        }
        let d = (length_axis_heading - self.heading).rem_euclid(PI);
        if d.min(PI - d) <= FRAC_PI_4 {
            self.grow_axes(anchor, length, width)
        } else {
            self.grow_axes(anchor, width, length)
        }
    }

    /// Moves each face outward by the given amount (m; negative or NaN counts
    /// as 0): front = +u face, back = −u, left = +v, right = −v. Normalised.
    ///
    /// ```
    /// use cogrid_track::OrientedBox;
    /// let b = OrientedBox::new(0.0, 0.0, 0.0, 4.0, 2.0).grow_faces(1.0, 0.0, 0.0, 0.5);
    /// assert_eq!((b.x, b.y, b.length, b.width), (0.5, -0.25, 5.0, 2.5));
    /// ```
    pub fn grow_faces(
        &self,
        grow_front: f64,
        grow_back: f64,
        grow_left: f64,
        grow_right: f64,
    ) -> OrientedBox {
        let g = |a: f64| if a > 0.0 { a } else { 0.0 };
        let (f, b, l, r) = (g(grow_front), g(grow_back), g(grow_left), g(grow_right));
        let [x, y] = self.from_local((f - b) / 2.0, (l - r) / 2.0);
        OrientedBox::new(x, y, self.heading, self.length + f + b, self.width + l + r)
    }

    /// Grows the u extent to ≥ `tu` and the v extent to ≥ `tv` away from the
    /// corner nearest `anchor` (the nearest corner lies in the anchor's
    /// quadrant of the box frame), then normalises.
    fn grow_axes(&self, anchor: [f64; 2], tu: f64, tv: f64) -> OrientedBox {
        let [au, av] = self.to_local(anchor[0], anchor[1]);
        if !(au.is_finite() && av.is_finite()) {
            return *self;
        }
        let su = if au >= 0.0 { 1.0 } else { -1.0 };
        let sv = if av >= 0.0 { 1.0 } else { -1.0 };
        let (nl, nw) = (self.length.max(tu), self.width.max(tv));
        let [x, y] = self.from_local(su * (self.length - nl) / 2.0, sv * (self.width - nw) / 2.0);
        OrientedBox::new(x, y, self.heading, nl, nw)
    }
}

/// Clips the convex polygon `poly[..n]` by the half-plane
/// `sign · p[axis] ≤ bound`; returns the new vertex count (≤ n + 1).
fn clip_half_plane(
    poly: &mut [[f64; 2]; 8],
    n: usize,
    axis: usize,
    sign: f64,
    bound: f64,
) -> usize {
    let input = *poly;
    let mut m = 0;
    for i in 0..n {
        let (p, q) = (input[i], input[(i + 1) % n]);
        let (dp, dq) = (sign * p[axis] - bound, sign * q[axis] - bound);
        if dp <= 0.0 && m < 8 {
            poly[m] = p;
            m += 1;
        }
        if (dp < 0.0 && dq > 0.0) || (dp > 0.0 && dq < 0.0) {
            let t = dp / (dp - dq);
            if m < 8 {
                poly[m] = [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])];
                m += 1;
            }
        }
    }
    m
}

/// Unsigned area of a simple polygon.
fn shoelace(poly: &[[f64; 2]]) -> f64 {
    let n = poly.len();
    let mut s = 0.0;
    for i in 0..n {
        let (p, q) = (poly[i], poly[(i + 1) % n]);
        s += p[0] * q[1] - q[0] * p[1];
    }
    0.5 * s.abs()
}

/// Scoring of a candidate rectangle orientation (Zhang et al. 2017).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Criterion {
    /// Minus the area of the bounding rectangle (Algorithm 3).
    Area,
    /// Sum of 1 / max(distance to the nearer chosen edge, d0) (Algorithm 4).
    #[default]
    Closeness,
    /// Minus the variances of the distances to the chosen edges (Algorithm 5).
    Variance,
}

/// Parameters of [`fit_box`].
///
/// ```
/// use cogrid_track::boxfit::{BoxFitParams, Criterion};
/// let p = BoxFitParams::default();
/// assert_eq!((p.angle_step_deg, p.criterion, p.min_closeness_distance), (1.0, Criterion::Closeness, 0.01));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoxFitParams {
    /// Coarse heading step (degrees, in [0.001, 90]); default 1.
    pub angle_step_deg: f64,
    /// Scoring criterion; default [`Criterion::Closeness`].
    pub criterion: Criterion,
    /// d0 of the closeness criterion (m, > 0); default 0.01.
    pub min_closeness_distance: f64,
    /// Iterations of the orthogonal least-squares polish after the search
    /// (0: off); default 5.
    pub polish_iterations: usize,
}

impl BoxFitParams {
    /// The defaults, as a constant (for `..BoxFitParams::DEFAULT` in constants).
    pub const DEFAULT: BoxFitParams = BoxFitParams {
        angle_step_deg: 1.0,
        criterion: Criterion::Closeness,
        min_closeness_distance: 0.01,
        polish_iterations: 5,
    };
}

impl Default for BoxFitParams {
    fn default() -> Self {
        BoxFitParams::DEFAULT
    }
}

/// Result of [`fit_box`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoxFit {
    /// The fitted, padded, normalised box.
    pub obox: OrientedBox,
    /// The criterion's value at the chosen heading (larger is better).
    pub score: f64,
    /// Number of points fitted.
    pub points: usize,
}

/// Sums of a group of centred points, for its scatter matrix.
#[derive(Clone, Copy, Default)]
struct Moments {
    n: f64,
    x: f64,
    y: f64,
    xx: f64,
    xy: f64,
    yy: f64,
}

impl Moments {
    fn add(&mut self, x: f64, y: f64) {
        self.n += 1.0;
        self.x += x;
        self.y += y;
        self.xx += x * x;
        self.xy += x * y;
        self.yy += y * y;
    }

    /// Scatter about the group's own mean: [Sxx, Sxy, Syy].
    fn scatter(&self) -> [f64; 3] {
        if self.n == 0.0 {
            return [0.0; 3];
        }
        let (mx, my) = (self.x / self.n, self.y / self.n);
        [
            self.xx - mx * self.x,
            self.xy - mx * self.y,
            self.yy - my * self.y,
        ]
    }
}

/// An axis whose extent is below this fraction of the other's is one face
/// seen edge-on (a thin band), not two faces.
const THIN: f64 = 0.25;

/// Rectangle bounds on the axes e1 = (c, s), e2 = (−s, c), about the centroid.
#[derive(Clone, Copy)]
struct Bounds {
    umin: f64,
    umax: f64,
    vmin: f64,
    vmax: f64,
}

/// Points relative to their centroid, and the scoring set-up.
struct Scorer<'a> {
    points: &'a [[f64; 2]],
    /// Convex hull of `points`: the bounds are attained on it.
    hull: &'a [[f64; 2]],
    mx: f64,
    my: f64,
    criterion: Criterion,
    d0: f64,
}

impl Scorer<'_> {
    #[inline]
    fn project(&self, p: &[f64; 2], c: f64, s: f64) -> (f64, f64) {
        let (dx, dy) = (p[0] - self.mx, p[1] - self.my);
        (c * dx + s * dy, -s * dx + c * dy)
    }

    /// Bounds of the projections, in four independent lanes (SIMD-friendly;
    /// the points are finite, so plain comparisons replace `f64::min`).
    fn bounds(&self, c: f64, s: f64) -> Bounds {
        let (mut ulo, mut uhi) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
        let (mut vlo, mut vhi) = ([f64::INFINITY; 4], [f64::NEG_INFINITY; 4]);
        let mut lane = |k: usize, p: &[f64; 2]| {
            let (u, v) = self.project(p, c, s);
            ulo[k] = if u < ulo[k] { u } else { ulo[k] };
            uhi[k] = if u > uhi[k] { u } else { uhi[k] };
            vlo[k] = if v < vlo[k] { v } else { vlo[k] };
            vhi[k] = if v > vhi[k] { v } else { vhi[k] };
        };
        let chunks = self.hull.chunks_exact(4);
        let rest = chunks.remainder();
        for ch in chunks {
            for (k, p) in ch.iter().enumerate() {
                lane(k, p);
            }
        }
        for p in rest {
            lane(0, p);
        }
        let lo = |a: [f64; 4]| a[0].min(a[1]).min(a[2].min(a[3]));
        let hi = |a: [f64; 4]| a[0].max(a[1]).max(a[2].max(a[3]));
        Bounds {
            umin: lo(ulo),
            umax: hi(uhi),
            vmin: lo(vlo),
            vmax: hi(vhi),
        }
    }

    /// Closeness β (Algorithm 4) with the chosen edges `eu`, `ev`.
    fn closeness(&self, c: f64, s: f64, eu: f64, ev: f64) -> f64 {
        let mut beta = [0.0; 4];
        let term = |p: &[f64; 2]| {
            let (u, v) = self.project(p, c, s);
            let (du, dv) = ((eu - u).abs(), (ev - v).abs());
            let d = if du < dv { du } else { dv };
            1.0 / if d > self.d0 { d } else { self.d0 }
        };
        let chunks = self.points.chunks_exact(4);
        let rest = chunks.remainder();
        for ch in chunks {
            for (b, p) in beta.iter_mut().zip(ch) {
                *b += term(p);
            }
        }
        for p in rest {
            beta[0] += term(p);
        }
        (beta[0] + beta[1]) + (beta[2] + beta[3])
    }

    /// Orthogonal least-squares polish (not in Zhang et al.): each point is
    /// assigned to the nearest face of the rectangle at `theta` (the two faces
    /// of a thin axis pooled), each face is a line through its points' mean,
    /// and e1 minimising the squared point–face distances is the eigenvector
    /// of the smallest eigenvalue of S_front+back − S_left+right. Cell centres
    /// lie on a lattice, which the search criteria favour; this removes that
    /// bias.
    fn polish(&self, mut theta: f64, iterations: usize) -> f64 {
        for _ in 0..iterations {
            let (s, c) = theta.sin_cos();
            let b = self.bounds(c, s);
            let (eu, ev) = (b.umax - b.umin, b.vmax - b.vmin);
            let (pool_u, pool_v) = (eu < THIN * ev, ev < THIN * eu);
            let mut g = [Moments::default(); 4];
            for p in self.points {
                let (u, v) = self.project(p, c, s);
                let (du, iu) = if b.umax - u <= u - b.umin {
                    (b.umax - u, 0)
                } else {
                    (u - b.umin, 1)
                };
                let (dv, iv) = if b.vmax - v <= v - b.vmin {
                    (b.vmax - v, 2)
                } else {
                    (v - b.vmin, 3)
                };
                let k = match (du < dv, pool_u, pool_v) {
                    (true, true, _) => 0,
                    (true, false, _) => iu,
                    (false, _, true) => 2,
                    (false, _, false) => iv,
                };
                g[k].add(p[0] - self.mx, p[1] - self.my);
            }
            let sc: [f64; 3] = std::array::from_fn(|i| {
                g[0].scatter()[i] + g[1].scatter()[i] - g[2].scatter()[i] - g[3].scatter()[i]
            });
            let (a, h) = (sc[0] - sc[2], 2.0 * sc[1]);
            if a.hypot(h) <= 1e-12 * (sc[0].abs() + sc[2].abs()) {
                break;
            }
            // Smallest-eigenvalue direction, taken mod π nearest to theta.
            let t = 0.5 * h.atan2(a) + FRAC_PI_2;
            let next = t + ((theta - t) / PI).round() * PI;
            let done = (next - theta).abs() < 1e-10;
            theta = next;
            if done {
                break;
            }
        }
        theta
    }

    /// Criterion value at heading (c, s), and the bounds.
    fn score(&self, c: f64, s: f64) -> (f64, Bounds) {
        let b = self.bounds(c, s);
        // The paper's edge choice per axis: the edge whose distance vector has
        // the smaller norm. About the centroid, Σ(e − u)² = n e² + Σu², so it
        // is the edge nearer to the centroid.
        let eu = if b.umax.abs() <= b.umin.abs() {
            b.umax
        } else {
            b.umin
        };
        let ev = if b.vmax.abs() <= b.vmin.abs() {
            b.vmax
        } else {
            b.vmin
        };
        let q = match self.criterion {
            Criterion::Area => -(b.umax - b.umin) * (b.vmax - b.vmin),
            Criterion::Closeness => self.closeness(c, s, eu, ev),
            Criterion::Variance => {
                let (mut n1, mut s1, mut q1, mut n2, mut s2, mut q2) =
                    (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
                for p in self.points {
                    let (u, v) = self.project(p, c, s);
                    let (d1, d2) = ((eu - u).abs(), (ev - v).abs());
                    if d1 < d2 {
                        n1 += 1.0;
                        s1 += d1;
                        q1 += d1 * d1;
                    } else {
                        n2 += 1.0;
                        s2 += d2;
                        q2 += d2 * d2;
                    }
                }
                let var = |n: f64, s: f64, q: f64| {
                    if n > 0.0 {
                        (q / n - (s / n) * (s / n)).max(0.0)
                    } else {
                        0.0
                    }
                };
                -var(n1, s1, q1) - var(n2, s2, q2)
            }
        };
        (q, b)
    }
}

/// Convex hull (Andrew's monotone chain), counter-clockwise; all points
/// for fewer than three distinct ones.
fn convex_hull(points: &[[f64; 2]]) -> Vec<[f64; 2]> {
    let mut p = points.to_vec();
    p.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: [f64; 2], a: [f64; 2], b: [f64; 2]| {
        (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    };
    let mut h: Vec<[f64; 2]> = Vec::with_capacity(p.len() + 1);
    for half in [&p[..], &p.iter().rev().copied().collect::<Vec<_>>()[..]] {
        let start = h.len();
        for &q in half {
            while h.len() >= start + 2 && cross(h[h.len() - 2], h[h.len() - 1], q) <= 0.0 {
                h.pop();
            }
            h.push(q);
        }
        h.pop();
    }
    h
}

/// Fits an oriented rectangle to 2-D points (e.g. occupied cell centres) by
/// the L-shape search of Zhang et al. (2017): every heading in [0°, 90°) by
/// `angle_step_deg` is scored by `params.criterion`, the best one is refined
/// locally (steps of step/10 within ±step), then polished by orthogonal least
/// squares (points assigned to their nearest face;
/// `params.polish_iterations`), and the rectangle enclosing all points on
/// those axes is padded by `pad` (m, ≥ 0) on every side.
///
/// One point (or all identical) gives a square of side 2·`pad`; collinear
/// points give width 2·`pad` along their line. Returns `None` for no point,
/// a non-finite coordinate, a negative or non-finite `pad`, or parameters
/// out of range.
///
/// ```
/// use cogrid_track::boxfit::{fit_box, BoxFitParams};
/// let (c, s) = (0.5f64.cos(), 0.5f64.sin());
/// let mut pts = Vec::new();
/// for i in 0..=20 { // an L: a 4 m side and a 2 m side
///     let t = i as f64 / 20.0;
///     pts.push([4.0 * t * c, 4.0 * t * s]);
///     pts.push([-2.0 * t * s, 2.0 * t * c]);
/// }
/// let fit = fit_box(&pts, 0.0, &BoxFitParams::default()).unwrap();
/// assert!((fit.obox.heading - 0.5).abs() < 1e-3);
/// assert!((fit.obox.length - 4.0).abs() < 1e-3 && (fit.obox.width - 2.0).abs() < 1e-3);
/// ```
pub fn fit_box(points: &[[f64; 2]], pad: f64, params: &BoxFitParams) -> Option<BoxFit> {
    let step_deg = params.angle_step_deg;
    if points.is_empty() || !(pad.is_finite() && pad >= 0.0) || !(1e-3..=90.0).contains(&step_deg) {
        return None;
    }
    let d0 = params.min_closeness_distance;
    if params.criterion == Criterion::Closeness && !(d0.is_finite() && d0 > 0.0) {
        return None;
    }
    let n = points.len() as f64;
    let (mut mx, mut my) = (0.0, 0.0);
    for p in points {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return None;
        }
        mx += p[0];
        my += p[1];
    }
    let (mx, my) = (mx / n, my / n);
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let hull = convex_hull(points);
    let sc = Scorer {
        points,
        hull: &hull,
        mx,
        my,
        criterion: params.criterion,
        d0,
    };
    let half_tr = 0.5 * (sxx + syy);
    let disc = (0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy).sqrt();
    let (lmax, lmin) = (half_tr + disc, half_tr - disc);

    let (theta, score, b) = if lmax <= 0.0 || lmin <= 1e-12 * lmax {
        // All points identical, or collinear: the line's direction, no width.
        let theta = if lmax > 0.0 {
            0.5 * (2.0 * sxy).atan2(sxx - syy)
        } else {
            0.0
        };
        let (s, c) = theta.sin_cos();
        let (q, mut b) = sc.score(c, s);
        let vm = 0.5 * (b.vmin + b.vmax);
        (b.vmin, b.vmax) = (vm, vm);
        (theta, q, b)
    } else {
        let step = step_deg.to_radians();
        let count = (90.0 / step_deg).ceil() as usize;
        let (sd, cd) = step.sin_cos();
        let (mut c, mut s) = (1.0, 0.0);
        let mut best = (0.0, f64::NEG_INFINITY);
        for k in 0..count {
            let (q, _) = sc.score(c, s);
            if q > best.1 {
                best = (k as f64 * step, q);
            }
            (c, s) = (c * cd - s * sd, s * cd + c * sd);
        }
        let centre = best.0;
        for j in (-10..=10).filter(|&j| j != 0) {
            let t = centre + j as f64 * step / 10.0;
            let (s, c) = t.sin_cos();
            let (q, _) = sc.score(c, s);
            if q > best.1 {
                best = (t, q);
            }
        }
        let theta = sc.polish(best.0, params.polish_iterations);
        let (s, c) = theta.sin_cos();
        let (q, b) = sc.score(c, s);
        (theta, q, b)
    };
    let (s, c) = theta.sin_cos();
    let (uc, vc) = (0.5 * (b.umin + b.umax), 0.5 * (b.vmin + b.vmax));
    let obox = OrientedBox::new(
        mx + c * uc - s * vc,
        my + s * uc + c * vc,
        theta,
        b.umax - b.umin + 2.0 * pad,
        b.vmax - b.vmin + 2.0 * pad,
    );
    Some(BoxFit {
        obox,
        score,
        points: points.len(),
    })
}
