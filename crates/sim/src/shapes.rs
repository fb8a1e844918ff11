//! Scene primitives (yawed and tilted boxes, vertical cylinders, spheres) and their exact
//! ray intersections, in f32 world coordinates (ENU metres).
//!
//! Every primitive carries its SemanticKITTI class and instance id, so a hit
//! gives the point's labels directly.

use glam::{Mat3, Vec3};

/// The geometry of a primitive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A box rotated about z: centre, half extents (along its own axes), heading.
    Box {
        /// Centre (m).
        center: Vec3,
        /// Half extents along the box's length, width and height axes (m).
        half: Vec3,
        /// Heading of the length axis (rad from +x).
        heading: f32,
    },
    /// A box of any orientation: road users and parked cars on sloped
    /// ground, pitched and rolled with it.
    TiltedBox {
        /// Centre (m).
        center: Vec3,
        /// Half extents along the box's length, width and height axes (m).
        half: Vec3,
        /// Box axes → ENU: the columns are the length, width and height axes.
        rotation: Mat3,
    },
    /// A vertical cylinder from `z0` to `z1`.
    Cylinder {
        /// Axis position x (m).
        x: f32,
        /// Axis position y (m).
        y: f32,
        /// Radius (m).
        radius: f32,
        /// Bottom height (m).
        z0: f32,
        /// Top height (m).
        z1: f32,
    },
    /// A sphere.
    Sphere {
        /// Centre (m).
        center: Vec3,
        /// Radius (m).
        radius: f32,
    },
}

/// A primitive with its labels.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Primitive {
    /// Geometry.
    pub shape: Shape,
    /// SemanticKITTI class id of points on it.
    pub label: u16,
    /// Instance id (0 for structures, one per road user).
    pub instance: u16,
}

impl Shape {
    /// Bounding sphere (centre, radius).
    pub fn bounding_sphere(&self) -> (Vec3, f32) {
        match *self {
            Shape::Box { center, half, .. } | Shape::TiltedBox { center, half, .. } => {
                (center, half.length())
            }
            Shape::Cylinder {
                x,
                y,
                radius,
                z0,
                z1,
            } => {
                let hz = 0.5 * (z1 - z0);
                (Vec3::new(x, y, 0.5 * (z0 + z1)), radius.hypot(hz))
            }
            Shape::Sphere { center, radius } => (center, radius),
        }
    }

    /// Distance along the ray `o + t d` (d unit) to the first entry into the
    /// shape, `None` if missed or if `o` is inside (a sensor never sees its
    /// own enclosure).
    #[inline]
    pub fn ray_entry(&self, o: Vec3, d: Vec3) -> Option<f32> {
        match *self {
            Shape::Box {
                center,
                half,
                heading,
            } => {
                let (s, c) = heading.sin_cos();
                slab(to_box_frame(o - center, c, s), to_box_frame(d, c, s), half)
            }
            Shape::TiltedBox {
                center,
                half,
                rotation,
            } => {
                let rt = rotation.transpose();
                slab(rt * (o - center), rt * d, half)
            }
            Shape::Cylinder {
                x,
                y,
                radius,
                z0,
                z1,
            } => cylinder_entry(o.x - x, o.y - y, radius * radius, z0 - o.z, z1 - o.z, d),
            Shape::Sphere { center, radius } => {
                let p = o - center;
                if p.length_squared() <= radius * radius {
                    return None;
                }
                sphere_entry(p, radius * radius, d)
            }
        }
    }

    /// The footprint of a box seen from above: centre (x, y), heading of its
    /// length axis and half length and width along the ground (m); `None` for
    /// the other shapes.
    pub fn box_footprint(&self) -> Option<([f32; 2], f32, f32, f32)> {
        match *self {
            Shape::Box {
                center,
                half,
                heading,
            } => Some(([center.x, center.y], heading, half.x, half.y)),
            Shape::TiltedBox {
                center,
                half,
                rotation,
            } => {
                let (ax, ay) = (rotation.x_axis, rotation.y_axis);
                Some((
                    [center.x, center.y],
                    ax.y.atan2(ax.x),
                    half.x * ax.truncate().length(),
                    half.y * ay.truncate().length(),
                ))
            }
            _ => None,
        }
    }

    /// `true` if the point is inside or on the shape.
    pub fn contains(&self, p: Vec3) -> bool {
        match *self {
            Shape::Box {
                center,
                half,
                heading,
            } => {
                let (s, c) = heading.sin_cos();
                let l = to_box_frame(p - center, c, s);
                l.x.abs() <= half.x && l.y.abs() <= half.y && l.z.abs() <= half.z
            }
            Shape::TiltedBox {
                center,
                half,
                rotation,
            } => {
                let l = rotation.transpose() * (p - center);
                l.x.abs() <= half.x && l.y.abs() <= half.y && l.z.abs() <= half.z
            }
            Shape::Cylinder {
                x,
                y,
                radius,
                z0,
                z1,
            } => (p.x - x).hypot(p.y - y) <= radius && p.z >= z0 && p.z <= z1,
            Shape::Sphere { center, radius } => p.distance(center) <= radius,
        }
    }
}

/// A world vector in the frame of a box of heading cosine `c` and sine `s`
/// (the inverse yaw rotation).
#[inline(always)]
pub(crate) fn to_box_frame(v: Vec3, c: f32, s: f32) -> Vec3 {
    Vec3::new(c * v.x + s * v.y, -s * v.x + c * v.y, v.z)
}

/// Entry distance along the unit direction `d` into a vertical cylinder, from
/// an origin at `(px, py)` relative to the axis, with squared radius `r2` and
/// z range `z0..z1` relative to the origin (see [`Shape::ray_entry`]).
#[inline(always)]
pub(crate) fn cylinder_entry(px: f32, py: f32, r2: f32, z0: f32, z1: f32, d: Vec3) -> Option<f32> {
    let a = d.x * d.x + d.y * d.y;
    let (mut t_in, mut t_out);
    if a < 1e-12 {
        if px * px + py * py > r2 {
            return None;
        }
        t_in = f32::NEG_INFINITY;
        t_out = f32::INFINITY;
    } else {
        // Closest approach first: stable for far, grazing rays.
        let tc = -(px * d.x + py * d.y) / a;
        let (qx, qy) = (px + tc * d.x, py + tc * d.y);
        let h2 = r2 - (qx * qx + qy * qy);
        if h2 < 0.0 {
            return None;
        }
        let half = (h2 / a).sqrt();
        t_in = tc - half;
        t_out = tc + half;
    }
    if d.z.abs() < 1e-12 {
        if 0.0 < z0 || 0.0 > z1 {
            return None;
        }
    } else {
        let inv = 1.0 / d.z;
        let (ta, tb) = (z0 * inv, z1 * inv);
        t_in = t_in.max(ta.min(tb));
        t_out = t_out.min(ta.max(tb));
    }
    (t_in <= t_out && t_in > 0.0).then_some(t_in)
}

/// Entry distance along the unit direction `d` into a sphere of squared radius
/// `r2`, from an origin at `p` relative to the centre (outside the sphere).
#[inline(always)]
pub(crate) fn sphere_entry(p: Vec3, r2: f32, d: Vec3) -> Option<f32> {
    // Closest approach first: stable for far, grazing rays.
    let tc = -p.dot(d);
    let q = p + tc * d;
    let h2 = r2 - q.length_squared();
    if h2 < 0.0 {
        return None;
    }
    let t = tc - h2.sqrt();
    (t > 0.0).then_some(t)
}

/// Slab test of a ray against a centred axis-aligned box.
#[inline]
pub(crate) fn slab(o: Vec3, d: Vec3, h: Vec3) -> Option<f32> {
    slab_below(o, d, h, f32::INFINITY)
}

/// [`slab`], except that `None` also comes early once the entry reaches
/// `limit` (it only grows axis by axis) or passes the exit (which only shrinks):
/// the same answer as `slab(..).filter(|&t| t < limit)`.
#[inline(always)]
pub(crate) fn slab_below(o: Vec3, d: Vec3, h: Vec3, limit: f32) -> Option<f32> {
    let mut t_in = f32::NEG_INFINITY;
    let mut t_out = f32::INFINITY;
    for (oi, di, hi) in [(o.x, d.x, h.x), (o.y, d.y, h.y), (o.z, d.z, h.z)] {
        if di.abs() < 1e-12 {
            if oi.abs() > hi {
                return None;
            }
        } else {
            let inv = 1.0 / di;
            let (a, b) = ((-hi - oi) * inv, (hi - oi) * inv);
            // Plain selects, not `f32::min`/`max`: no NaN can occur (|di| >=
            // 1e-12, finite o and h), so only their NaN handling is saved. On a
            // tie (±0 included) the pick may differ only in the sign of a zero,
            // which no comparison below sees and which is never returned (t > 0).
            let (near, far) = if a < b { (a, b) } else { (b, a) };
            if near > t_in {
                t_in = near;
            }
            if far < t_out {
                t_out = far;
            }
            if t_in >= limit || t_in > t_out {
                return None;
            }
        }
    }
    (t_in <= t_out && t_in > 0.0 && t_in < limit).then_some(t_in)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hits_at_the_expected_distances() {
        let o = Vec3::ZERO;
        let x = Vec3::X;
        let b = Shape::Box {
            center: Vec3::new(10.0, 0.0, 0.0),
            half: Vec3::new(1.0, 2.0, 3.0),
            heading: 0.0,
        };
        assert!((b.ray_entry(o, x).unwrap() - 9.0).abs() < 1e-5);
        let rotated = Shape::Box {
            center: Vec3::new(10.0, 0.0, 0.0),
            half: Vec3::new(1.0, 2.0, 3.0),
            heading: std::f32::consts::FRAC_PI_2,
        };
        assert!((rotated.ray_entry(o, x).unwrap() - 8.0).abs() < 1e-5);
        let cyl = Shape::Cylinder {
            x: 5.0,
            y: 0.0,
            radius: 0.5,
            z0: -1.0,
            z1: 1.0,
        };
        assert!((cyl.ray_entry(o, x).unwrap() - 4.5).abs() < 1e-5);
        assert!(cyl.ray_entry(Vec3::new(0.0, 0.0, 2.0), x).is_none());
        // Down onto the cylinder's top cap.
        let down = Shape::Cylinder {
            x: 0.0,
            y: 0.0,
            radius: 1.0,
            z0: 0.0,
            z1: 1.0,
        };
        assert!((down.ray_entry(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z).unwrap() - 2.0).abs() < 1e-5);
        let sph = Shape::Sphere {
            center: Vec3::new(0.0, 7.0, 0.0),
            radius: 2.0,
        };
        assert!((sph.ray_entry(o, Vec3::Y).unwrap() - 5.0).abs() < 1e-5);
        assert!(sph.ray_entry(o, -Vec3::Y).is_none());
        // Inside: no hit.
        assert!(b.ray_entry(Vec3::new(10.0, 0.0, 0.0), x).is_none());
        assert!(b.contains(Vec3::new(10.5, 1.5, -2.5)));
    }
}
