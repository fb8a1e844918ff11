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

/// A bird's-eye rectangle: centre, heading, length (along the heading), width.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Centre x (m).
    pub x: f64,
    /// Centre y (m).
    pub y: f64,
    /// Heading (rad).
    pub heading: f64,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
}

/// Separating-axis test of two oriented rectangles: `true` if they intersect
/// (touching counts as intersecting).
pub fn rects_overlap(a: &Rect, b: &Rect) -> bool {
    let ca = polygon::rectangle(a.x, a.y, a.heading, a.length, a.width);
    let cb = polygon::rectangle(b.x, b.y, b.heading, b.length, b.width);
    for h in [
        a.heading,
        a.heading + std::f64::consts::FRAC_PI_2,
        b.heading,
        b.heading + std::f64::consts::FRAC_PI_2,
    ] {
        let (s, c) = h.sin_cos();
        let proj = |cs: &[[f64; 2]; 4]| {
            cs.iter().fold((f64::MAX, f64::MIN), |(lo, hi), p| {
                let v = p[0] * c + p[1] * s;
                (lo.min(v), hi.max(v))
            })
        };
        let ((a0, a1), (b0, b1)) = (proj(&ca), proj(&cb));
        if a1 < b0 || b1 < a0 {
            return false;
        }
    }
    true
}

/// The first overlap, sampling every `step` s over the whole scenario: two
/// road-user boxes (equipped vehicles included), a road user and a parked car
/// present at that time, two parked cars present at once, or a road user or
/// parked car and the footprint of a structure (building, fence, pole, trunk).
/// `None` if there is none; the message if the scenario is not valid.
pub fn first_overlap(sc: &Scenario, step: f64) -> Option<String> {
    use cogrid_sim::shapes::Shape;
    let sim = match cogrid_sim::Simulator::new(sc) {
        Ok(sim) => sim,
        Err(e) => return Some(format!("not a valid scenario: {e}")),
    };
    let statics: Vec<Rect> = sim.primitives_at(0.0)[..sim.static_primitive_count()]
        .iter()
        .filter_map(|p| match p.shape {
            Shape::Box {
                center,
                half,
                heading,
            } => Some(Rect {
                x: center.x as f64,
                y: center.y as f64,
                heading: heading as f64,
                length: 2.0 * half.x as f64,
                width: 2.0 * half.y as f64,
            }),
            Shape::Cylinder { x, y, radius, .. } => Some(Rect {
                x: x as f64,
                y: y as f64,
                heading: 0.0,
                length: 2.0 * radius as f64,
                width: 2.0 * radius as f64,
            }),
            Shape::Sphere { .. } => None,
        })
        .collect();
    let n = (sc.duration_s / step).floor() as usize;
    for k in 0..=n {
        let t = k as f64 * step;
        let users: Vec<(u32, Rect)> = sim
            .boxes_at(t)
            .iter()
            .map(|b| {
                (
                    b.id,
                    Rect {
                        x: b.x,
                        y: b.y,
                        heading: b.heading,
                        length: b.length,
                        width: b.width,
                    },
                )
            })
            .collect();
        let parked: Vec<(usize, Rect)> = sc
            .parked_cars
            .iter()
            .enumerate()
            .filter(|(_, c)| c.present_at(t))
            .map(|(i, c)| {
                (
                    i,
                    Rect {
                        x: c.center[0],
                        y: c.center[1],
                        heading: c.heading,
                        length: c.length,
                        width: c.width,
                    },
                )
            })
            .collect();
        for (i, (ia, a)) in users.iter().enumerate() {
            for (ib, b) in &users[i + 1..] {
                if rects_overlap(a, b) {
                    return Some(format!("t = {t:.1}: road users {ia} and {ib} overlap"));
                }
            }
            for (p, b) in &parked {
                if rects_overlap(a, b) {
                    return Some(format!("t = {t:.1}: road user {ia} and parked car {p}"));
                }
            }
            for s in &statics {
                if rects_overlap(a, s) {
                    return Some(format!(
                        "t = {t:.1}: road user {ia} crosses a structure at ({:.1}, {:.1})",
                        s.x, s.y
                    ));
                }
            }
        }
        for (i, (pa, a)) in parked.iter().enumerate() {
            for (pb, b) in &parked[i + 1..] {
                if rects_overlap(a, b) {
                    return Some(format!("t = {t:.1}: parked cars {pa} and {pb} overlap"));
                }
            }
            if let Some(s) = statics.iter().find(|s| rects_overlap(a, s)) {
                return Some(format!(
                    "t = {t:.1}: parked car {pa} crosses a structure at ({:.1}, {:.1})",
                    s.x, s.y
                ));
            }
        }
    }
    None
}
