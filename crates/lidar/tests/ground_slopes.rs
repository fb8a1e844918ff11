//! Ground segmentation on sloped ground.
//!
//! 1. The augmented KITTI scans with a bird's-eye ground-height truth grid (1 m
//!    cells, `gnd_labels/*.npy`, cell `[iy, ix]` with `ix = ⌊x + 50⌋`,
//!    `iy = ⌊y + 50⌋`, exact zeros unfilled): the estimated ground height at each
//!    cell centre is compared with the truth.
//! 2. Real labelled KITTI scans made sloped with a known transform: the whole scan
//!    tilted by ±10° (a tilted sensor, or a uniform slope), and the world bent onto
//!    10° ramps beyond 10 m ahead and behind (a change of slope the near-field
//!    plane cannot absorb). Labels stay valid under both, so the strict F1 is kept
//!    as the measure.

mod common;

use std::path::PathBuf;

use cogrid_lidar::formats::kitti::read_bin_labelled;
use cogrid_lidar::ground::{score_semantic_kitti, GroundParams, GroundSegmenter};
use cogrid_lidar::PointCloud;
use common::data;
use glam::{Mat3, Vec3};

fn npy<T: npyz::Deserialize>(path: PathBuf) -> Vec<T> {
    let bytes = std::fs::read(&path).unwrap();
    npyz::NpyFile::new(&bytes[..]).unwrap().into_vec().unwrap()
}

fn quantile(v: &mut [f32], q: f32) -> f32 {
    v.sort_by(f32::total_cmp);
    v[((v.len() - 1) as f32 * q).round() as usize]
}

#[test]
fn ground_height_matches_the_bev_truth_grid() {
    let Some(dir) = data("gndnet-kitti00-augmented-bev-ground") else {
        return;
    };
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let (mut all_med, mut seen_med) = (Vec::new(), Vec::new());
    for k in 0..5 {
        let pts: Vec<f32> = npy(dir.join(format!("reduced_velo/{k:06}.npy")));
        let truth: Vec<f64> = npy(dir.join(format!("gnd_labels/{k:06}.npy")));
        assert_eq!((pts.len(), truth.len()), (400_000, 10_000));
        let mut cloud = PointCloud::default();
        for p in pts.chunks_exact(4) {
            cloud.push(Vec3::new(p[0], p[1], p[2]), p[3]);
        }
        let out = seg.segment(&cloud);
        let mut seen = vec![false; 10_000];
        for (p, &g) in cloud.xyz.iter().zip(&out.ground) {
            let (ix, iy) = ((p.x + 50.0).floor(), (p.y + 50.0).floor());
            if g && (0.0..100.0).contains(&ix) && (0.0..100.0).contains(&iy) {
                seen[iy as usize * 100 + ix as usize] = true;
            }
        }
        let (mut all, mut obs) = (Vec::new(), Vec::new());
        for (c, &t) in truth.iter().enumerate() {
            if t == 0.0 {
                continue;
            }
            let (x, y) = ((c % 100) as f32 - 49.5, (c / 100) as f32 - 49.5);
            let e = (seg.ground_height_at(x, y).unwrap() - t as f32).abs();
            all.push(e);
            if seen[c] {
                obs.push(e);
            }
        }
        let plane = seg.plane().unwrap();
        let (m_all, m_obs, p90_obs) = (
            quantile(&mut all, 0.5),
            quantile(&mut obs, 0.5),
            quantile(&mut obs, 0.9),
        );
        println!(
            "sample {k}: near-field tilt {:.1}°; {} truth cells, median |error| {m_all:.3} m; \
             {} cells holding our ground points: median {m_obs:.3} m, 90th percentile {p90_obs:.3} m",
            plane.tilt_deg(),
            all.len(),
            obs.len()
        );
        all_med.push(m_all);
        seen_med.push(m_obs);
        assert!(p90_obs < 0.3, "sample {k}: 90th percentile {p90_obs}");
    }
    // Measured: 0.042–0.049 m where we see ground, 0.063–0.105 m over all filled
    // truth cells (the truth is a surface fitted over vegetation too, and fills
    // cells no return reached).
    let worst_seen = seen_med.iter().cloned().fold(0.0, f32::max);
    let worst_all = all_med.iter().cloned().fold(0.0, f32::max);
    assert!(
        worst_seen < 0.08,
        "median error where observed {worst_seen}"
    );
    assert!(
        worst_all < 0.15,
        "median error over all truth cells {worst_all}"
    );
}

fn kitti_scan(k: usize) -> Option<PointCloud> {
    let dir = data("kitti-odom-00-first6")?;
    Some(
        read_bin_labelled(
            dir.join(format!("velodyne/{k:06}.bin")),
            dir.join(format!("labels/{k:06}.label")),
        )
        .unwrap()
        .0,
    )
}

fn strict_f1(cloud: &PointCloud) -> f64 {
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(cloud);
    score_semantic_kitti(&out, &cloud.label).f1()
}

#[test]
fn tilted_scans_keep_their_f1() {
    let Some(cloud) = kitti_scan(0) else { return };
    let base = strict_f1(&cloud);
    for (name, rot) in [
        ("pitch +10°", Mat3::from_rotation_y(10f32.to_radians())),
        ("pitch -10°", Mat3::from_rotation_y(-10f32.to_radians())),
        ("roll +10°", Mat3::from_rotation_x(10f32.to_radians())),
        (
            "roll -7°, pitch +7°",
            Mat3::from_rotation_x(-7f32.to_radians()) * Mat3::from_rotation_y(7f32.to_radians()),
        ),
    ] {
        let mut c = cloud.clone();
        for p in &mut c.xyz {
            *p = rot * *p;
        }
        let f1 = strict_f1(&c);
        println!("KITTI 00 scan 0 {name}: F1 {f1:.2} (untilted {base:.2})");
        assert!(f1 > base - 1.0, "{name}: F1 {f1:.2} vs {base:.2}");
    }
}

#[test]
fn ramps_beyond_the_near_field_keep_the_f1_high() {
    let Some(cloud) = kitti_scan(0) else { return };
    let base = strict_f1(&cloud);
    for (name, slope_deg) in [("10° ramps", 10f32), ("-8° ramps", -8.0)] {
        let t = slope_deg.to_radians().tan();
        let mut c = cloud.clone();
        for p in &mut c.xyz {
            // Up (or down) ahead beyond 10 m and behind beyond 10 m.
            p.z += t * (p.x.abs() - 10.0).max(0.0);
        }
        let f1 = strict_f1(&c);
        println!("KITTI 00 scan 0 on {name}: F1 {f1:.2} (flat {base:.2})");
        assert!(f1 > base - 3.0, "{name}: F1 {f1:.2} vs {base:.2}");
    }
}
