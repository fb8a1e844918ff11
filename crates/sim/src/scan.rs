//! One LiDAR scan: a ray per beam and azimuth column, range noise, dropouts,
//! intensity, and SemanticKITTI labels from what each ray hit.
//!
//! Points are in the sensor frame (x forward, y left, z up), ordered by azimuth
//! column then beam (ring 0 = lowest beam). The sweep is instantaneous: every
//! ray of a frame sees the world at the frame's time (as a motion-compensated
//! scan would), so per-point time offsets are not filled.

use glam::Vec3;
use rand::Rng;
use rand_distr::StandardNormal;

use crate::caster::{ColumnCaster, Hit};
use crate::ground::GroundMap;
use crate::reference::{parry_cast, ParryScene};
use crate::scan_buffer::ChunkOut;
use crate::scenario::Noise;
use crate::seed::{self, Stream};
use crate::shapes::Primitive;

/// Columns per independent random stream (and per parallel task).
pub(crate) const CHUNK: usize = 60;

/// Beam and azimuth tables of a sensor.
#[derive(Debug, Clone)]
pub(crate) struct Beams {
    pub elev: Vec<f32>,
    pub cos_el: Vec<f32>,
    pub sin_el: Vec<f32>,
    pub cos_az: Vec<f32>,
    pub sin_az: Vec<f32>,
}

impl Beams {
    pub(crate) fn new(elev_deg: &[f32], steps: usize) -> Beams {
        let elev: Vec<f32> = elev_deg.iter().map(|e| e.to_radians()).collect();
        let az: Vec<f64> = (0..steps)
            .map(|j| std::f64::consts::TAU * j as f64 / steps as f64)
            .collect();
        Beams {
            cos_el: elev.iter().map(|e| e.cos()).collect(),
            sin_el: elev.iter().map(|e| e.sin()).collect(),
            elev,
            cos_az: az.iter().map(|a| a.cos() as f32).collect(),
            sin_az: az.iter().map(|a| a.sin() as f32).collect(),
        }
    }

    pub(crate) fn steps(&self) -> usize {
        self.cos_az.len()
    }

    /// Sensor-frame unit direction of beam `i` at column `j`.
    #[inline]
    pub(crate) fn dir(&self, i: usize, j: usize) -> Vec3 {
        Vec3::new(
            self.cos_el[i] * self.cos_az[j],
            self.cos_el[i] * self.sin_az[j],
            self.sin_el[i],
        )
    }
}

/// Which caster answers a ray.
pub(crate) enum Caster<'a> {
    /// The fast column caster.
    Fast(ColumnCaster<'a>),
    /// parry3d, for reference runs.
    Parry {
        statics: &'a ParryScene,
        frame: ParryScene,
        static_len: u32,
        origin: Vec3,
        max: f32,
        slope: (f32, f32),
        exclude: u16,
    },
}

impl Caster<'_> {
    /// Casts the ray of column `col`, elevation `elev`, world direction `d_world`
    /// (the sensor → world rotation of the scan times the sensor-frame direction).
    #[inline]
    fn cast(&self, col: usize, elev: f32, d_world: Vec3) -> Option<(f32, Hit)> {
        match self {
            Caster::Fast(c) => c.cast(col, elev, d_world),
            Caster::Parry {
                statics,
                frame,
                static_len,
                origin,
                max,
                slope,
                exclude,
            } => parry_cast(
                statics,
                frame,
                *static_len,
                *origin,
                d_world,
                *max,
                *slope,
                *exclude,
            ),
        }
    }
}

/// Typical reflectivity of a SemanticKITTI class, for intensities in [0, 1].
const fn reflectivity(label: u16) -> f32 {
    match label {
        40 => 0.15,
        48 => 0.30,
        72 => 0.35,
        50 => 0.45,
        51 => 0.40,
        70 => 0.30,
        71 => 0.25,
        80 => 0.55,
        10 | 252 => 0.60,
        31 | 253 => 0.45,
        _ => 0.35,
    }
}

/// [`reflectivity`] of the labels below 256, as a table: one load instead of
/// a branchy match per point.
const REFLECTIVITY: [f32; 256] = {
    let mut t = [0.0; 256];
    let mut i = 0;
    while i < 256 {
        t[i] = reflectivity(i as u16);
        i += 1;
    }
    t
};

#[inline]
fn reflectivity_fast(label: u16) -> f32 {
    match REFLECTIVITY.get(label as usize) {
        Some(&r) => r,
        None => reflectivity(label),
    }
}

/// Everything a chunk of a scan needs.
pub(crate) struct ScanJob<'a> {
    pub beams: &'a Beams,
    pub caster: &'a Caster<'a>,
    pub prims: &'a [Primitive],
    pub ground: &'a GroundMap,
    /// Sensor origin in the world (f64, for ground labels).
    pub origin: [f64; 3],
    /// Sensor → world rotation (the casters' rotation too).
    pub rot: glam::Mat3,
    pub noise: Noise,
    pub min_range: f32,
    pub seed: u64,
    pub frame: u64,
    pub source: u64,
}

impl ScanJob<'_> {
    /// Points of a chunk at most (the last chunk may have fewer rays).
    pub(crate) fn rays_per_chunk(&self) -> usize {
        CHUNK * self.beams.elev.len()
    }

    /// Simulates chunk `c` (columns `c·CHUNK ..`) into `out` (room for its
    /// rays); returns the number of points, the first ones of `out`.
    pub(crate) fn run_chunk(&self, c: usize, mut out: ChunkOut<'_>) -> usize {
        let mut rng = seed::rng(self.seed, Stream::Scan, self.frame, self.source, c as u64);
        let steps = self.beams.steps();
        let nb = self.beams.elev.len();
        let cols = (c * CHUNK)..((c + 1) * CHUNK).min(steps);
        let sigma = self.noise.range_sigma_m as f32;
        let dropout = self.noise.dropout as f32;
        let mut k = 0;
        for j in cols {
            for i in 0..nb {
                let ds = self.beams.dir(i, j);
                let dw = self.rot * ds;
                // Always three draws per ray, so streams stay aligned across casters.
                let u_drop: f32 = rng.gen();
                let n: f32 = rng.sample(StandardNormal);
                let u_int: f32 = rng.gen();
                let Some((t, hit)) = self.caster.cast(j, self.beams.elev[i], dw) else {
                    continue;
                };
                if u_drop < dropout {
                    continue;
                }
                let r = t + sigma * n;
                if r < self.min_range {
                    continue;
                }
                let (label, instance) = match hit {
                    Hit::Ground => {
                        let x = self.origin[0] + (dw.x * t) as f64;
                        let y = self.origin[1] + (dw.y * t) as f64;
                        (self.ground.label_at(x, y), 0)
                    }
                    Hit::Primitive(p) => {
                        let p = &self.prims[p as usize];
                        (p.label, p.instance)
                    }
                };
                let fall = 1.0 - 0.3 * (t / 100.0).min(1.0);
                let it = (reflectivity_fast(label) * fall + (u_int - 0.5) * 0.06).clamp(0.0, 1.0);
                out.set(k, ds * r, it, i as u16, label, instance);
                k += 1;
            }
        }
        k
    }
}
