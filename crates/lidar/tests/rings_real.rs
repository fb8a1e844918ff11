//! Ring recovery on real scans: from KITTI's scan order (its files store no ring),
//! and from elevation checked against the rings stored by nuScenes and Ouster.

mod common;

use cogrid_lidar::formats::{kitti, nuscenes, ouster};
use cogrid_lidar::sensor::{rings_from_elevation, rings_from_scan_order};
use cogrid_lidar::{PointCloud, SensorModel};
use common::{data, NUSCENES_SWEEP};

/// Median elevation (degrees) of each ring.
fn ring_elevations(c: &PointCloud, rings: &[u16], n: usize) -> Vec<f32> {
    let mut per: Vec<Vec<f32>> = vec![Vec::new(); n];
    for (p, &r) in c.xyz.iter().zip(rings) {
        per[r as usize].push(p.z.atan2((p.x * p.x + p.y * p.y).sqrt()).to_degrees());
    }
    per.iter_mut()
        .map(|v| {
            v.sort_by(f32::total_cmp);
            v.get(v.len() / 2).copied().unwrap_or(f32::NAN)
        })
        .collect()
}

#[test]
fn kitti_rings_from_scan_order() {
    let Some(dir) = data("kitti-odom-00-first6") else {
        return;
    };
    for k in 0..6 {
        let (c, _) = kitti::read_bin(dir.join(format!("velodyne/{k:06}.bin"))).unwrap();
        let rings = rings_from_scan_order(&c, 64, true).unwrap();
        let el = ring_elevations(&c, &rings, 64);
        // 64 rings, every one populated, median elevation strictly rising with the ring.
        assert!(el.iter().all(|e| e.is_finite()), "scan {k}: empty ring");
        assert!(el.windows(2).all(|w| w[0] < w[1]), "scan {k}: {el:?}");
        // Spacing: about 1/2° in the lower block, 1/3° in the upper (HDL-64E S2).
        let lower = (el[31] - el[0]) / 31.0;
        let upper = (el[63] - el[32]) / 31.0;
        assert!(
            (lower - 0.5).abs() < 0.05 && (upper - 1.0 / 3.0).abs() < 0.03,
            "{lower} {upper}"
        );
        // Points of one ring are consecutive in the file.
        assert!(rings.windows(2).all(|w| w[0] >= w[1]));
        if k == 0 {
            println!("scan 0 ring elevations (deg): {:.2?}", el);
            // Nearest-beam recovery with the nominal table drifts on this unit.
            let by_el = rings_from_elevation(&c, SensorModel::Hdl64e.elevation_table());
            let agree = by_el.iter().zip(&rings).filter(|(a, b)| a == b).count();
            let near = by_el
                .iter()
                .zip(&rings)
                .filter(|(a, b)| (**a as i32 - **b as i32).abs() <= 2)
                .count();
            println!(
                "nearest-beam rings vs scan order: {:.1} % equal, {:.1} % within 2",
                100.0 * agree as f64 / c.len() as f64,
                100.0 * near as f64 / c.len() as f64
            );
        }
    }
    // A scan with its points shuffled has no such order.
    let (mut c, _) = kitti::read_bin(dir.join("velodyne/000000.bin")).unwrap();
    c.xyz.reverse();
    c.xyz.swap(10, 60_000);
    assert!(rings_from_scan_order(&c, 64, true).is_err());
}

/// Share of points (horizontal range within `band`) whose nearest-beam ring
/// equals the stored one, and share within one ring.
fn agreement(c: &PointCloud, by_el: &[u16], band: std::ops::Range<f32>) -> (f64, f64, usize) {
    let idx: Vec<usize> = (0..c.len())
        .filter(|&i| band.contains(&c.xyz[i].truncate().length()))
        .collect();
    let eq = idx.iter().filter(|&&i| by_el[i] == c.ring[i]).count();
    let one = idx
        .iter()
        .filter(|&&i| (by_el[i] as i32 - c.ring[i] as i32).abs() <= 1)
        .count();
    let n = idx.len().max(1) as f64;
    (eq as f64 / n, one as f64 / n, idx.len())
}

// Elevations computed from x, y, z are seen from the frame origin, not from the
// beam origins (a few centimetres away), so near returns read up to a few tenths
// of a degree off: nearest-beam recovery is exact only beyond ~10-20 m.

#[test]
fn nuscenes_rings_from_elevation_match_the_stored_rings() {
    let Some(dir) = data("nuscenes-mini-single-sweep") else {
        return;
    };
    let (c, _) = nuscenes::read_pcd_bin(dir.join(NUSCENES_SWEEP)).unwrap();
    let by_el = rings_from_elevation(&c, SensorModel::Hdl32e.elevation_table());
    for band in [0.0..10.0, 10.0..1e3] {
        let (eq, one, n) = agreement(&c, &by_el, band.clone());
        println!(
            "HDL-32E, range {band:?} m ({n} points): {:.2} % equal, {:.2} % within one",
            100.0 * eq,
            100.0 * one
        );
    }
    let (eq, _, n) = agreement(&c, &by_el, 10.0..1e3);
    assert!(n > 10_000 && eq > 0.99, "{eq}");
}

#[test]
fn ouster_rings_from_elevation_match_the_stored_rings() {
    let Some(dir) = data("ouster-os1-128-3frames") else {
        return;
    };
    let (mut c, _) = kitti::read_bin(dir.join("velodyne/000000.bin")).unwrap();
    ouster::attach_ring_u8(&mut c, dir.join("velodyne/000000.ring.u8"), 128, true).unwrap();
    let by_el = rings_from_elevation(&c, SensorModel::Os1_128.elevation_table());
    for band in [0.0..10.0, 10.0..20.0, 20.0..1e3] {
        let (eq, one, n) = agreement(&c, &by_el, band.clone());
        println!(
            "OS1-128, range {band:?} m ({n} points): {:.2} % equal, {:.2} % within one",
            100.0 * eq,
            100.0 * one
        );
    }
    let (eq, _, n) = agreement(&c, &by_el, 20.0..1e3);
    assert!(n > 10_000 && eq > 0.99, "{eq}");
    let (_, one, _) = agreement(&c, &by_el, 10.0..1e3);
    assert!(one > 0.99, "{one}");
}
