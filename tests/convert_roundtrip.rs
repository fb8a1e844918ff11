//! Each converter's output read back through `RecordingFrames`: the same
//! points, poses and times as the format's reader gives (issue 16).

mod common;

use std::path::Path;

use cogrid::convert::{self, ConvertError, ConvertOptions};
use cogrid::lidar::formats::kitti_sequence::{open_kitti_sequence, KittiSequenceOptions};
use cogrid::lidar::formats::nuscenes::{read_pcd_bin, write_pcd_bin};
use cogrid::lidar::observe::FrameClock;
use cogrid::lidar::PointCloud;
use cogrid::{FrameSource, RecordingFrames};
use common::data;
use nalgebra::Isometry3;

fn same_pose(a: &Isometry3<f64>, b: &Isometry3<f64>) -> bool {
    (a.translation.vector - b.translation.vector).norm() < 1e-6
        && a.rotation.angle_to(&b.rotation) < 1e-7
}

fn read_back(out: &Path) -> RecordingFrames {
    RecordingFrames::open(out, &FrameClock::default()).unwrap()
}

#[test]
fn kitti_round_trip() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let r = convert::kitti(&dir, tmp.path(), &ConvertOptions::default()).unwrap();
    assert_eq!((r.scans, r.labelled_scans, r.non_finite_dropped), (6, 3, 0));
    assert_eq!(
        r.points,
        124668 + 124605 + 124478 + 124167 + 123969 + 123924
    );
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    let seq = open_kitti_sequence(&dir, &KittiSequenceOptions::default()).unwrap();
    let frames = read_back(tmp.path());
    assert_eq!(frames.frame_count(), 6);
    for k in 0..6 {
        let scans = frames.load_frame(k).unwrap();
        let want = seq.read_scan(k).unwrap();
        assert_eq!(scans.len(), 1);
        assert_eq!(scans[0].cloud.xyz, want.xyz, "scan {k}");
        assert_eq!(scans[0].cloud.intensity, want.intensity);
        assert_eq!(scans[0].cloud.label, want.label);
        assert_eq!(scans[0].cloud.instance, want.instance);
        assert!(same_pose(&scans[0].pose, &seq.poses[k]), "scan {k}");
        assert_eq!(scans[0].time, seq.times[k]);
    }
    // Converting again into the same folder is refused.
    let e = convert::kitti(&dir, tmp.path(), &ConvertOptions::default()).unwrap_err();
    assert!(matches!(e, ConvertError::OutputExists(_)), "{e}");
}

#[test]
fn nuscenes_single_sweep_round_trip() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let r = convert::nuscenes(&dir, tmp.path(), &ConvertOptions::default()).unwrap();
    assert_eq!((r.scans, r.points), (1, 34688));
    let frames = read_back(tmp.path());
    let s = &frames.load_frame(0).unwrap()[0];
    let (want, _) = read_pcd_bin(
        dir.join("n015-2018-07-24-11-22-45+0800__LIDAR_TOP__1532402927647951.pcd.bin"),
    )
    .unwrap();
    assert_eq!(s.cloud.xyz, want.xyz);
    assert_eq!(s.cloud.intensity, want.intensity);
    let info =
        cogrid::lidar::formats::nuscenes_info::read_sample_info(dir.join("sample_info.json"))
            .unwrap();
    assert!(same_pose(&s.pose, &info.lidar_to_global()));
    assert_eq!(s.time, 1532402927.647951);
}

/// Writes a nuScenes dataroot with the layout of the v1.0 tables: two scenes,
/// three LiDAR sweeps in scene A (one out of order in the table, one key frame),
/// one in scene B, and a camera image to be skipped.
fn synthetic_nuscenes(root: &Path) {
    let t = root.join("v1.0-test");
    for d in [
        t.clone(),
        root.join("samples/LIDAR_TOP"),
        root.join("sweeps/LIDAR_TOP"),
    ] {
        std::fs::create_dir_all(d).unwrap();
    }
    let w = |name: &str, v: serde_json::Value| {
        std::fs::write(t.join(name), serde_json::to_string_pretty(&v).unwrap()).unwrap()
    };
    w(
        "sensor.json",
        serde_json::json!([
        {"token": "s-lidar", "channel": "LIDAR_TOP", "modality": "lidar"},
        {"token": "s-cam", "channel": "CAM_FRONT", "modality": "camera"}]),
    );
    w(
        "calibrated_sensor.json",
        serde_json::json!([
        {"token": "c-lidar", "sensor_token": "s-lidar", "translation": [1.0, 0.0, 2.0], "rotation": [1.0, 0.0, 0.0, 0.0], "camera_intrinsic": []},
        {"token": "c-cam", "sensor_token": "s-cam", "translation": [0.0, 0.0, 1.5], "rotation": [1.0, 0.0, 0.0, 0.0], "camera_intrinsic": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]}]),
    );
    let h = std::f64::consts::FRAC_1_SQRT_2; // 90° about z
    w(
        "ego_pose.json",
        serde_json::json!([
        {"token": "e0", "timestamp": 1_000_000, "rotation": [h, 0.0, 0.0, h], "translation": [100.0, 200.0, 0.0]},
        {"token": "e1", "timestamp": 1_100_000, "rotation": [h, 0.0, 0.0, h], "translation": [100.0, 200.5, 0.0]},
        {"token": "e2", "timestamp": 1_200_000, "rotation": [h, 0.0, 0.0, h], "translation": [100.0, 201.0, 0.0]},
        {"token": "e3", "timestamp": 9_000_000, "rotation": [1.0, 0.0, 0.0, 0.0], "translation": [0.0, 0.0, 0.0]}]),
    );
    w(
        "scene.json",
        serde_json::json!([
        {"token": "scA", "name": "scene-A", "first_sample_token": "smA", "last_sample_token": "smA", "nbr_samples": 1, "log_token": "l", "description": ""},
        {"token": "scB", "name": "scene-B", "first_sample_token": "smB", "last_sample_token": "smB", "nbr_samples": 1, "log_token": "l", "description": ""}]),
    );
    w(
        "sample.json",
        serde_json::json!([
        {"token": "smA", "timestamp": 1_100_000, "scene_token": "scA", "prev": "", "next": ""},
        {"token": "smB", "timestamp": 9_000_000, "scene_token": "scB", "prev": "", "next": ""}]),
    );
    let sd = |tok: &str, ep: &str, cs: &str, ts: i64, key: bool, file: &str, fmt: &str| {
        serde_json::json!({
        "token": tok, "sample_token": if ts < 5_000_000 { "smA" } else { "smB" }, "ego_pose_token": ep,
        "calibrated_sensor_token": cs, "timestamp": ts, "fileformat": fmt, "is_key_frame": key,
        "height": 0, "width": 0, "filename": file, "prev": "", "next": ""})
    };
    w(
        "sample_data.json",
        serde_json::json!([
            sd(
                "d2",
                "e2",
                "c-lidar",
                1_200_000,
                false,
                "sweeps/LIDAR_TOP/d2.pcd.bin",
                "pcd"
            ),
            sd(
                "d0",
                "e0",
                "c-lidar",
                1_000_000,
                false,
                "sweeps/LIDAR_TOP/d0.pcd.bin",
                "pcd"
            ),
            sd(
                "d1",
                "e1",
                "c-lidar",
                1_100_000,
                true,
                "samples/LIDAR_TOP/d1.pcd.bin",
                "pcd"
            ),
            sd(
                "cam",
                "e1",
                "c-cam",
                1_100_000,
                true,
                "samples/CAM_FRONT/x.jpg",
                "jpg"
            ),
            sd(
                "d3",
                "e3",
                "c-lidar",
                9_000_000,
                true,
                "samples/LIDAR_TOP/d3.pcd.bin",
                "pcd"
            )
        ]),
    );
    for (k, f) in [
        "sweeps/LIDAR_TOP/d0",
        "samples/LIDAR_TOP/d1",
        "sweeps/LIDAR_TOP/d2",
        "samples/LIDAR_TOP/d3",
    ]
    .iter()
    .enumerate()
    {
        let mut c = PointCloud::default();
        for i in 0..=k {
            c.push(glam::Vec3::new(i as f32, k as f32, -1.5), 10.0 * k as f32);
        }
        c.ring = vec![3; c.len()];
        write_pcd_bin(root.join(format!("{f}.pcd.bin")), &c).unwrap();
    }
}

#[test]
fn nuscenes_tables_round_trip() {
    let root = tempfile::tempdir().unwrap();
    synthetic_nuscenes(root.path());
    let tmp = tempfile::tempdir().unwrap();
    // Two scenes: one must be chosen.
    let e = convert::nuscenes(root.path(), tmp.path(), &ConvertOptions::default()).unwrap_err();
    let e = chain(&e);
    assert!(e.contains("scene.json") && e.contains("scene-A"), "{e}");
    let options = ConvertOptions {
        nuscenes_scene: Some("scene-A".into()),
        ..Default::default()
    };
    let r = convert::nuscenes(root.path(), tmp.path(), &options).unwrap();
    assert_eq!((r.scans, r.points), (3, 1 + 2 + 3));
    assert!(r.warnings.is_empty(), "{:?}", r.warnings);
    let frames = read_back(tmp.path());
    assert_eq!(frames.frame_count(), 3);
    let rec = frames.recording();
    let src = &rec.sources()[0];
    assert_eq!(src.times(), [1.0, 1.1, 1.2]);
    // ego (100, 200 + 0.5 k, 0) turned 90° about z, sensor 1 m ahead and 2 m up → (100, 201 + 0.5 k, 2).
    for (k, p) in src.poses().iter().enumerate() {
        let want = Isometry3::new(
            nalgebra::Vector3::new(100.0, 201.0 + 0.5 * k as f64, 2.0),
            nalgebra::Vector3::z() * std::f64::consts::FRAC_PI_2,
        );
        assert!(same_pose(p, &want), "sweep {k}: {p}");
        let c = src.read_scan(k).unwrap();
        assert_eq!(c.len(), k + 1);
        assert_eq!(c.xyz[k], glam::Vec3::new(k as f32, k as f32, -1.5));
    }
    // A broken reference names the table, the row and the token.
    let t = root.path().join("v1.0-test/ego_pose.json");
    let text = std::fs::read_to_string(&t)
        .unwrap()
        .replace("\"e1\"", "\"e9\"");
    std::fs::write(&t, text).unwrap();
    let e =
        convert::nuscenes(root.path(), tempfile::tempdir().unwrap().path(), &options).unwrap_err();
    let e = chain(&e);
    assert!(
        e.contains("sample_data.json") && e.contains("row 2") && e.contains("e1"),
        "{e}"
    );
    // A row with a missing field names its row.
    std::fs::write(&t, r#"[{"token": "e0", "rotation": [1, 0, 0, 0]}]"#).unwrap();
    let e =
        convert::nuscenes(root.path(), tempfile::tempdir().unwrap().path(), &options).unwrap_err();
    let e = chain(&e);
    assert!(
        e.contains("ego_pose.json") && e.contains("row 0") && e.contains("translation"),
        "{e}"
    );
    // Broken JSON names the line.
    std::fs::write(&t, "[\n{\"token\": \"e0\",,}\n]").unwrap();
    let e =
        convert::nuscenes(root.path(), tempfile::tempdir().unwrap().path(), &options).unwrap_err();
    let e = chain(&e);
    assert!(e.contains("ego_pose.json") && e.contains("line 2"), "{e}");
}

#[cfg(feature = "av2")]
#[test]
fn av2_round_trip() {
    use cogrid::lidar::formats::av2::{open_av2_log, Av2Options};
    let Some(dir) = data("av2-sensor-log-adcf7d18/adcf7d18-0510-35b0-a2fa-b4cea13a6d76") else {
        return;
    };
    let tmp = tempfile::tempdir().unwrap();
    let r = convert::av2(&dir, tmp.path(), &ConvertOptions::default()).unwrap();
    assert_eq!((r.scans, r.points), (1, 100660));
    let d = r.deskew.unwrap();
    assert_eq!(d.points, 100660);
    println!("AV2 convert: deskew {d:?}; warnings {:?}", r.warnings);
    let log = open_av2_log(&dir, &Av2Options::default()).unwrap();
    let (want, _, _) = log.read_sweep(0, true).unwrap();
    let frames = read_back(tmp.path());
    let s = &frames.load_frame(0).unwrap()[0];
    assert_eq!(s.cloud.xyz, want.xyz);
    assert_eq!(s.cloud.intensity, want.intensity);
    assert!(same_pose(&s.pose, &log.sweep_pose(0)));
    assert_eq!(s.time, 315973157.959879);
    // Without deskew: the file's points (in the sensor frame).
    let raw = tempfile::tempdir().unwrap();
    let options = ConvertOptions {
        deskew: false,
        ..Default::default()
    };
    assert!(convert::av2(&dir, raw.path(), &options)
        .unwrap()
        .deskew
        .is_none());
    let (plain, _, _) = log.read_sweep(0, false).unwrap();
    assert_eq!(
        read_back(raw.path()).load_frame(0).unwrap()[0].cloud.xyz,
        plain.xyz
    );
}

/// An error and its causes, one line each (what the `cogrid` command prints).
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut cause = e.source();
    while let Some(c) = cause {
        s += &format!("\ncaused by: {c}");
        cause = c.source();
    }
    s
}
