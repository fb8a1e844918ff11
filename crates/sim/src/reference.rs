//! The reference ray caster: parry3d shapes in parry3d BVHs — one over the
//! static scene (built once), one over the primitives of a frame (road users,
//! parked cars) — plus the ground as a parry3d half-space.
//!
//! It is the ground truth of the fast [`ColumnCaster`](crate::caster::ColumnCaster)
//! (tests compare them on random rays) and can drive a whole simulation
//! ([`Backend::Parry`](crate::Backend::Parry)).

use glam::Vec3;
use nalgebra::{Isometry3, Point3, Translation3, Unit, UnitQuaternion, Vector3};
use parry3d::query::{Ray, RayCast};
use parry3d::shape::{Compound, HalfSpace, SharedShape};

use crate::caster::Hit;
use crate::shapes::{Primitive, Shape};

/// A parry3d scene over a list of primitives (indices are kept).
pub struct ParryScene {
    compound: Option<Compound>,
    instances: Vec<u16>,
}

/// parry3d shape and placement of a primitive.
pub fn parry_shape(s: &Shape) -> (Isometry3<f32>, SharedShape) {
    match *s {
        Shape::Box {
            center,
            half,
            heading,
        } => (
            Isometry3::from_parts(
                Translation3::new(center.x, center.y, center.z),
                UnitQuaternion::from_euler_angles(0.0, 0.0, heading),
            ),
            SharedShape::cuboid(half.x, half.y, half.z),
        ),
        Shape::TiltedBox {
            center,
            half,
            rotation,
        } => (
            Isometry3::from_parts(
                Translation3::new(center.x, center.y, center.z),
                UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
                    nalgebra::Matrix3::from_column_slice(&rotation.to_cols_array()),
                )),
            ),
            SharedShape::cuboid(half.x, half.y, half.z),
        ),
        Shape::Cylinder {
            x,
            y,
            radius,
            z0,
            z1,
        } => (
            // parry3d cylinders run along their local y: turn y onto z.
            Isometry3::from_parts(
                Translation3::new(x, y, 0.5 * (z0 + z1)),
                UnitQuaternion::from_euler_angles(std::f32::consts::FRAC_PI_2, 0.0, 0.0),
            ),
            SharedShape::cylinder(0.5 * (z1 - z0), radius),
        ),
        Shape::Sphere { center, radius } => (
            Isometry3::translation(center.x, center.y, center.z),
            SharedShape::ball(radius),
        ),
    }
}

impl ParryScene {
    /// Builds the BVH over the primitives.
    pub fn new(prims: &[Primitive]) -> ParryScene {
        let shapes: Vec<_> = prims.iter().map(|p| parry_shape(&p.shape)).collect();
        ParryScene {
            compound: (!shapes.is_empty()).then(|| Compound::new(shapes)),
            instances: prims.iter().map(|p| p.instance).collect(),
        }
    }

    /// First hit (distance, primitive index) of the ray `o + t d` (d unit) up to
    /// `max`, skipping primitives of instance `exclude` (0 = none) and shapes
    /// containing `o`.
    pub fn cast(&self, o: Vec3, d: Vec3, max: f32, exclude: u16) -> Option<(f32, u32)> {
        let c = self.compound.as_ref()?;
        let ray = Ray::new(Point3::new(o.x, o.y, o.z), Vector3::new(d.x, d.y, d.z));
        let shapes = c.shapes();
        c.bvh()
            .cast_ray(&ray, max, |i, best| {
                if exclude != 0 && self.instances[i as usize] == exclude {
                    return None;
                }
                let (iso, shape) = &shapes[i as usize];
                // solid = true: a ray starting inside reports 0; those are
                // dropped, as the fast caster does.
                shape.cast_ray(iso, &ray, best, true).filter(|&t| t > 0.0)
            })
            .map(|(i, t)| (t, i))
    }
}

/// The ground plane `z = sx·x + sy·y` as a parry3d half-space: distance of its hit.
pub fn parry_ground(o: Vec3, d: Vec3, slope: (f32, f32), max: f32) -> Option<f32> {
    let n = Unit::new_normalize(Vector3::new(-slope.0, -slope.1, 1.0));
    let hs = HalfSpace::new(n);
    let ray = Ray::new(Point3::new(o.x, o.y, o.z), Vector3::new(d.x, d.y, d.z));
    hs.cast_ray(&Isometry3::identity(), &ray, max, false)
}

/// Reference cast against a static scene and a frame scene (indices of the
/// frame scene are offset by `static_len`), and the ground.
#[allow(clippy::too_many_arguments)]
pub fn parry_cast(
    statics: &ParryScene,
    frame: &ParryScene,
    static_len: u32,
    o: Vec3,
    d: Vec3,
    max: f32,
    slope: (f32, f32),
    exclude: u16,
) -> Option<(f32, Hit)> {
    let mut best: Option<(f32, Hit)> = parry_ground(o, d, slope, max).map(|t| (t, Hit::Ground));
    let lim = |b: &Option<(f32, Hit)>| b.map_or(max, |x| x.0);
    if let Some((t, i)) = statics.cast(o, d, lim(&best), exclude) {
        if t < lim(&best) {
            best = Some((t, Hit::Primitive(i)));
        }
    }
    if let Some((t, i)) = frame.cast(o, d, lim(&best), exclude) {
        if t < lim(&best) {
            best = Some((t, Hit::Primitive(static_len + i)));
        }
    }
    best
}
