//! Observation grids from real KITTI scans (odometry sequence 00, scans 0–5,
//! HDL-64E) with `poses_velodyne.txt`: sanity of each grid, agreement of
//! consecutive frames on static structure, and the polar free-space method
//! against the per-return reference.
//!
//! Segmentation: the crate's ground segmenter with its default parameters
//! (the projector does not care which segmenter produced the
//! [`Segmentation`]). On scans 0–2 the SemanticKITTI labels give the classes.

use std::collections::HashSet;
use std::path::PathBuf;

use cogrid_dst_core::FocalSet;
use cogrid_lidar::classes::SemanticKittiClasses;
use cogrid_lidar::formats::{kitti, poses, times};
use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_lidar::observe::{
    FreeSpaceMode, Observation, ObservationLattice, Projector, ScanInput, SensorConfig, SourceId,
};
use cogrid_lidar::{PointCloud, Segmentation};

fn data_dir() -> Option<PathBuf> {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/kitti-odom-00-first6"
    ));
    if d.join("velodyne/000000.bin").exists() {
        Some(d)
    } else {
        println!("SKIP: KITTI extract not found at {}", d.display());
        None
    }
}

struct Kitti {
    clouds: Vec<PointCloud>,
    segs: Vec<Segmentation>,
    poses: Vec<nalgebra::Isometry3<f64>>,
    times: Vec<f64>,
}

fn load() -> Option<Kitti> {
    let d = data_dir()?;
    let poses = poses::read_poses(d.join("poses_velodyne.txt")).unwrap();
    let times = times::read_times(d.join("times.txt")).unwrap();
    let mut clouds = Vec::new();
    for i in 0..6 {
        let (mut c, report) = kitti::read_bin(d.join(format!("velodyne/{i:06}.bin"))).unwrap();
        assert_eq!(report.non_finite_dropped, 0);
        let lp = d.join(format!("labels/{i:06}.label"));
        if lp.exists() {
            let (class, inst) = kitti::read_labels(lp).unwrap();
            assert_eq!(class.len(), c.len());
            c.label = class;
            c.instance = inst;
        }
        clouds.push(c);
    }
    let mut segmenter = GroundSegmenter::new(GroundParams::default());
    let segs = clouds.iter().map(|c| segmenter.segment(c)).collect();
    Some(Kitti {
        clouds,
        segs,
        poses,
        times,
    })
}

fn project(
    k: &Kitti,
    i: usize,
    cfg: SensorConfig,
    classes: Option<&SemanticKittiClasses>,
) -> Observation {
    let p = Projector::new(cfg, ObservationLattice::new(0.2).unwrap()).unwrap();
    let mut input = ScanInput::new(
        k.times[i],
        SourceId(0),
        &k.clouds[i],
        &k.segs[i],
        k.poses[i],
    );
    if let (Some(c), true) = (classes, k.clouds[i].has_labels()) {
        input = input.with_classifier(c);
    }
    p.project(&input).unwrap()
}

/// Lattice cells (global indices) of a binary grid matching `pred`, within
/// `radius` m of `centre`.
fn cells_where(
    o: &Observation,
    centre: (f64, f64),
    radius: f64,
    pred: impl Fn(FocalSet) -> bool,
) -> HashSet<(i64, i64)> {
    let g = o.grid.as_categorical().unwrap();
    let geo = g.geometry();
    let (c0, r0) = (
        (geo.origin_x / geo.resolution).round() as i64,
        (geo.origin_y / geo.resolution).round() as i64,
    );
    let mut out = HashSet::new();
    for row in 0..geo.height {
        for col in 0..geo.width {
            let (x, y) = geo.cell_center(col, row);
            if (x - centre.0).hypot(y - centre.1) <= radius && pred(g[(col, row)]) {
                out.insert((c0 + col as i64, r0 + row as i64));
            }
        }
    }
    out
}

/// Static structure: occupied cells other than pure D (the ego footprint, moving objects).
fn occupied(s: FocalSet) -> bool {
    !s.is_empty() && s.is_subset_of(FocalSet::O) && s != FocalSet::D
}

#[test]
fn kitti_scans_become_sane_observation_grids() {
    let Some(k) = load() else { return };
    let classes = SemanticKittiClasses {
        moving_as_dynamic: true,
    };
    let cfg = SensorConfig {
        moving_as_dynamic: true,
        ..SensorConfig::default()
    };
    let lattice = ObservationLattice::new(0.2).unwrap();
    for i in 0..6 {
        let o = project(&k, i, cfg.clone(), Some(&classes));
        lattice.check(o.grid.geometry()).unwrap();
        let (sx, sy) = (k.poses[i].translation.x, k.poses[i].translation.y);
        let e = o.extent;
        assert!(
            e.min_x >= sx - 80.2
                && e.max_x <= sx + 80.2
                && e.min_y >= sy - 80.2
                && e.max_y <= sy + 80.2
        );
        let s = &o.stats;
        let kept = s.non_finite
            + s.cropped
            + s.above_band
            + s.below_band
            + s.ground
            + s.obstacle
            + s.beyond_range;
        assert_eq!(kept, s.points, "every point accounted for: {s:?}");
        let g = o.grid.as_categorical().unwrap();
        let count = |f: &dyn Fn(FocalSet) -> bool| g.cells().iter().filter(|&&c| f(c)).count();
        let (free, occ, d, i_cells, m_cells) = (
            count(&|c| c == FocalSet::F),
            count(&|c| occupied(c)),
            count(&|c| c == FocalSet::D),
            count(&|c| c == FocalSet::I),
            count(&|c| c == FocalSet::M),
        );
        println!(
            "scan {i}: {}×{} cells, F {free}, occupied {occ} (I {i_cells}, M {m_cells}), D {d}, rays {}, stats {s:?}",
            g.width(),
            g.height(),
            s.rays
        );
        // Free space stops at each azimuth's first obstacle: 49 971–54 734
        // free cells on scans 0–5 (97 511 with rays over obstacles).
        assert!(free > 40_000, "free cells {free}");
        assert!(occ > 3_000, "occupied cells {occ}");
        // The ego footprint (4.8 m × 1.9 m ≈ 228 cells at 0.2 m) is D, at the sensor.
        assert!(d >= 200);
        assert_eq!(o.grid.mass_at(sx, sy).as_categorical(), Some(FocalSet::D));
        assert!(
            g.cells().iter().all(|&c| c != FocalSet::EMPTY),
            "no conflict within one scan"
        );
        if k.clouds[i].has_labels() {
            assert!(i_cells > 1_000 && m_cells > 100, "classes refine obstacles");
            // The moving motorcyclist (class 255, ~25 m ahead) gives D cells
            // away from the ego footprint.
            let moving = k.clouds[i].label.iter().filter(|&&l| l == 255).count();
            assert!(moving > 0);
            let far_d = cells_where(&o, (sx, sy), 1e9, |c| c == FocalSet::D).len()
                - cells_where(&o, (sx, sy), 4.0, |c| c == FocalSet::D).len();
            println!("scan {i}: {moving} moving points → {far_d} D cells beyond 4 m");
            assert!(far_d >= 10, "moving object cells as D: {far_d}");
        }
    }
}

#[test]
fn consecutive_frames_agree_on_static_structure() {
    let Some(k) = load() else { return };
    let obs: Vec<Observation> = (0..6)
        .map(|i| project(&k, i, SensorConfig::default(), None))
        .collect();
    let mut worst = (1.0f64, 1.0f64);
    let mut worst_tol = 1.0f64;
    for i in 0..5 {
        // Compare within 30 m of both sensors (returns are dense there) and overall.
        let c = (k.poses[i].translation.x, k.poses[i].translation.y);
        for (radius, slot) in [(30.0, 0), (80.0, 1)] {
            let a = cells_where(&obs[i], c, radius, occupied);
            let b = cells_where(&obs[i + 1], c, radius, occupied);
            let both = a.intersection(&b).count();
            let either = a.union(&b).count();
            let iou = both as f64 / either as f64;
            // For information: the same with a one-cell tolerance (a cell of
            // one frame counts as matched if the other has one within 1 cell).
            let near = |s: &HashSet<(i64, i64)>, c: &(i64, i64)| {
                (-1..=1).any(|dx| (-1..=1).any(|dy| s.contains(&(c.0 + dx, c.1 + dy))))
            };
            let matched =
                a.iter().filter(|c| near(&b, c)).count() + b.iter().filter(|c| near(&a, c)).count();
            let tol = matched as f64 / (a.len() + b.len()) as f64;
            println!(
                "frames {i}-{}: within {radius} m, occupied in both / in either = {both}/{either} = {iou:.3}; matched within one cell {tol:.3}",
                i + 1
            );
            worst_tol = worst_tol.min(tol);
            if slot == 0 {
                worst.0 = worst.0.min(iou);
            } else {
                worst.1 = worst.1.min(iou);
            }
        }
    }
    println!(
        "worst agreement: {:.3} (≤ 30 m), {:.3} (all)",
        worst.0, worst.1
    );
    // Measured with the crate's ground segmenter at 0.2 m: worst 0.501 within
    // 30 m, 0.418 overall, 0.927 within one cell (label-derived segmentation
    // gave 0.477 / 0.413 / 0.906). The bounds sit ~0.07–0.1 below: the car
    // moves ~0.86 m per scan, the beams sample walls, poles and foliage at
    // other points, and a 0.2 m cell of a thin structure hit in one scan is
    // often its neighbour in the next — so exact-cell agreement near 0.5 is
    // what static structure gives, while the one-cell figure (≈ 0.93) shows the
    // structure itself is the same; a 2 m pose error drops it to ≈ 0.12.
    assert!(worst.0 >= 0.40, "agreement within 30 m {:.3}", worst.0);
    assert!(worst.1 >= 0.35, "agreement overall {:.3}", worst.1);
    // Most of the disagreement is one-cell discretisation: with a one-cell
    // tolerance, the frames agree on about nine cells in ten.
    assert!(worst_tol >= 0.85, "matched within one cell {worst_tol:.3}");
    // And it is not trivially high: shifting frame i+1 by 2 m (a wrong pose)
    // must agree much less than the true poses do.
    let c = (k.poses[0].translation.x, k.poses[0].translation.y);
    let a = cells_where(&obs[0], c, 30.0, occupied);
    let b: HashSet<_> = cells_where(&obs[1], c, 30.0, occupied)
        .into_iter()
        .map(|(x, y)| (x + 10, y))
        .collect();
    let shifted = a.intersection(&b).count() as f64 / a.union(&b).count() as f64;
    println!("frames 0-1 with frame 1 shifted by 2 m: {shifted:.3}");
    assert!(shifted < 0.5 * worst.0);
}

/// The polar approximation against the per-return reference where they mean
/// the same thing: with the obstacle band lifted out of reach (every non-ground
/// return then gives a ray and no hit), each bin traces its farthest return in
/// both. With obstacles, polar free space stops at a bin's first obstacle on
/// purpose (see `free_space.rs`; checked by `observe_geometry.rs`).
#[test]
fn polar_free_space_matches_the_per_return_reference_on_kitti() {
    let Some(k) = load() else { return };
    let no_obstacles = SensorConfig {
        height_band: cogrid_lidar::observe::HeightBand {
            min: 100.0,
            max: 200.0,
        },
        ..SensorConfig::default()
    };
    for i in [0usize, 3] {
        let polar = project(&k, i, no_obstacles.clone(), None);
        let reference = project(
            &k,
            i,
            SensorConfig {
                free_space: FreeSpaceMode::PerPoint,
                ..no_obstacles.clone()
            },
            None,
        );
        let c = (0.0, 0.0);
        let all = |s: FocalSet| s != FocalSet::THETA && s != FocalSet::F;
        assert_eq!(
            cells_where(&polar, c, 1e9, all),
            cells_where(&reference, c, 1e9, all),
            "hits identical"
        );
        let pf = cells_where(&polar, c, 1e9, |s| s == FocalSet::F);
        let rf = cells_where(&reference, c, 1e9, |s| s == FocalSet::F);
        assert!(pf.is_subset(&rf), "polar free ⊆ reference free");
        let missed = rf.len() - pf.len();
        let frac = missed as f64 / rf.len() as f64;
        println!(
            "scan {i}: reference free {} cells ({} rays), polar free {} ({} rays), missed {missed} = {:.4}",
            rf.len(),
            reference.stats.rays,
            pf.len(),
            polar.stats.rays,
            frac
        );
        assert!(
            frac <= 0.05,
            "polar misses {frac:.4} of the reference's free cells"
        );
    }
}
