//! The segmenter on bad input: non-finite points handed to `segment()` directly,
//! a scan with nothing below the sensor, and reflection outliers metres below
//! the road (SemanticKITTI class 1) on real KITTI scans.

mod common;

use cogrid_lidar::classes::GROUND_CLASSES;
use cogrid_lidar::formats::kitti::read_bin_labelled;
use cogrid_lidar::ground::{score_semantic_kitti, GroundError, GroundParams, GroundSegmenter};
use cogrid_lidar::{PointCloud, Segmentation};
use common::data;
use glam::Vec3;

fn kitti(k: usize) -> Option<PointCloud> {
    let dir = data("kitti-odom-00-first6")?;
    let (cloud, _) = read_bin_labelled(
        dir.join(format!("velodyne/{k:06}.bin")),
        dir.join(format!("labels/{k:06}.label")),
    )
    .unwrap();
    Some(cloud)
}

/// A flat ring road 1.8 m below the sensor (always available).
fn synthetic() -> PointCloud {
    let mut c = PointCloud::default();
    for i in 0..100 {
        for j in 0..120 {
            let (a, r) = (
                j as f32 / 120.0 * std::f32::consts::TAU,
                2.0 + 0.3 * i as f32,
            );
            c.push(Vec3::new(r * a.cos(), r * a.sin(), -1.8), 0.0);
        }
    }
    c
}

/// Every 50th point gets a NaN or infinite coordinate (x, y or z; ±∞).
fn poison(c: &mut PointCloud) -> Vec<usize> {
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    let mut idx = Vec::new();
    for (k, i) in (0..c.len()).step_by(50).enumerate() {
        let v = bad[k % 3];
        match (k / 3) % 3 {
            0 => c.xyz[i].x = v,
            1 => c.xyz[i].y = v,
            _ => c.xyz[i].z = v,
        }
        idx.push(i);
    }
    idx
}

fn check_dropped(name: &str, c: &PointCloud, out: &Segmentation, idx: &[usize]) {
    assert_eq!(out.ground.len(), c.len(), "{name}");
    let ground = idx.iter().filter(|&&i| out.ground[i]).count();
    assert_eq!(
        ground,
        0,
        "{name}: {ground} of {} non-finite points ground",
        idx.len()
    );
    assert!(
        out.ground_z.iter().all(|z| z.is_finite()),
        "{name}: a non-finite ground_z"
    );
}

#[test]
fn non_finite_points_are_dropped_counted_and_never_ground() {
    let mut clouds = vec![("synthetic road", synthetic())];
    if let Some(c) = kitti(0) {
        clouds.push(("KITTI scan 0", c));
    }
    for (name, mut c) in clouds {
        let clean_ground = GroundSegmenter::new(GroundParams::default())
            .segment(&c)
            .ground
            .iter()
            .filter(|&&g| g)
            .count();
        let idx = poison(&mut c);
        let mut seg = GroundSegmenter::new(GroundParams::default());
        let (out, report) = seg.segment_with_report(&c);
        println!("{name}: {} non-finite points, report {report:?}", idx.len());
        check_dropped(name, &c, &out, &idx);
        assert_eq!(report.dropped_non_finite, idx.len(), "{name}");
        assert!(report.implausible.is_none(), "{name}");
        // The rest of the scan is segmented as before (2 % of its points gone).
        let g = out.ground.iter().filter(|&&g| g).count() as f64;
        assert!(
            g > 0.95 * clean_ground as f64,
            "{name}: {g} vs {clean_ground}"
        );
        assert_eq!(
            seg.segment_checked(&c),
            Err(GroundError::NonFinitePoints {
                count: idx.len(),
                points: c.len()
            })
        );
        // segment_into gives the same.
        let mut again = Segmentation::default();
        seg.segment_into(&c, &mut again);
        assert_eq!(again, out);
    }
}

#[test]
fn a_scan_with_nothing_below_the_sensor_is_flagged_and_gets_no_ground() {
    let base = kitti(0).unwrap_or_else(synthetic);
    let normal = GroundSegmenter::new(GroundParams::default()).segment_checked(&base);
    assert!(normal.is_ok(), "the plain scan is plausible");
    // The scan lifted 3 m (every point above the sensor) and 2.5 m (its road
    // 0.8 m above the sensor, 0.6 % of the points still below it), and only the
    // points above the sensor of the original scan.
    let lift = |h: f32| {
        let mut c = base.clone();
        c.xyz.iter_mut().for_each(|p| p.z += h);
        c
    };
    let (lifted3, lifted2) = (lift(3.0), lift(2.5));
    let mut above = base.clone();
    let keep: Vec<bool> = base.xyz.iter().map(|p| p.z > 0.0).collect();
    above.retain_mask(&keep).unwrap();
    for known in [None, Some(1.73)] {
        let prm = GroundParams {
            sensor_height: known,
            ..GroundParams::default()
        };
        for (name, c) in [
            ("lifted 3 m", &lifted3),
            ("lifted 2.5 m", &lifted2),
            ("points above the sensor", &above),
        ] {
            if c.is_empty() {
                continue;
            }
            let mut seg = GroundSegmenter::new(prm.clone());
            let (out, report) = seg.segment_with_report(c);
            let why = report.implausible.unwrap_or_else(|| {
                panic!("{name} (sensor height {known:?}) not flagged: {report:?}")
            });
            println!("{name}, sensor height {known:?}: {why}");
            assert!(out.ground.iter().all(|&g| !g), "{name}: ground labelled");
            assert!(out.ground_z.iter().all(|z| z.is_finite()));
            match seg.segment_checked(c) {
                Err(GroundError::Implausible(w)) => assert_eq!(w, why),
                other => panic!("{name}: {other:?}"),
            }
        }
    }
}

/// Ground points labelled non-ground in `cloud`, minus the same without its
/// class-1 (outlier) points: the misses the outliers cause.
fn outlier_misses(seg: &mut GroundSegmenter, cloud: &PointCloud, classes: &[u16]) -> i64 {
    let misses = |c: &PointCloud, out: &Segmentation| {
        (0..c.len())
            .filter(|&i| classes.contains(&c.label[i]) && !out.ground[i])
            .count() as i64
    };
    let with = misses(cloud, &seg.segment(cloud));
    let mut clean = cloud.clone();
    let keep: Vec<bool> = cloud.label.iter().map(|&l| l != 1).collect();
    clean.retain_mask(&keep).unwrap();
    with - misses(&clean, &seg.segment(&clean))
}

#[test]
fn reflections_below_the_road_do_not_pull_the_ground_down() {
    let Some(cloud) = kitti(1) else { return };
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let road = outlier_misses(&mut seg, &cloud, &[40]);
    let ground = outlier_misses(&mut seg, &cloud, &GROUND_CLASSES);
    let report = seg.segment_with_report(&cloud).1;
    println!(
        "KITTI scan 1: misses due to class-1 outliers: road {road}, all ground classes {ground}; \
         {} returns left out as below-ground outliers",
        report.below_ground_outliers
    );
    // Before: 37 road, 224 ground-class points (default parameters, strict classes).
    assert!(road <= 18 && ground <= 112, "road {road}, ground {ground}");
    assert!(report.below_ground_outliers > 0);
    // The outliers themselves (metres below the road) are not ground.
    let out = seg.segment(&cloud);
    let deep_ground = (0..cloud.len())
        .filter(|&i| cloud.label[i] == 1 && cloud.xyz[i].z < -4.0 && out.ground[i])
        .count();
    assert_eq!(deep_ground, 0);
}

#[test]
fn macro_strict_f1_on_kitti_scans_0_to_2_is_at_least_96_3() {
    let mut f1 = 0.0;
    let mut seg = GroundSegmenter::new(GroundParams::default());
    for k in 0..3 {
        let Some(c) = kitti(k) else { return };
        let s = score_semantic_kitti(&seg.segment(&c), &c.label);
        println!("KITTI scan {k}: F1 {:.3}", s.f1());
        f1 += s.f1() / 3.0;
    }
    println!("macro strict F1 {f1:.3}");
    assert!(f1 >= 96.3, "macro F1 {f1:.3}");
}

#[test]
fn lower_bodies_of_nearby_cars_are_not_ground() {
    // Car (class 10) points within 15 m labelled ground. Before the stricter
    // label in mixed cells: 85, 104, 109 on scans 0–2; measured after: 50, 51, 73.
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let mut total = 0;
    for k in 0..3 {
        let Some(c) = kitti(k) else { return };
        let out = seg.segment(&c);
        let near = (0..c.len())
            .filter(|&i| c.label[i] == 10 && out.ground[i] && c.xyz[i].truncate().length() < 15.0)
            .count();
        println!("KITTI scan {k}: {near} car points within 15 m labelled ground");
        assert!(near <= 80, "scan {k}: {near}");
        total += near;
    }
    assert!(total <= 200, "{total}");
}
