//! Ground segmentation accuracy on real labelled KITTI scans (SemanticKITTI labels),
//! strict protocol: ground = road 40, parking 44, sidewalk 48, other-ground 49,
//! lane-marking 60, terrain 72; all other labelled classes are non-ground,
//! vegetation 70 included; unlabelled 0 and outlier 1 are not scored.
//! The bar: mean F1 over scans 0–2 at least 95.0.

mod common;

use cogrid_lidar::formats::kitti::read_bin_labelled;
use cogrid_lidar::ground::{score_semantic_kitti, GroundParams, GroundSegmenter};
use common::data;

#[test]
fn strict_f1_on_kitti_scans_0_to_2_is_at_least_95() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let mut f1 = Vec::new();
    for k in 0..3 {
        let (cloud, report) = read_bin_labelled(
            dir.join(format!("velodyne/{k:06}.bin")),
            dir.join(format!("labels/{k:06}.label")),
        )
        .unwrap();
        assert_eq!(report.non_finite_dropped, 0);
        let out = seg.segment(&cloud);
        assert_eq!(out.ground.len(), cloud.len());
        assert_eq!(out.ground_z.len(), cloud.len());
        let s = score_semantic_kitti(&out, &cloud.label);
        println!(
            "KITTI 00 scan {k}: precision {:.2} recall {:.2} F1 {:.2} (TP {} FP {} FN {} TN {})",
            s.precision(),
            s.recall(),
            s.f1(),
            s.true_positive,
            s.false_positive,
            s.false_negative,
            s.true_negative
        );
        f1.push(s.f1());
    }
    let mean = f1.iter().sum::<f64>() / 3.0;
    println!("mean F1 {mean:.2}");
    assert!(mean >= 95.0, "mean F1 {mean:.2} below 95.0");
}

#[test]
fn sensor_height_is_estimated_and_ground_heights_are_consistent() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let (cloud, _) = read_bin_labelled(
        dir.join("velodyne/000000.bin"),
        dir.join("labels/000000.label"),
    )
    .unwrap();
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(&cloud);
    // The KITTI Velodyne is about 1.73 m above the road.
    let h = -seg.plane().unwrap().c;
    assert!((h - 1.73).abs() < 0.1, "estimated sensor height {h}");
    // Road points (class 40) lie on the estimated ground: median |z - ground_z| small.
    let mut d: Vec<f32> = (0..cloud.len())
        .filter(|&i| cloud.label[i] == 40)
        .map(|i| (cloud.xyz[i].z - out.ground_z[i]).abs())
        .collect();
    d.sort_by(f32::total_cmp);
    let med = d[d.len() / 2];
    println!("road points: median |z - ground_z| = {med:.3} m");
    assert!(med < 0.05, "{med}");
    // Cars (class 10) stand on the ground: their lowest points are near it and
    // their points are mostly obstacles.
    let car: Vec<usize> = (0..cloud.len()).filter(|&i| cloud.label[i] == 10).collect();
    let obstacle = car.iter().filter(|&&i| !out.ground[i]).count() as f64 / car.len() as f64;
    println!("car points labelled obstacle: {:.1} %", 100.0 * obstacle);
    assert!(obstacle > 0.9);
    // A known sensor height gives the same result.
    let mut known = GroundSegmenter::new(GroundParams {
        sensor_height: Some(1.73),
        ..GroundParams::default()
    });
    let out2 = known.segment(&cloud);
    let same = out
        .ground
        .iter()
        .zip(&out2.ground)
        .filter(|(a, b)| a == b)
        .count();
    assert!(same as f64 / cloud.len() as f64 > 0.999);
}
