//! Pins the exact outputs of ground segmentation and observation projection
//! on real scans (KITTI odometry 00 scans 0–5, Ouster OS1-128, a nuScenes
//! sweep) and on synthetic scans, as 64-bit digests of every label, every
//! `ground_z` bit pattern, the plane, the report, every grid cell's mass bits,
//! the grid geometry and the stats.
//!
//! The expected digests were printed by the code before the speed work
//! (commit 59e3c11); any change of any output bit changes a digest. When a
//! digest differs on purpose (a deliberate change of results), print the new
//! ones with `cargo test -p cogrid-lidar --release --test output_pins --
//! --nocapture` and say why in the commit.

use std::fmt::Debug;
use std::path::PathBuf;

use cogrid_grid::GridGeometry;
use cogrid_lidar::classes::SemanticKittiClasses;
use cogrid_lidar::formats::{kitti, nuscenes, poses};
use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_lidar::observe::{
    fuse, CropBox, FreeSpaceMode, HeightBand, MassModel, Observation, ObservationGrid,
    ObservationLattice, Projector, ScanInput, SensorConfig, SourceId, VehicleBox,
};
use cogrid_lidar::{PointCloud, Segmentation};
use glam::Vec3;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};

mod common;

/// FNV-1a, 64 bit: a stable digest (no dependency, same on every platform).
struct Digest(u64);

impl Digest {
    fn new() -> Self {
        Digest(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= x as u64;
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn u64(&mut self, v: u64) {
        self.bytes(&v.to_le_bytes());
    }
    fn f32(&mut self, v: f32) {
        self.bytes(&v.to_bits().to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.bytes(&v.to_bits().to_le_bytes());
    }
    /// `Debug` prints floats exactly (shortest round-trip), so this pins them.
    fn debug(&mut self, v: &impl Debug) {
        self.bytes(format!("{v:?}").as_bytes());
    }
}

fn seg_digest(d: &mut Digest, seg: &Segmentation, s: &GroundSegmenter) {
    d.u64(seg.ground.len() as u64);
    for &g in &seg.ground {
        d.bytes(&[g as u8]);
    }
    d.u64(seg.ground_z.len() as u64);
    for &z in &seg.ground_z {
        d.f32(z);
    }
    d.debug(&s.plane());
    d.debug(s.report());
    // The public ground-height query reads the solved field.
    for i in -12..=12 {
        for j in -12..=12 {
            let (x, y) = (i as f32 * 6.3 + 0.17, j as f32 * 6.1 - 0.29);
            d.debug(&s.ground_height_at(x, y).map(f32::to_bits));
        }
    }
}

fn geometry_digest(d: &mut Digest, g: &GridGeometry) {
    d.f64(g.origin_x);
    d.f64(g.origin_y);
    d.f64(g.resolution);
    d.u64(g.width as u64);
    d.u64(g.height as u64);
}

fn grid_digest(d: &mut Digest, grid: &ObservationGrid) {
    geometry_digest(d, grid.geometry());
    match grid {
        ObservationGrid::Categorical(g) => {
            d.bytes(b"categorical");
            for s in g.cells() {
                d.bytes(&[s.bits()]);
            }
        }
        ObservationGrid::Dense(g) => {
            d.bytes(b"dense");
            for m in g.cells() {
                for &v in m.as_array() {
                    d.f32(v);
                }
            }
        }
    }
}

fn obs_digest(d: &mut Digest, o: &Observation) {
    d.f64(o.time);
    d.u64(o.source.0 as u64);
    d.debug(&o.extent);
    d.debug(&o.stats);
    grid_digest(d, &o.grid);
}

// ---------------------------------------------------------------- inputs

struct Scan {
    name: String,
    cloud: PointCloud,
    pose: Isometry3<f64>,
}

fn kitti_scans() -> Option<Vec<Scan>> {
    let d = common::data("kitti-odom-00-first6")?;
    let poses = poses::read_poses(d.join("poses_velodyne.txt")).unwrap();
    let mut out = Vec::new();
    for (i, pose) in poses.iter().enumerate().take(6) {
        let (mut cloud, _) = kitti::read_bin(d.join(format!("velodyne/{i:06}.bin"))).unwrap();
        let lp = d.join(format!("labels/{i:06}.label"));
        if lp.exists() {
            let (class, inst) = kitti::read_labels(lp).unwrap();
            cloud.label = class;
            cloud.instance = inst;
        }
        out.push(Scan {
            name: format!("kitti-{i}"),
            cloud,
            pose: *pose,
        });
    }
    Some(out)
}

fn other_real_scans() -> Vec<Scan> {
    let mut out = Vec::new();
    if let Some(d) = common::data("ouster-os1-128-3frames") {
        for i in 0..3 {
            let p: PathBuf = d.join(format!("velodyne/{i:06}.bin"));
            let (cloud, _) = kitti::read_bin(p).unwrap();
            out.push(Scan {
                name: format!("ouster-{i}"),
                cloud,
                pose: Isometry3::from_parts(
                    Translation3::new(101.3 + i as f64, -47.9, 2.0),
                    UnitQuaternion::from_euler_angles(0.01, -0.02, 0.7 + 0.1 * i as f64),
                ),
            });
        }
    }
    if let Some(d) = common::data("nuscenes-mini-single-sweep") {
        let (cloud, _) = nuscenes::read_pcd_bin(d.join(common::NUSCENES_SWEEP)).unwrap();
        out.push(Scan {
            name: "nuscenes".into(),
            cloud,
            pose: Isometry3::from_parts(
                Translation3::new(-12.34, 56.78, 1.8),
                UnitQuaternion::from_euler_angles(0.0, 0.0, -2.2),
            ),
        });
    }
    out
}

/// Deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// A synthetic spinning-LiDAR scan: sloped and bending ground, a kerb,
/// boxes (cars), a wall, a tree crown, reflections below the road, points at
/// the origin and beyond every range, non-finite points; labelled with a few
/// SemanticKITTI classes so the classifier has something to say.
fn synthetic(seed: u64, tilt: f32) -> Scan {
    let mut rng = Rng(seed | 1);
    let mut cloud = PointCloud::default();
    let mut labels = Vec::new();
    let ground = |x: f32, y: f32| {
        let ramp = if x > 20.0 { 0.12 * (x - 20.0) } else { 0.0 };
        let kerb = if y > 6.0 { 0.15 } else { 0.0 };
        -1.8 + tilt * x + ramp + kerb + 0.02 * (0.3 * y).sin()
    };
    for ring in 0..48 {
        let elev = (-24.0 + ring as f32 * 0.55).to_radians();
        for k in 0..900 {
            let az = k as f32 / 900.0 * std::f32::consts::TAU + 0.001 * ring as f32;
            let (dx, dy, dz) = (az.cos() * elev.cos(), az.sin() * elev.cos(), elev.sin());
            // March along the beam to the first surface.
            let mut hit = None;
            let mut t = 0.5f32;
            while t < 110.0 {
                let (x, y, z) = (dx * t, dy * t, dz * t);
                let in_box = |cx: f32, cy: f32, hx: f32, hy: f32, top: f32| {
                    (x - cx).abs() < hx && (y - cy).abs() < hy && z < ground(x, y) + top
                };
                let label = if in_box(9.0, -3.0, 2.2, 0.9, 1.5) || in_box(-14.0, 4.0, 2.4, 1.0, 1.6)
                {
                    Some(10u16) // car
                } else if (x - 35.0).abs() < 0.3 && y.abs() < 25.0 && z < ground(x, y) + 4.0 {
                    Some(50) // building
                } else if ((x + 6.0).powi(2) + (y + 11.0).powi(2)).sqrt() < 2.0
                    && z > ground(x, y) + 2.5
                    && z < ground(x, y) + 5.0
                {
                    Some(70) // vegetation
                } else if z <= ground(x, y) {
                    Some(if y > 6.0 { 48 } else { 40 })
                } else {
                    None
                };
                if let Some(l) = label {
                    hit = Some((x, y, z, l));
                    break;
                }
                t += 0.05 + 0.01 * t;
            }
            if let Some((x, y, z, l)) = hit {
                let n = 0.01 * (rng.next() - 0.5);
                cloud.push(Vec3::new(x + n, y - n, z + n), rng.next());
                labels.push(l);
            }
        }
    }
    // Reflections far below the road, isolated and in a pair.
    for (x, y, z) in [(7.0, 1.0, -9.0), (12.0, -2.0, -8.0), (12.1, -2.0, -8.1)] {
        cloud.push(Vec3::new(x, y, z), 0.0);
        labels.push(1);
    }
    // Degenerate points: origin, self hits, beyond every range, non-finite.
    for (x, y, z) in [
        (0.0, 0.0, 0.0),
        (0.5, 0.2, -0.3),
        (150.0, 3.0, -1.0),
        (-400.0, 1e4, 2.0),
        (f32::NAN, 1.0, -1.7),
        (2.0, f32::INFINITY, -1.7),
        (3.0, 1.0, f32::NEG_INFINITY),
        (1e30, -1e30, 0.0),
    ] {
        cloud.push(Vec3::new(x, y, z), 0.0);
        labels.push(0);
    }
    // A shuffle, so the point order is not the scan order.
    let n = cloud.len();
    for i in (1..n).rev() {
        let j = (rng.next() * (i + 1) as f32) as usize % (i + 1);
        cloud.xyz.swap(i, j);
        cloud.intensity.swap(i, j);
        labels.swap(i, j);
    }
    cloud.label = labels;
    Scan {
        name: format!("synthetic-{seed}"),
        cloud,
        pose: Isometry3::from_parts(
            Translation3::new(-3.21, 7.65, 0.4),
            UnitQuaternion::from_euler_angles(0.0, 0.0, 0.3 * seed as f64),
        ),
    }
}

fn synthetic_scans() -> Vec<Scan> {
    vec![synthetic(1, 0.0), synthetic(2, 0.04), synthetic(3, -0.03)]
}

fn ground_param_sets() -> Vec<(&'static str, GroundParams)> {
    vec![
        ("default", GroundParams::default()),
        (
            "given-height",
            GroundParams {
                sensor_height: Some(1.0),
                ..GroundParams::default()
            },
        ),
        (
            "coarse",
            GroundParams {
                sectors: 90,
                range_bin: 1.5,
                max_range: 60.0,
                bend_confirm_cells: 0,
                lbp_rounds: 2,
                ..GroundParams::default()
            },
        ),
    ]
}

fn sensor_configs() -> Vec<(&'static str, SensorConfig)> {
    let d = SensorConfig::default();
    vec![
        ("polar-binary", d.clone()),
        (
            "polar-graded",
            SensorConfig {
                mass_model: MassModel::GRADED_DEFAULT,
                ..d.clone()
            },
        ),
        (
            "off",
            SensorConfig {
                free_space: FreeSpaceMode::Off,
                ..d.clone()
            },
        ),
        (
            "per-point",
            SensorConfig {
                free_space: FreeSpaceMode::PerPoint,
                ..d.clone()
            },
        ),
        (
            "per-point-graded",
            SensorConfig {
                free_space: FreeSpaceMode::PerPoint,
                mass_model: MassModel::GRADED_DEFAULT,
                ..d.clone()
            },
        ),
        (
            "short-few-bins-dynamic",
            SensorConfig {
                max_range: 30.0,
                min_range: 2.5,
                azimuth_bins: 500,
                moving_as_dynamic: true,
                crop_box: None,
                footprint: Some(VehicleBox {
                    length: 4.5,
                    width: 1.9,
                    center_forward: 1.0,
                    center_left: 0.1,
                }),
                height_band: HeightBand { min: 0.4, max: 2.0 },
                ..d.clone()
            },
        ),
        (
            "wide-crop-graded",
            SensorConfig {
                max_range: 120.0,
                crop_box: Some(CropBox {
                    min: [-3.0, -1.5, -3.0],
                    max: [3.0, 1.5, 1.0],
                }),
                mass_model: MassModel::Graded {
                    hit_confidence: 0.7,
                    free_confidence: 0.2,
                },
                ..d
            },
        ),
    ]
}

fn lattices() -> Vec<(&'static str, ObservationLattice)> {
    vec![
        ("0.2", ObservationLattice::new(0.2).unwrap()),
        ("0.5", ObservationLattice::new(0.5).unwrap()),
        // Fixed bounds that clip every window (hits outside the window).
        (
            "bounded-0.25",
            ObservationLattice::with_bounds(
                GridGeometry::new(-20.0, -30.0, 0.25, 240, 200).unwrap(),
            )
            .unwrap(),
        ),
    ]
}

// ---------------------------------------------------------------- digests

/// Segments every scan with one reused segmenter (buffers carried over from
/// scan to scan, as in the pipeline) into one reused output; one digest per
/// parameter set.
fn segmentation_digests(scans: &[Scan]) -> Vec<(String, u64)> {
    let mut out = Vec::new();
    for (pname, params) in ground_param_sets() {
        let mut d = Digest::new();
        let mut s = GroundSegmenter::new(params);
        let mut seg = Segmentation::default();
        for sc in scans {
            s.segment_into(&sc.cloud, &mut seg);
            seg_digest(&mut d, &seg, &s);
            // A fresh segmenter gives the same result.
            let fresh = GroundSegmenter::new(s.params().clone()).segment(&sc.cloud);
            assert_eq!(fresh, seg, "{} {pname}: fresh segmenter differs", sc.name);
        }
        out.push((format!("segment/{pname}"), d.0));
    }
    out
}

/// Projects every scan with every configuration and lattice; one digest per
/// configuration × lattice, plus the fusion of the scans as one frame.
fn observation_digests(scans: &[Scan]) -> Vec<(String, u64)> {
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let segs: Vec<Segmentation> = scans.iter().map(|s| seg.segment(&s.cloud)).collect();
    let classes = SemanticKittiClasses::default();
    let dynamic = SemanticKittiClasses {
        moving_as_dynamic: true,
    };
    let mut out = Vec::new();
    for (lname, lattice) in lattices() {
        for (cname, cfg) in sensor_configs() {
            let dyn_cls = cfg.moving_as_dynamic;
            let p = Projector::new(cfg, lattice).unwrap();
            let mut d = Digest::new();
            let mut observations = Vec::new();
            for (i, (sc, sg)) in scans.iter().zip(&segs).enumerate() {
                let mut input =
                    ScanInput::new(0.1 * i as f64, SourceId(i as u32), &sc.cloud, sg, sc.pose);
                if sc.cloud.has_labels() {
                    input = input.with_classifier(if dyn_cls { &dynamic } else { &classes });
                }
                if i % 2 == 1 {
                    input = input.with_ego_pose(sc.pose * Translation3::new(-0.8, 0.3, -1.5));
                }
                let o = p.project(&input).unwrap();
                obs_digest(&mut d, &o);
                observations.push(o);
            }
            if cname == "polar-binary" || cname == "polar-graded" {
                if let Ok(f) = fuse(0.0, &observations) {
                    grid_digest(&mut d, &f.grid);
                    d.debug(&f.extent);
                }
            }
            out.push((format!("observe/{lname}/{cname}"), d.0));
        }
    }
    out
}

fn check(what: &str, got: &[(String, u64)], want: &[(&str, u64)]) {
    let mut bad = Vec::new();
    for (name, h) in got {
        println!("    (\"{name}\", {h:#018x}),");
        match want.iter().find(|(n, _)| n == name) {
            Some((_, w)) if w == h => {}
            Some((_, w)) => bad.push(format!("{name}: {h:#018x}, pinned {w:#018x}")),
            None => bad.push(format!("{name}: not pinned")),
        }
    }
    assert_eq!(got.len(), want.len(), "{what}: digest count");
    assert!(
        bad.is_empty(),
        "{what}: outputs changed:\n{}",
        bad.join("\n")
    );
}

/// A digest of a fixed byte string, so the digest itself cannot drift.
#[test]
fn digest_is_stable() {
    let mut d = Digest::new();
    d.bytes(b"cogrid");
    d.f32(-1.7);
    let mut e = Digest::new();
    e.bytes(b"a");
    assert_eq!(e.0, 0xaf63_dc4c_8601_ec8c, "FNV-1a of \"a\"");
    // One flipped bit of one value changes the digest.
    let mut f = Digest::new();
    f.bytes(b"cogrid");
    f.f32(f32::from_bits((-1.7f32).to_bits() ^ 1));
    assert_ne!(d.0, f.0);
}

const KITTI_SEGMENT: &[(&str, u64)] = &[
    ("segment/default", 0x3f0a09329acccfbf),
    ("segment/given-height", 0x3f0a09329acccfbf),
    ("segment/coarse", 0x18b39365c255d6ae),
];
const KITTI_OBSERVE: &[(&str, u64)] = &[
    ("observe/0.2/polar-binary", 0xeb7f1bf523922f04),
    ("observe/0.2/polar-graded", 0x082e76ab6a9cbe91),
    ("observe/0.2/off", 0x643869ffff3400ff),
    ("observe/0.2/per-point", 0xda8f8d0768787332),
    ("observe/0.2/per-point-graded", 0xde32eb8355f15bb2),
    ("observe/0.2/short-few-bins-dynamic", 0x24fbaddb01482ad2),
    ("observe/0.2/wide-crop-graded", 0x0480ac9e5ea829bd),
    ("observe/0.5/polar-binary", 0xf5e99c19b953150d),
    ("observe/0.5/polar-graded", 0xc08b5c630ab97606),
    ("observe/0.5/off", 0x777fe412663d1b12),
    ("observe/0.5/per-point", 0xa717d97ff01c6503),
    ("observe/0.5/per-point-graded", 0x1e8c483ad6be48cd),
    ("observe/0.5/short-few-bins-dynamic", 0xb3ff8b0767988f99),
    ("observe/0.5/wide-crop-graded", 0xf12976708e083798),
    ("observe/bounded-0.25/polar-binary", 0x2a829dfb8757c3db),
    ("observe/bounded-0.25/polar-graded", 0x752b953c2c988906),
    ("observe/bounded-0.25/off", 0x90e6f79259898b8e),
    ("observe/bounded-0.25/per-point", 0x4e1c499733f5dbe1),
    ("observe/bounded-0.25/per-point-graded", 0x4eb921530fb1221a),
    (
        "observe/bounded-0.25/short-few-bins-dynamic",
        0xf5be60f241ee4d5b,
    ),
    ("observe/bounded-0.25/wide-crop-graded", 0x7f7901052dbf8d37),
];
const OTHER_SEGMENT: &[(&str, u64)] = &[
    ("segment/default", 0xa298b6a349600d38),
    ("segment/given-height", 0xa298b6a349600d38),
    ("segment/coarse", 0xd2a6a2158c4d9a31),
];
const OTHER_OBSERVE: &[(&str, u64)] = &[
    ("observe/0.2/polar-binary", 0x6b58a3142155b404),
    ("observe/0.2/polar-graded", 0xa10564ab2b903beb),
    ("observe/0.2/off", 0xf79ffaf2e6e43e93),
    ("observe/0.2/per-point", 0x42d877d1cd23dc61),
    ("observe/0.2/per-point-graded", 0x44b8c42eb0dfb0bd),
    ("observe/0.2/short-few-bins-dynamic", 0xfb61be5bc3f68a49),
    ("observe/0.2/wide-crop-graded", 0xa9dff5e53f2a0045),
    ("observe/0.5/polar-binary", 0x971410aa9cde3381),
    ("observe/0.5/polar-graded", 0x1426f7f2fc0c8feb),
    ("observe/0.5/off", 0x8a5ecad0fddee86c),
    ("observe/0.5/per-point", 0x511ec027b119e915),
    ("observe/0.5/per-point-graded", 0x054309b477135411),
    ("observe/0.5/short-few-bins-dynamic", 0xc8911028cd704096),
    ("observe/0.5/wide-crop-graded", 0xc6ae8797b9c82e89),
    ("observe/bounded-0.25/polar-binary", 0xef95bf6ca56a502d),
    ("observe/bounded-0.25/polar-graded", 0x0814edd34054e788),
    ("observe/bounded-0.25/off", 0x530759d82d016bfc),
    ("observe/bounded-0.25/per-point", 0x3785a4d980dd0079),
    ("observe/bounded-0.25/per-point-graded", 0x934e7d7340a574d2),
    (
        "observe/bounded-0.25/short-few-bins-dynamic",
        0xfbf88961c2878ccd,
    ),
    ("observe/bounded-0.25/wide-crop-graded", 0xa159b1be4ae880ad),
];
const SYNTH_SEGMENT: &[(&str, u64)] = &[
    ("segment/default", 0x33be625459c89e72),
    ("segment/given-height", 0x33be625459c89e72),
    ("segment/coarse", 0xa5117ca6d6578cfb),
];
const SYNTH_OBSERVE: &[(&str, u64)] = &[
    ("observe/0.2/polar-binary", 0x9c49a6a4252f530c),
    ("observe/0.2/polar-graded", 0xf35a46441d3fedc6),
    ("observe/0.2/off", 0x0881ffd5f1c0b9d5),
    ("observe/0.2/per-point", 0xf29638d22be64ac7),
    ("observe/0.2/per-point-graded", 0xfcd78d710f6e2f89),
    ("observe/0.2/short-few-bins-dynamic", 0x88fc20babcdbfa7e),
    ("observe/0.2/wide-crop-graded", 0xf85da0ef188a248f),
    ("observe/0.5/polar-binary", 0x0235234c11a39d1a),
    ("observe/0.5/polar-graded", 0xdd49e30bafe6c9e3),
    ("observe/0.5/off", 0x746ca57741efa733),
    ("observe/0.5/per-point", 0xd6f6a51713a9f839),
    ("observe/0.5/per-point-graded", 0x14b2ba4121b4d644),
    ("observe/0.5/short-few-bins-dynamic", 0xfa67e53a45529ad7),
    ("observe/0.5/wide-crop-graded", 0x70cab719ef43e628),
    ("observe/bounded-0.25/polar-binary", 0xbe9a1c15d6d26d6a),
    ("observe/bounded-0.25/polar-graded", 0x32d2ce73802b647d),
    ("observe/bounded-0.25/off", 0xbb2a4e0f393de973),
    ("observe/bounded-0.25/per-point", 0xa4bec1ac9fde29b1),
    ("observe/bounded-0.25/per-point-graded", 0x3cb5e9dfd535a3b3),
    (
        "observe/bounded-0.25/short-few-bins-dynamic",
        0x6eeffa999933c1c8,
    ),
    ("observe/bounded-0.25/wide-crop-graded", 0xcc49789677c9239a),
];

#[test]
fn kitti_segmentation_is_pinned() {
    let Some(scans) = kitti_scans() else { return };
    check("kitti", &segmentation_digests(&scans), KITTI_SEGMENT);
}

#[test]
fn kitti_observation_is_pinned() {
    let Some(scans) = kitti_scans() else { return };
    check("kitti", &observation_digests(&scans), KITTI_OBSERVE);
}

#[test]
fn other_sensors_segmentation_is_pinned() {
    let scans = other_real_scans();
    if scans.is_empty() {
        return;
    }
    check("other", &segmentation_digests(&scans), OTHER_SEGMENT);
}

#[test]
fn other_sensors_observation_is_pinned() {
    let scans = other_real_scans();
    if scans.is_empty() {
        return;
    }
    check("other", &observation_digests(&scans), OTHER_OBSERVE);
}

#[test]
fn synthetic_segmentation_is_pinned() {
    check(
        "synthetic",
        &segmentation_digests(&synthetic_scans()),
        SYNTH_SEGMENT,
    );
}

#[test]
fn synthetic_observation_is_pinned() {
    check(
        "synthetic",
        &observation_digests(&synthetic_scans()),
        SYNTH_OBSERVE,
    );
}
