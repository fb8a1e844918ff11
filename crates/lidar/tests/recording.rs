//! The recording layout: write → open → read gives the same scans, poses and
//! times; malformed folders are typed errors naming the file; a real KITTI
//! extract arranged in the layout opens with the same reader.

use std::path::{Path, PathBuf};

use cogrid_lidar::formats::recording::{
    parse_sensor_model, sensor_model_name, Recording, RecordingWriter, SourceInfo, SourceKind,
    VehicleBody,
};
use cogrid_lidar::{LidarError, PointCloud, SensorModel};
use glam::Vec3;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use proptest::prelude::*;

fn tmp(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("cogrid-rec-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

fn cloud(n: usize, seed: f32, labels: bool) -> PointCloud {
    let mut c = PointCloud::default();
    for i in 0..n {
        let f = i as f32 + seed;
        c.push(
            Vec3::new(f * 0.5, -f * 0.25, 1.0 - f * 0.01),
            (f * 0.1).fract(),
        );
        if labels {
            c.label.push((i % 300) as u16);
            c.instance.push((i / 7) as u16);
        }
    }
    c
}

fn pose(k: usize) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(10.0 + k as f64, -3.5 * k as f64, 1.9),
        UnitQuaternion::from_euler_angles(0.01, -0.02, 0.3 * k as f64),
    )
}

fn body() -> VehicleBody {
    VehicleBody {
        length: 4.5,
        width: 1.8,
        height: 1.5,
        mount: [0.2, 0.0, 1.9],
    }
}

#[test]
fn write_then_open_gives_the_same_frames() {
    let dir = tmp("roundtrip");
    let mut w = RecordingWriter::create(&dir).unwrap();
    let mut v = w
        .add_source(SourceInfo::vehicle("veh1", SensorModel::Vlp32c, body()))
        .unwrap();
    let mut r = w
        .add_source(SourceInfo::roadside("rsu", SensorModel::Vls128))
        .unwrap();
    let mut written = Vec::new();
    for k in 0..3 {
        let cv = cloud(50 + k, k as f32, true);
        let cr = cloud(20, 0.5, false);
        assert_eq!(v.write_scan(&cv, &pose(k), 0.1 * k as f64).unwrap(), k);
        r.write_scan(&cr, &pose(0), 0.1 * k as f64).unwrap();
        written.push((cv, cr));
    }
    v.finish().unwrap();
    r.finish().unwrap();
    std::fs::create_dir_all(dir.join("truth")).unwrap();

    let rec = Recording::open(&dir).unwrap();
    assert!(rec.truth_dir().is_some());
    let names: Vec<_> = rec
        .sources()
        .iter()
        .map(|s| s.info().name.clone())
        .collect();
    assert_eq!(
        names,
        ["rsu", "veh1"],
        "sources in name order, truth is not one"
    );
    let veh = rec.source("veh1").unwrap();
    assert_eq!(veh.info().kind, SourceKind::Vehicle);
    assert_eq!(veh.info().vehicle, Some(body()));
    assert_eq!(veh.info().sensor_model(), Some(SensorModel::Vlp32c));
    assert_eq!(veh.scan_count(), 3);
    for (k, (cv, cr)) in written.iter().enumerate() {
        let got = veh.read_scan(k).unwrap();
        assert_eq!(got.xyz, cv.xyz);
        assert_eq!(got.intensity, cv.intensity);
        assert_eq!(got.label, cv.label);
        assert_eq!(got.instance, cv.instance);
        let d = veh.poses()[k].inverse() * pose(k);
        assert!(d.translation.vector.norm() < 1e-9 && d.rotation.angle() < 1e-9);
        assert_eq!(veh.times()[k], 0.1 * k as f64);
        let gr = rec.source("rsu").unwrap().read_scan(k).unwrap();
        assert_eq!(gr.xyz, cr.xyz);
        assert!(!gr.has_labels());
    }
    assert!(veh.read_scan(3).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn missing_scan_or_bad_info_is_a_typed_error_naming_the_file() {
    let dir = tmp("bad");
    let mut w = RecordingWriter::create(&dir).unwrap();
    let mut s = w
        .add_source(SourceInfo::roadside("rsu", SensorModel::Vls128))
        .unwrap();
    for k in 0..3 {
        s.write_scan(&cloud(5, 0.0, true), &pose(k), k as f64)
            .unwrap();
    }
    s.finish().unwrap();
    // A gap in the scans.
    std::fs::remove_file(dir.join("rsu/velodyne/000001.bin")).unwrap();
    match Recording::open(&dir) {
        Err(LidarError::Malformed { path, what }) => {
            assert!(path.ends_with("poses.txt"), "{path:?}");
            assert!(what.contains("3 poses"), "{what}");
        }
        other => panic!("expected Malformed, got {other:?}"),
    }
    // A vehicle without a body.
    std::fs::write(
        dir.join("rsu/source.toml"),
        "name = \"rsu\"\nkind = \"vehicle\"\nsensor = \"vlp32c\"\n",
    )
    .unwrap();
    match Recording::open(&dir) {
        Err(LidarError::Malformed { path, .. }) => assert!(path.ends_with("source.toml")),
        other => panic!("expected Malformed, got {other:?}"),
    }
    std::fs::write(dir.join("rsu/source.toml"), "kind = 3").unwrap();
    assert!(matches!(
        Recording::open(&dir),
        Err(LidarError::Malformed { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn label_count_mismatch_is_an_error() {
    let dir = tmp("labels");
    let mut w = RecordingWriter::create(&dir).unwrap();
    let mut s = w
        .add_source(SourceInfo::roadside("rsu", SensorModel::Vls128))
        .unwrap();
    s.write_scan(&cloud(5, 0.0, true), &pose(0), 0.0).unwrap();
    s.finish().unwrap();
    cogrid_lidar::formats::kitti::write_labels(dir.join("rsu/labels/000000.label"), &[1], &[0])
        .unwrap();
    let rec = Recording::open(&dir).unwrap();
    assert!(matches!(
        rec.sources()[0].read_scan(0),
        Err(LidarError::Malformed { .. })
    ));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn sensor_names_round_trip() {
    for m in SensorModel::ALL {
        assert_eq!(parse_sensor_model(&sensor_model_name(m)), Some(m));
    }
    assert_eq!(parse_sensor_model("VLP32C"), Some(SensorModel::Vlp32c));
    assert_eq!(parse_sensor_model("lidar9000"), None);
}

fn data_dir() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data"))
}

#[cfg(unix)]
fn link(from: &Path, to: &Path) {
    std::os::unix::fs::symlink(from, to).unwrap();
}

/// A real KITTI extract, arranged in the layout with links, opens with the same reader.
#[cfg(unix)]
#[test]
fn real_kitti_extract_in_the_layout_opens() {
    let src = data_dir().join("kitti-odom-00-first6");
    if !src.is_dir() {
        println!("skipped: {} is absent", src.display());
        return;
    }
    let dir = tmp("kitti");
    let s = dir.join("kitti");
    std::fs::create_dir_all(&s).unwrap();
    link(&src.join("velodyne"), &s.join("velodyne"));
    link(&src.join("labels"), &s.join("labels"));
    link(&src.join("poses_velodyne.txt"), &s.join("poses.txt"));
    link(&src.join("times.txt"), &s.join("times.txt"));
    let info = SourceInfo::vehicle(
        "kitti",
        SensorModel::Hdl64e,
        VehicleBody {
            length: 4.8,
            width: 1.8,
            height: 1.6,
            mount: [0.0, 0.0, 1.73],
        },
    );
    std::fs::write(s.join("source.toml"), info.to_toml_string()).unwrap();
    let rec = Recording::open(&dir).unwrap();
    let k = &rec.sources()[0];
    assert_eq!(k.scan_count(), 6);
    let s0 = k.read_scan(0).unwrap();
    assert!(s0.len() > 100_000 && s0.has_labels());
    assert!(!k.read_scan(5).unwrap().has_labels(), "labels only for 0–2");
    assert!(k.times()[1] > 0.09 && k.times()[1] < 0.11);
    std::fs::remove_dir_all(&dir).unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]
    /// Any source info survives `source.toml`.
    #[test]
    fn source_info_toml_round_trip(
        name in "[a-z][a-z0-9_]{0,12}",
        vehicle in any::<bool>(),
        l in 0.5f64..20.0, w in 0.3f64..4.0, h in 0.5f64..5.0,
        mx in -3.0f64..3.0, mz in 0.0f64..4.0,
    ) {
        let info = if vehicle {
            SourceInfo::vehicle(name, SensorModel::Vlp32c, VehicleBody { length: l, width: w, height: h, mount: [mx, 0.0, mz] })
        } else {
            SourceInfo::roadside(name, SensorModel::Vls128)
        };
        prop_assert_eq!(SourceInfo::from_toml_str(&info.to_toml_string()).unwrap(), info);
    }
}
