//! Truth: parked-car changes happen (in the truth and in the scans), the truth
//! raster matches the scene at known points, the default scenario looks like
//! the paper's and its road users never overlap.

mod common;

use std::f64::consts::FRAC_PI_2;

use cogrid_sim::shapes::Shape;
use cogrid_sim::{code, Scenario, Simulator, SourceKind, UserClass};

#[test]
fn parked_car_leaves_and_another_arrives() {
    let sc = common::short_default(500, 360);
    let sim = Simulator::new(&sc).unwrap();
    let st = sim.static_objects();
    let leaving = st.iter().find(|o| o.present_to < 50.0).expect("one leaves");
    let arriving = st
        .iter()
        .find(|o| o.present_from > 0.0)
        .expect("one arrives");
    let at = |o: &cogrid_sim::StaticObject, t: f64| {
        // One cell centred on the car.
        sim.truth_raster(o.x - 0.05, o.y - 0.05, 0.1, 1, 1, t)[0]
    };
    assert_eq!(at(leaving, leaving.present_to - 1.0), code::STATIC);
    assert_eq!(at(leaving, leaving.present_to + 1.0), code::PASSABLE);
    assert_eq!(at(arriving, arriving.present_from - 1.0), code::PASSABLE);
    assert_eq!(at(arriving, arriving.present_from + 1.0), code::STATIC);
    // The scans see the leaving car before and never after.
    let seen = |k: usize, id: u32| {
        sim.simulate_frame(k)
            .scans
            .iter()
            .any(|s| s.cloud.instance.iter().any(|&i| i as u32 == id))
    };
    let before = (leaving.present_to * 10.0) as usize - 20;
    assert!(
        seen(before, leaving.id),
        "leaving car unseen at frame {before}"
    );
    assert!(!seen(before + 40, leaving.id));
    let after = (arriving.present_from * 10.0) as usize + 20;
    assert!(
        seen(after, arriving.id),
        "arrived car unseen at frame {after}"
    );
    assert!(!seen(after - 40, arriving.id));
}

#[test]
fn truth_raster_codes_at_known_points() {
    let sim = Simulator::new(&Scenario::default()).unwrap();
    let cell = |x: f64, y: f64, t: f64| sim.truth_raster(x - 0.05, y - 0.05, 0.1, 1, 1, t)[0];
    assert_eq!(cell(22.0, 21.0, 0.0), code::IMMOVABLE, "inside a building");
    assert_eq!(cell(-60.0, 7.8, 0.0), code::IMMOVABLE, "a tree trunk");
    assert_eq!(
        cell(36.0, 4.0, 0.0),
        code::PASSABLE,
        "road under an overhanging canopy"
    );
    assert_eq!(cell(-62.0, 4.5, 0.0), code::STATIC, "a parked car");
    assert_eq!(cell(-30.0, 6.5, 0.0), code::PASSABLE, "sidewalk");
    assert_eq!(cell(100.0, 60.0, 0.0), code::UNKNOWN, "terrain");
    for b in sim.boxes_at(12.3) {
        assert_eq!(cell(b.x, b.y, 12.3), code::DYNAMIC, "road user {b:?}");
    }
    // A raster: row 0 south, row-major.
    let (w, h) = (40, 30);
    let r = sim.truth_raster(-20.0, -15.0, 1.0, w, h, 0.0);
    assert_eq!(r.len(), w * h);
    // Cell (i=12, j=29): centre (-7.5, 14.5) is terrain between the sidewalk and a building.
    assert_eq!(r[29 * w + 12], code::UNKNOWN);
    // Cell (i=10, j=29): centre (-9.5, 14.5) is on that building's east wall.
    assert_eq!(r[29 * w + 10], code::IMMOVABLE);
    // Cell (i=20, j=0): centre (0.5, -14.5) is the N–S road.
    assert!(matches!(r[20], code::PASSABLE | code::DYNAMIC));
    // Building SW corner region (-32..-9.5, -30..-11): cell (i=5, j=1) centre (-14.5, -13.5).
    assert_eq!(r[w + 5], code::IMMOVABLE);
}

fn footprint(x: f32, y: f32, heading: f32, hl: f32, hw: f32) -> cogrid_sim::TruthBox {
    cogrid_sim::TruthBox {
        id: 0,
        class: String::new(),
        x: x as f64,
        y: y as f64,
        heading: heading as f64,
        length: 2.0 * hl as f64,
        width: 2.0 * hw as f64,
        moving: false,
    }
}

fn overlap(a: &cogrid_sim::TruthBox, b: &cogrid_sim::TruthBox) -> bool {
    // Separating axis test of two rectangles.
    let corners = |q: &cogrid_sim::TruthBox| {
        cogrid_sim::polygon::rectangle(q.x, q.y, q.heading, q.length, q.width)
    };
    let (ca, cb) = (corners(a), corners(b));
    for h in [
        a.heading,
        a.heading + FRAC_PI_2,
        b.heading,
        b.heading + FRAC_PI_2,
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

#[test]
fn default_scenario_is_paper_like_and_collision_free() {
    let sc = Scenario::default();
    let sim = Simulator::new(&sc).unwrap();
    assert_eq!(sim.frame_count(), 500);
    assert_eq!(sc.rate_hz, 10.0);
    let src = sim.sources();
    let vehicles: Vec<_> = src
        .iter()
        .filter(|s| s.kind == SourceKind::Vehicle)
        .collect();
    let roadside: Vec<_> = src
        .iter()
        .filter(|s| s.kind == SourceKind::Roadside)
        .collect();
    assert_eq!(vehicles.len(), 3);
    assert!(vehicles.iter().all(|v| v.sensor == "vlp32c"));
    assert!(vehicles.iter().all(|v| {
        let m = v.vehicle.unwrap().mount[2];
        (1.8..=2.0).contains(&m)
    }));
    assert_eq!(roadside.len(), 1);
    assert_eq!(roadside[0].sensor, "vls128");
    assert!((5..=10).contains(&sc.road_users.len()));
    for class in [UserClass::Car, UserClass::Cyclist, UserClass::Pedestrian] {
        assert!(sc.road_users.iter().any(|u| u.class == class));
    }
    // Some cars stop at the intersection and go again.
    let stop_and_go = sc
        .road_users
        .iter()
        .filter(|u| u.class == UserClass::Car && !u.path.stops.is_empty())
        .count();
    assert!(stop_and_go >= 2);
    // Some canopy overhangs the road, at 3 m or more.
    let overhang = sc.trees.iter().filter(|t| {
        let cy = t.position[1] + t.canopy_offset[1];
        (cy.abs() - 5.5) < t.canopy_radius && t.position[1].abs() > 5.5
    });
    let mut n = 0;
    for t in overhang {
        n += 1;
        let cy = t.position[1] + t.canopy_offset[1];
        let dy = (5.5 - cy.abs()).max(0.0);
        let lowest_over_road = t.canopy_height - (t.canopy_radius.powi(2) - dy * dy).sqrt();
        assert!(
            lowest_over_road >= 3.0,
            "canopy at {lowest_over_road} m over the road"
        );
    }
    assert!(n >= 4);
    // No two road users overlap, at any frame; everyone moves at some point.
    let mut moving_frames = std::collections::BTreeMap::new();
    for k in 0..sim.frame_count() {
        let b = sim.truth(k).boxes;
        for i in 0..b.len() {
            if b[i].moving {
                *moving_frames.entry(b[i].id).or_insert(0) += 1;
            }
            for j in i + 1..b.len() {
                assert!(
                    !overlap(&b[i], &b[j]),
                    "frame {k}: {:?} overlaps {:?}",
                    b[i],
                    b[j]
                );
            }
        }
    }
    assert_eq!(moving_frames.len(), 3 + sc.road_users.len());
    // Nor do they cross parked cars or the footprints of structures (every 5th frame).
    let statics = sim.static_primitive_count();
    for k in (0..sim.frame_count()).step_by(5) {
        let t = sim.frame_time(k);
        let prims = sim.primitives_at(t);
        let users = sim.truth(k).boxes;
        let ids: std::collections::BTreeSet<u32> = users.iter().map(|b| b.id).collect();
        for (n, p) in prims.iter().enumerate() {
            let fp = match p.shape {
                Shape::Box { .. } | Shape::TiltedBox { .. } => {
                    let ([x, y], heading, hl, hw) = p.shape.box_footprint().unwrap();
                    footprint(x, y, heading, hl, hw)
                }
                Shape::Cylinder { x, y, radius, .. } => footprint(x, y, 0.0, radius, radius),
                Shape::Sphere { .. } => continue,
            };
            if n >= statics && ids.contains(&(p.instance as u32)) {
                continue; // a road user itself
            }
            for b in &users {
                assert!(
                    !overlap(b, &fp),
                    "frame {k}: {b:?} crosses a {} at {:?}",
                    p.label,
                    (fp.x, fp.y)
                );
            }
        }
    }
    // About a dozen road users at once near the intersection at some instant.
    let busiest = (0..sim.frame_count())
        .map(|k| sim.truth(k).boxes.len())
        .max()
        .unwrap();
    assert!(busiest >= 10, "at most {busiest} road users at once");
    // Key frames every 10 frames, and the last one.
    let keys: Vec<u64> = sim.keyframes().iter().map(|f| f.frame as u64).collect();
    assert_eq!(keys.len(), 51);
    assert_eq!(
        keys[..50],
        (0..50).map(|k| 10 * k).collect::<Vec<u64>>()[..]
    );
    assert_eq!(keys[50], 499);
}

#[test]
fn bad_scenarios_are_typed_errors() {
    let mut s = Scenario::default();
    s.vehicles[0].sensor = "lidar9000".into();
    assert!(
        matches!(Simulator::new(&s), Err(cogrid_sim::SimError::Invalid(m)) if m.contains("vehicles[0]"))
    );
    let mut s = Scenario::default();
    s.roadside[0].name = s.vehicles[0].name.clone();
    assert!(Simulator::new(&s).is_err());
    let mut s = Scenario::default();
    s.road_users[0].path.waypoints.truncate(1);
    assert!(Simulator::new(&s).is_err());
    let mut s = Scenario::default();
    s.noise.dropout = 1.0;
    assert!(Simulator::new(&s).is_err());
    assert!(matches!(
        Scenario::from_toml_str("seed = 1"),
        Err(cogrid_sim::SimError::Toml(_))
    ));
    let mut text = Scenario::default().to_toml_string();
    text = text.replace("rate_hz = 10.0", "rate_hz = -1.0");
    assert!(matches!(
        Scenario::from_toml_str(&text),
        Err(cogrid_sim::SimError::Invalid(_))
    ));
}
