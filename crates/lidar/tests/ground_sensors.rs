//! Ground segmentation on the other sensors of the shared data: off-road Ouster
//! OS1-64 with labels (RELLIS-3D) and its Velodyne, Ouster OS1-128 / OS0-128 /
//! OS2-128 street scans, a sparse nuScenes HDL-32E sweep with annotated boxes.
//! Each prints its ground fraction; what is asserted is said at each test.

mod common;

use cogrid_lidar::formats::{kitti, nuscenes};
use cogrid_lidar::ground::{GroundParams, GroundScore, GroundSegmenter};
use cogrid_lidar::{PointCloud, Segmentation};
use common::{data, NUSCENES_SWEEP};

fn segment(name: &str, c: &PointCloud) -> (Segmentation, f64, f32) {
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(c);
    assert_eq!(out.ground.len(), c.len());
    assert!(
        out.ground_z.iter().all(|z| z.is_finite()),
        "{name}: non-finite ground height"
    );
    let frac = out.ground.iter().filter(|&&g| g).count() as f64 / c.len() as f64;
    let h = -seg.plane().unwrap().c;
    println!(
        "{name}: {} points, ground fraction {frac:.3}, sensor height {h:.2} m",
        c.len()
    );
    (out, frac, h)
}

#[test]
fn rellis_off_road_ouster_against_its_labels() {
    let Some(dir) = data("rellis3d-os1-single") else {
        return;
    };
    let (mut c, _) = kitti::read_bin(dir.join("000104.bin")).unwrap();
    kitti::attach_labels(&mut c, dir.join("000104.label")).unwrap();
    // Invalid returns sit at the origin: drop them (they are all void-labelled).
    let valid: Vec<bool> = c.xyz.iter().map(|p| p.length_squared() > 0.0).collect();
    c.retain_mask(&valid).unwrap();
    let (out, frac, _) = segment("RELLIS-3D OS1-64", &c);
    // RELLIS-3D ontology: ground = dirt 1, grass 3, asphalt 10, concrete 23,
    // puddle 31, mud 33; void 0 not scored; every other class is an obstacle.
    let truth = |l: u16| match l {
        0 => None,
        1 | 3 | 10 | 23 | 31 | 33 => Some(true),
        _ => Some(false),
    };
    let s = GroundScore::from_truth(&out, c.label.iter().map(|&l| truth(l)));
    let labelled = c.label.iter().filter_map(|&l| truth(l)).collect::<Vec<_>>();
    let true_frac = labelled.iter().filter(|&&g| g).count() as f64 / labelled.len() as f64;
    println!(
        "  vs RELLIS labels: precision {:.2} recall {:.2} F1 {:.2}; labelled ground share {true_frac:.3}",
        s.precision(),
        s.recall(),
        s.f1()
    );
    // Measured F1 94.2 (grass against bushes, trees, a person and a fence).
    assert!(s.f1() > 90.0, "F1 {:.2}", s.f1());
    assert!((0.2..0.9).contains(&frac));
    // The person (class 17) is an obstacle.
    let person: Vec<usize> = (0..c.len()).filter(|&i| c.label[i] == 17).collect();
    let ob = person.iter().filter(|&&i| !out.ground[i]).count() as f64 / person.len() as f64;
    println!("  person points labelled obstacle: {:.1} %", 100.0 * ob);
    assert!(ob > 0.9);
}

#[test]
fn rellis_velodyne_no_labels() {
    let Some(dir) = data("rellis3d-os1-single") else {
        return;
    };
    let (c, _) = kitti::read_bin(dir.join("vel000104.bin")).unwrap();
    let (_, frac, _) = segment("RELLIS-3D Velodyne", &c);
    // Same instant as the labelled Ouster scan, whose labelled ground share is
    // about 0.6: the fraction must be of that order.
    assert!((0.2..0.9).contains(&frac));
}

#[test]
fn ouster_street_scans() {
    let Some(dir) = data("ouster-os1-128-3frames") else {
        return;
    };
    for k in 0..3 {
        let (c, _) = kitti::read_bin(dir.join(format!("velodyne/{k:06}.bin"))).unwrap();
        let (_, frac, h) = segment(&format!("Ouster OS1-128 frame {k}"), &c);
        // A street seen from a car roof: the provenance notes ≈ 2 m mounting height.
        assert!((1.5..2.5).contains(&h), "sensor height {h}");
        assert!((0.2..0.9).contains(&frac));
    }
    let Some(dir) = data("ouster-singles") else {
        return;
    };
    for s in ["os0-128", "os2-128"] {
        let (c, _) = kitti::read_bin(dir.join(format!("{s}.bin"))).unwrap();
        // No truth here, and fields of view far from the others (90° and 22°):
        // only that the run completes and the ground is neither absent nor all.
        let (_, frac, _) = segment(&format!("Ouster {s}"), &c);
        assert!((0.05..0.95).contains(&frac));
    }
}

#[test]
fn nuscenes_sparse_sweep_with_boxes() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let (c, _) = nuscenes::read_pcd_bin(dir.join(NUSCENES_SWEEP)).unwrap();
    let (out, frac, h) = segment("nuScenes HDL-32E", &c);
    // nuScenes' top LiDAR is mounted about 1.84 m above the ground.
    assert!((h - 1.84).abs() < 0.15, "sensor height {h}");
    assert!((0.2..0.9).contains(&frac));
    // Points inside annotated boxes, above their bottom 0.3 m, are objects.
    // The file writes unknown velocities as a bare `NaN`, which is not JSON.
    let text = std::fs::read_to_string(dir.join("sample_info.json"))
        .unwrap()
        .replace("NaN", "null");
    let info: serde_json::Value = serde_json::from_str(&text).unwrap();
    let boxes: Vec<[f32; 7]> = info["instances"]
        .as_array()
        .unwrap()
        .iter()
        .map(|b| {
            let v: Vec<f32> = b["bbox_3d"]
                .as_array()
                .unwrap()
                .iter()
                .map(|x| x.as_f64().unwrap() as f32)
                .collect();
            [v[0], v[1], v[2], v[3], v[4], v[5], v[6]]
        })
        .collect();
    let (mut inside, mut obstacle) = (0usize, 0usize);
    for (i, p) in c.xyz.iter().enumerate() {
        let hit = boxes.iter().any(|b| {
            let (dx, dy) = (p.x - b[0], p.y - b[1]);
            let (s, co) = b[6].sin_cos();
            let (lx, ly) = (co * dx + s * dy, -s * dx + co * dy);
            lx.abs() <= b[3] / 2.0
                && ly.abs() <= b[4] / 2.0
                && p.z >= b[2] + 0.3
                && p.z <= b[2] + b[5]
        });
        if hit {
            inside += 1;
            obstacle += !out.ground[i] as usize;
        }
    }
    let share = obstacle as f64 / inside as f64;
    println!(
        "  points in boxes (above their bottom 0.3 m): {inside}, labelled obstacle {:.1} %",
        100.0 * share
    );
    // 317 such points in this single sweep, all labelled obstacle when measured.
    assert!(inside > 250 && share > 0.97, "{inside} {share}");
}
