//! Do two objects of a scenario overlap? Oriented rectangles on the ground
//! (separating axes), and the first pair of road users, equipped vehicles,
//! parked cars or structures that overlap at a frame time.
//!
//! A scenario whose road users drive through each other has no physical truth:
//! their boxes share cells, every cell-level score counts them twice, and the
//! tracker's "one object per box" no longer holds. [`Scenario::validate`]
//! refuses it with [`first_overlap`]'s answer.
//!
//! [`Scenario::validate`]: crate::Scenario::validate

use crate::Scenario;

/// How deep two footprints must overlap to count (m): touching boxes, and
/// boxes overlapping by rounding, are not an overlap.
pub const MIN_DEPTH_M: f64 = 0.01;

/// A footprint on the ground: centre (ENU m), heading (rad from +x), length
/// along the heading and width across it (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Centre x (ENU m).
    pub x: f64,
    /// Centre y (ENU m).
    pub y: f64,
    /// Heading of the length axis (rad from +x).
    pub heading: f64,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
}

impl Footprint {
    fn corners(&self) -> [[f64; 2]; 4] {
        crate::polygon::rectangle(self.x, self.y, self.heading, self.length, self.width)
    }

    fn radius(&self) -> f64 {
        0.5 * self.length.hypot(self.width)
    }
}

/// Penetration depth of two footprints (m): the shortest move that separates
/// them, over the four edge normals (separating axes), so a box inside
/// another is as deep as the move that gets it out; ≤ 0 when they are apart.
///
/// ```
/// use cogrid_sim::overlap::{penetration, Footprint};
/// let a = Footprint { x: 0.0, y: 0.0, heading: 0.0, length: 4.0, width: 2.0 };
/// let b = Footprint { x: 3.5, ..a };
/// assert!((penetration(&a, &b) - 0.5).abs() < 1e-12);
/// let c = Footprint { x: 5.0, ..a };
/// assert!(penetration(&a, &c) < 0.0);
/// ```
pub fn penetration(a: &Footprint, b: &Footprint) -> f64 {
    let (ca, cb) = (a.corners(), b.corners());
    let mut depth = f64::INFINITY;
    for h in [a.heading, b.heading] {
        let (s, c) = h.sin_cos();
        for axis in [[c, s], [-s, c]] {
            let project = |pts: &[[f64; 2]; 4]| {
                pts.iter()
                    .map(|p| p[0] * axis[0] + p[1] * axis[1])
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                        (lo.min(v), hi.max(v))
                    })
            };
            let ((a0, a1), (b0, b1)) = (project(&ca), project(&cb));
            // how far b must move along ±axis to leave a (containment too)
            depth = depth.min((a1 - b0).min(b1 - a0));
        }
    }
    depth
}

/// Two objects of a scenario that overlap at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Overlap {
    /// The first object, as the scenario names it (`road_users[3] (car)`).
    pub a: String,
    /// The second object.
    pub b: String,
    /// When (s): a frame time.
    pub time: f64,
    /// By how much (m, the penetration depth).
    pub depth_m: f64,
}

/// The first overlap, in frame order, of:
/// - two moving objects (road users and equipped vehicles, while in the scene),
/// - a moving object and a parked car (while parked) or a structure,
/// - two parked cars parked at once, or a parked car and a structure.
///
/// Structures are buildings, fences, poles, tree trunks and roadside poles
/// (round ones as their bounding square); structures among themselves are not
/// checked. Paths that do not plan are left to [`Scenario::validate`].
///
/// ```
/// use cogrid_sim::{overlap::first_overlap, Scenario};
/// let mut sc = Scenario::default();
/// assert_eq!(first_overlap(&sc), None);
/// let mut twin = sc.road_users[0].clone();
/// twin.path.start_time = sc.road_users[0].path.start_time + 0.05;
/// sc.road_users.push(twin); // drives through its twin
/// let o = first_overlap(&sc).unwrap();
/// assert_eq!(o.a, "road_users[0] (car)");
/// ```
///
/// [`Scenario::validate`]: crate::Scenario::validate
pub fn first_overlap(sc: &Scenario) -> Option<Overlap> {
    let movers: Vec<_> = sc
        .road_users
        .iter()
        .enumerate()
        .filter_map(|(i, u)| {
            let name = format!("road_users[{i}] ({})", u.class.name());
            Some((name, u.path.plan().ok()?, u.length, u.width))
        })
        .chain(sc.vehicles.iter().enumerate().filter_map(|(i, v)| {
            let name = format!("vehicles[{i}] ({})", v.name);
            Some((name, v.path.plan().ok()?, v.length, v.width))
        }))
        .collect();
    let structures = structures(sc);
    for k in 0..sc.frame_count() {
        let t = k as f64 / sc.rate_hz;
        let moving: Vec<(String, Footprint)> = movers
            .iter()
            .filter_map(|(name, plan, length, width)| {
                let s = plan.state_at(t)?;
                let f = Footprint {
                    x: s.x,
                    y: s.y,
                    heading: s.heading,
                    length: *length,
                    width: *width,
                };
                Some((name.clone(), f))
            })
            .collect();
        let parked: Vec<(String, Footprint)> = sc
            .parked_cars
            .iter()
            .enumerate()
            .filter(|(_, c)| c.present_at(t))
            .map(|(i, c)| {
                let f = rect(c.center, c.heading, c.length, c.width);
                (format!("parked_cars[{i}]"), f)
            })
            .collect();
        let on_ground: Vec<&(String, Footprint)> = moving.iter().chain(&parked).collect();
        for (i, (na, fa)) in on_ground.iter().enumerate() {
            // Each object against the later ones and the structures.
            let others = on_ground[i + 1..].iter().copied().chain(&structures);
            for (nb, fb) in others {
                if (fa.x - fb.x).hypot(fa.y - fb.y) > fa.radius() + fb.radius() {
                    continue;
                }
                let depth = penetration(fa, fb);
                if depth > MIN_DEPTH_M {
                    return Some(Overlap {
                        a: na.clone(),
                        b: nb.clone(),
                        time: t,
                        depth_m: depth,
                    });
                }
            }
        }
    }
    None
}

fn rect(c: [f64; 2], heading: f64, length: f64, width: f64) -> Footprint {
    Footprint {
        x: c[0],
        y: c[1],
        heading,
        length,
        width,
    }
}

/// The footprints of the structures, named as the scenario names them.
fn structures(sc: &Scenario) -> Vec<(String, Footprint)> {
    let square = |p: [f64; 2], r: f64| rect(p, 0.0, 2.0 * r, 2.0 * r);
    let mut out = Vec::new();
    for (i, b) in sc.buildings.iter().enumerate() {
        out.push((
            format!("buildings[{i}]"),
            rect(b.center, b.heading, b.length, b.width),
        ));
    }
    for (i, f) in sc.fences.iter().enumerate() {
        let mid = [(f.from[0] + f.to[0]) / 2.0, (f.from[1] + f.to[1]) / 2.0];
        let (dx, dy) = (f.to[0] - f.from[0], f.to[1] - f.from[1]);
        let fp = rect(mid, dy.atan2(dx), dx.hypot(dy), f.thickness);
        out.push((format!("fences[{i}]"), fp));
    }
    for (i, p) in sc.poles.iter().enumerate() {
        out.push((format!("poles[{i}]"), square(p.position, p.radius)));
    }
    for (i, t) in sc.trees.iter().enumerate() {
        out.push((
            format!("trees[{i}] (trunk)"),
            square(t.position, t.trunk_radius),
        ));
    }
    for (i, r) in sc.roadside.iter().enumerate() {
        let fp = square([r.position[0], r.position[1]], r.pole_radius);
        out.push((format!("roadside[{i}] ({}) pole", r.name), fp));
    }
    out
}
