//! The world built from a scenario: static primitives, road users with their
//! timelines and instance ids, and the primitives present at any instant.
//!
//! Instance ids: equipped vehicles first (1, 2, ...), then the other road
//! users, then the parked cars, in scenario order. Structures have id 0.

use glam::Vec3;

use crate::ground::GroundMap;
use crate::scenario::{Scenario, UserClass};
use crate::shapes::{Primitive, Shape};
use crate::trajectory::{Plan, UserState};

/// SemanticKITTI ids of structures.
pub(crate) mod class {
    /// building
    pub const BUILDING: u16 = 50;
    /// fence
    pub const FENCE: u16 = 51;
    /// vegetation
    pub const VEGETATION: u16 = 70;
    /// trunk
    pub const TRUNK: u16 = 71;
    /// pole
    pub const POLE: u16 = 80;
    /// car (parked or stopped)
    pub const CAR: u16 = 10;
}

/// A road user (equipped or not) with its timeline.
#[derive(Debug, Clone)]
pub(crate) struct User {
    pub class: UserClass,
    pub length: f64,
    pub width: f64,
    pub height: f64,
    pub plan: Plan,
    pub instance: u16,
}

/// A parked car with its instance id.
#[derive(Debug, Clone)]
pub(crate) struct Parked {
    pub car: crate::scenario::ParkedCar,
    pub instance: u16,
}

/// Everything the sensors can see.
#[derive(Debug, Clone)]
pub(crate) struct World {
    pub ground: GroundMap,
    pub statics: Vec<Primitive>,
    pub users: Vec<User>,
    pub parked: Vec<Parked>,
}

/// Longest piece (m) of a fence or wall primitive, so culling stays tight.
const MAX_PIECE: f64 = 8.0;

impl World {
    pub(crate) fn new(s: &Scenario) -> Result<World, String> {
        let ground = GroundMap::new(s.ground, &s.areas);
        let g = s.ground;
        let slope = g.slope_x.hypot(g.slope_y);
        let mut statics = Vec::new();
        let boxed = |cx: f64, cy: f64, heading: f64, l: f64, w: f64, h: f64| {
            // Sink the base below the lowest ground corner, so slopes leave no gap.
            let sink = slope * 0.5 * l.hypot(w) + 0.05;
            let z0 = g.height(cx, cy) - sink;
            let z1 = g.height(cx, cy) + h;
            Shape::Box {
                center: Vec3::new(cx as f32, cy as f32, (0.5 * (z0 + z1)) as f32),
                half: Vec3::new((l / 2.0) as f32, (w / 2.0) as f32, (0.5 * (z1 - z0)) as f32),
                heading: heading as f32,
            }
        };
        let cylinder = |x: f64, y: f64, r: f64, h: f64| {
            let base = g.height(x, y);
            Shape::Cylinder {
                x: x as f32,
                y: y as f32,
                radius: r as f32,
                z0: (base - slope * r - 0.05) as f32,
                z1: (base + h) as f32,
            }
        };
        for b in &s.buildings {
            statics.push(Primitive {
                shape: boxed(
                    b.center[0],
                    b.center[1],
                    b.heading,
                    b.length,
                    b.width,
                    b.height,
                ),
                label: class::BUILDING,
                instance: 0,
            });
        }
        for t in &s.trees {
            let [x, y] = t.position;
            statics.push(Primitive {
                shape: cylinder(x, y, t.trunk_radius, t.canopy_height),
                label: class::TRUNK,
                instance: 0,
            });
            let (cx, cy) = (x + t.canopy_offset[0], y + t.canopy_offset[1]);
            statics.push(Primitive {
                shape: Shape::Sphere {
                    center: Vec3::new(
                        cx as f32,
                        cy as f32,
                        (g.height(cx, cy) + t.canopy_height) as f32,
                    ),
                    radius: t.canopy_radius as f32,
                },
                label: class::VEGETATION,
                instance: 0,
            });
        }
        for p in &s.poles {
            statics.push(Primitive {
                shape: cylinder(p.position[0], p.position[1], p.radius, p.height),
                label: class::POLE,
                instance: 0,
            });
        }
        for r in &s.roadside {
            statics.push(Primitive {
                shape: cylinder(
                    r.position[0],
                    r.position[1],
                    r.pole_radius,
                    r.position[2] - 0.3,
                ),
                label: class::POLE,
                instance: 0,
            });
        }
        for f in &s.fences {
            let (dx, dy) = (f.to[0] - f.from[0], f.to[1] - f.from[1]);
            let len = dx.hypot(dy);
            let pieces = (len / MAX_PIECE).ceil().max(1.0) as usize;
            let heading = dy.atan2(dx);
            for k in 0..pieces {
                let m = (k as f64 + 0.5) / pieces as f64;
                statics.push(Primitive {
                    shape: boxed(
                        f.from[0] + m * dx,
                        f.from[1] + m * dy,
                        heading,
                        len / pieces as f64,
                        f.thickness,
                        f.height,
                    ),
                    label: class::FENCE,
                    instance: 0,
                });
            }
        }
        let mut users = Vec::new();
        let mut next: u16 = 1;
        for v in &s.vehicles {
            users.push(User {
                class: UserClass::Car,
                length: v.length,
                width: v.width,
                height: v.height,
                plan: v.path.plan()?,
                instance: next,
            });
            next += 1;
        }
        for u in &s.road_users {
            users.push(User {
                class: u.class,
                length: u.length,
                width: u.width,
                height: u.height,
                plan: u.path.plan()?,
                instance: next,
            });
            next += 1;
        }
        let mut parked = Vec::new();
        for c in &s.parked_cars {
            parked.push(Parked {
                car: *c,
                instance: next,
            });
            next += 1;
        }
        Ok(World {
            ground,
            statics,
            users,
            parked,
        })
    }

    /// Road users present at `t`, with their states.
    pub(crate) fn users_at(&self, t: f64) -> Vec<(&User, UserState)> {
        self.users
            .iter()
            .filter_map(|u| u.plan.state_at(t).map(|s| (u, s)))
            .collect()
    }

    /// The box of a road user or parked car at a position.
    fn user_box(&self, x: f64, y: f64, heading: f64, l: f64, w: f64, h: f64) -> Shape {
        let g = self.ground.ground();
        let base = g.height(x, y);
        // A small clearance keeps the box off the ground plane.
        let (z0, z1) = (base + 0.02, base + h);
        let half = Vec3::new((l / 2.0) as f32, (w / 2.0) as f32, (0.5 * (z1 - z0)) as f32);
        if g.is_level() {
            return Shape::Box {
                center: Vec3::new(x as f32, y as f32, (0.5 * (z0 + z1)) as f32),
                half,
                heading: heading as f32,
            };
        }
        // On a slope the box is pitched and rolled with the ground, as the
        // equipped vehicles' bodies are (`Ground::body_rotation`): its base
        // stays 0.02 m above the road along its whole length, above the
        // point (x, y) where its wheels stand.
        let r = g.body_rotation(heading).to_rotation_matrix();
        let m = r.matrix();
        let up = nalgebra::Vector3::new(0.0, 0.0, 0.02 + half.z as f64);
        let c = nalgebra::Vector3::new(x, y, base) + r * up;
        let col = |j: usize| Vec3::new(m[(0, j)] as f32, m[(1, j)] as f32, m[(2, j)] as f32);
        Shape::TiltedBox {
            center: Vec3::new(c.x as f32, c.y as f32, c.z as f32),
            half,
            rotation: glam::Mat3::from_cols(col(0), col(1), col(2)),
        }
    }

    /// Primitives that exist only at some instants (road users, parked cars) at `t`.
    pub(crate) fn dynamic_at(&self, t: f64) -> Vec<Primitive> {
        let mut out = Vec::new();
        for (u, s) in self.users_at(t) {
            out.push(Primitive {
                shape: self.user_box(s.x, s.y, s.heading, u.length, u.width, u.height),
                label: u.class.semantic_kitti(s.moving),
                instance: u.instance,
            });
        }
        for p in &self.parked {
            if p.car.present_at(t) {
                let c = &p.car;
                out.push(Primitive {
                    shape: self.user_box(
                        c.center[0],
                        c.center[1],
                        c.heading,
                        c.length,
                        c.width,
                        c.height,
                    ),
                    label: class::CAR,
                    instance: p.instance,
                });
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shapes::Shape;

    /// On a slope a parked car's box is pitched and rolled with the ground:
    /// every corner of its base stands 0.02 m above the road (no wedge of
    /// gap under one end for rays to pass through, no end buried), and its
    /// footprint stays centred where the scenario puts the car.
    #[test]
    fn parked_cars_stand_on_sloped_ground() {
        let mut s = Scenario::default();
        s.ground.slope_x = 0.12;
        s.ground.slope_y = -0.03;
        let w = World::new(&s).unwrap();
        let g = s.ground;
        let boxes = w.dynamic_at(0.0);
        assert!(!boxes.is_empty());
        for p in boxes {
            let Shape::TiltedBox {
                center,
                half,
                rotation,
            } = p.shape
            else {
                panic!("a road user or parked car on a slope is a tilted box");
            };
            for (u, v) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
                let c = center + rotation * (half * glam::Vec3::new(u, v, -1.0));
                let gap = c.z as f64 - g.height(c.x as f64, c.y as f64);
                assert!(
                    (gap - 0.02).abs() < 1e-3,
                    "base corner {c} is {gap:.3} m above the ground"
                );
            }
            let ([x, y], _, _, _) = p.shape.box_footprint().unwrap();
            let base = center - rotation * glam::Vec3::new(0.0, 0.0, half.z);
            assert!((base.x - x).abs() < 0.2 && (base.y - y).abs() < 0.2);
        }
        // Level ground keeps the yawed box.
        let w = World::new(&Scenario::default()).unwrap();
        assert!(w
            .dynamic_at(0.0)
            .iter()
            .all(|p| matches!(p.shape, Shape::Box { .. })));
    }
}
