//! The KITTI raw reader on a small synthetic drive written here: three OXTS
//! records (east 1e-4° of longitude and turned 90°, then north 1e-4° of
//! latitude and 1 m up), three scans timed at, between and after the records,
//! an IMU → Velodyne calibration of a pure translation. Expected positions are
//! worked out by hand: 1e-4° of longitude at 49° N is 7.30321 m east, 1e-4° of
//! latitude 11.13195 m north.

use std::path::Path;

use cogrid_lidar::formats::checks::RecordingWarning;
use cogrid_lidar::formats::kitti_raw::{open_kitti_raw, KittiRawOptions};
use nalgebra::Vector3;

fn write(p: &Path, text: &str) {
    std::fs::create_dir_all(p.parent().unwrap()).unwrap();
    std::fs::write(p, text).unwrap();
}

fn synthetic(root: &Path) -> std::path::PathBuf {
    let drive = root.join("2011_09_26/2011_09_26_drive_0001_sync");
    write(
        &root.join("2011_09_26/calib_imu_to_velo.txt"),
        "calib_time: 25-May-2012 12:00:00\nR: 1 0 0 0 1 0 0 0 1\nT: -0.81 0.32 -0.80\n",
    );
    let rest = " 0".repeat(24);
    let yaw = std::f64::consts::FRAC_PI_2;
    let records = [
        format!("49.0 8.4 110.0 0 0 0{rest}"),
        format!("49.0 8.4001 110.0 0 0 {yaw}{rest}"),
        format!("49.0001 8.4001 111.0 0 0 {yaw}{rest}"),
    ];
    for (k, r) in records.iter().enumerate() {
        write(&drive.join(format!("oxts/data/{k:010}.txt")), r);
    }
    write(
        &drive.join("oxts/timestamps.txt"),
        "2011-09-26 13:02:25.000000000\n2011-09-26 13:02:25.100000000\n2011-09-26 13:02:25.200000000\n",
    );
    write(
        &drive.join("velodyne_points/timestamps.txt"),
        "2011-09-26 13:02:25.000000000\n2011-09-26 13:02:25.150000000\n2011-09-26 13:02:25.260000000\n",
    );
    for k in 0..3 {
        let pts: Vec<u8> = [1.0f32 + k as f32, 2.0, -1.5, 0.5]
            .iter()
            .flat_map(|v| v.to_le_bytes())
            .collect();
        let p = drive.join(format!("velodyne_points/data/{k:010}.bin"));
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, pts).unwrap();
    }
    drive
}

#[test]
fn synthetic_drive_poses_times_and_points() {
    let tmp = tempfile::tempdir().unwrap();
    let drive = synthetic(tmp.path());
    let d = open_kitti_raw(&drive, &KittiRawOptions::default()).unwrap();
    assert_eq!(d.len(), 3);
    assert!((d.times[0] - 1_317_042_145.0).abs() < 1e-6);
    assert!((d.times[1] - d.times[0] - 0.15).abs() < 1e-6);
    // The Velodyne sits at −T in the IMU frame: (0.81, −0.32, 0.80); turned
    // 90° it is (0.32, 0.81, 0.80).
    let (east, north) = (7.303_21, 11.131_95);
    let want = [
        Vector3::new(0.81, -0.32, 0.80),
        // Half-way between records 1 and 2 (both turned 90°).
        Vector3::new(east + 0.32, north / 2.0 + 0.81, 0.5 + 0.80),
        // After the last record: held there, and warned.
        Vector3::new(east + 0.32, north + 0.81, 1.0 + 0.80),
    ];
    for (k, (p, w)) in d.poses.iter().zip(want).enumerate() {
        let e = (p.translation.vector - w).norm();
        assert!(e < 1e-3, "scan {k}: {} vs {w} ({e})", p.translation.vector);
    }
    let yaw = d.poses[1].rotation.euler_angles().2;
    assert!((yaw - std::f64::consts::FRAC_PI_2).abs() < 1e-9);
    // Scan 2 is 0.06 s past the last record; the 90° turn in 0.15 s before
    // scan 1 is beyond the plausible 180°/s.
    assert!(
        matches!(
            d.warnings.as_slice(),
            [
                RecordingWarning::PoseTimeResidual { scan: 2, residual_s, .. },
                RecordingWarning::PoseTurn { scan: 1, .. },
            ] if (residual_s - 0.06).abs() < 1e-6
        ),
        "{:?}",
        d.warnings
    );
    let (c, dropped) = d.read_scan(2).unwrap();
    assert_eq!((c.len(), dropped), (1, 0));
    assert_eq!(c.xyz[0].to_array(), [3.0, 2.0, -1.5]);
    // Without timestamps: record k for scan k, and said so.
    std::fs::remove_file(drive.join("velodyne_points/timestamps.txt")).unwrap();
    let d = open_kitti_raw(&drive, &KittiRawOptions::default()).unwrap();
    assert!((d.poses[1].translation.vector - Vector3::new(east + 0.32, 0.81, 0.80)).norm() < 1e-3);
    assert!(d
        .warnings
        .iter()
        .any(|w| w.to_string().contains("no timestamps.txt")));
    // A bad record names its file and value.
    write(&drive.join("oxts/data/0000000001.txt"), "49.0 x 110 0 0 0");
    let e = open_kitti_raw(&drive, &KittiRawOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("0000000001.txt") && e.contains("value 2"), "{e}");
}
