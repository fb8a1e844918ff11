//! The MCAP reader against bags written by an independent producer: the
//! official Python writer (`mcap-ros2-support`), from the KITTI extract, by
//! `scripts/make_mcap_fixtures.sh`. Each bag has a `.expect.json` written by
//! the same script with numpy: point counts, first and last points, poses and
//! times, which the reader must return exactly.
#![cfg(feature = "mcap")]

use std::path::PathBuf;

use cogrid_lidar::formats::checks::RecordingWarning;
use cogrid_lidar::formats::mcap::{open_mcap, EnuOrigin, McapBag, McapOptions};
use nalgebra::Isometry3;
use serde_json::Value;

fn bag(name: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/mcap")).join(name)
}

fn expect(path: &std::path::Path) -> Value {
    let p = format!("{}.expect.json", path.display());
    serde_json::from_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

fn matrix(p: &Isometry3<f64>) -> [f64; 12] {
    let m = p.to_homogeneous();
    std::array::from_fn(|i| m[(i / 4, i % 4)])
}

/// Compares everything but the poses (checked by the caller with a tolerance).
fn check_points(bag: &McapBag, exp: &Value) {
    let sources = exp["sources"].as_array().unwrap();
    assert_eq!(bag.sources.len(), sources.len());
    for (s, e) in bag.sources.iter().zip(sources) {
        assert_eq!(s.topic, e["topic"].as_str().unwrap());
        assert_eq!(s.frame_id, e["frame_id"].as_str().unwrap());
        let scans = e["scans"].as_array().unwrap();
        assert_eq!(s.times.len(), scans.len());
        for (t, es) in s.times.iter().zip(scans) {
            assert!((t - f(&es["time"])).abs() < 1e-6, "{t} vs {}", es["time"]);
        }
    }
    let mut seen = vec![0; bag.sources.len()];
    for scan in bag.scans(false).unwrap() {
        let scan = scan.unwrap();
        assert_eq!(scan.scan, seen[scan.source]);
        seen[scan.source] += 1;
        let es = &sources[scan.source]["scans"][scan.scan];
        let c = &scan.cloud;
        assert_eq!(c.len() as u64, es["points"].as_u64().unwrap());
        assert_eq!(
            scan.report.non_finite_dropped as u64,
            es["dropped"].as_u64().unwrap()
        );
        for (i, ep) in [(0, &es["first"]), (c.len() - 1, &es["last"])] {
            let xyz: Vec<f32> = ep["xyz"]
                .as_array()
                .unwrap()
                .iter()
                .map(|v| f(v) as f32)
                .collect();
            assert_eq!(c.xyz[i].to_array().to_vec(), xyz, "point {i}");
            assert_eq!(c.intensity[i], f(&ep["intensity"]) as f32);
            match ep.get("ring") {
                Some(r) => assert_eq!(c.ring[i] as u64, r.as_u64().unwrap()),
                None => assert!(c.ring.is_empty()),
            }
            match ep.get("time") {
                Some(t) => assert_eq!(c.time[i], f(t) as f32),
                None => assert!(c.time.is_empty()),
            }
        }
    }
    let counts: Vec<usize> = bag.sources.iter().map(|s| s.times.len()).collect();
    assert_eq!(seen, counts);
}

fn check_poses(bag: &McapBag, exp: &Value, tol: f64) {
    for (s, e) in bag.sources.iter().zip(exp["sources"].as_array().unwrap()) {
        for (k, (p, es)) in s
            .poses
            .iter()
            .zip(e["scans"].as_array().unwrap())
            .enumerate()
        {
            let want: Vec<f64> = es["pose"].as_array().unwrap().iter().map(f).collect();
            let got = matrix(p);
            let err = got
                .iter()
                .zip(&want)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                err < tol,
                "{} scan {k}: {err} ({got:?} vs {want:?})",
                s.name
            );
        }
    }
}

#[test]
fn velodyne_tf_float64_odometry_and_ouster_layouts_read_exactly() {
    for name in [
        "velodyne_tf.mcap",
        "float64_bigendian_odom.mcap",
        "ouster_padded.mcap",
    ] {
        let path = bag(name);
        let b = open_mcap(&path, &McapOptions::default()).unwrap();
        let exp = expect(&path);
        check_points(&b, &exp);
        check_poses(&b, &exp, 1e-9);
        assert!(b.warnings.is_empty(), "{name}: {:?}", b.warnings);
        assert!(b.sources[0].residuals_s.iter().all(|&r| r < 1e-9));
    }
    let b = open_mcap(bag("float64_bigendian_odom.mcap"), &McapOptions::default()).unwrap();
    assert_eq!(b.sources[0].world_frame, "odom");
    assert!(!b.sources[0].has_point_time);
    let b = open_mcap(bag("ouster_padded.mcap"), &McapOptions::default()).unwrap();
    assert_eq!(
        (
            b.sources[0].name.as_str(),
            b.sources[0].world_frame.as_str()
        ),
        ("ouster_padded", "map")
    );
    assert!(b.sources[0].has_point_time);
}

#[test]
fn two_vehicles_by_namespace_with_a_tf_gap() {
    let path = bag("livox_two_vehicles.mcap");
    let b = open_mcap(&path, &McapOptions::default()).unwrap();
    let exp = expect(&path);
    check_points(&b, &exp);
    // car2's scan 3 has no tf at its stamp: interpolated (slerp) between scans 2
    // and 4, 0.104 s from either; the Python side slerped too.
    check_poses(&b, &exp, 1e-9);
    let names: Vec<&str> = b.sources.iter().map(|s| s.name.as_str()).collect();
    assert_eq!(names, ["car1", "car2"]);
    let res = &b.sources[1].residuals_s;
    assert!((res[3] - 0.1036).abs() < 1e-3, "{res:?}");
    assert!(b.sources[0].residuals_s.iter().all(|&r| r == 0.0));
    assert_eq!(
        b.warnings,
        vec![RecordingWarning::PoseTimeResidual {
            source: "car2".into(),
            scan: 3,
            residual_s: res[3],
            tolerance_s: 0.05
        }]
    );
    // The same frames in two namespaces give poses 3.5 m apart.
    let d = b.sources[1].poses[0].translation.vector - b.sources[0].poses[0].translation.vector;
    assert!((d.y - 3.5).abs() < 1e-9, "{d}");
    // Topic selection and names.
    let one = open_mcap(
        &path,
        &McapOptions {
            topics: vec!["/car2/livox/lidar".into()],
            names: vec![("/car2".into(), "truck".into())],
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(one.sources.len(), 1);
    assert_eq!(one.sources[0].name, "truck");
    assert_eq!(one.scans(false).unwrap().count(), 6);
}

#[test]
fn navsat_poses_in_enu() {
    let path = bag("navsat.mcap");
    let exp = expect(&path);
    let o = exp["enu_origin"].as_array().unwrap();
    let origin = EnuOrigin {
        lat_deg: f(&o[0]),
        lon_deg: f(&o[1]),
        alt_m: f(&o[2]),
    };
    let b = open_mcap(
        &path,
        &McapOptions {
            enu_origin: Some(origin),
            ..Default::default()
        },
    )
    .unwrap();
    check_points(&b, &exp);
    assert_eq!(b.sources[0].world_frame, "wgs84_enu");
    // Positions are measured; the heading is the direction of travel, not the
    // LiDAR's yaw: KITTI's car drives 0.054 rad off its LiDAR's x axis, and the
    // fixture mounts the LiDAR 0.02 rad yawed, so ~0.074 rad apart (and a few
    // cm at the LiDAR, 0.6 m from the antenna).
    let mut worst = (0.0f64, 0.0f64);
    for (p, es) in b.sources[0]
        .poses
        .iter()
        .zip(exp["sources"][0]["scans"].as_array().unwrap())
    {
        let w: Vec<f64> = es["pose"].as_array().unwrap().iter().map(f).collect();
        let want = nalgebra::Matrix3::from_row_slice(&[
            w[0], w[1], w[2], w[4], w[5], w[6], w[8], w[9], w[10],
        ]);
        let r = nalgebra::Rotation3::from_matrix(&want);
        let dt = (p.translation.vector - nalgebra::Vector3::new(w[3], w[7], w[11])).norm();
        let da = p.rotation.to_rotation_matrix().angle_to(&r);
        worst = (worst.0.max(dt), worst.1.max(da));
    }
    println!(
        "navsat: worst position error {:.4} m, heading error {:.4} rad",
        worst.0, worst.1
    );
    assert!(worst.0 < 0.06 && worst.1 < 0.09, "{worst:?}");
    assert!(
        b.warnings
            .iter()
            .any(|w| w.to_string().contains("1 of 7 fixes without a fix skipped")),
        "{:?}",
        b.warnings
    );
    // Without an origin: the first fix is the origin, the antenna of scan 0 at 0.
    let b = open_mcap(&path, &McapOptions::default()).unwrap();
    let first = b.enu_origin.unwrap();
    let back = origin.to_wgs84([0.0; 3]);
    assert!((first.lat_deg - back[0]).abs() < 1e-4, "{first:?}");
    let antenna = b.sources[0].poses[0] * Isometry3::translation(0.0, 0.0, 0.0);
    assert!(antenna.translation.vector.norm() < 2.0);
}

#[test]
fn errors_name_the_file_and_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let src = std::fs::read(bag("ouster_padded.mcap")).unwrap();
    let cut = tmp.path().join("cut.mcap");
    std::fs::write(&cut, &src[..src.len() / 2]).unwrap();
    let e = open_mcap(&cut, &McapOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("cut.mcap") && e.contains("byte"), "{e}");
    // One flipped byte inside a chunk: the chunk's CRC fails, named with its place.
    let mut bad = src.clone();
    let at = src.len() / 3;
    bad[at] ^= 0x55;
    let p = tmp.path().join("flipped.mcap");
    std::fs::write(&p, &bad).unwrap();
    let e = open_mcap(&p, &McapOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("flipped.mcap") && e.contains("byte"), "{e}");
    let e = open_mcap(
        bag("ouster_padded.mcap"),
        &McapOptions {
            topics: vec!["/nothing".into()],
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("no PointCloud2 message on [\"/nothing\"]"),
        "{e}"
    );
    let e = open_mcap(
        bag("ouster_padded.mcap"),
        &McapOptions {
            world_frame: Some("earth".into()),
            ..Default::default()
        },
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("/os1/points: no transform chain from `os_sensor` to earth"),
        "{e}"
    );
}

/// The full-size bag (every point of the 6 KITTI scans), when
/// `scripts/make_mcap_fixtures.sh` has written it: the same points as the
/// KITTI reader reads from the `.bin` files, the same poses as it computes.
#[test]
fn full_kitti_bag_matches_the_kitti_reader() {
    let root = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."));
    let path = root.join("target/mcap-fixtures/kitti-odom-00-first6.mcap");
    let kitti = root.join("../shared/data/kitti-odom-00-first6");
    if !path.is_file() || !kitti.is_dir() {
        println!(
            "skipped: {} or {} is absent (run scripts/make_mcap_fixtures.sh)",
            path.display(),
            kitti.display()
        );
        return;
    }
    let seq =
        cogrid_lidar::formats::kitti_sequence::open_kitti_sequence(&kitti, &Default::default())
            .unwrap();
    let b = open_mcap(&path, &McapOptions::default()).unwrap();
    assert_eq!(b.sources[0].poses.len(), seq.len());
    for (a, e) in b.sources[0].poses.iter().zip(&seq.poses) {
        // KITTI's rotations are orthonormal to ~1e-7; the bag holds quaternions.
        let err = matrix(a)
            .iter()
            .zip(matrix(e))
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-6, "{err}");
    }
    let mut n = 0;
    for scan in b.scans(false).unwrap() {
        let scan = scan.unwrap();
        let k = seq.read_scan(scan.scan).unwrap();
        assert_eq!(scan.cloud.xyz, k.xyz);
        assert_eq!(scan.cloud.intensity, k.intensity);
        n += scan.cloud.len();
    }
    assert_eq!(n, 745_811);
}

/// A PointCloud2 message by hand (little-endian CDR): one point of three
/// float32 fields at `offsets`, `point_step` 12.
fn one_point_cloud(offsets: [u32; 3]) -> Vec<u8> {
    let mut m = vec![0u8, 1, 0, 0];
    let pad = |m: &mut Vec<u8>| {
        while !(m.len() - 4).is_multiple_of(4) {
            m.push(0)
        }
    };
    let u32_ = |m: &mut Vec<u8>, v: u32| {
        pad(m);
        m.extend_from_slice(&v.to_le_bytes());
    };
    let string = |m: &mut Vec<u8>, s: &str| {
        u32_(m, s.len() as u32 + 1);
        m.extend_from_slice(s.as_bytes());
        m.push(0);
    };
    u32_(&mut m, 100);
    u32_(&mut m, 0);
    string(&mut m, "lidar");
    u32_(&mut m, 1); // height
    u32_(&mut m, 1); // width
    u32_(&mut m, 3);
    for (name, o) in ["x", "y", "z"].iter().zip(offsets) {
        string(&mut m, name);
        u32_(&mut m, o);
        m.push(7);
        u32_(&mut m, 1);
    }
    m.push(0); // little endian
    u32_(&mut m, 12);
    u32_(&mut m, 12);
    u32_(&mut m, 12);
    for v in [1.0f32, 2.0, 3.0] {
        m.extend_from_slice(&v.to_le_bytes());
    }
    m.push(1);
    m
}

/// A message that cannot be decoded is named by topic and index on it.
#[test]
fn a_bad_message_is_named_by_topic_and_index() {
    let tmp = tempfile::tempdir().unwrap();
    let path = tmp.path().join("bad.mcap");
    let mut w = mcap::Writer::new(std::io::BufWriter::new(
        std::fs::File::create(&path).unwrap(),
    ))
    .unwrap();
    let schema = w
        .add_schema("sensor_msgs/msg/PointCloud2", "ros2msg", b"")
        .unwrap();
    let ch = w
        .add_channel(schema, "/bad/points", "cdr", &Default::default())
        .unwrap();
    for (k, offsets) in [[0, 4, 8], [0, 4, 8], [0, 4, 20]].into_iter().enumerate() {
        let header = mcap::records::MessageHeader {
            channel_id: ch,
            sequence: k as u32,
            log_time: 100_000_000_000 + k as u64,
            publish_time: 0,
        };
        w.write_to_known_channel(&header, &one_point_cloud(offsets))
            .unwrap();
    }
    w.finish().unwrap();
    drop(w);
    let e = open_mcap(&path, &McapOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("bad.mcap")
            && e.contains("byte")
            && e.contains("/bad/points message 2 (log time 100000000002 ns)")
            && e.contains("field `z` (offset 20, 4 bytes) does not fit in point_step 12"),
        "{e}"
    );
}
