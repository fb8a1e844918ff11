//! Observation grids on synthetic scans with known answers: a wall, a
//! ground-only scan, two disagreeing sources, the ego footprint, polar vs
//! per-return free space, and bad input.

use cogrid_dst_core::FocalSet;
use cogrid_grid::GridGeometry;
use cogrid_lidar::classes::SemanticKittiClasses;
use cogrid_lidar::observe::{
    fuse, observe_frame, FreeSpaceMode, MassModel, Observation, ObservationGrid,
    ObservationLattice, ObservationStats, ObserveError, Projector, ScanInput, SensorConfig,
    SourceId, VehicleBox,
};
use cogrid_lidar::{PointCloud, Segmentation};
use glam::Vec3;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use proptest::prelude::*;

const SENSOR_H: f32 = 1.73;

fn pose(x: f64, y: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, 0.0),
        UnitQuaternion::from_euler_angles(0.0, 0.0, yaw),
    )
}

/// A scan builder: points with ground flags and a flat ground at −1.73 m.
#[derive(Default)]
struct Scan {
    cloud: PointCloud,
    seg: Segmentation,
}

impl Scan {
    fn add(&mut self, p: Vec3, ground: bool, label: u16) {
        self.cloud.push(p, 0.0);
        self.cloud.label.push(label);
        self.seg.ground.push(ground);
        self.seg.ground_z.push(-SENSOR_H);
    }
    /// The scan at time 0 from source `id`, sensor at `at`.
    fn input(&self, id: u32, at: Isometry3<f64>) -> ScanInput<'_> {
        ScanInput::new(0.0, SourceId(id), &self.cloud, &self.seg, at)
    }
    /// Ground returns on rays at azimuths `az` (deg) from `r0` to `r1` m.
    fn ground_fan(&mut self, az: impl Iterator<Item = f32>, r0: f32, r1: f32) {
        for a in az {
            let (s, c) = a.to_radians().sin_cos();
            let mut r = r0;
            while r <= r1 {
                self.add(Vec3::new(r * c, r * s, -SENSOR_H), true, 40);
                r += 0.5;
            }
        }
    }
    /// A wall at sensor-frame x = `x`, y ∈ [y0, y1], heights 0.25..3.5 m above ground.
    fn wall(&mut self, x: f32, y0: f32, y1: f32, label: u16) {
        let mut y = y0;
        while y <= y1 {
            let mut hgt = 0.25;
            while hgt <= 3.5 {
                self.add(Vec3::new(x, y, -SENSOR_H + hgt), false, label);
                hgt += 0.25;
            }
            y += 0.05;
        }
    }
}

fn degs(a: f32, b: f32, step: f32) -> impl Iterator<Item = f32> {
    let n = ((b - a) / step).round() as usize;
    (0..=n).map(move |i| a + i as f32 * step)
}

fn projector(cfg: SensorConfig, r: f64) -> Projector {
    Projector::new(cfg, ObservationLattice::new(r).unwrap()).unwrap()
}

fn no_ego() -> SensorConfig {
    SensorConfig {
        footprint: None,
        ..SensorConfig::default()
    }
}

fn at(obs: &ObservationGrid, x: f64, y: f64) -> FocalSet {
    obs.mass_at(x, y).as_categorical().expect("binary")
}

#[test]
fn wall_at_known_range_free_before_occupied_at_unknown_behind() {
    // Sensor at ENU (100.3, -50.1) facing north (yaw 90°): sensor +x is ENU +y.
    let mut s = Scan::default();
    s.ground_fan(degs(-25.0, 25.0, 0.25), 3.0, 9.5);
    s.wall(10.0, -3.0, 3.0, 50); // building
    let (sx, sy) = (100.3, -50.1);
    let p = projector(no_ego(), 0.2);
    let classes = SemanticKittiClasses::default();
    for with_classes in [false, true] {
        let mut input = ScanInput::new(
            1.0,
            SourceId(3),
            &s.cloud,
            &s.seg,
            pose(sx, sy, 90f64.to_radians()),
        );
        if with_classes {
            input = input.with_classifier(&classes);
        }
        let obs = p.project(&input).unwrap();
        let g = &obs.grid;
        let hit = if with_classes {
            FocalSet::I
        } else {
            FocalSet::O
        };
        for dx in [-2.0, -0.5, 0.0, 0.7, 2.0] {
            let x = sx + dx;
            // Free from where the ±25° fan covers this lateral offset to just before the wall.
            let mut d = (dx.abs() / 25f64.to_radians().tan() + 0.5).max(1.5);
            while d < 9.7 {
                assert_eq!(at(g, x, sy + d), FocalSet::F, "free at dx {dx}, range {d}");
                d += 0.1;
            }
            assert_eq!(at(g, x, sy + 10.0 + 0.01), hit, "wall at dx {dx}");
            // Behind the wall: unknown, up to the reach and beyond.
            let mut d = 10.3;
            while d < 85.0 {
                assert_eq!(
                    at(g, x, sy + d),
                    FocalSet::THETA,
                    "unknown behind at dx {dx}, range {d}"
                );
                d += 0.3;
            }
        }
        // Wall points above 2.5 m (the band) count for nothing; none are cropped.
        assert!(obs.stats.above_band > 0 && obs.stats.obstacle > 0);
        assert_eq!(obs.stats.cropped, 0);
        // The extent is the touched box: it ends at the wall row, not at the reach.
        assert!(obs.extent.max_y <= sy + 10.0 + 0.2 + 1e-9 && obs.extent.max_y > sy + 10.0);
        ObservationLattice::new(0.2)
            .unwrap()
            .check(g.geometry())
            .unwrap();
    }
}

#[test]
fn ground_only_scan_is_free_and_never_occupied() {
    let mut s = Scan::default();
    s.ground_fan(degs(0.0, 359.9, 0.1), 2.0, 30.0);
    for mode in [
        FreeSpaceMode::Polar,
        FreeSpaceMode::PerPoint,
        FreeSpaceMode::Off,
    ] {
        let cfg = SensorConfig {
            free_space: mode,
            ..no_ego()
        };
        let obs = projector(cfg, 0.25)
            .project(&s.input(0, pose(5.0, 7.0, 0.3)))
            .unwrap();
        let g = obs.grid.as_categorical().unwrap();
        assert!(g
            .cells()
            .iter()
            .all(|&c| c == FocalSet::F || c == FocalSet::THETA));
        // Inside the ring 3 m..29 m, everything is free (with rays or from the dense returns).
        let geo = g.geometry();
        let (mut inside, mut free) = (0, 0);
        for row in 0..geo.height {
            for col in 0..geo.width {
                let (x, y) = geo.cell_center(col, row);
                let d = ((x - 5.0).powi(2) + (y - 7.0).powi(2)).sqrt();
                if (3.0..29.0).contains(&d) {
                    inside += 1;
                    free += (g[(col, row)] == FocalSet::F) as usize;
                }
                if d > 30.6 {
                    assert_eq!(g[(col, row)], FocalSet::THETA);
                }
            }
        }
        let frac = free as f64 / inside as f64;
        if mode == FreeSpaceMode::Off {
            assert!(
                frac < 0.9,
                "without rays, gaps between returns stay unknown ({frac})"
            );
        } else {
            assert!(frac > 0.999, "{mode:?}: free fraction {frac}");
        }
        assert!(obs.extent.max_x <= 5.0 + 30.0 + 0.25 + 1e-9);
    }
}

#[test]
fn two_sources_disagree_conflict_where_they_overlap() {
    // Source 0 at the origin sees a wall 10 m east; source 1 at (20, 0) facing
    // west sees only ground up to 14 m ahead, i.e. ENU x from 18 down to 6.
    let mut a = Scan::default();
    a.ground_fan(degs(-20.0, 20.0, 0.25), 3.0, 9.5);
    a.wall(10.0, -2.0, 2.0, 0);
    let mut b = Scan::default();
    b.ground_fan(degs(-20.0, 20.0, 0.25), 2.0, 14.0);
    let cfg = SensorConfig::roadside();
    let (pa, pb) = (projector(cfg.clone(), 0.2), projector(cfg, 0.2));
    let ia = a.input(0, pose(0.0, 0.0, 0.0));
    let ib = ScanInput::new(
        0.01,
        SourceId(1),
        &b.cloud,
        &b.seg,
        pose(20.0, 0.0, std::f64::consts::PI),
    );
    let (obs, fused) = observe_frame(0.0, &[(&pa, ia), (&pb, ib)]).unwrap();
    assert_eq!(fused.sources, vec![SourceId(0), SourceId(1)]);
    let g = &fused.grid;
    for y in [-1.5, -0.3, 0.0, 0.9, 1.5] {
        assert_eq!(at(&obs[0].grid, 10.05, y), FocalSet::O);
        assert_eq!(at(&obs[1].grid, 10.05, y), FocalSet::F);
        assert_eq!(
            at(g, 10.05, y),
            FocalSet::EMPTY,
            "conflict at the wall, y {y}"
        );
        assert_eq!(at(g, 8.0, y), FocalSet::F, "both free");
        assert_eq!(at(g, 5.0, y), FocalSet::F, "only source 0");
        assert_eq!(
            at(g, 14.0, y),
            FocalSet::F,
            "only source 1 (behind the wall for 0)"
        );
    }
    // The fused window is the union of both windows.
    let u = obs[0].extent.union(&obs[1].extent);
    assert_eq!(fused.extent, u);
    // Dense fusion keeps the same conflict as a mass on ∅.
    let dense = ObservationGrid::Dense(obs[1].grid.to_dense());
    let mut obs_d = obs.clone();
    obs_d[1].grid = dense;
    let fd = fuse(0.0, &obs_d).unwrap();
    assert!((fd.grid.mass_at(10.05, 0.0).conflict() - 1.0).abs() < 1e-6);
    assert_eq!(
        fd.grid.mass_at(8.0, 0.0).as_categorical(),
        Some(FocalSet::F)
    );
}

#[test]
fn ego_footprint_at_known_pose_and_heading() {
    let (ex, ey, yaw) = (5.0f64, 3.0f64, 30f64.to_radians());
    let vbox = VehicleBox {
        length: 4.0,
        width: 2.0,
        center_forward: 0.5,
        center_left: 0.0,
    };
    let cfg = SensorConfig {
        footprint: Some(vbox),
        ..SensorConfig::default()
    };
    // A body return (inside the crop box) and a ground return 10 m ahead.
    let mut s = Scan::default();
    s.add(Vec3::new(1.0, 0.3, -0.5), false, 0);
    s.add(Vec3::new(10.0, 0.0, -SENSOR_H), true, 40);
    let sensor = pose(ex + 0.3, ey, yaw);
    let input = s.input(7, sensor).with_ego_pose(pose(ex, ey, yaw));
    let obs = projector(cfg, 0.1).project(&input).unwrap();
    assert_eq!(obs.stats.cropped, 1, "the body return is cropped");
    let g = obs.grid.as_categorical().unwrap();
    let geo = g.geometry();
    let (s_, c_) = yaw.sin_cos();
    let (mut d_cells, mut checked) = (0, 0);
    for row in 0..geo.height {
        for col in 0..geo.width {
            let (x, y) = geo.cell_center(col, row);
            let (dx, dy) = (x - ex, y - ey);
            let u = c_ * dx + s_ * dy - 0.5;
            let v = -s_ * dx + c_ * dy;
            let inside = u.abs() <= 2.0 && v.abs() <= 1.0;
            // Cells clearly inside/outside (one half-diagonal from the edges).
            let margin = 0.0;
            if inside {
                assert_eq!(
                    g[(col, row)],
                    FocalSet::D,
                    "cell centre ({x:.2}, {y:.2}) in the box"
                );
                d_cells += 1;
            } else if u.abs() > 2.0 + margin || v.abs() > 1.0 + margin {
                assert_ne!(
                    g[(col, row)],
                    FocalSet::D,
                    "cell centre ({x:.2}, {y:.2}) outside the box"
                );
            }
            checked += 1;
        }
    }
    assert!(checked > 0);
    // 8 m² at 0.01 m² per cell.
    assert!(
        (d_cells as f64 - 800.0).abs() < 40.0,
        "{d_cells} footprint cells"
    );
    // Corners in the box's own frame, mapped to ENU, land in D cells.
    for (u, v) in [(2.4, 0.9), (-1.4, -0.9), (2.4, -0.9), (-1.4, 0.9)] {
        let (x, y) = (ex + c_ * u - s_ * v, ey + s_ * u + c_ * v);
        assert_eq!(at(&obs.grid, x, y), FocalSet::D, "box point ({u}, {v})");
    }
    // Roadside: no footprint at all.
    let obs = projector(SensorConfig::roadside(), 0.1)
        .project(&input)
        .unwrap();
    assert!(obs
        .grid
        .as_categorical()
        .unwrap()
        .cells()
        .iter()
        .all(|&c| c != FocalSet::D));
}

#[test]
fn zero_points_give_a_documented_empty_grid() {
    let s = Scan::default();
    let input = s.input(0, pose(3.0, 4.0, 0.0));
    let obs = projector(SensorConfig::roadside(), 0.2)
        .project(&input)
        .unwrap();
    assert!(obs.is_empty());
    assert_eq!(obs.grid.geometry().len(), 0);
    assert_eq!(obs.stats, ObservationStats::default());
    // With a footprint, only the footprint.
    let obs = projector(SensorConfig::default(), 0.2)
        .project(&input)
        .unwrap();
    assert!(!obs.is_empty());
    let g = obs.grid.as_categorical().unwrap();
    assert!(g
        .cells()
        .iter()
        .all(|&c| c == FocalSet::D || c == FocalSet::THETA));
    // Empty observations fuse to an empty grid, not a panic.
    let e = projector(SensorConfig::roadside(), 0.2)
        .project(&input)
        .unwrap();
    let f = fuse(0.0, &[e.clone(), e]).unwrap();
    assert!(f.grid.geometry().is_empty());
}

#[test]
fn bad_input_is_a_typed_error_never_a_panic() {
    let mut s = Scan::default();
    s.ground_fan(degs(0.0, 10.0, 1.0), 2.0, 5.0);
    let p = projector(no_ego(), 0.2);
    let mut bad = pose(0.0, 0.0, 0.0);
    bad.translation.x = f64::NAN;
    let r = p.project(&s.input(1, bad));
    assert!(
        matches!(
            r,
            Err(ObserveError::NonFinitePose {
                which: "sensor",
                source_id: 1,
                ..
            })
        ),
        "{r:?}"
    );
    let mut bad_rot = pose(0.0, 0.0, 0.0);
    bad_rot.rotation =
        UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    assert!(p.project(&s.input(1, bad_rot)).is_err());
    let r = p.project(&s.input(1, pose(0.0, 0.0, 0.0)).with_ego_pose(bad));
    assert!(matches!(
        r,
        Err(ObserveError::NonFinitePose { which: "ego", .. })
    ));
    let r = p.project(&ScanInput::new(
        f64::NAN,
        SourceId(1),
        &s.cloud,
        &s.seg,
        pose(0.0, 0.0, 0.0),
    ));
    assert!(matches!(r, Err(ObserveError::NonFiniteTime { .. })));
    // Segmentation of the wrong length.
    let mut short = s.seg.clone();
    short.ground.pop();
    let r = p.project(&ScanInput::new(
        0.0,
        SourceId(1),
        &s.cloud,
        &short,
        pose(0.0, 0.0, 0.0),
    ));
    assert!(matches!(
        r,
        Err(ObserveError::LengthMismatch {
            what: "segmentation.ground",
            ..
        })
    ));
    // Non-finite points are skipped and counted.
    let mut nan = Scan::default();
    nan.add(Vec3::new(f32::NAN, 0.0, 0.0), false, 0);
    nan.add(Vec3::new(5.0, 0.0, -SENSOR_H), true, 40);
    nan.seg.ground_z[0] = f32::NAN;
    let obs = p.project(&nan.input(1, pose(0.0, 0.0, 0.0))).unwrap();
    assert_eq!((obs.stats.non_finite, obs.stats.ground), (1, 1));
    // Lattice mismatch: different resolutions or an origin off the lattice.
    let o1 = p.project(&s.input(1, pose(0.0, 0.0, 0.0))).unwrap();
    let o2 = projector(no_ego(), 0.25)
        .project(&s.input(2, pose(0.0, 0.0, 0.0)))
        .unwrap();
    assert!(matches!(
        fuse(0.0, &[o1.clone(), o2]),
        Err(ObserveError::LatticeMismatch(_))
    ));
    let mut shifted = o1.clone();
    if let ObservationGrid::Categorical(g) = &o1.grid {
        let mut geo = *g.geometry();
        geo.origin_x += 0.05;
        shifted.grid = ObservationGrid::Categorical(
            cogrid_grid::CategoricalGrid::from_vec(geo, g.cells().to_vec()).unwrap(),
        );
    }
    assert!(matches!(
        fuse(0.0, &[o1, shifted]),
        Err(ObserveError::LatticeMismatch(_))
    ));
    assert!(fuse(0.0, &[]).is_err());
    let off = GridGeometry::new(0.1, 0.0, 0.2, 10, 10).unwrap();
    assert!(matches!(
        ObservationLattice::with_bounds(off),
        Err(ObserveError::LatticeMismatch(_))
    ));
    // Bad configuration.
    let bad_cfg = SensorConfig {
        min_range: 100.0,
        ..SensorConfig::default()
    };
    assert!(matches!(
        Projector::new(bad_cfg, ObservationLattice::new(0.2).unwrap()),
        Err(ObserveError::BadConfig(_))
    ));
    let bad_cfg = SensorConfig {
        mass_model: MassModel::Graded {
            hit_confidence: 1.5,
            free_confidence: 0.1,
        },
        ..SensorConfig::default()
    };
    assert!(Projector::new(bad_cfg, ObservationLattice::new(0.2).unwrap()).is_err());
}

#[test]
fn fixed_map_bounds_clip_the_window() {
    let mut s = Scan::default();
    s.ground_fan(degs(-10.0, 10.0, 0.5), 2.0, 20.0);
    let map = GridGeometry::new(-5.0, -5.0, 0.5, 20, 20).unwrap(); // x, y ∈ [-5, 5)
    let p = Projector::new(no_ego(), ObservationLattice::with_bounds(map).unwrap()).unwrap();
    let obs = p.project(&s.input(0, pose(0.0, 0.0, 0.0))).unwrap();
    assert!(obs.extent.max_x <= 5.0 && obs.extent.min_x >= -5.0);
    assert!(obs.stats.outside_window > 0);
    assert_eq!(at(&obs.grid, 4.9, 0.1), FocalSet::F);
    // A sensor far outside the bounds: an empty observation.
    let far = p.project(&s.input(0, pose(500.0, 0.0, 0.0))).unwrap();
    assert!(far.is_empty());
}

#[test]
fn graded_masses_follow_the_documented_formula() {
    let mut s = Scan::default();
    // Three wall returns in one cell, ground returns before it.
    for z in [0.5f32, 1.0, 1.5] {
        s.add(Vec3::new(10.05, 0.05, -SENSOR_H + z), false, 0);
    }
    s.add(Vec3::new(6.05, 0.05, -SENSOR_H), true, 40);
    s.add(Vec3::new(6.07, 0.07, -SENSOR_H), true, 40);
    let cfg = SensorConfig {
        mass_model: MassModel::Graded {
            hit_confidence: 0.6,
            free_confidence: 0.3,
        },
        free_space: FreeSpaceMode::Off,
        ..SensorConfig::roadside()
    };
    let obs = projector(cfg, 0.5)
        .project(&s.input(0, pose(0.0, 0.0, 0.0)))
        .unwrap();
    let m = obs.grid.mass_at(10.05, 0.05);
    assert!((m.get(FocalSet::O) - (1.0 - 0.4f32.powi(3))).abs() < 1e-6);
    let m = obs.grid.mass_at(6.05, 0.05);
    assert!((m.get(FocalSet::F) - (1.0 - 0.7f32.powi(2))).abs() < 1e-6);
    assert!((m.get(FocalSet::THETA) - 0.49).abs() < 1e-6);
}

#[test]
fn config_round_trips_through_toml() {
    let cfg = SensorConfig {
        mass_model: MassModel::GRADED_DEFAULT,
        free_space: FreeSpaceMode::PerPoint,
        ..SensorConfig::default()
    };
    let text = toml::to_string(&cfg).unwrap();
    let back: SensorConfig = toml::from_str(&text).unwrap();
    assert_eq!(back, cfg);
    let partial: SensorConfig =
        toml::from_str("max_range = 40.0\n[mass_model]\nkind = \"binary\"\n").unwrap();
    assert_eq!(partial.max_range, 40.0);
    assert_eq!(partial.height_band, SensorConfig::default().height_band);
    assert!(
        toml::from_str::<SensorConfig>("max_rnage = 40.0").is_err(),
        "unknown fields are errors"
    );
}

/// Occupied cells (non-empty subsets of O) and free cells of a binary grid, as ENU cell indices.
type Cells = Vec<(i64, i64)>;

fn cell_sets(o: &Observation) -> (Cells, Cells) {
    let g = o.grid.as_categorical().unwrap();
    let geo = g.geometry();
    let (c0, r0) = (
        (geo.origin_x / geo.resolution).round() as i64,
        (geo.origin_y / geo.resolution).round() as i64,
    );
    let (mut occ, mut free) = (Vec::new(), Vec::new());
    for row in 0..geo.height {
        for col in 0..geo.width {
            let c = g[(col, row)];
            let key = (c0 + col as i64, r0 + row as i64);
            if c == FocalSet::F {
                free.push(key);
            } else if !c.is_empty() && c.is_subset_of(FocalSet::O) {
                occ.push(key);
            }
        }
    }
    (occ, free)
}

fn polar_and_reference(s: &Scan, p: Isometry3<f64>, bins: u32) -> (Observation, Observation) {
    let base = SensorConfig {
        azimuth_bins: bins,
        ..no_ego()
    };
    let polar = projector(base.clone(), 0.25);
    let reference = projector(
        SensorConfig {
            free_space: FreeSpaceMode::PerPoint,
            ..base
        },
        0.25,
    );
    let i = s.input(0, p);
    (polar.project(&i).unwrap(), reference.project(&i).unwrap())
}

#[test]
fn polar_free_space_stops_at_the_first_obstacle_of_its_azimuth() {
    // A low obstacle (a car, 0.3–1.4 m above ground) at 8 m and ground returns
    // beyond it, on the same azimuths (seen over its roof): the polar method
    // traces free space up to the obstacle only; the ground returns behind it
    // still mark their own cells free; the per-return reference marks the
    // cells right behind the obstacle free along the rays over it.
    let mut s = Scan::default();
    s.ground_fan(degs(-10.0, 10.0, 0.25), 3.0, 7.5);
    for a in degs(-10.0, 10.0, 0.25) {
        let (sn, c) = a.to_radians().sin_cos();
        for hgt in [0.3, 0.8, 1.4] {
            s.add(Vec3::new(8.0 * c, 8.0 * sn, -SENSOR_H + hgt), false, 0);
        }
        s.add(Vec3::new(30.0 * c, 30.0 * sn, -SENSOR_H), true, 40);
    }
    let (polar, reference) = polar_and_reference(&s, pose(0.0, 0.0, 0.0), 1440);
    let g = &polar.grid;
    for d in [4.0, 6.0, 7.5] {
        assert_eq!(
            at(g, d, 0.1),
            FocalSet::F,
            "free before the obstacle at {d} m"
        );
    }
    assert_eq!(at(g, 8.0 + 0.05, 0.1), FocalSet::O, "the obstacle");
    for d in [9.0, 12.0, 20.0, 29.0] {
        assert_eq!(at(g, d, 0.1), FocalSet::THETA, "unknown behind it at {d} m");
        assert_eq!(
            at(&reference.grid, d, 0.1),
            FocalSet::F,
            "reference: free over it at {d} m"
        );
    }
    assert_eq!(
        at(g, 30.0 + 0.05, 0.1),
        FocalSet::F,
        "the ground return behind it"
    );
}

#[test]
fn polar_equals_reference_with_one_return_per_bin() {
    // One return per azimuth bin, at the bin centre, mixed kinds and ranges.
    let bins = 720u32;
    let mut s = Scan::default();
    for b in 0..bins {
        let a = -std::f32::consts::PI + (b as f32 + 0.5) * 2.0 * std::f32::consts::PI / bins as f32;
        let r = 3.0 + (b % 37) as f32 * 0.9;
        let (sa, ca) = a.sin_cos();
        match b % 3 {
            0 => s.add(Vec3::new(r * ca, r * sa, -SENSOR_H), true, 40),
            1 => s.add(Vec3::new(r * ca, r * sa, -SENSOR_H + 1.0), false, 0),
            _ => s.add(Vec3::new(r * ca, r * sa, -SENSOR_H + 0.1), false, 0),
        }
    }
    let (polar, reference) = polar_and_reference(&s, pose(1.1, -2.3, 0.0), bins);
    assert_eq!(polar.grid, reference.grid);
    assert_eq!(polar.stats.rays, reference.stats.rays);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// On random scans the polar free set is a subset of the reference's and
    /// the hits are identical (the polar method traces some reference rays).
    #[test]
    fn polar_is_a_subset_of_the_reference(
        pts in proptest::collection::vec((0.0f32..std::f32::consts::TAU, 1.5f32..40.0, 0u8..4), 1..400),
        bins in 16u32..2000, yaw in -3.2f64..3.2,
    ) {
        let mut s = Scan::default();
        for &(a, r, k) in &pts {
            let (sa, ca) = a.sin_cos();
            let z = match k { 0 => 0.0, 1 => 0.1, 2 => 1.0, _ => 4.0 };
            s.add(Vec3::new(r * ca, r * sa, -SENSOR_H + z), k == 0, 0);
        }
        let (polar, reference) = polar_and_reference(&s, pose(0.3, 0.7, yaw), bins);
        let (po, pf) = cell_sets(&polar);
        let (ro, rf) = cell_sets(&reference);
        prop_assert_eq!(po, ro);
        let rf: std::collections::HashSet<_> = rf.into_iter().collect();
        prop_assert!(pf.iter().all(|c| rf.contains(c)));
    }
}

fn random_obs(
    id: u32,
    col0: i64,
    row0: i64,
    w: usize,
    h: usize,
    sets: &[u8],
    dense: bool,
) -> Observation {
    let geo = GridGeometry::new(col0 as f64 * 0.5, row0 as f64 * 0.5, 0.5, w, h).unwrap();
    let cells: Vec<FocalSet> = (0..w * h)
        .map(|i| FocalSet::from_bits_retain(sets[i % sets.len()] & 15))
        .collect();
    let cat = cogrid_grid::CategoricalGrid::from_vec(geo, cells).unwrap();
    let grid = if dense {
        ObservationGrid::Dense(ObservationGrid::Categorical(cat).to_dense())
    } else {
        ObservationGrid::Categorical(cat)
    };
    Observation {
        time: 0.0,
        source: SourceId(id),
        extent: geo.extent(),
        grid,
        stats: ObservationStats::default(),
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Fusing on the union window equals folding the conjunctive rule cell by
    /// cell over every source's mass at that point (vacuous where unobserved).
    #[test]
    fn fusion_equals_the_per_cell_rule(
        grids in proptest::collection::vec(
            (-40i64..40, -40i64..40, 1usize..60, 1usize..60, proptest::collection::vec(0u8..16, 1..50)),
            1..5),
        dense_at in 0usize..6,
    ) {
        use cogrid_dst_core::rules::{Conjunctive, Rule};
        let obs: Vec<_> = grids.iter().enumerate()
            .map(|(i, (c, r, w, h, s))| random_obs(i as u32, *c, *r, *w, *h, s, i == dense_at))
            .collect();
        let f = fuse(0.0, &obs).unwrap();
        prop_assert_eq!(f.grid.as_dense().is_some(), dense_at < obs.len());
        let geo = *f.grid.geometry();
        for row in 0..geo.height {
            for col in 0..geo.width {
                let (x, y) = geo.cell_center(col, row);
                let mut m = cogrid_dst_core::Mass::vacuous();
                for o in &obs {
                    m = Conjunctive.combine(&m, &o.grid.mass_at(x, y)).unwrap();
                }
                prop_assert_eq!(f.grid.mass(col, row).unwrap(), m, "cell ({}, {})", col, row);
            }
        }
    }
}

#[test]
fn frames_of_three_sources_fuse_per_tick() {
    use cogrid_lidar::observe::{group_frames, FrameClock, ScanStamp};
    // Three roadside units at 10 Hz with clock jitter; one scan 45 ms late.
    let mut s = Scan::default();
    s.ground_fan(degs(-10.0, 10.0, 1.0), 2.0, 6.0);
    let p = projector(SensorConfig::roadside(), 0.5);
    let times = [
        [0.000, 0.101, 0.199],
        [0.004, 0.098, 0.203],
        [0.009, 0.145, 0.207],
    ];
    let mut stamps = Vec::new();
    for (src, ts) in times.iter().enumerate() {
        for &t in ts {
            stamps.push(ScanStamp {
                source: SourceId(src as u32),
                time: t,
            });
        }
    }
    let clock = FrameClock {
        period: 0.1,
        tolerance: 0.02,
        start: Some(0.0),
    };
    let framing = group_frames(&stamps, &clock).unwrap();
    assert_eq!(framing.frames.len(), 3);
    assert_eq!(
        framing.unassigned.len(),
        1,
        "the late scan is reported, not dropped"
    );
    assert_eq!(stamps[framing.unassigned[0].index].time, 0.145);
    for frame in &framing.frames {
        let jobs: Vec<_> = frame
            .members
            .iter()
            .map(|&i| {
                let st = stamps[i];
                let x = 10.0 * st.source.0 as f64;
                (
                    &p,
                    ScanInput::new(st.time, st.source, &s.cloud, &s.seg, pose(x, 0.0, 0.0)),
                )
            })
            .collect();
        let (obs, fused) = observe_frame(frame.time, &jobs).unwrap();
        assert_eq!(fused.sources.len(), frame.members.len());
        assert_eq!(obs.len(), frame.members.len());
        assert!((fused.time - frame.tick as f64 * 0.1).abs() < 1e-12);
        // Each source's free fan shows up in the fused grid.
        for o in &obs {
            let x = 10.0 * o.source.0 as f64 + 4.0;
            assert_eq!(at(&fused.grid, x, 0.1), FocalSet::F);
        }
    }
}

#[test]
fn recorded_vehicle_body_gives_footprint_and_crop_box() {
    use cogrid_lidar::formats::recording::VehicleBody;
    // Sensor 0.5 m ahead of the body centre, 1.8 m up; body 4 m × 2 m × 1.6 m.
    let body = VehicleBody {
        length: 4.0,
        width: 2.0,
        height: 1.6,
        mount: [0.5, 0.0, 1.8],
    };
    let cfg = SensorConfig::for_vehicle(&body);
    let crop = cfg.crop_box.unwrap();
    assert!(crop.contains(-2.4, 0.0, -1.0), "rear bumper, sensor frame");
    assert!(
        !crop.contains(2.0, 0.0, -1.0),
        "beyond the front (front at x = 1.5 + margin)"
    );
    // Footprint at the sensor pose: the body centre is 0.5 m behind the sensor.
    let s = Scan::default();
    let input = s.input(0, pose(10.0, 20.0, 90f64.to_radians()));
    let obs = projector(cfg, 0.1).project(&input).unwrap();
    // Heading north: the body spans y ∈ [20 − 0.5 − 2, 20 − 0.5 + 2], x ∈ [9, 11].
    assert_eq!(at(&obs.grid, 10.0, 17.55), FocalSet::D);
    assert_eq!(at(&obs.grid, 10.0, 21.45), FocalSet::D);
    assert_eq!(at(&obs.grid, 10.0, 21.65), FocalSet::THETA);
    assert_eq!(at(&obs.grid, 10.95, 19.0), FocalSet::D);
    assert_eq!(at(&obs.grid, 11.15, 19.0), FocalSet::THETA);
}

#[test]
fn sources_absurdly_far_apart_are_an_error_not_an_allocation() {
    let mut s = Scan::default();
    s.ground_fan(degs(0.0, 5.0, 1.0), 2.0, 4.0);
    let p = projector(SensorConfig::roadside(), 0.1);
    let a = p.project(&s.input(0, pose(0.0, 0.0, 0.0))).unwrap();
    let b = p.project(&s.input(1, pose(1e7, 1e7, 0.0))).unwrap();
    assert!(matches!(
        fuse(0.0, &[a, b]),
        Err(ObserveError::BadConfig(_))
    ));
}
