//! The readers of issue 16 on the shared real recordings: each returns its
//! fixture exactly (point count, first and last points, poses, times).
//!
//! Expected values were read independently, once, from the raw files: KITTI
//! and nuScenes with numpy (`np.fromfile(f, '<f4').reshape(-1, 4 or 5)`,
//! `np.loadtxt` of the poses with `inv(Tr) @ T @ Tr`), AV2 with pyarrow
//! (`pyarrow.feather.read_table(f).column(c).to_numpy()`), in a throw-away venv.

// The f32 values are written as numpy printed them (their exact f64 value).
#![allow(clippy::excessive_precision)]

mod common;

use cogrid_lidar::formats::checks::RecordingWarning;
use cogrid_lidar::formats::kitti_sequence::{open_kitti_sequence, KittiSequenceOptions};
use cogrid_lidar::formats::{nuscenes, nuscenes_info, poses};
use common::{data, NUSCENES_SWEEP};
use glam::Vec3;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn kitti_sequence_returns_its_fixture() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let seq = open_kitti_sequence(&dir, &KittiSequenceOptions::default()).unwrap();
    assert_eq!(seq.len(), 6);
    assert!(seq.warnings.is_empty(), "{:?}", seq.warnings);
    let first = seq.read_scan(0).unwrap();
    let last = seq.read_scan(5).unwrap();
    assert_eq!(first.len(), 124668);
    assert_eq!(last.len(), 123924);
    // numpy: a[0], a[-1] of 000000.bin and 000005.bin (x, y, z, remission).
    assert_eq!(
        first.xyz[0],
        Vec3::new(52.89794158935547, 0.02298973873257637, 1.9979945421218872)
    );
    assert_eq!(first.intensity[0], 0.07999999821186066);
    assert_eq!(
        *first.xyz.last().unwrap(),
        Vec3::new(4.0923752784729, -1.5071961879730225, -1.8955610990524292)
    );
    assert_eq!(
        last.xyz[0],
        Vec3::new(67.97630310058594, 0.3578560948371887, 2.5079216957092285)
    );
    assert_eq!(
        *last.xyz.last().unwrap(),
        Vec3::new(3.8533236980438232, -1.4165985584259033, -1.776789903640747)
    );
    // SemanticKITTI labels for scans 0-2 only: class evidence comes from `cloud.label`.
    assert!(first.has_labels() && !last.has_labels());
    assert_eq!((first.label[0], *first.label.last().unwrap()), (0, 40));
    assert_eq!(first.label.iter().filter(|&&l| l == 255).count(), 88);
    // Poses: camera-0 → LiDAR through Tr agree with the provided poses_velodyne.txt
    // (T_world_velo = Tr⁻¹ · T_world_cam0 · Tr; numpy's own conversion differs from
    // that file by at most 3.5e-10).
    let want = poses::read_poses(dir.join("poses_velodyne.txt")).unwrap();
    for (g, w) in seq.poses.iter().zip(&want) {
        assert!((g.translation.vector - w.translation.vector).norm() < 1e-6);
        assert!(g.rotation.angle_to(&w.rotation) < 1e-6);
    }
    let t5 = seq.poses[5].translation.vector;
    assert!(
        close(t5.x, 4.291718726353152, 1e-6)
            && close(t5.y, 0.23244683348909945, 1e-6)
            && close(t5.z, 0.11113516502372031, 1e-6),
        "{t5:?}"
    );
    assert_eq!(
        seq.times,
        vec![
            0.0,
            1.037359e-01,
            2.073381e-01,
            3.110752e-01,
            4.146917e-01,
            5.184302e-01
        ]
    );
}

#[test]
fn kitti_sequence_errors_and_warnings() {
    let Some(src) = data("kitti-odom-00-first6") else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::create_dir(d.join("velodyne")).unwrap();
    // Synthetic: two tiny scans, lidar poses with a jump, times out of order.
    for k in 0..3 {
        std::fs::write(d.join(format!("velodyne/{k:06}.bin")), [0u8; 16]).unwrap();
    }
    std::fs::write(d.join("poses.txt"), "1 0 0 0 0 1 0 0 0 0 1 0\n1 0 0 50 0 1 0 0 0 0 1 0\n1 0 0 51 0 1 0 0 0 0 1 0\n1 0 0 0 0 1 0 0 0 0 1 0\n").unwrap();
    std::fs::write(d.join("times.txt"), "0\n0.1\n0.05\n").unwrap();
    let lidar = KittiSequenceOptions {
        pose_frame: cogrid_lidar::formats::kitti_sequence::KittiPoseFrame::Lidar,
        ..Default::default()
    };
    let seq = open_kitti_sequence(d, &lidar).unwrap();
    let kinds: Vec<&str> = seq
        .warnings
        .iter()
        .map(|w| match w {
            RecordingWarning::UnusedEntries { .. } => "unused",
            RecordingWarning::PoseJump { .. } => "jump",
            RecordingWarning::TimeNotIncreasing { .. } => "order",
            _ => "other",
        })
        .collect();
    assert_eq!(kinds, ["unused", "jump", "order"], "{:?}", seq.warnings);
    // Camera poses need calib.txt: the error names it.
    let e = open_kitti_sequence(d, &KittiSequenceOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("calib.txt"), "{e}");
    std::fs::copy(src.join("calib.txt"), d.join("calib.txt")).unwrap();
    assert!(open_kitti_sequence(d, &KittiSequenceOptions::default()).is_ok());
    // A scan without a time line: the error names times.txt and the scan.
    std::fs::write(d.join("velodyne/000003.bin"), [0u8; 16]).unwrap();
    let e = open_kitti_sequence(d, &lidar).unwrap_err().to_string();
    assert!(e.contains("times.txt") && e.contains("000003.bin"), "{e}");
    // A bad poses line: file and line.
    std::fs::write(d.join("poses.txt"), "1 0 0\n").unwrap();
    let e = open_kitti_sequence(d, &lidar).unwrap_err().to_string();
    assert!(e.contains("poses.txt") && e.contains("line 1"), "{e}");
}

#[test]
fn nuscenes_sweep_and_sample_info_return_their_fixture() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let (c, r) = nuscenes::read_pcd_bin(dir.join(NUSCENES_SWEEP)).unwrap();
    assert_eq!((c.len(), r.points_in_file), (34688, 34688));
    // numpy: a[0], a[-1] of the .pcd.bin (x, y, z, intensity, ring).
    assert_eq!(
        c.xyz[0],
        Vec3::new(-3.124373435974121, -0.43415367603302, -1.867192029953003)
    );
    assert_eq!((c.intensity[0], c.ring[0]), (4.0, 0));
    assert_eq!(
        *c.xyz.last().unwrap(),
        Vec3::new(
            -14.113669395446777,
            0.014782516285777092,
            2.6591546535491943
        )
    );
    assert_eq!(
        (*c.intensity.last().unwrap(), *c.ring.last().unwrap()),
        (40.0, 31)
    );
    let info = nuscenes_info::read_sample_info(dir.join("sample_info.json")).unwrap();
    assert_eq!(info.token, "ca9a282c9e77460f8360f564131a8af5");
    assert_eq!(info.timestamp, 1532402927.647951);
    // numpy: (ego2global @ lidar2ego)[:3, 3] and [0, :3].
    let p = info.lidar_to_global();
    let t = p.translation.vector;
    assert!(
        close(t.x, 411.0077853467885, 1e-6)
            && close(t.y, 1179.9728210024373, 1e-6)
            && close(t.z, 1.8295972816270312, 1e-6),
        "{t:?}"
    );
    let m = p.rotation.to_rotation_matrix();
    for (j, want) in [
        -0.9390383691083096,
        -0.34380384665063585,
        0.002413122379707894,
    ]
    .iter()
    .enumerate()
    {
        assert!(close(m[(0, j)], *want, 1e-6), "R[0][{j}] = {}", m[(0, j)]);
    }
}

#[cfg(feature = "av2")]
mod av2 {
    use super::*;
    use cogrid_lidar::deskew::deskew;
    use cogrid_lidar::formats::av2::{
        open_av2_log, read_city_poses, read_sweep, Av2Options, NOMINAL_UP_LIDAR,
    };
    use nalgebra::Isometry3;

    const LOG: &str = "av2-sensor-log-adcf7d18/adcf7d18-0510-35b0-a2fa-b4cea13a6d76";

    #[test]
    fn av2_sweep_and_poses_return_their_fixture() {
        let Some(dir) = data(LOG) else {
            return;
        };
        let (c, r) = read_sweep(dir.join("sensors/lidar/315973157959879000.feather")).unwrap();
        assert_eq!((c.len(), r.non_finite_dropped), (100660, 0));
        // pyarrow: row 0 and row 100659 of x, y, z (float16), intensity, laser_number, offset_ns.
        assert_eq!(c.xyz[0], Vec3::new(-17.1875, 16.125, 0.20947265625));
        assert_eq!((c.intensity[0], c.ring[0]), (15.0, 23));
        assert!(close(c.time[0] as f64, 244224e-9, 1e-10));
        assert_eq!(
            *c.xyz.last().unwrap(),
            Vec3::new(10.1640625, -11.390625, 2.037109375)
        );
        assert_eq!(
            (*c.intensity.last().unwrap(), *c.ring.last().unwrap()),
            (9.0, 51)
        );
        assert!(close(*c.time.last().unwrap() as f64, 105957512e-9, 1e-8)); // f32 seconds: ~4 ns steps here
        let poses = read_city_poses(dir.join("city_SE3_egovehicle.feather")).unwrap();
        assert_eq!(poses.len(), 2637);
        let (t0, p0) = poses[0];
        assert_eq!(t0, 315973157899927214);
        let q = p0.rotation.quaternion();
        assert_eq!(
            (q.w, q.i, q.j, q.k),
            (
                0.9860093917167497,
                0.005059756394806972,
                0.0032402786373784674,
                0.1665814482646331
            )
        );
        assert_eq!(
            p0.translation.vector.as_slice(),
            [1468.8716807486521, 211.5117185547357, 13.137544425791022]
        );
        assert_eq!(poses[2636].0, 315973173842441186);
        // The sweep's own pose is row 11.
        let (t11, p11) = poses[11];
        assert_eq!(t11, 315973157959879000);
        assert_eq!(
            p11.translation.vector.as_slice(),
            [1468.8715400961275, 211.51179261099088, 13.137160248434473]
        );

        let log = open_av2_log(&dir, &Av2Options::default()).unwrap();
        assert_eq!(log.len(), 1);
        assert!(!log.calibrated);
        assert!(
            matches!(log.warnings.as_slice(), [RecordingWarning::Assumed { .. }]),
            "{:?}",
            log.warnings
        );
        assert_eq!(log.sweep_time(0), 315973157.959879);
        let want = p11
            * Isometry3::translation(
                NOMINAL_UP_LIDAR[0],
                NOMINAL_UP_LIDAR[1],
                NOMINAL_UP_LIDAR[2],
            );
        let got = log.sweep_pose(0);
        assert!((got.translation.vector - want.translation.vector).norm() < 1e-9);
        // Without deskew the points are the file's, moved into the nominal up_lidar frame.
        let (s, _, stats) = log.read_sweep(0, false).unwrap();
        assert!(stats.is_none());
        let back = s.xyz[0] + Vec3::new(1.35, 0.0, 1.64);
        assert!((back - c.xyz[0]).length() < 1e-5);
    }

    /// The deskew measurement stated in the README: on this sweep the ego
    /// barely moves (0.002 m/s between the sweep's poses), so points move
    /// sub-millimetre; the same sweep deskewed with the log's fastest
    /// 0.1 s of poses shows what the offsets do at speed.
    #[test]
    fn av2_deskew_displacement() {
        let Some(dir) = data(LOG) else {
            return;
        };
        let log = open_av2_log(&dir, &Av2Options::default()).unwrap();
        let (_, _, stats) = log.read_sweep(0, true).unwrap();
        let s = stats.unwrap();
        println!("deskew at the sweep: {s:?}");
        assert_eq!((s.points, s.outside_track), (100660, 0));
        assert!(s.max_m < 0.01, "{s:?}");
        // Fastest stretch of the track: the largest distance over 0.1 s.
        let (t, p) = (log.track.times(), log.track.poses());
        let (mut best, mut at) = (0.0, 0);
        for i in 0..t.len() {
            let j = t.partition_point(|&x| x < t[i] + 0.1);
            if j < t.len() {
                let d = (p[j].translation.vector - p[i].translation.vector).norm() / (t[j] - t[i]);
                if d > best {
                    (best, at) = (d, i);
                }
            }
        }
        let (mut c, _) = read_sweep(&log.sweeps[0].1).unwrap();
        let fast = deskew(&mut c, t[at], &log.track, &Isometry3::identity());
        println!(
            "deskew at {best:.2} m/s (track time {:.2} s): {fast:?}",
            t[at]
        );
        // A point 0.106 s after the sweep time moves about speed × 0.106 s.
        assert!(
            fast.max_m > 0.8 * best * 0.1 && fast.max_m < 1.5 * best * 0.11 + 0.05,
            "{fast:?}"
        );
    }
}
