//! The fast ray caster of one rotating sensor at one instant.
//!
//! A rotating LiDAR fires its beams in azimuth columns. For each column the
//! caster keeps the primitives whose bounding sphere can meet a ray of that
//! azimuth (in the sensor frame) within the maximum range, sorted by their
//! nearest possible distance, each with the elevation band it can cover. A ray
//! starts from the analytic ground-plane hit and tests candidates in order until
//! the next one cannot be nearer. The result is exact for the primitives (same
//! hits as parry3d, see the tests), at a cost of a few candidates per ray.

use glam::{Mat3, Vec3};

use crate::shapes::{cylinder_entry, slab_below, sphere_entry, to_box_frame, Primitive, Shape};

/// What a ray hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Hit {
    /// The ground plane.
    Ground,
    /// Primitive number `i` of the caster's list.
    Primitive(u32),
}

/// A primitive with everything that depends only on the sensor origin
/// precomputed, so a ray costs only its direction-dependent part.
#[derive(Debug, Clone, Copy)]
enum Prepared {
    /// Box: origin in the box frame, heading cosine and sine, half extents.
    Box {
        lo: Vec3,
        c: f32,
        s: f32,
        half: Vec3,
    },
    /// Tilted box: origin in the box frame, world → box rotation, half extents.
    TiltedBox { lo: Vec3, rt: Mat3, half: Vec3 },
    /// Vertical cylinder: origin relative to the axis, squared radius, z range relative to the origin.
    Cylinder {
        px: f32,
        py: f32,
        r2: f32,
        z0: f32,
        z1: f32,
    },
    /// Sphere: origin relative to the centre, squared radius.
    Sphere { p: Vec3, r2: f32 },
    /// The origin is inside: never hit.
    Never,
}

impl Prepared {
    fn new(shape: &Shape, o: Vec3) -> Prepared {
        let out = match *shape {
            Shape::Box {
                center,
                half,
                heading,
            } => {
                let (s, c) = heading.sin_cos();
                let lo = to_box_frame(o - center, c, s);
                Prepared::Box { lo, c, s, half }
            }
            Shape::TiltedBox {
                center,
                half,
                rotation,
            } => {
                let rt = rotation.transpose();
                Prepared::TiltedBox {
                    lo: rt * (o - center),
                    rt,
                    half,
                }
            }
            Shape::Cylinder {
                x,
                y,
                radius,
                z0,
                z1,
            } => Prepared::Cylinder {
                px: o.x - x,
                py: o.y - y,
                r2: radius * radius,
                z0: z0 - o.z,
                z1: z1 - o.z,
            },
            Shape::Sphere { center, radius } => Prepared::Sphere {
                p: o - center,
                r2: radius * radius,
            },
        };
        if shape.contains(o) {
            Prepared::Never
        } else {
            out
        }
    }

    /// Entry distance along the unit direction `d` (see [`Shape::ray_entry`]),
    /// or `None` if there is none or it is not below `limit` (boxes may stop early).
    #[inline]
    fn entry_below(&self, d: Vec3, limit: f32) -> Option<f32> {
        let t = match *self {
            Prepared::Box { lo, c, s, half } => {
                return slab_below(lo, to_box_frame(d, c, s), half, limit)
            }
            Prepared::TiltedBox { lo, rt, half } => return slab_below(lo, rt * d, half, limit),
            Prepared::Cylinder { px, py, r2, z0, z1 } => cylinder_entry(px, py, r2, z0, z1, d),
            Prepared::Sphere { p, r2 } => sphere_entry(p, r2, d),
            Prepared::Never => None,
        };
        t.filter(|&t| t < limit)
    }
}

/// Distance from `o` to the nearest point of the shape (a lower bound of any hit distance).
fn near_distance(shape: &Shape, o: Vec3) -> f32 {
    match *shape {
        Shape::Box {
            center,
            half,
            heading,
        } => {
            let (s, c) = heading.sin_cos();
            let l = to_box_frame(o - center, c, s);
            (l.abs() - half).max(Vec3::ZERO).length()
        }
        Shape::TiltedBox {
            center,
            half,
            rotation,
        } => {
            let l = rotation.transpose() * (o - center);
            (l.abs() - half).max(Vec3::ZERO).length()
        }
        Shape::Cylinder {
            x,
            y,
            radius,
            z0,
            z1,
        } => {
            let radial = ((o.x - x).hypot(o.y - y) - radius).max(0.0);
            let vertical = (z0 - o.z).max(o.z - z1).max(0.0);
            radial.hypot(vertical)
        }
        Shape::Sphere { center, radius } => (o.distance(center) - radius).max(0.0),
    }
}

/// A candidate of a column.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    prim: u32,
    near: f32,
    el_lo: f32,
    el_hi: f32,
}

/// Per-column candidate lists for one sensor pose.
#[derive(Debug, Clone)]
pub struct ColumnCaster<'a> {
    prepared: Vec<Prepared>,
    _prims: std::marker::PhantomData<&'a [Primitive]>,
    origin: Vec3,
    rot: Mat3,
    steps: usize,
    max_range: f32,
    /// Ground plane: normal (unnormalised, z = 1) with n·p = 0 on the ground.
    ground_n: Vec3,
    offsets: Vec<u32>,
    cands: Vec<Candidate>,
}

const EPS: f32 = 1e-4;

impl<'a> ColumnCaster<'a> {
    /// Indexes `prims` for a sensor at `origin` with sensor → world rotation `rot`,
    /// `steps` azimuth columns (column j at azimuth 2πj/steps from the sensor's +x),
    /// ignoring primitives of instance `exclude` (the sensor's own vehicle; 0 = none).
    pub fn new(
        prims: &'a [Primitive],
        origin: Vec3,
        rot: Mat3,
        steps: usize,
        max_range: f32,
        slope: (f32, f32),
        exclude: u16,
    ) -> Self {
        let tau = std::f32::consts::TAU;
        let daz = tau / steps as f32;
        let rt = rot.transpose();
        let mut lists: Vec<(Candidate, usize, usize)> = Vec::new();
        for (i, p) in prims.iter().enumerate() {
            if exclude != 0 && p.instance == exclude {
                continue;
            }
            let (c, r) = p.shape.bounding_sphere();
            let v = rt * (c - origin);
            let dist = v.length();
            let near = near_distance(&p.shape, origin).max(dist - r).max(0.0);
            if near > max_range {
                continue;
            }
            let (el_lo, el_hi) = if dist <= r {
                (-tau, tau)
            } else {
                let el = (v.z / dist).asin();
                let half = (r / dist).min(1.0).asin();
                (el - half - EPS, el + half + EPS)
            };
            let hxy = v.x.hypot(v.y);
            let cand = Candidate {
                prim: i as u32,
                near,
                el_lo,
                el_hi,
            };
            if hxy <= r {
                lists.push((cand, 0, steps));
                continue;
            }
            let az = v.y.atan2(v.x);
            let half = (r / hxy).asin() + EPS;
            let first = ((az - half) / daz).ceil() as i64;
            let last = ((az + half) / daz).floor() as i64;
            let count = ((last - first + 1).max(0) as usize).min(steps);
            let start = first.rem_euclid(steps as i64) as usize;
            lists.push((cand, start, count));
        }
        // Counting sort into columns.
        let mut counts = vec![0u32; steps + 1];
        for &(_, start, count) in &lists {
            for k in 0..count {
                counts[(start + k) % steps] += 1;
            }
        }
        let mut offsets = vec![0u32; steps + 1];
        for j in 0..steps {
            offsets[j + 1] = offsets[j] + counts[j];
        }
        let mut fill = offsets.clone();
        let mut cands = vec![
            Candidate {
                prim: 0,
                near: 0.0,
                el_lo: 0.0,
                el_hi: 0.0
            };
            offsets[steps] as usize
        ];
        for &(cand, start, count) in &lists {
            for k in 0..count {
                let j = (start + k) % steps;
                cands[fill[j] as usize] = cand;
                fill[j] += 1;
            }
        }
        for j in 0..steps {
            cands[offsets[j] as usize..offsets[j + 1] as usize]
                .sort_unstable_by(|a, b| a.near.total_cmp(&b.near).then(a.prim.cmp(&b.prim)));
        }
        let prepared = prims
            .iter()
            .map(|p| Prepared::new(&p.shape, origin))
            .collect();
        ColumnCaster {
            prepared,
            _prims: std::marker::PhantomData,
            origin,
            rot,
            steps,
            max_range,
            ground_n: Vec3::new(-slope.0, -slope.1, 1.0),
            offsets,
            cands,
        }
    }

    /// Number of azimuth columns.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// The world direction of a sensor-frame direction.
    #[inline]
    pub fn world_dir(&self, d_sensor: Vec3) -> Vec3 {
        self.rot * d_sensor
    }

    /// Casts the ray of column `col` with sensor-frame elevation `elev` (rad)
    /// and world direction `d` (unit). Returns the distance and what was hit.
    #[inline]
    pub fn cast(&self, col: usize, elev: f32, d: Vec3) -> Option<(f32, Hit)> {
        let mut best = self.max_range;
        let mut hit = None;
        let nd = self.ground_n.dot(d);
        if nd < 0.0 {
            let t = -self.ground_n.dot(self.origin) / nd;
            if t > 0.0 && t <= best {
                best = t;
                hit = Some(Hit::Ground);
            }
        }
        let (a, b) = (self.offsets[col] as usize, self.offsets[col + 1] as usize);
        for c in &self.cands[a..b] {
            if c.near >= best {
                break;
            }
            if elev < c.el_lo || elev > c.el_hi {
                continue;
            }
            if let Some(t) = self.prepared[c.prim as usize].entry_below(d, best) {
                best = t;
                hit = Some(Hit::Primitive(c.prim));
            }
        }
        hit.map(|h| (best, h))
    }
}
