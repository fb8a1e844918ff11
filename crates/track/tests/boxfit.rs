//! Box fitting on synthetic cell outlines, growing, IoU (against `geo`).

use cogrid_track::boxfit::{fit_box, wrap_angle, BoxFitParams, Criterion};
use cogrid_track::OrientedBox;
use geo::{Area, BooleanOps, ConvexHull, LineString, MultiPoint, Point, Polygon};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI};

const CELL: f64 = 0.2;
const L: f64 = 4.5;
const W: f64 = 1.8;

/// The true car at heading `deg`, centre off the lattice.
fn truth(deg: f64) -> OrientedBox {
    OrientedBox::new(10.37, -3.21, deg.to_radians(), L, W)
}

/// Distance from p to segment a–b.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let t = (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)).clamp(0.0, 1.0);
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Centres of the 0.2 m cells lying within half a cell of the given faces
/// (what a LiDAR sees of the outline), faces as pairs of corner indices.
fn cells(b: &OrientedBox, faces: &[(usize, usize)]) -> Vec<[f64; 2]> {
    let c = b.corners();
    let mut out = Vec::new();
    let r = 0.5 * L.hypot(W) + 0.5;
    let (i0, i1) = (
        ((b.x - r) / CELL).floor() as i64,
        ((b.x + r) / CELL).ceil() as i64,
    );
    let (j0, j1) = (
        ((b.y - r) / CELL).floor() as i64,
        ((b.y + r) / CELL).ceil() as i64,
    );
    for i in i0..=i1 {
        for j in j0..=j1 {
            let p = [(i as f64 + 0.5) * CELL, (j as f64 + 0.5) * CELL];
            if faces
                .iter()
                .any(|&(a, e)| seg_dist(p, c[a], c[e]) <= 0.5 * CELL)
            {
                out.push(p);
            }
        }
    }
    out
}

// Corners: 0 front-left, 1 rear-left, 2 rear-right, 3 front-right.
const LEFT: (usize, usize) = (0, 1);
const FRONT: (usize, usize) = (3, 0);
const REAR: (usize, usize) = (1, 2);
const RIGHT: (usize, usize) = (2, 3);

/// Heading error modulo π/2 (deg).
fn err_mod_90(a: f64, b: f64) -> f64 {
    let e = (a - b).rem_euclid(FRAC_PI_2);
    e.min(FRAC_PI_2 - e).to_degrees()
}

fn headings() -> Vec<f64> {
    let mut h: Vec<f64> = (0..=90).map(f64::from).collect();
    h.extend([
        95.0, 123.0, 135.0, 180.0, 211.0, -30.0, -90.0, -135.5, -179.0,
    ]);
    h
}

/// Fits with pad 0: the cells straddle the outline by half a cell on both
/// sides, so their centres already reach the true faces (±0.1 m); padding by
/// half a cell would measure the cells' outer edges instead.
fn fit(pts: &[[f64; 2]]) -> OrientedBox {
    fit_box(pts, 0.0, &BoxFitParams::default()).unwrap().obox
}

/// Worst heading error (deg, mod 90°) over [`headings`], with its heading,
/// and the worst of `extra` (a per-fit measure).
fn worst(
    faces: &[(usize, usize)],
    extra: impl Fn(&OrientedBox, &OrientedBox) -> f64,
) -> (f64, f64, f64) {
    let mut w = (0.0f64, 0.0, 0.0f64);
    for deg in headings() {
        let t = truth(deg);
        let b = fit(&cells(&t, faces));
        let e = err_mod_90(b.heading, t.heading);
        if e > w.0 {
            (w.0, w.1) = (e, deg);
        }
        w.2 = w.2.max(extra(&b, &t));
    }
    eprintln!(
        "faces {faces:?}: worst heading error {:.3}° at {}°, worst extra {:.3}",
        w.0, w.1, w.2
    );
    w
}

// Lattice limit: a face whose cells form one straight row (or column) is the
// same cell set for headings ±a on either side of the lattice axis (a ≈ 2.5°
// for the 4.5 m side, ≈ 6.3° for the 1.8 m side, from half the side times
// tan a ≤ half a cell), so a fit cannot tell them apart: at 2° (or 88°) the
// long side is one row and the symmetric answer 0° (90°) errs by 2°.

#[test]
fn l_shape_heading_and_corner() {
    let corner = |b: &OrientedBox, t: &OrientedBox| {
        let k = t.corners()[0];
        b.corners()
            .iter()
            .map(|c| (c[0] - k[0]).hypot(c[1] - k[1]))
            .fold(f64::INFINITY, f64::min)
    };
    let (e, _, d) = worst(&[LEFT, FRONT], corner);
    // Measured: 2.000° (at 88°: the lattice limit above); corner 0.251 m at
    // 88° (the 2° error over the 4.5 m side), ≤ 0.2 m on every other heading.
    assert!(e <= 2.0 + 1e-9, "heading error {e}°");
    assert!(d <= 0.26, "corner off by {d} m");
}

#[test]
fn one_face_heading() {
    // Measured: long side 2.000° (at 2°, the lattice limit).
    let (e, _, _) = worst(&[LEFT], |_, _| 0.0);
    assert!(e <= 3.0, "long side: {e}°");
    // Measured: short side 6.249° (at 4°). The 1.8 m side is 9 or 10 cells:
    // its lattice limit is ≈ 6.3°, so 3° cannot be met on every heading.
    let (e, _, _) = worst(&[FRONT], |_, _| 0.0);
    assert!(e <= 6.5, "short side: {e}°");
}

#[test]
fn four_faces_heading_and_size() {
    let size = |b: &OrientedBox, _: &OrientedBox| (b.length - L).abs().max((b.width - W).abs());
    let (e, _, ds) = worst(&[LEFT, FRONT, REAR, RIGHT], size);
    // Measured: 2.273° (at 2°, where all four sides are single rows and
    // columns, i.e. the lattice limit); size 0.300 m at 3° (the cell centres
    // reach 0.1 m past each face, plus the 1.6° error over the long side),
    // ≤ 0.25 m on every other heading.
    assert!(e <= 2.5, "heading error {e}°");
    assert!(ds <= 0.3 + 1e-9, "size off by {ds} m");
}

#[test]
fn other_criteria_fit_the_l_shape() {
    for criterion in [Criterion::Area, Criterion::Variance] {
        let p = BoxFitParams {
            criterion,
            ..BoxFitParams::default()
        };
        for deg in [0.0, 17.0, 44.0, 63.0, 89.0] {
            let t = truth(deg);
            let b = fit_box(&cells(&t, &[LEFT, FRONT, REAR, RIGHT]), 0.0, &p)
                .unwrap()
                .obox;
            assert!(
                err_mod_90(b.heading, t.heading) <= 2.0,
                "{criterion:?} {deg}"
            );
        }
    }
}

#[test]
fn grow_one_face_fit_to_true_size() {
    for deg in headings() {
        let t = truth(deg);
        // Long side seen from its outside: grow from the corner nearest the sensor.
        let sensor = t.from_local(1.0, W / 2.0 + 10.0);
        let b = fit(&cells(&t, &[LEFT])).grow_from_corner(sensor, L, W);
        let d = (b.x - t.x).hypot(b.y - t.y);
        assert!(d <= 0.2, "long side {deg}: centre off by {d}");
        // Short side only: the length goes along the heading hint.
        let sensor = t.from_local(L / 2.0 + 10.0, 0.3);
        let b = fit(&cells(&t, &[FRONT])).grow_from_corner_along(sensor, L, W, t.heading);
        let d = (b.x - t.x).hypot(b.y - t.y);
        // The short side's heading error (≤ 6.5°, above) swings the 4.5 m
        // length about the face: allow 0.3 m here.
        assert!(d <= 0.3, "short side {deg}: centre off by {d}");
        assert!((b.length - L).abs() < 0.25 && (b.width - W).abs() < 0.25);
    }
}

#[test]
fn grow_never_shrinks_and_grow_faces() {
    let b = OrientedBox::new(0.0, 0.0, 0.4, 4.0, 2.0);
    assert_eq!(b.grow_from_corner([10.0, 10.0], 1.0, 1.0), b);
    let g = b.grow_from_corner([f64::NAN, 0.0], 9.0, 9.0);
    assert_eq!(g, b);
    let g = b.grow_faces(0.5, 0.5, 0.25, 0.25);
    assert!(
        (g.x - b.x).abs() < 1e-12
            && (g.length - 5.0).abs() < 1e-12
            && (g.width - 2.5).abs() < 1e-12
    );
    assert_eq!(b.grow_faces(-1.0, f64::NAN, 0.0, 0.0), b);
}

#[test]
fn fit_edge_cases() {
    let p = BoxFitParams::default();
    assert!(fit_box(&[], 0.1, &p).is_none());
    assert!(fit_box(&[[0.0, f64::NAN]], 0.1, &p).is_none());
    assert!(fit_box(&[[0.0, 0.0], [1.0, f64::INFINITY]], 0.1, &p).is_none());
    assert!(fit_box(&[[0.0, 0.0]], -0.1, &p).is_none());
    assert!(fit_box(
        &[[0.0, 0.0]],
        0.1,
        &BoxFitParams {
            angle_step_deg: 0.0,
            ..p
        }
    )
    .is_none());
    let one = fit_box(&[[3.0, 4.0]], 0.1, &p).unwrap();
    assert_eq!((one.obox.x, one.obox.y, one.points), (3.0, 4.0, 1));
    assert!((one.obox.length - 0.2).abs() < 1e-12 && (one.obox.width - 0.2).abs() < 1e-12);
    let line: Vec<[f64; 2]> = (0..10)
        .map(|i| [1.0 + 0.3 * i as f64, 2.0 + 0.1 * i as f64])
        .collect();
    let b = fit_box(&line, 0.1, &p).unwrap().obox;
    assert!((b.width - 0.2).abs() < 1e-9, "{b:?}");
    assert!((b.heading - (1.0f64 / 3.0).atan()).abs() < 1e-9);
    assert!((b.length - (2.7f64.hypot(0.9) + 0.2)).abs() < 1e-9);
    // Padding adds exactly `pad` on every side.
    let pts = cells(&truth(23.0), &[LEFT, FRONT]);
    let (a, b) = (
        fit_box(&pts, 0.0, &p).unwrap().obox,
        fit_box(&pts, 0.1, &p).unwrap().obox,
    );
    assert!((b.length - a.length - 0.2).abs() < 1e-9 && (b.width - a.width - 0.2).abs() < 1e-9);
    assert!((a.x - b.x).abs() < 1e-9 && (a.heading - b.heading).abs() < 1e-12);
}

#[test]
fn box_geometry() {
    let b = OrientedBox::new(1.0, 2.0, 0.5, 4.0, 2.0);
    let c = b.corners();
    let l0 = b.to_local(c[0][0], c[0][1]);
    assert!((l0[0] - 2.0).abs() < 1e-12 && (l0[1] - 1.0).abs() < 1e-12);
    for p in c {
        assert!(b.distance_to(p[0], p[1]) < 1e-12);
    }
    assert!(b.contains(1.0, 2.0));
    assert!((b.area() - 8.0).abs() < 1e-12);
    let far = b.from_local(5.0, 0.0);
    assert!((b.distance_to(far[0], far[1]) - 3.0).abs() < 1e-12);
    let diag = b.from_local(5.0, 5.0);
    assert!((b.distance_to(diag[0], diag[1]) - 5.0).abs() < 1e-12);
    // Counter-clockwise: positive signed area.
    let s: f64 = (0..4)
        .map(|i| c[i][0] * c[(i + 1) % 4][1] - c[(i + 1) % 4][0] * c[i][1])
        .sum();
    assert!((0.5 * s - 8.0).abs() < 1e-9);
}

#[test]
fn iou_known_values() {
    let a = OrientedBox::new(5.0, -2.0, 0.9, 4.0, 2.0);
    assert!((a.iou(&a) - 1.0).abs() < 1e-12);
    let far = OrientedBox { x: 50.0, ..a };
    assert_eq!(a.iou(&far), 0.0);
    let [x, y] = a.from_local(2.0, 0.0);
    let half = OrientedBox { x, y, ..a };
    assert!((a.iou(&half) - 1.0 / 3.0).abs() < 1e-12);
    assert!((half.iou(&a) - 1.0 / 3.0).abs() < 1e-12);
    // Touching along an edge, and degenerate boxes.
    let [x, y] = a.from_local(4.0, 0.0);
    assert!(a.iou(&OrientedBox { x, y, ..a }).abs() < 1e-12);
    assert_eq!(a.iou(&OrientedBox { width: 0.0, ..a }), 0.0);
    assert_eq!(a.iou(&OrientedBox { x: f64::NAN, ..a }), 0.0);
    // Rotated by 90° about the same centre: 2×2 overlap of 8 + 8.
    let r = OrientedBox {
        heading: a.heading + FRAC_PI_2,
        ..a
    };
    assert!((a.iou(&r) - 4.0 / 12.0).abs() < 1e-12);
}

fn geo_poly(b: &OrientedBox) -> Polygon<f64> {
    let c = b.corners();
    Polygon::new(
        LineString::from(c.iter().map(|p| (p[0], p[1])).collect::<Vec<_>>()),
        vec![],
    )
}

/// Intersection area of two convex quadrilaterals by a different route: the
/// convex hull (geo) of the vertices of each inside the other and of all
/// edge–edge crossings.
fn hull_intersection(a: &OrientedBox, b: &OrientedBox) -> f64 {
    let (ca, cb) = (a.corners(), b.corners());
    let mut pts: Vec<Point<f64>> = Vec::new();
    let inside = |o: &OrientedBox, p: [f64; 2]| o.distance_to(p[0], p[1]) == 0.0;
    pts.extend(
        ca.iter()
            .filter(|p| inside(b, **p))
            .map(|p| Point::new(p[0], p[1])),
    );
    pts.extend(
        cb.iter()
            .filter(|p| inside(a, **p))
            .map(|p| Point::new(p[0], p[1])),
    );
    for i in 0..4 {
        for j in 0..4 {
            let (p, r) = (
                ca[i],
                [ca[(i + 1) % 4][0] - ca[i][0], ca[(i + 1) % 4][1] - ca[i][1]],
            );
            let (q, s) = (
                cb[j],
                [cb[(j + 1) % 4][0] - cb[j][0], cb[(j + 1) % 4][1] - cb[j][1]],
            );
            let den = r[0] * s[1] - r[1] * s[0];
            if den.abs() < 1e-15 {
                continue;
            }
            let (qp0, qp1) = (q[0] - p[0], q[1] - p[1]);
            let t = (qp0 * s[1] - qp1 * s[0]) / den;
            let u = (qp0 * r[1] - qp1 * r[0]) / den;
            if (0.0..=1.0).contains(&t) && (0.0..=1.0).contains(&u) {
                pts.push(Point::new(p[0] + t * r[0], p[1] + t * r[1]));
            }
        }
    }
    if pts.len() < 3 {
        return 0.0;
    }
    MultiPoint::new(pts).convex_hull().unsigned_area()
}

fn any_box() -> impl Strategy<Value = OrientedBox> {
    (
        -4.0..4.0f64,
        -4.0..4.0f64,
        -4.0..4.0f64,
        0.1..6.0f64,
        0.1..6.0f64,
    )
        .prop_map(|(x, y, h, l, w)| OrientedBox::new(x, y, h, l, w))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn iou_matches_geo(a in any_box(), b in any_box()) {
        let iou = a.iou(&b);
        prop_assert!((0.0..=1.0).contains(&iou));
        prop_assert!((iou - b.iou(&a)).abs() < 1e-12);
        let iou_of = |inter: f64| inter / (a.area() + b.area() - inter);
        // IoU is intersection / union: an absolute bound on it is relative to the union.
        let hull = iou_of(hull_intersection(&a, &b));
        prop_assert!((iou - hull).abs() <= 1e-9, "{} vs hull {}", iou, hull);
        // geo's BooleanOps (i_overlay 1.9) snaps coordinates to an integer
        // grid over the bounding box: measured deviations reach ~1e-9, so 1e-8.
        let bool_ops = iou_of(geo_poly(&a).intersection(&geo_poly(&b)).unsigned_area());
        prop_assert!((iou - bool_ops).abs() <= 1e-8, "{} vs geo BooleanOps {}", iou, bool_ops);
    }

    #[test]
    fn normalisation_keeps_the_rectangle(x in -100.0..100.0f64, y in -100.0..100.0f64,
                                         h in -20.0..20.0f64, l in 0.0..8.0f64, w in 0.0..8.0f64) {
        let raw = OrientedBox { x, y, heading: h, length: l, width: w };
        let n = OrientedBox::new(x, y, h, l, w);
        prop_assert!(n.heading > -PI && n.heading <= PI);
        prop_assert!(n.length >= n.width);
        for p in raw.corners() {
            let d = n.corners().iter().map(|q| (p[0] - q[0]).hypot(p[1] - q[1])).fold(f64::INFINITY, f64::min);
            prop_assert!(d < 1e-9, "corner moved by {}", d);
        }
        prop_assert_eq!(OrientedBox::new(n.x, n.y, n.heading, n.length, n.width), n);
    }

    #[test]
    fn wrap_is_in_range(a in -1e4..1e4f64) {
        let w = wrap_angle(a);
        prop_assert!(w > -PI && w <= PI);
        prop_assert!(((a - w) / (2.0 * PI) - ((a - w) / (2.0 * PI)).round()).abs() < 1e-9);
    }

    #[test]
    fn fit_heading_in_range(pts in prop::collection::vec((-5.0..5.0f64, -5.0..5.0f64), 1..40)) {
        let pts: Vec<[f64; 2]> = pts.into_iter().map(|(x, y)| [x, y]).collect();
        let f = fit_box(&pts, 0.1, &BoxFitParams::default()).unwrap().obox;
        prop_assert!(f.heading > -PI && f.heading <= PI && f.length >= f.width);
        for p in &pts {
            prop_assert!(f.distance_to(p[0], p[1]) < 1e-9);
        }
    }
}
