//! Sensor height and near-field ground plane: the densest level of the lowest
//! returns near the sensor, then a robust least-squares plane through them.
//!
//! The plane is the reference of the later stages: heights are handled as
//! residuals above it, so a tilted sensor or a uniform slope costs nothing.

/// A ground plane `z = a·x + b·y + c` in the sensor frame (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GroundPlane {
    /// Slope along x.
    pub a: f32,
    /// Slope along y.
    pub b: f32,
    /// Height at the sensor's foot (negative sensor height).
    pub c: f32,
}

impl GroundPlane {
    /// A level plane at height `c`.
    pub fn level(c: f32) -> Self {
        GroundPlane { a: 0.0, b: 0.0, c }
    }

    /// Plane height at `(x, y)`.
    #[inline]
    pub fn z(&self, x: f32, y: f32) -> f32 {
        self.a * x + self.b * y + self.c
    }

    /// Tilt of the plane from level (degrees).
    pub fn tilt_deg(&self) -> f32 {
        (self.a * self.a + self.b * self.b)
            .sqrt()
            .atan()
            .to_degrees()
    }
}

/// Least squares plane through the samples with `keep`, or `None` if degenerate.
fn lsq(samples: &[[f32; 3]], keep: impl Fn(&[f32; 3]) -> bool) -> Option<(GroundPlane, usize)> {
    let (mut sxx, mut sxy, mut syy, mut sx, mut sy, mut n) = (0f64, 0f64, 0f64, 0f64, 0f64, 0f64);
    let (mut sxz, mut syz, mut sz) = (0f64, 0f64, 0f64);
    for p in samples.iter().filter(|p| keep(p)) {
        let (x, y, z) = (p[0] as f64, p[1] as f64, p[2] as f64);
        sxx += x * x;
        sxy += x * y;
        syy += y * y;
        sx += x;
        sy += y;
        n += 1.0;
        sxz += x * z;
        syz += y * z;
        sz += z;
    }
    if n < 8.0 {
        return None;
    }
    // Solve [sxx sxy sx; sxy syy sy; sx sy n] · [a b c] = [sxz syz sz] (Cramer).
    let m = nalgebra::Matrix3::new(sxx, sxy, sx, sxy, syy, sy, sx, sy, n);
    let rhs = nalgebra::Vector3::new(sxz, syz, sz);
    let sol = m.lu().solve(&rhs)?;
    if !sol.iter().all(|v| v.is_finite()) {
        return None;
    }
    Some((
        GroundPlane {
            a: sol[0] as f32,
            b: sol[1] as f32,
            c: sol[2] as f32,
        },
        n as usize,
    ))
}

/// Densest 0.1 m level of `z` (smoothed over three levels), or `None` if empty.
pub(crate) fn densest_level(z: impl Iterator<Item = f32>, hist: &mut Vec<u32>) -> Option<f32> {
    const LO: f32 = -20.0;
    const STEP: f32 = 0.1;
    const N: usize = 400;
    hist.clear();
    hist.resize(N, 0);
    let mut any = false;
    for v in z {
        let k = ((v - LO) / STEP).floor();
        if k >= 0.0 && (k as usize) < N {
            hist[k as usize] += 1;
            any = true;
        }
    }
    if !any {
        return None;
    }
    let mut best = (0u32, 0usize);
    for k in 1..N - 1 {
        let s = hist[k - 1] + 2 * hist[k] + hist[k + 1];
        if s > best.0 {
            best = (s, k);
        }
    }
    Some(LO + (best.1 as f32 + 0.5) * STEP)
}

/// Fits the near-field plane to `samples` (x, y, z of the lowest return of each
/// near-field cell): starts level at `seed_c` (or the densest level), then
/// re-fits to the samples within a shrinking height band. A tilt above
/// `max_tilt_deg` is rejected in favour of the level plane.
///
/// A second candidate comes from planes through sample triples (see
/// [`sampled_candidate`]); the candidate with the better [`support`] wins, the
/// level-seeded one on ties. The level seed alone fails where the ground is
/// tilted against the sensor and something flat and dense sits in the near
/// field: a level sensor on a pole above a sloped street with cars passing
/// below it, whose roofs are then the densest level.
pub(crate) fn fit_near_field(
    samples: &[[f32; 3]],
    seed_c: Option<f32>,
    radius: f32,
    max_tilt_deg: f32,
    hist: &mut Vec<u32>,
) -> Option<GroundPlane> {
    let seeded = fit_from_level(samples, seed_c, radius, max_tilt_deg, hist)?;
    let Some(sampled) = sampled_candidate(samples, radius, max_tilt_deg) else {
        return Some(seeded);
    };
    let sampled = refine(
        samples,
        sampled,
        &[(radius, 0.4), (radius, 0.25), (radius, 0.15)],
    );
    if sampled.tilt_deg() <= max_tilt_deg
        && support(samples, &sampled, radius) > support(samples, &seeded, radius)
    {
        Some(sampled)
    } else {
        Some(seeded)
    }
}

/// Half-width (m) of the band around a plane whose samples support it.
const SUPPORT_BAND: f32 = 0.15;
/// Depth (m) below a plane beyond which a sample contradicts it.
const BELOW_BAND: f32 = 0.3;
/// Plane hypotheses tried by [`sampled_candidate`].
const HYPOTHESES: usize = 96;

/// How well `plane` explains the near-field lowest returns within `radius`:
/// samples within [`SUPPORT_BAND`] of it, less twice the samples more than
/// [`BELOW_BAND`] below it. The lowest return of a cell lies on or above the
/// ground (below it only by noise or a reflection), so a plane with many
/// samples under it, such as the roofs of cars, is not the ground.
pub(crate) fn support(samples: &[[f32; 3]], plane: &GroundPlane, radius: f32) -> i64 {
    let r2 = radius * radius;
    let mut score = 0i64;
    for s in samples.iter().filter(|s| s[0] * s[0] + s[1] * s[1] <= r2) {
        let d = s[2] - plane.z(s[0], s[1]);
        if d.abs() <= SUPPORT_BAND {
            score += 1;
        } else if d < -BELOW_BAND {
            score -= 2;
        }
    }
    score
}

/// [`support`] of samples all within the radius: the same score, branch-free
/// (the two cases exclude each other, `BELOW_BAND > SUPPORT_BAND`).
fn support_near(near: &[[f32; 3]], plane: &GroundPlane) -> i64 {
    let mut score = 0i32;
    for s in near {
        let d = s[2] - plane.z(s[0], s[1]);
        score += i32::from(d.abs() <= SUPPORT_BAND) - 2 * i32::from(d < -BELOW_BAND);
    }
    i64::from(score)
}

/// The best-supported plane through triples of samples within `radius`
/// (deterministic: the triples come from a fixed-seed generator), or `None`
/// with fewer than 8 samples or no plane within `max_tilt_deg`.
pub(crate) fn sampled_candidate(
    samples: &[[f32; 3]],
    radius: f32,
    max_tilt_deg: f32,
) -> Option<GroundPlane> {
    let r2 = radius * radius;
    let near: Vec<[f32; 3]> = samples
        .iter()
        .copied()
        .filter(|s| s[0] * s[0] + s[1] * s[1] <= r2)
        .collect();
    if near.len() < 8 {
        return None;
    }
    let max_tan = max_tilt_deg.to_radians().tan();
    let mut state = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = |n: usize| {
        // xorshift64*: fixed seed, so a scan always gives the same plane.
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 33) as usize % n
    };
    let mut best: Option<(i64, GroundPlane)> = None;
    for _ in 0..HYPOTHESES {
        let (p, q, r) = (
            near[next(near.len())],
            near[next(near.len())],
            near[next(near.len())],
        );
        let Some(plane) = through(p, q, r) else {
            continue;
        };
        if (plane.a * plane.a + plane.b * plane.b).sqrt() > max_tan {
            continue;
        }
        let sc = support_near(&near, &plane);
        if best.is_none_or(|(b, _)| sc > b) {
            best = Some((sc, plane));
        }
    }
    best.map(|(_, p)| p)
}

/// The plane through three points, or `None` if they are (nearly) collinear
/// or the plane is (nearly) vertical.
fn through(p: [f32; 3], q: [f32; 3], r: [f32; 3]) -> Option<GroundPlane> {
    let (u, v) = (
        [q[0] - p[0], q[1] - p[1], q[2] - p[2]],
        [r[0] - p[0], r[1] - p[1], r[2] - p[2]],
    );
    let n = [
        u[1] * v[2] - u[2] * v[1],
        u[2] * v[0] - u[0] * v[2],
        u[0] * v[1] - u[1] * v[0],
    ];
    // |n_z| is twice the triangle's area seen from above: at least 1 m².
    if n[2].abs() < 2.0 {
        return None;
    }
    let (a, b) = (-n[0] / n[2], -n[1] / n[2]);
    Some(GroundPlane {
        a,
        b,
        c: p[2] - a * p[0] - b * p[1],
    })
}

/// Least-squares re-fits of `plane` to the samples within each `(radius, band)`.
fn refine(samples: &[[f32; 3]], mut plane: GroundPlane, passes: &[(f32, f32)]) -> GroundPlane {
    for &(rad, tol) in passes {
        let cur = plane;
        let r2 = rad * rad;
        if let Some((p, _)) = lsq(samples, |s| {
            s[0] * s[0] + s[1] * s[1] <= r2 && (s[2] - cur.z(s[0], s[1])).abs() <= tol
        }) {
            plane = p;
        }
    }
    plane
}

/// The level-seeded fit of [`fit_near_field`].
fn fit_from_level(
    samples: &[[f32; 3]],
    seed_c: Option<f32>,
    radius: f32,
    max_tilt_deg: f32,
    hist: &mut Vec<u32>,
) -> Option<GroundPlane> {
    let c0 = match seed_c {
        Some(c) => c,
        None => densest_level(samples.iter().map(|p| p[2]), hist)?,
    };
    let level = GroundPlane::level(c0);
    let r_in = (0.5 * radius).max(4.0);
    let plane = refine(
        samples,
        level,
        &[(r_in, 0.6), (radius, 0.4), (radius, 0.25), (radius, 0.15)],
    );
    if plane.tilt_deg() > max_tilt_deg {
        // Keep the level plane, refined in height only.
        let inl: Vec<f32> = samples
            .iter()
            .filter(|s| (s[2] - c0).abs() <= 0.25)
            .map(|s| s[2])
            .collect();
        let c = if inl.is_empty() {
            c0
        } else {
            inl.iter().sum::<f32>() / inl.len() as f32
        };
        return Some(GroundPlane::level(c));
    }
    Some(plane)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn branch_free_support_matches_support() {
        let plane = GroundPlane {
            a: 0.02,
            b: -0.01,
            c: -1.7,
        };
        let s: Vec<[f32; 3]> = (0..500)
            .map(|i| {
                let (x, y) = ((i % 23) as f32 - 11.0, (i % 17) as f32 - 8.0);
                [x, y, plane.z(x, y) + ((i * 37) % 101) as f32 * 0.01 - 0.5]
            })
            .collect();
        assert_eq!(support_near(&s, &plane), support(&s, &plane, 100.0));
    }

    #[test]
    fn recovers_a_tilted_plane_among_obstacles() {
        let truth = GroundPlane {
            a: 0.15,
            b: -0.05,
            c: -1.7,
        };
        let mut s = Vec::new();
        for i in 0..40 {
            for j in 0..40 {
                let (x, y) = (-15.0 + i as f32 * 0.75, -15.0 + j as f32 * 0.75);
                if x * x + y * y > 225.0 || x * x + y * y < 4.0 {
                    continue;
                }
                // A block of obstacle samples (a parked car's underside) 0.4 m up.
                let z = truth.z(x, y)
                    + if (3.0..6.0).contains(&x) && y > 2.0 {
                        0.4
                    } else {
                        0.0
                    };
                s.push([x, y, z]);
            }
        }
        let mut h = Vec::new();
        let p = fit_near_field(&s, None, 15.0, 20.0, &mut h).unwrap();
        assert!(
            (p.a - truth.a).abs() < 0.01 && (p.b - truth.b).abs() < 0.01,
            "{p:?}"
        );
        assert!((p.c - truth.c).abs() < 0.03, "{p:?}");
        assert!(fit_near_field(&[], None, 15.0, 20.0, &mut h).is_none());
        let p = fit_near_field(&s, None, 15.0, 5.0, &mut h).unwrap();
        assert_eq!(
            (p.a, p.b),
            (0.0, 0.0),
            "tilt above the limit falls back to level"
        );
    }
}
