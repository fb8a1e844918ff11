//! The segmenter's contract on edge cases: empty clouds, non-finite and
//! degenerate input, odd parameters, buffer reuse.

use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
use cogrid_lidar::PointCloud;
use glam::Vec3;
use proptest::prelude::*;

/// A flat road 1.8 m below the sensor, optionally tilted, with a wall.
fn scene(tilt: f32) -> PointCloud {
    let mut c = PointCloud::default();
    for i in 0..120 {
        for j in 0..90 {
            let a = j as f32 / 90.0 * std::f32::consts::TAU;
            let r = 3.0 + i as f32 * 0.3;
            let (x, y) = (r * a.cos(), r * a.sin());
            c.push(Vec3::new(x, y, -1.8 + tilt * x), 0.0);
        }
    }
    for k in 0..30 {
        for j in 0..20 {
            let (x, y) = (12.0, -2.0 + j as f32 * 0.2);
            c.push(Vec3::new(x, y, -1.8 + tilt * x + k as f32 * 0.1), 0.0);
        }
    }
    c
}

#[test]
fn empty_cloud_gives_empty_segmentation() {
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(&PointCloud::default());
    assert!(out.ground.is_empty() && out.ground_z.is_empty());
    assert!(seg.plane().is_none());
    assert!(seg.ground_height_at(1.0, 1.0).is_none());
}

#[test]
fn flat_and_tilted_scenes() {
    for tilt in [0.0, 0.15, -0.1] {
        let c = scene(tilt);
        let mut seg = GroundSegmenter::new(GroundParams::default());
        let out = seg.segment(&c);
        let n_road = 120 * 90;
        let road_ok = out.ground[..n_road].iter().filter(|&&g| g).count();
        // The wall's rows from 0.2 m up (k ≥ 2) are obstacles; its first rows are
        // within the 0.1 m ground threshold.
        let wall_ok = out.ground[n_road + 2 * 20..]
            .iter()
            .filter(|&&g| !g)
            .count();
        assert!(
            road_ok as f64 / n_road as f64 > 0.99,
            "tilt {tilt}: {road_ok}"
        );
        assert_eq!(wall_ok, 28 * 20, "tilt {tilt}");
        for (p, &gz) in c.xyz[..n_road].iter().zip(&out.ground_z) {
            assert!((gz - p.z).abs() < 0.05, "tilt {tilt}: {gz} vs {}", p.z);
        }
        let g = seg.ground_height_at(12.0, 0.0).unwrap();
        assert!((g - (-1.8 + tilt * 12.0)).abs() < 0.05, "tilt {tilt}: {g}");
    }
}

#[test]
fn non_finite_close_and_far_points_do_not_panic() {
    let mut c = scene(0.0);
    c.push(Vec3::new(f32::NAN, 1.0, 0.0), 0.0);
    c.push(Vec3::new(1.0, f32::INFINITY, -1.0), 0.0);
    c.push(Vec3::new(0.0, 0.0, 0.0), 0.0);
    c.push(Vec3::new(1e6, -1e6, 3.0), 0.0);
    c.push(Vec3::new(0.1, 0.2, f32::NAN), 0.0);
    let mut seg = GroundSegmenter::new(GroundParams::default());
    let out = seg.segment(&c);
    assert_eq!(out.ground.len(), c.len());
    let n = c.len();
    // Points at the origin or not finite are never ground.
    assert!(!out.ground[n - 5] && !out.ground[n - 4] && !out.ground[n - 3] && !out.ground[n - 1]);
    assert!(out.ground_z[n - 2].is_finite());
}

#[test]
fn results_do_not_depend_on_buffer_reuse() {
    let (a, b) = (scene(0.0), scene(0.12));
    let mut fresh = GroundSegmenter::new(GroundParams::default());
    let want = fresh.segment(&b);
    let mut reused = GroundSegmenter::new(GroundParams::default());
    let mut out = Default::default();
    reused.segment_into(&a, &mut out);
    reused.segment_into(&PointCloud::default(), &mut out);
    reused.segment_into(&b, &mut out);
    assert_eq!(out, want);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn arbitrary_clouds_and_parameters_never_panic(
        pts in prop::collection::vec(
            (prop::num::f32::ANY, -100.0f32..100.0, -20.0f32..20.0), 0..300),
        sectors in 0usize..400,
        bin in prop::num::f32::ANY,
        min_r in -5.0f32..10.0,
        max_r in -5.0f32..200.0,
        h in prop::option::of(prop::num::f32::ANY),
        iters in 0usize..4,
    ) {
        let mut c = PointCloud::default();
        for (x, y, z) in pts {
            c.push(Vec3::new(x, y, z), 0.0);
        }
        let p = GroundParams {
            sectors,
            range_bin: bin,
            min_range: min_r,
            max_range: max_r,
            sensor_height: h,
            lbp_iterations: iters,
            ..GroundParams::default()
        };
        let mut seg = GroundSegmenter::new(p);
        let out = seg.segment(&c);
        prop_assert_eq!(out.ground.len(), c.len());
        prop_assert_eq!(out.ground_z.len(), c.len());
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Parameters survive TOML both ways; a valid set validates, and a set
    /// `validate` rejects is one `sanitized` changes (the field it names).
    #[test]
    fn params_round_trip_through_toml_and_validate_as_sanitized(
        sectors in 0usize..5000,
        range_bin in -1.0f32..3.0,
        height in proptest::option::of(0.5f32..3.0),
        smoothing in -0.5f32..1.5,
        rounds in 0usize..200,
        threshold in -0.5f32..0.5,
    ) {
        let p = GroundParams {
            sectors,
            range_bin,
            sensor_height: height,
            slope_smoothing: smoothing,
            lbp_rounds: rounds,
            ground_threshold: threshold,
            ..GroundParams::default()
        };
        let text = toml::to_string(&p).unwrap();
        let back: GroundParams = toml::from_str(&text).unwrap();
        prop_assert_eq!(&back, &p);
        match p.validate() {
            Ok(()) => prop_assert_eq!(p.sanitized(), p),
            Err(e) => {
                prop_assert_ne!(p.sanitized(), p.clone());
                let s = p.sanitized();
                prop_assert!(s.validate().is_ok(), "sanitized parameters validate");
                prop_assert!(["sectors", "range_bin", "max_range", "slope_smoothing", "lbp_rounds"].contains(&e.field), "{}", e);
            }
        }
    }
}
