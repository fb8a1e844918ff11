//! Scenario overlap checks: the footprint penetration against parry3d's
//! contact depth (boxes 2 m tall, so a depth under 2 m is the ground one),
//! and scenarios that [`Scenario::validate`] must refuse, naming the objects.

use cogrid_sim::overlap::{penetration, Footprint};
use cogrid_sim::{ParkedCar, Scenario};
use parry3d::math::{Isometry, Vector};
use parry3d::shape::Cuboid;
use proptest::prelude::*;

fn cuboid(f: &Footprint) -> (Isometry<f32>, Cuboid) {
    let iso = Isometry::new(
        Vector::new(f.x as f32, f.y as f32, 0.0),
        Vector::new(0.0, 0.0, f.heading as f32),
    );
    let half = Vector::new(f.length as f32 / 2.0, f.width as f32 / 2.0, 1.0);
    (iso, Cuboid::new(half))
}

fn footprint() -> impl Strategy<Value = Footprint> {
    (-4.0..4.0, -4.0..4.0, -3.2..3.2, 0.3..5.0, 0.3..3.0).prop_map(
        |(x, y, heading, length, width)| Footprint {
            x,
            y,
            heading,
            length,
            width,
        },
    )
}

proptest! {
    #[test]
    fn penetration_agrees_with_parry(a in footprint(), b in footprint()) {
        let d = penetration(&a, &b);
        let (ia, ca) = cuboid(&a);
        let (ib, cb) = cuboid(&b);
        let hit = parry3d::query::intersection_test(&ia, &ca, &ib, &cb).unwrap();
        // f32 geometry in parry: leave out near-touching pairs.
        prop_assume!(d.abs() > 1e-3);
        prop_assert_eq!(hit, d > 0.0, "depth {}", d);
        if d > 0.0 && d < 1.9 {
            let c = parry3d::query::contact(&ia, &ca, &ib, &cb, 0.0).unwrap().unwrap();
            prop_assert!((-c.dist as f64 - d).abs() < 1e-3, "parry {} vs {}", -c.dist, d);
        }
    }
}

fn refused(sc: &Scenario) -> String {
    sc.validate().expect_err("must be refused").to_string()
}

#[test]
fn overlapping_road_users_are_refused_by_name() {
    let mut sc = Scenario::default();
    sc.validate().unwrap();
    // a parked car dropped onto the first road user's path, while it passes
    let plan = sc.road_users[0].path.plan().unwrap();
    let t = plan.start_time() + 1.0;
    let s = plan.state_at(t).unwrap();
    sc.parked_cars.push(ParkedCar {
        center: [s.x, s.y],
        heading: s.heading,
        length: 4.0,
        width: 1.8,
        height: 1.5,
        present_from: None,
        present_to: None,
    });
    let e = refused(&sc);
    let n = sc.parked_cars.len() - 1;
    assert!(
        e.contains(&format!(
            "road_users[0] (car) and parked_cars[{n}] overlap by"
        )),
        "{e}"
    );
    // the same car parked only before the user comes by is fine
    sc.parked_cars[n].present_to = Some(plan.start_time() - 1.0);
    sc.validate().unwrap();
}

#[test]
fn non_finite_geometry_is_refused_by_name() {
    let mut sc = Scenario::default();
    sc.buildings[1].center[0] = f64::NAN;
    assert!(
        refused(&sc).contains("buildings[1]: center and heading must be finite"),
        "{}",
        refused(&sc)
    );
    let mut sc = Scenario::default();
    sc.roadside[0].heading = f64::INFINITY;
    assert!(refused(&sc).contains("roadside[0] (roadside): position and heading"));
    let mut sc = Scenario::default();
    sc.parked_cars[0].present_from = Some(f64::NAN);
    assert!(refused(&sc).contains("parked_cars[0]: center, heading and presence times"));
}
