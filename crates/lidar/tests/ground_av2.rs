//! Ground segmentation on the real Argoverse 2 sweep against AV2's own rule
//! for ground: a point is ground when |z_city − ground_height(x, y)| ≤ 0.3 m,
//! with the log's ground-height raster (`map/*ground_height_surface*.npy`,
//! float16, 0.3 m cells, NaN = unknown; city → raster by the Sim(2) in
//! `map/*img_Sim2_city.json`, rounded to the nearest cell: this reproduces
//! the 14,573 ground and 7,838 unknown points that `PROVENANCE.md` states for
//! AV2's API; truncating gives 14,537 and 7,761). Points
//! off the raster or on NaN cells are not scored.
//!
//! The segmenter runs as the pipeline runs it: default parameters, on the
//! sweep as `cogrid convert av2` writes it (up_lidar frame, deskewed).
#![cfg(feature = "av2")]

mod common;

use cogrid_lidar::formats::av2::{open_av2_log, read_sweep, Av2Options};
use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use common::data;
use nalgebra::Point3;

/// An IEEE half → f32 (normal, subnormal, inf and NaN).
fn f16_to_f32(h: u16) -> f32 {
    let sign = if h & 0x8000 != 0 { -1.0 } else { 1.0 };
    let exp = (h >> 10) & 0x1f;
    let frac = (h & 0x3ff) as f32;
    sign * match exp {
        0 => frac * 2f32.powi(-24),
        31 if frac == 0.0 => f32::INFINITY,
        31 => f32::NAN,
        e => (1.0 + frac / 1024.0) * 2f32.powi(e as i32 - 15),
    }
}

/// A little-endian float16 C-order 2-D `.npy`: (rows, cols, values).
fn read_npy_f16(path: &std::path::Path) -> (usize, usize, Vec<f32>) {
    let b = std::fs::read(path).unwrap();
    assert_eq!(&b[..6], b"\x93NUMPY");
    let (len, start) = match b[6] {
        1 => (u16::from_le_bytes([b[8], b[9]]) as usize, 10),
        _ => (u32::from_le_bytes([b[8], b[9], b[10], b[11]]) as usize, 12),
    };
    let header = std::str::from_utf8(&b[start..start + len]).unwrap();
    assert!(
        header.contains("'<f2'") && header.contains("'fortran_order': False"),
        "{header}"
    );
    let shape = &header[header.find("'shape': (").unwrap() + 10..];
    let dims: Vec<usize> = shape[..shape.find(')').unwrap()]
        .split(',')
        .filter_map(|s| s.trim().parse().ok())
        .collect();
    let v = b[start + len..]
        .chunks_exact(2)
        .map(|c| f16_to_f32(u16::from_le_bytes([c[0], c[1]])))
        .collect::<Vec<_>>();
    assert_eq!(v.len(), dims[0] * dims[1]);
    (dims[0], dims[1], v)
}

#[test]
fn av2_ground_against_the_ground_height_raster() {
    let Some(dir) = data("av2-sensor-log-adcf7d18/adcf7d18-0510-35b0-a2fa-b4cea13a6d76") else {
        return;
    };
    let map = dir.join("map");
    let find = |pat: &str| {
        std::fs::read_dir(&map)
            .unwrap()
            .map(|e| e.unwrap().path())
            .find(|p| p.to_string_lossy().contains(pat))
            .unwrap()
    };
    let (rows, cols, height) = read_npy_f16(&find("ground_height_surface"));
    let sim: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(find("img_Sim2_city")).unwrap()).unwrap();
    let r: Vec<f64> = sim["R"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let t: Vec<f64> = sim["t"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    let s = sim["s"].as_f64().unwrap();

    let log = open_av2_log(&dir, &Av2Options::default()).unwrap();
    let ego_to_city = log.sweep_pose(0) * log.sensor_to_ego.inverse();
    // The rule on the points as measured (ego frame, as AV2 applies it).
    let (raw, _) = read_sweep(&log.sweeps[0].1).unwrap();
    let truth: Vec<Option<bool>> = raw
        .xyz
        .iter()
        .map(|p| {
            let q = ego_to_city * Point3::new(p.x as f64, p.y as f64, p.z as f64);
            let ix = s * (r[0] * q.x + r[1] * q.y + t[0]);
            let iy = s * (r[2] * q.x + r[3] * q.y + t[1]);
            let (c, rw) = (ix.round() as i64, iy.round() as i64);
            if c < 0 || rw < 0 || c as usize >= cols || rw as usize >= rows {
                return None;
            }
            let h = height[rw as usize * cols + c as usize];
            h.is_finite().then(|| (q.z - h as f64).abs() <= 0.3)
        })
        .collect();
    let ground_truth = truth.iter().filter(|t| **t == Some(true)).count();
    let unknown = truth.iter().filter(|t| t.is_none()).count();
    println!(
        "AV2 rule: {ground_truth} ground points, {unknown} unknown of {}",
        raw.len()
    );
    // The data folder's own count with AV2's API (PROVENANCE.md).
    assert_eq!((ground_truth, unknown), (14_573, 7_838));

    // The segmenter on the sweep as converted (up_lidar frame, deskewed).
    let (cloud, _, _) = log.read_sweep(0, true).unwrap();
    assert_eq!(cloud.len(), raw.len());
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(&cloud);
    let (mut tp, mut fp, mut fnn, mut tn) = (0usize, 0usize, 0usize, 0usize);
    for (g, t) in out.ground.iter().zip(&truth) {
        match (g, t) {
            (true, Some(true)) => tp += 1,
            (true, Some(false)) => fp += 1,
            (false, Some(true)) => fnn += 1,
            (false, Some(false)) => tn += 1,
            _ => {}
        }
    }
    let p = 100.0 * tp as f64 / (tp + fp) as f64;
    let rc = 100.0 * tp as f64 / (tp + fnn) as f64;
    let f1 = 2.0 * p * rc / (p + rc);
    println!(
        "AV2 sweep ground vs |z_city - ground_height| <= 0.3 m: precision {p:.2} recall {rc:.2} F1 {f1:.2} (TP {tp} FP {fp} FN {fnn} TN {tn})"
    );
    assert!(f1 >= 95.0, "F1 {f1:.2} below 95");
}
