//! Readers on the real recordings of the shared data: point counts, value ranges,
//! label alignment, calibration and pose conversion, other sensors' formats.

mod common;

use cogrid_lidar::formats::{calib, kitti, nuscenes, ouster, pcd, poses, times};
use cogrid_lidar::sensor::rings_from_organised;
use common::{data, NUSCENES_SWEEP};

#[test]
fn kitti_scans_and_labels() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let counts = [124668, 124605, 124478, 124167, 123969, 123924];
    for (k, &n) in counts.iter().enumerate() {
        let (c, r) = kitti::read_bin(dir.join(format!("velodyne/{k:06}.bin"))).unwrap();
        assert_eq!((c.len(), r.points_in_file, r.non_finite_dropped), (n, n, 0));
        assert!(c.intensity.iter().all(|&i| (0.0..=1.0).contains(&i)));
    }
    let (c, _) = kitti::read_bin_labelled(
        dir.join("velodyne/000000.bin"),
        dir.join("labels/000000.label"),
    )
    .unwrap();
    // Class histogram checks from the data's provenance notes.
    let count = |cl: u16| c.label.iter().filter(|&&l| l == cl).count();
    assert_eq!((count(40), count(70), count(255)), (34228, 27123, 88));
    assert!(c.instance.iter().any(|&i| i > 0));
    // A label file of another scan does not fit: the error names it.
    let e = kitti::read_bin_labelled(
        dir.join("velodyne/000000.bin"),
        dir.join("labels/000001.label"),
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("000001.label") && e.contains("124605 labels"),
        "{e}"
    );
    let (mut c, _) = kitti::read_bin(dir.join("velodyne/000000.bin")).unwrap();
    assert!(kitti::attach_labels(&mut c, dir.join("labels/000002.label")).is_err());
    kitti::attach_labels(&mut c, dir.join("labels/000000.label")).unwrap();
    assert!(c.has_labels());
}

#[test]
fn kitti_camera_poses_become_the_lidar_poses() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    let cal = calib::read_calib(dir.join("calib.txt")).unwrap();
    assert_eq!(cal.others.len(), 4);
    let cam = poses::read_poses(dir.join("poses.txt")).unwrap();
    let want = poses::read_poses(dir.join("poses_velodyne.txt")).unwrap();
    let got = calib::lidar_poses_from_camera(&cam, &cal.velo_to_cam);
    assert_eq!((got.len(), want.len()), (6, 6));
    for (g, w) in got.iter().zip(&want) {
        let dt = (g.translation.vector - w.translation.vector).norm();
        let da = g.rotation.angle_to(&w.rotation);
        assert!(dt < 1e-5 && da < 1e-6, "dt {dt} da {da}");
    }
    // The car drives forward (+x in the LiDAR frame) about 0.86 m per scan.
    let step = got[1].translation.vector - got[0].translation.vector;
    assert!(
        step.x > 0.8 && step.x < 0.9 && step.y.abs() < 0.1,
        "{step:?}"
    );
    let t = times::read_times(dir.join("times.txt")).unwrap();
    assert_eq!(t.len(), 6);
    assert!(t.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 0.01));
}

#[test]
fn nuscenes_sweep() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let (c, r) = nuscenes::read_pcd_bin(dir.join(NUSCENES_SWEEP)).unwrap();
    assert_eq!((c.len(), r.non_finite_dropped), (34688, 0));
    assert!(c.has_rings());
    assert_eq!(*c.ring.iter().max().unwrap(), 31);
    assert!(c.intensity.iter().all(|&i| (0.0..=255.0).contains(&i)));
}

#[test]
fn ouster_scans_with_ring_sidecars() {
    let Some(dir) = data("ouster-os1-128-3frames") else {
        return;
    };
    for (k, n) in [(0, 107647), (1, 107357), (2, 107532)] {
        let (mut c, _) = kitti::read_bin(dir.join(format!("velodyne/{k:06}.bin"))).unwrap();
        assert_eq!(c.len(), n);
        ouster::attach_ring_u8(
            &mut c,
            dir.join(format!("velodyne/{k:06}.ring.u8")),
            128,
            true,
        )
        .unwrap();
        // Ring 0 is the lowest beam: the mean elevation rises with the ring.
        let mut el = vec![(0.0f64, 0usize); 128];
        for (p, &r) in c.xyz.iter().zip(&c.ring) {
            let e = p.z.atan2((p.x * p.x + p.y * p.y).sqrt()) as f64;
            el[r as usize].0 += e;
            el[r as usize].1 += 1;
        }
        let means: Vec<f64> = el.iter().map(|(s, n)| s / *n.max(&1) as f64).collect();
        assert!(means.windows(2).all(|w| w[0] < w[1]), "frame {k}");
    }
    let p = poses::read_poses(dir.join("poses.txt")).unwrap();
    assert_eq!(p.len(), 3);
}

#[test]
fn rellis_organised_scan_with_labels() {
    let Some(dir) = data("rellis3d-os1-single") else {
        return;
    };
    let (mut c, r) = kitti::read_bin(dir.join("000104.bin")).unwrap();
    assert_eq!((c.len(), r.non_finite_dropped), (131072, 0));
    kitti::attach_labels(&mut c, dir.join("000104.label")).unwrap();
    // Organised column after column, 64 beams, top beam first.
    c.ring = rings_from_organised(c.len(), 64, true, true).unwrap();
    let invalid: Vec<bool> = c.xyz.iter().map(|p| p.length_squared() > 0.0).collect();
    assert_eq!(c.retain_mask(&invalid), Ok(53364));
    assert_eq!(c.len(), 131072 - 53364);
    assert_eq!((c.label.len(), c.ring.len()), (c.len(), c.len()));
    let grass = c.label.iter().filter(|&&l| l == 3).count();
    assert_eq!(grass, 18040);
    let mut el = vec![(0.0f64, 0usize); 64];
    for (p, &r) in c.xyz.iter().zip(&c.ring) {
        el[r as usize].0 += p.z.atan2((p.x * p.x + p.y * p.y).sqrt()) as f64;
        el[r as usize].1 += 1;
    }
    let means: Vec<f64> = el.iter().map(|(s, n)| s / *n.max(&1) as f64).collect();
    assert!(means.windows(2).all(|w| w[0] < w[1]));
}

#[test]
fn a_real_scan_survives_pcd_ascii_and_binary() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let (c, _) = nuscenes::read_pcd_bin(dir.join(NUSCENES_SWEEP)).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    for enc in [pcd::PcdEncoding::Binary, pcd::PcdEncoding::Ascii] {
        let p = tmp.path().join("scan.pcd");
        pcd::write_pcd(&p, &c, enc).unwrap();
        let (back, r) = pcd::read_pcd(&p).unwrap();
        assert_eq!(r.points_in_file, c.len());
        assert_eq!(back.ring, c.ring);
        if enc == pcd::PcdEncoding::Binary {
            assert_eq!(back, c);
        } else {
            // ASCII keeps what `{}` prints of an f32, which round-trips exactly.
            assert_eq!(back.xyz, c.xyz);
        }
    }
}
