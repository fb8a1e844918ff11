//! Shared helpers of the integration tests: small scenarios.

#![allow(dead_code)]

use cogrid_sim::{polygon, Building, Ground, Noise, RoadsideUnit, Scenario, Sensing};

/// The default scenario, shortened to `frames` frames at `steps` azimuth steps.
pub fn short_default(frames: usize, steps: usize) -> Scenario {
    let mut s = Scenario::default();
    s.duration_s = frames as f64 / s.rate_hz;
    s.sensing.azimuth_steps = Some(steps);
    s
}

/// A roadside sensor at (0, 0, `height`) facing +x, and a wall whose face is at x = `wall_x`.
pub fn wall_scene(wall_x: f64, height: f64, sigma: f64) -> Scenario {
    Scenario {
        seed: 7,
        rate_hz: 10.0,
        duration_s: 0.1,
        keyframe_every: 1,
        ground: Ground::default(),
        noise: Noise {
            range_sigma_m: sigma,
            dropout: 0.0,
            pose_sigma_xy_m: 0.0,
            pose_sigma_z_m: 0.0,
            pose_sigma_yaw_rad: 0.0,
            pose_sigma_tilt_rad: 0.0,
            roadside_calibration_scale: 0.0,
        },
        sensing: Sensing {
            azimuth_steps: Some(720),
            max_range_m: Some(120.0),
            min_range_m: 0.5,
            backend: Default::default(),
        },
        roi: polygon::aabb(-10.0, -10.0, 10.0, 10.0),
        areas: vec![],
        buildings: vec![Building {
            center: [wall_x + 5.0, 0.0],
            heading: 0.0,
            length: 10.0,
            width: 40.0,
            height: 30.0,
        }],
        trees: vec![],
        poles: vec![],
        fences: vec![],
        parked_cars: vec![],
        road_users: vec![],
        vehicles: vec![],
        roadside: vec![RoadsideUnit {
            name: "rsu".into(),
            sensor: "vls128".into(),
            position: [0.0, 0.0, height],
            heading: 0.0,
            pole_radius: 0.05,
        }],
    }
}

/// A fresh temporary folder.
pub fn tmp(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("cogrid-sim-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}
