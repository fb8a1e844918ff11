//! Scan → observation grid: ground → F, in-band obstacles → O (refined by
//! class), free space along the rays, the ego footprint → D.
//!
//! Per scan, in one pass over the points (sensor frame → ENU by the pose):
//!
//! 1. non-finite points, points in the self-hit crop box and points nearer
//!    than `min_range` are dropped (counted in [`ObservationStats`]);
//! 2. ground points give F in their cell; a non-ground point at height
//!    `h = z − ground_z` (sensor-frame z, metres) above the local ground is an
//!    obstacle hit if `h` is in the height band, refined by the classifier
//!    (non-movable → I, movable → M, moving → D when `moving_as_dynamic`, else
//!    M); below the band it only gives a ray; above it counts for nothing;
//! 3. returns beyond `max_range` give no hit, their ray is clipped at
//!    `max_range`;
//! 4. free space along the rays (see [`crate::observe::free_space`]).
//!
//! Within one scan a cell's evidence is, in order of precedence: the ego
//! footprint (D); else the union of its hits' refined sets (an obstacle
//! outweighs free evidence; I and M hits in one cell give O); else F if a
//! ground return or a ray gave free evidence; else Θ (cells beyond every
//! return stay unknown). The result is independent of the point order.

use cogrid_dst_core::{FocalSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid};
use nalgebra::Isometry3;

use crate::classes::PointClassifier;
use crate::observe::footprint::{ego_pose_2d, rasterise_footprint};
use crate::observe::free_space::PolarBins;
use crate::observe::lattice::CellRect;
use crate::observe::traverse::traverse_marking;
use crate::observe::{
    CropBox, FreeSpaceMode, MassModel, Observation, ObservationGrid, ObservationLattice,
    ObservationStats, ObserveError, SensorConfig, SourceId,
};
use crate::{PointCloud, Segmentation};

/// Everything one scan brings: points, their segmentation, the pose, and
/// optionally classes and the vehicle's body pose.
#[derive(Clone, Copy)]
pub struct ScanInput<'a> {
    /// Scan timestamp (s).
    pub time: f64,
    /// The source that took it.
    pub source: SourceId,
    /// The points, sensor frame.
    pub cloud: &'a PointCloud,
    /// Ground flags and ground heights, aligned with the points (from any segmenter).
    pub segmentation: &'a Segmentation,
    /// Sensor → ENU.
    pub pose: Isometry3<f64>,
    /// Vehicle body (GNSS/INS) → ENU, for the footprint; the sensor pose if `None`.
    pub ego_pose: Option<Isometry3<f64>>,
    /// Per-point classes refining obstacle points, if any.
    pub classifier: Option<&'a dyn PointClassifier>,
}

impl<'a> ScanInput<'a> {
    /// A scan without classes; the footprint (if configured) sits at the sensor pose.
    pub fn new(
        time: f64,
        source: SourceId,
        cloud: &'a PointCloud,
        segmentation: &'a Segmentation,
        pose: Isometry3<f64>,
    ) -> Self {
        ScanInput {
            time,
            source,
            cloud,
            segmentation,
            pose,
            ego_pose: None,
            classifier: None,
        }
    }

    /// Adds a per-point classifier.
    pub fn with_classifier(mut self, classifier: &'a dyn PointClassifier) -> Self {
        self.classifier = Some(classifier);
        self
    }

    /// Adds the vehicle's body pose (GNSS/INS → ENU) for the footprint.
    pub fn with_ego_pose(mut self, ego_pose: Isometry3<f64>) -> Self {
        self.ego_pose = Some(ego_pose);
        self
    }
}

/// Turns one source's scans into observation grids on the run's lattice.
///
/// ```
/// use cogrid_lidar::observe::{ObservationLattice, Projector, ScanInput, SensorConfig, SourceId};
/// use cogrid_lidar::{PointCloud, Segmentation};
/// use cogrid_dst_core::FocalSet;
/// use glam::Vec3;
/// use nalgebra::Isometry3;
///
/// // One ground return 5 m ahead and one wall return 8 m ahead, sensor 1.7 m up.
/// let mut cloud = PointCloud::default();
/// cloud.push(Vec3::new(5.0, 0.05, -1.7), 0.0);
/// cloud.push(Vec3::new(8.0, 0.05, -0.7), 0.0);
/// let seg = Segmentation { ground: vec![true, false], ground_z: vec![-1.7, -1.7] };
/// let config = SensorConfig { footprint: None, ..SensorConfig::default() };
/// let p = Projector::new(config, ObservationLattice::new(0.5).unwrap()).unwrap();
/// let obs = p.project(&ScanInput::new(0.0, SourceId(0), &cloud, &seg, Isometry3::identity())).unwrap();
/// let at = |x: f64| obs.grid.focal_set(obs.grid.geometry().cell_of(x, 0.1).unwrap().0,
///                                     obs.grid.geometry().cell_of(x, 0.1).unwrap().1);
/// assert_eq!(at(3.0), Some(FocalSet::F)); // on the ray
/// assert_eq!(at(8.2), Some(FocalSet::O)); // the hit
/// assert!(obs.grid.geometry().cell_of(9.0, 0.1).is_none()); // beyond: outside the touched extent
/// ```
#[derive(Debug, Clone)]
pub struct Projector {
    config: SensorConfig,
    lattice: ObservationLattice,
    bins: usize,
}

const SETS: u8 = 0x0F;
const FREE: u8 = 0x10;
const EGO: u8 = 0x20;

fn finite_iso(p: &Isometry3<f64>) -> bool {
    p.translation.vector.iter().all(|v| v.is_finite())
        && p.rotation.coords.iter().all(|v| v.is_finite())
}

/// The working canvas of one projection: per-cell codes and (graded) counts.
struct Canvas {
    w: usize,
    h: usize,
    code: Vec<u8>,
    hits: Vec<u16>,
    free: Vec<u16>,
}

/// The bounding box (min col, min row, end col, end row) of non-zero bytes of
/// a row-major `w`-wide canvas, scanning eight bytes at a time.
fn touched_box(code: &[u8], w: usize) -> Option<(usize, usize, usize, usize)> {
    fn first(line: &[u8]) -> Option<usize> {
        let mut chunks = line.chunks_exact(8);
        let mut base = 0;
        for c in chunks.by_ref() {
            let v = u64::from_le_bytes(c.try_into().expect("8 bytes"));
            if v != 0 {
                return Some(base + (v.trailing_zeros() / 8) as usize);
            }
            base += 8;
        }
        chunks
            .remainder()
            .iter()
            .position(|&b| b != 0)
            .map(|p| base + p)
    }
    fn last(line: &[u8]) -> Option<usize> {
        let mut chunks = line.rchunks_exact(8);
        let mut end = line.len();
        for c in chunks.by_ref() {
            let v = u64::from_le_bytes(c.try_into().expect("8 bytes"));
            if v != 0 {
                return Some(end - 1 - (v.leading_zeros() / 8) as usize);
            }
            end -= 8;
        }
        chunks.remainder().iter().rposition(|&b| b != 0)
    }
    let (mut c0, mut r0, mut c1, mut r1) = (usize::MAX, usize::MAX, 0, 0);
    for (row, line) in code.chunks_exact(w.max(1)).enumerate() {
        let Some(f) = first(line) else { continue };
        let l = last(line).unwrap_or(f);
        c0 = c0.min(f);
        c1 = c1.max(l + 1);
        r0 = r0.min(row);
        r1 = row + 1;
    }
    (r0 != usize::MAX).then_some((c0, r0, c1, r1))
}

/// Sensor frame → window-local cell units, and the range limits in cells².
struct Local {
    rx: [f32; 3],
    ry: [f32; 3],
    s_x: f32,
    s_y: f32,
    min_c: f32,
    max_c: f32,
}

impl Local {
    /// The free-space segment of a return at offset `(dx, dy)` from the sensor
    /// (cell units): from `min_range` along the ray to the return, clipped at
    /// `max_range`. Both free-space modes call this, so the polar method traces
    /// exactly the reference's segment for the rays it keeps.
    #[inline(always)]
    fn segment(&self, dx: f32, dy: f32) -> [f32; 4] {
        let d = (dx * dx + dy * dy).sqrt();
        let k0 = if d > 0.0 { self.min_c / d } else { 0.0 };
        let k1 = if d > self.max_c { self.max_c / d } else { 1.0 };
        [
            self.s_x + dx * k0,
            self.s_y + dy * k0,
            self.s_x + dx * k1,
            self.s_y + dy * k1,
        ]
    }
}

const MODE_OFF: u8 = 0;
const MODE_POLAR: u8 = 1;
const MODE_PER_POINT: u8 = 2;

impl Projector {
    /// A projector of one source's scans onto `lattice`.
    ///
    /// # Errors
    ///
    /// [`ObserveError::BadConfig`] if the configuration is invalid
    /// ([`SensorConfig::validate`]).
    pub fn new(config: SensorConfig, lattice: ObservationLattice) -> Result<Self, ObserveError> {
        config.validate()?;
        let bins = if config.azimuth_bins > 0 {
            config.azimuth_bins as usize
        } else {
            let n = (2.0 * std::f64::consts::PI * config.max_range as f64 / lattice.resolution())
                .ceil();
            (n as usize).clamp(8, 1 << 22)
        };
        Ok(Projector {
            config,
            lattice,
            bins,
        })
    }

    /// The sensor configuration.
    pub fn config(&self) -> &SensorConfig {
        &self.config
    }

    /// The lattice.
    pub fn lattice(&self) -> &ObservationLattice {
        &self.lattice
    }

    /// Azimuth bins used by the polar free-space method.
    pub fn azimuth_bins(&self) -> usize {
        self.bins
    }

    /// One scan → one observation grid, cropped to the cells it touched.
    ///
    /// # Errors
    ///
    /// [`ObserveError::NonFiniteTime`], [`ObserveError::NonFinitePose`] on a
    /// non-finite timestamp or pose, [`ObserveError::LengthMismatch`] if the
    /// segmentation's lengths differ from the point count, [`ObserveError::BadConfig`]
    /// if the window is too large. A scan with zero points is not an error:
    /// it gives only the ego footprint (if configured), or else an empty 0×0
    /// grid at the sensor's cell ([`Observation::is_empty`]).
    pub fn project(&self, scan: &ScanInput<'_>) -> Result<Observation, ObserveError> {
        let sid = scan.source.0;
        if !scan.time.is_finite() {
            return Err(ObserveError::NonFiniteTime {
                source_id: sid,
                time: scan.time,
            });
        }
        if !finite_iso(&scan.pose) {
            return Err(ObserveError::NonFinitePose {
                which: "sensor",
                source_id: sid,
                time: scan.time,
            });
        }
        if let Some(e) = &scan.ego_pose {
            if !finite_iso(e) {
                return Err(ObserveError::NonFinitePose {
                    which: "ego",
                    source_id: sid,
                    time: scan.time,
                });
            }
        }
        let cloud = scan.cloud;
        let n = cloud.len();
        let seg = scan.segmentation;
        for (what, len) in [
            ("segmentation.ground", seg.ground.len()),
            ("segmentation.ground_z", seg.ground_z.len()),
        ] {
            if len != n {
                return Err(ObserveError::LengthMismatch {
                    what,
                    expected: n,
                    found: len,
                });
            }
        }

        let cfg = &self.config;
        let r = self.lattice.resolution();
        let (sx, sy) = (scan.pose.translation.x, scan.pose.translation.y);
        let window = self.lattice.reach_rect(sx, sy, cfg.max_range as f64)?;
        let mut stats = ObservationStats {
            points: n,
            ..Default::default()
        };
        if window.is_empty() {
            return Ok(self.empty(scan, sx, sy, stats));
        }
        let (w, h) = (window.width as usize, window.height as usize);
        let geo = self.lattice.geometry_of(&window);
        let graded = matches!(cfg.mass_model, MassModel::Graded { .. });
        let mut canvas = Canvas {
            w,
            h,
            code: vec![0u8; w * h],
            hits: if graded { vec![0; w * h] } else { Vec::new() },
            free: if graded { vec![0; w * h] } else { Vec::new() },
        };

        // Sensor frame → window-local cell units: q = (R p + t − origin) / r.
        let inv_r = 1.0 / r;
        let m = scan.pose.rotation.to_rotation_matrix();
        let m = m.matrix();
        let row = |k: usize| {
            [
                (m[(k, 0)] * inv_r) as f32,
                (m[(k, 1)] * inv_r) as f32,
                (m[(k, 2)] * inv_r) as f32,
            ]
        };
        let local = Local {
            rx: row(0),
            ry: row(1),
            s_x: ((sx - geo.origin_x) * inv_r) as f32,
            s_y: ((sy - geo.origin_y) * inv_r) as f32,
            min_c: (cfg.min_range as f64 * inv_r) as f32,
            max_c: (cfg.max_range as f64 * inv_r) as f32,
        };
        let mut bins = PolarBins::new(if cfg.free_space == FreeSpaceMode::Polar {
            self.bins
        } else {
            1
        });
        // One specialisation of the per-point pass per mode and mass model.
        type Pass = fn(
            &Projector,
            &ScanInput<'_>,
            &Local,
            &mut Canvas,
            &mut PolarBins,
            &mut ObservationStats,
        );
        let pass: Pass = match (cfg.free_space, graded) {
            (FreeSpaceMode::Off, false) => Self::scan_points::<MODE_OFF, false>,
            (FreeSpaceMode::Off, true) => Self::scan_points::<MODE_OFF, true>,
            (FreeSpaceMode::Polar, false) => Self::scan_points::<MODE_POLAR, false>,
            (FreeSpaceMode::Polar, true) => Self::scan_points::<MODE_POLAR, true>,
            (FreeSpaceMode::PerPoint, false) => Self::scan_points::<MODE_PER_POINT, false>,
            (FreeSpaceMode::PerPoint, true) => Self::scan_points::<MODE_PER_POINT, true>,
        };
        pass(self, scan, &local, &mut canvas, &mut bins, &mut stats);
        if cfg.free_space == FreeSpaceMode::Polar {
            stats.rays += if graded {
                trace_bins::<true>(&bins, &local, &mut canvas)
            } else {
                trace_bins::<false>(&bins, &local, &mut canvas)
            };
        }
        if let Some(vbox) = &cfg.footprint {
            let ego = scan.ego_pose.as_ref().unwrap_or(&scan.pose);
            let (ex, ey, yaw) = ego_pose_2d(ego);
            let pos = ((ex - geo.origin_x) * inv_r, (ey - geo.origin_y) * inv_r);
            rasterise_footprint(pos, yaw, vbox, r, w, h, |c| {
                canvas.code[c] |= EGO;
            });
        }
        Ok(self.finish(scan, &window, canvas, stats, sx, sy))
    }

    /// The per-point pass, specialised on the free-space mode and mass model.
    #[inline(never)]
    fn scan_points<const MODE: u8, const GRADED: bool>(
        &self,
        scan: &ScanInput<'_>,
        l: &Local,
        canvas: &mut Canvas,
        bins: &mut PolarBins,
        stats: &mut ObservationStats,
    ) {
        let cfg = &self.config;
        let cloud = scan.cloud;
        let seg = scan.segmentation;
        let n = cloud.len();
        let (xyz, ground, ground_z) = (&cloud.xyz[..n], &seg.ground[..n], &seg.ground_z[..n]);
        // No crop box: an empty box (min > max) that contains nothing.
        let crop = cfg.crop_box.unwrap_or(CropBox {
            min: [f32::INFINITY; 3],
            max: [f32::NEG_INFINITY; 3],
        });
        let (band_min, band_max) = (cfg.height_band.min, cfg.height_band.max);
        let (min2, max2) = (l.min_c * l.min_c, l.max_c * l.max_c);
        let obstacle_key = 2.0 * max2 + 1.0;
        let (w, wf, hf) = (canvas.w, canvas.w as f32, canvas.h as f32);
        let mut st = ObservationStats::default();
        // Polar mode: ray-giving returns are binned in a second, tight loop.
        let mut rays: Vec<[f32; 3]> = Vec::with_capacity(if MODE == MODE_POLAR { n } else { 0 });
        for i in 0..n {
            let p = xyz[i];
            let hgt = p.z - ground_z[i];
            if !(p.is_finite() && hgt.is_finite()) {
                st.non_finite += 1;
                continue;
            }
            if crop.contains(p.x, p.y, p.z) {
                st.cropped += 1;
                continue;
            }
            let is_ground = ground[i];
            if !is_ground && hgt > band_max {
                st.above_band += 1;
                continue;
            }
            let qx = l.rx[0] * p.x + l.rx[1] * p.y + l.rx[2] * p.z + l.s_x;
            let qy = l.ry[0] * p.x + l.ry[1] * p.y + l.ry[2] * p.z + l.s_y;
            let (dx, dy) = (qx - l.s_x, qy - l.s_y);
            let d2 = dx * dx + dy * dy;
            if d2 < min2 {
                st.cropped += 1;
                continue;
            }
            if d2 > max2 {
                st.beyond_range += 1;
            } else if is_ground || hgt >= band_min {
                if is_ground {
                    st.ground += 1;
                } else {
                    st.obstacle += 1;
                }
                if qx >= 0.0 && qy >= 0.0 && qx < wf && qy < hf {
                    // In [0, w) × [0, h) here: through u32, the conversion
                    // is one instruction (to usize it needs a range fix-up).
                    let (c, r) = (qx as u32 as usize, qy as u32 as usize);
                    let idx = r * w + c;
                    if is_ground {
                        canvas.code[idx] |= FREE;
                        if GRADED {
                            canvas.free[idx] = canvas.free[idx].saturating_add(1);
                        }
                    } else {
                        let set = self.refine(scan.classifier, cloud, i);
                        canvas.code[idx] |= set.bits();
                        if GRADED {
                            canvas.hits[idx] = canvas.hits[idx].saturating_add(1);
                        }
                    }
                } else {
                    st.outside_window += 1;
                }
            } else {
                st.below_band += 1;
            }
            match MODE {
                MODE_POLAR => {
                    // An in-band obstacle outranks every ground or below-band
                    // return of its bin, and the nearer obstacle the farther one.
                    let obstacle = !is_ground && hgt >= band_min && d2 <= max2;
                    let key = if obstacle {
                        obstacle_key - d2
                    } else {
                        d2.min(max2)
                    };
                    rays.push([dx, dy, key])
                }
                MODE_PER_POINT => {
                    st.rays += 1;
                    trace::<GRADED>(l, dx, dy, canvas);
                }
                _ => {}
            }
        }
        if MODE == MODE_POLAR {
            bins.offer_all(&rays);
        }
        st.points = stats.points;
        *stats = st;
    }

    /// The refined set of obstacle point `i` (⊆ O, non-empty).
    #[inline]
    fn refine(
        &self,
        classifier: Option<&dyn PointClassifier>,
        cloud: &PointCloud,
        i: usize,
    ) -> FocalSet {
        let Some(c) = classifier else {
            return FocalSet::O;
        };
        let Some(s) = c.obstacle_evidence(cloud, i) else {
            return FocalSet::O;
        };
        let mut s = s & FocalSet::O;
        if s.is_empty() {
            return FocalSet::O;
        }
        if !self.config.moving_as_dynamic && s.contains(FocalSet::D) {
            s |= FocalSet::S;
        }
        s
    }

    fn empty(
        &self,
        scan: &ScanInput<'_>,
        sx: f64,
        sy: f64,
        stats: ObservationStats,
    ) -> Observation {
        let r = self.lattice.resolution();
        let g = GridGeometry {
            origin_x: (sx / r).floor() * r,
            origin_y: (sy / r).floor() * r,
            resolution: r,
            width: 0,
            height: 0,
        };
        let grid = match self.config.mass_model {
            MassModel::Binary => {
                ObservationGrid::Categorical(CategoricalGrid::filled(g, FocalSet::THETA))
            }
            MassModel::Graded { .. } => {
                ObservationGrid::Dense(MassGrid::filled(g, Mass::vacuous()))
            }
        };
        Observation {
            time: scan.time,
            source: scan.source,
            extent: g.extent(),
            grid,
            stats,
        }
    }

    /// Crops the canvas to the touched cells and decides each cell's mass.
    fn finish(
        &self,
        scan: &ScanInput<'_>,
        window: &CellRect,
        canvas: Canvas,
        stats: ObservationStats,
        sx: f64,
        sy: f64,
    ) -> Observation {
        let w = canvas.w;
        let code = &canvas.code;
        let Some((c0, r0, c1, r1)) = touched_box(code, w) else {
            return self.empty(scan, sx, sy, stats);
        };
        let touched = CellRect {
            col0: window.col0 + c0 as i64,
            row0: window.row0 + r0 as i64,
            width: (c1 - c0) as i64,
            height: (r1 - r0) as i64,
        };
        let geo = self.lattice.geometry_of(&touched);
        let grid = match self.config.mass_model {
            MassModel::Binary => {
                let mut cells = Vec::with_capacity(geo.len());
                for row in r0..r1 {
                    cells.extend(
                        code[row * w + c0..row * w + c1]
                            .iter()
                            .map(|&b| FocalSet::from_bits_retain(decide_bits(b))),
                    );
                }
                ObservationGrid::Categorical(CategoricalGrid::from_vec(geo, cells).expect("sized"))
            }
            MassModel::Graded {
                hit_confidence,
                free_confidence,
            } => {
                let mut cells = Vec::with_capacity(geo.len());
                for row in r0..r1 {
                    let span = row * w + c0..row * w + c1;
                    let cell = code[span.clone()]
                        .iter()
                        .zip(&canvas.hits[span.clone()])
                        .zip(&canvas.free[span]);
                    cells.extend(cell.map(|((&c, &hi), &fr)| {
                        graded_mass(c, hi, fr, hit_confidence, free_confidence)
                    }));
                }
                ObservationGrid::Dense(MassGrid::from_vec(geo, cells).expect("sized"))
            }
        };
        Observation {
            time: scan.time,
            source: scan.source,
            extent: geo.extent(),
            grid,
            stats,
        }
    }
}

/// Branch-free [`decide`] on raw bits (vectorises over a row).
#[inline(always)]
fn decide_bits(c: u8) -> u8 {
    let sets = c & SETS;
    let r = if sets != 0 {
        sets
    } else if c & FREE != 0 {
        FocalSet::F.bits()
    } else {
        FocalSet::THETA.bits()
    };
    if c & EGO != 0 {
        FocalSet::D.bits()
    } else {
        r
    }
}

/// Free evidence along every non-empty bin's ray; returns the number of rays.
/// Kept out of line so the traversal loop has the registers to itself.
#[inline(never)]
fn trace_bins<const GRADED: bool>(bins: &PolarBins, l: &Local, canvas: &mut Canvas) -> usize {
    let mut n = 0;
    for ray in bins.rays() {
        n += 1;
        trace::<GRADED>(l, ray.dx, ray.dy, canvas);
    }
    n
}

/// Free evidence along the segment of the return at `(dx, dy)`.
#[inline(always)]
fn trace<const GRADED: bool>(l: &Local, dx: f32, dy: f32, canvas: &mut Canvas) {
    let [x0, y0, x1, y1] = l.segment(dx, dy);
    let (w, h) = (canvas.w, canvas.h);
    // Slices, not the vectors: their pointers and lengths then stay in
    // registers (a store through a `&mut Vec` reloads them).
    let code = &mut canvas.code[..];
    let free = &mut canvas.free[..];
    // Marking the same cell twice in a row is harmless for the flag; the
    // count only takes the marks that `traverse_marking` counts.
    traverse_marking(x0, y0, x1, y1, w, h, |c, counted| {
        code[c] |= FREE;
        if GRADED {
            free[c] = free[c].saturating_add(counted as u16);
        }
    });
}

/// The graded mass of a cell (formula in [`MassModel`]).
fn graded_mass(code: u8, hits: u16, free: u16, c_hit: f32, c_free: f32) -> Mass {
    let support = |set: FocalSet, c: f32, k: u16| {
        let rest = (1.0 - c).powi(k as i32);
        let mut m = [0.0f32; 16];
        m[set.index()] += 1.0 - rest;
        m[FocalSet::THETA.index()] += rest;
        Mass::from_array_unchecked(m)
    };
    if code & EGO != 0 {
        Mass::categorical(FocalSet::D)
    } else if code & SETS != 0 && hits > 0 {
        support(FocalSet::from_bits_retain(code & SETS), c_hit, hits)
    } else if code & FREE != 0 && free > 0 {
        support(FocalSet::F, c_free, free)
    } else {
        Mass::vacuous()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Binary decision of a cell code (see the module doc for the precedence).
    const fn decide(code: u8) -> FocalSet {
        if code & EGO != 0 {
            FocalSet::D
        } else if code & SETS != 0 {
            FocalSet::from_bits_retain(code & SETS)
        } else if code & FREE != 0 {
            FocalSet::F
        } else {
            FocalSet::THETA
        }
    }

    const DECIDE: [FocalSet; 64] = {
        let mut t = [FocalSet::THETA; 64];
        let mut i = 0;
        while i < 64 {
            t[i] = decide(i as u8);
            i += 1;
        }
        t
    };

    #[test]
    fn touched_box_finds_the_extreme_bytes() {
        for w in [1usize, 7, 8, 9, 17, 40] {
            for (r, c) in [(0usize, 0usize), (2, w - 1), (3, w / 2)] {
                let mut code = vec![0u8; w * 5];
                assert_eq!(touched_box(&code, w), None);
                code[r * w + c] = 1;
                assert_eq!(touched_box(&code, w), Some((c, r, c + 1, r + 1)));
                code[4 * w] = 2;
                assert_eq!(touched_box(&code, w), Some((0, r, c + 1, 5)));
            }
        }
    }

    #[test]
    fn branch_free_decision_matches_the_table() {
        for c in 0..64u8 {
            assert_eq!(decide_bits(c), DECIDE[c as usize].bits(), "code {c:#x}");
        }
    }

    #[test]
    fn decision_table_precedence() {
        assert_eq!(DECIDE[0], FocalSet::THETA);
        assert_eq!(DECIDE[FREE as usize], FocalSet::F);
        assert_eq!(DECIDE[(FREE | FocalSet::I.bits()) as usize], FocalSet::I);
        assert_eq!(
            DECIDE[(FocalSet::I | FocalSet::M).bits() as usize],
            FocalSet::O
        );
        assert_eq!(
            DECIDE[(EGO | FREE | FocalSet::I.bits()) as usize],
            FocalSet::D
        );
    }

    #[test]
    fn graded_formula() {
        let m = graded_mass(FocalSet::O.bits() | FREE, 2, 5, 0.6, 0.3);
        assert!((m.get(FocalSet::O) - (1.0 - 0.16)).abs() < 1e-6);
        assert!((m.get(FocalSet::THETA) - 0.16).abs() < 1e-6);
        let m = graded_mass(FREE, 0, 3, 0.6, 0.5);
        assert!((m.get(FocalSet::F) - 0.875).abs() < 1e-6);
        assert_eq!(graded_mass(0, 0, 0, 0.6, 0.5), Mass::vacuous());
        assert_eq!(
            graded_mass(EGO, 3, 3, 0.6, 0.5),
            Mass::categorical(FocalSet::D)
        );
    }
}
