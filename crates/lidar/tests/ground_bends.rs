//! Ground that bends upward beyond the near field: real labelled KITTI scans
//! (00, scans 0–2) whose part beyond 10 m is rotated upward about a line at
//! 10 m on the ground, by 0, 5, 10, 15 and 20°. Labels stay valid, so the strict
//! F1 (ground 40 44 48 49 60 72; 0 and 1 not scored) is the measure.
//!
//! Three shapes: ahead only (x > 10 m), ahead and behind (|x| > 10 m, a
//! valley), and every direction (range > 10 m, a bowl: each azimuth rotated
//! about the tangent line at 10 m). The bar: F1 ≥ 92 on every scan, shape and
//! bend (before the confirmed bends and the 25° limits: 82.9 on the 20° bowl).

mod common;

use cogrid_lidar::formats::kitti::read_bin_labelled;
use cogrid_lidar::ground::{score_semantic_kitti, GroundParams, GroundSegmenter};
use cogrid_lidar::PointCloud;
use common::data;
use glam::Vec2;

/// Where the ground bends up.
#[derive(Debug, Clone, Copy)]
enum Shape {
    Ahead,
    AheadAndBehind,
    Bowl,
}

/// The pivot: 10 m out, on the ground (KITTI's sensor is 1.73 m above it).
const PIVOT_R: f32 = 10.0;
const PIVOT_Z: f32 = -1.73;

/// `cloud` with its part beyond the pivot rotated up by `deg` about the pivot
/// line (the ground rises with slope tan(deg) beyond 10 m; what stands on it
/// tilts with it).
fn bend(cloud: &PointCloud, deg: f32, shape: Shape) -> PointCloud {
    let (sin, cos) = deg.to_radians().sin_cos();
    let mut out = cloud.clone();
    for p in &mut out.xyz {
        // Unit direction away from the sensor along which the scan bends, and
        // the distance along it.
        let xy = Vec2::new(p.x, p.y);
        let dir = match shape {
            Shape::Ahead if p.x > PIVOT_R => Vec2::X,
            Shape::AheadAndBehind if p.x.abs() > PIVOT_R => Vec2::new(p.x.signum(), 0.0),
            Shape::Bowl if xy.length() > PIVOT_R => xy.normalize(),
            _ => continue,
        };
        let along = xy.dot(dir);
        let (d, h) = (along - PIVOT_R, p.z - PIVOT_Z);
        let moved = xy + dir * (PIVOT_R + d * cos - h * sin - along);
        p.x = moved.x;
        p.y = moved.y;
        p.z = PIVOT_Z + d * sin + h * cos;
    }
    out
}

#[test]
fn bend_moves_the_ground_onto_the_ramp() {
    let mut c = PointCloud::default();
    c.push(glam::Vec3::new(20.0, 3.0, PIVOT_Z), 0.0);
    c.push(glam::Vec3::new(5.0, 0.0, PIVOT_Z), 0.0);
    let b = bend(&c, 20.0, Shape::Ahead);
    let (s, co) = 20f32.to_radians().sin_cos();
    assert!((b.xyz[0].x - (10.0 + 10.0 * co)).abs() < 1e-4);
    assert!((b.xyz[0].z - (PIVOT_Z + 10.0 * s)).abs() < 1e-4);
    assert_eq!(b.xyz[0].y, 3.0);
    assert_eq!(b.xyz[1], c.xyz[1]);
    let b = bend(&c, 20.0, Shape::Bowl);
    let r = Vec2::new(b.xyz[0].x, b.xyz[0].y).length();
    let r0 = Vec2::new(20.0, 3.0).length();
    assert!((r - (10.0 + (r0 - 10.0) * co)).abs() < 1e-3);
}

#[test]
fn bent_kitti_scans_keep_f1_above_92() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let mut worst = f64::INFINITY;
    for k in 0..3 {
        let (cloud, _) = read_bin_labelled(
            dir.join(format!("velodyne/{k:06}.bin")),
            dir.join(format!("labels/{k:06}.label")),
        )
        .unwrap();
        for shape in [Shape::Ahead, Shape::AheadAndBehind, Shape::Bowl] {
            let mut line = format!("KITTI scan {k}, {shape:?}:");
            for deg in [0.0, 5.0, 10.0, 15.0, 20.0] {
                let c = bend(&cloud, deg, shape);
                let f1 = score_semantic_kitti(&seg.segment(&c), &c.label).f1();
                line += &format!(" {deg}° {f1:.2}");
                worst = worst.min(f1);
                assert!(f1 >= 92.0, "scan {k}, {shape:?} {deg}°: F1 {f1:.2}");
            }
            println!("{line}");
        }
    }
    println!("worst F1 {worst:.2}");
}
