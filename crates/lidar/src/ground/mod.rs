//! Ground segmentation after Jiménez et al. (2021), "Ground Segmentation Algorithm
//! for Sloped Terrain and Sparse LiDAR Point Cloud" (IEEE Access): an initial
//! classification from gradients along vertical scans, then the ground height of
//! cylindrical (polar) cells as a Markov random field solved by loopy belief
//! propagation, then a per-point label from the height above that ground.
//!
//! The pipeline of [`GroundSegmenter::segment`]:
//!
//! 1. **Buckets** ([`polar`]): every point gets its azimuth sector and range bin;
//!    a counting sort groups the points by cell (no per-point allocation).
//! 2. **Near-field plane** ([`plane`]): the sensor height (given or estimated as
//!    the densest level of the lowest returns near the sensor) seeds a robust plane
//!    fit; all heights below are residuals above that plane, so a tilted sensor or a
//!    uniform slope is free.
//! 3. **Vertical scans** ([`scan`]): each sector is walked outward; the lowest
//!    return of a cell is ground if its height difference and gradient from the
//!    previous ground group are small (`max_step`, `max_slope_deg`, following the
//!    running slope of the scan), or if the next cells confirm a bend of the
//!    ground there (`max_bend_deg`, `bend_confirm_cells`). Returns near a ground
//!    cell's low are its ground candidates.
//! 4. **MRF + loopy belief propagation** ([`lbp`]): cell ground heights from the
//!    candidates, smoothed over neighbouring cells, outliers and steps handled by
//!    reweighting, cells with only obstacles kept below their lowest return, empty
//!    cells filled from their neighbours.
//! 5. **Labels**: a point is ground if it is at most `ground_threshold` above the
//!    ground interpolated (bilinearly over cell centres) below it (and not more
//!    than `outlier_depth` below it); in a cell that also holds an obstacle
//!    return (`mixed_cell_height` above its lowest) the stricter
//!    `mixed_cell_threshold` applies. Its `ground_z` is that height.
//!
//! Bad input never panics and is never ground: points with a non-finite
//! coordinate are dropped and counted, returns far below their neighbours
//! (reflections) are left out of the ground estimate (`outliers`), and a
//! scan with nothing below the sensor is flagged and gets no ground label
//! ([`GroundReport`]; [`GroundSegmenter::segment_checked`] makes both errors).
//!
//! Where the paper leaves a choice open, this implementation uses Gaussian
//! messages with robust reweighting (continuous heights, a few flops per message)
//! rather than a discrete label set; see [`lbp`].
//!
//! ```
//! use cogrid_lidar::ground::{GroundParams, GroundSegmenter};
//! use cogrid_lidar::PointCloud;
//! use glam::Vec3;
//! // A flat road 1.7 m below the sensor with a 1 m box on it.
//! let mut cloud = PointCloud::default();
//! for i in 0..200 {
//!     for j in 0..60 {
//!         let (x, y) = (-20.0 + 0.2 * i as f32, -6.0 + 0.2 * j as f32);
//!         let on_box = (5.0..7.0).contains(&x) && (1.0..3.0).contains(&y);
//!         cloud.push(Vec3::new(x, y, if on_box { -0.7 } else { -1.7 }), 0.0);
//!     }
//! }
//! let mut seg = GroundSegmenter::new(GroundParams::default());
//! let out = seg.segment(&cloud);
//! let box_point = cloud.xyz.iter().position(|p| p.z > -1.0).unwrap();
//! assert!(!out.ground[box_point]);
//! assert!((out.ground_z[box_point] + 1.7).abs() < 0.1);
//! assert!(out.ground.iter().filter(|&&g| g).count() > 11_000);
//! ```

pub mod lbp;
mod outliers;
mod params;
pub mod plane;
pub mod polar;
mod report;
pub mod scan;
mod score;

pub use params::{GroundParams, GroundParamsError};
pub use plane::GroundPlane;
pub use report::{GroundError, GroundReport, ImplausibleScan, MAX_GROUND_ABOVE_SENSOR};
pub use score::{score_semantic_kitti, GroundScore};

use crate::{PointCloud, Segmentation};
use lbp::{Mrf, MrfParams};
use polar::{Buckets, PolarGrid, NO_CELL};
use scan::{CellKind, CellStats, WalkParams};

/// The ground segmenter. Holds its buffers, so segmenting scan after scan does
/// not allocate once they have grown.
#[derive(Debug, Clone)]
pub struct GroundSegmenter {
    params: GroundParams,
    grid: PolarGrid,
    // Per point.
    u: Vec<f32>,
    v: Vec<f32>,
    cell: Vec<u32>,
    // Per bucketed point.
    buckets: Buckets,
    // Near-field cells: the two lowest returns (their counts are the buckets').
    nf_low: Vec<[[f32; 3]; 2]>,
    // Per cell.
    stats: CellStats,
    mrf: Mrf,
    lam_r: Vec<f32>,
    lam_a: Vec<f32>,
    samples: Vec<[f32; 3]>,
    hist: Vec<u32>,
    /// Per cell of the solved field, for the bilinear lookup from it towards
    /// the next sector and bin: `[h00, h01 − h00, h10, h11 − h10]`.
    corners: Vec<[f32; 4]>,
    plane: Option<GroundPlane>,
    /// Range bins solved in the last scan (up to the farthest return).
    active_bins: usize,
    report: GroundReport,
    scratch: [Vec<f32>; 2],
}

impl GroundSegmenter {
    /// A segmenter with these parameters (made safe with
    /// [`GroundParams::sanitized`]).
    pub fn new(params: GroundParams) -> Self {
        let params = params.sanitized();
        let grid = PolarGrid::new(
            params.sectors,
            params.range_bin,
            params.min_range,
            params.max_range,
        );
        let arc = grid.sector_angle();
        let lam_r = vec![params.smoothness / (params.range_bin * params.range_bin); grid.bins];
        let lam_a = (0..grid.bins)
            .map(|b| {
                let d = (grid.bin_centre(b) * arc).max(0.2 * params.range_bin);
                params.smoothness / (d * d)
            })
            .collect();
        GroundSegmenter {
            params,
            grid,
            u: Vec::new(),
            v: Vec::new(),
            cell: Vec::new(),
            buckets: Buckets::default(),
            nf_low: Vec::new(),
            stats: CellStats::default(),
            mrf: Mrf::default(),
            lam_r,
            lam_a,
            samples: Vec::new(),
            hist: Vec::new(),
            corners: Vec::new(),
            plane: None,
            active_bins: 1,
            report: GroundReport::default(),
            scratch: Default::default(),
        }
    }

    /// The parameters in use.
    pub fn params(&self) -> &GroundParams {
        &self.params
    }

    /// The near-field ground plane of the last scan (`None` before any scan or
    /// after an empty one). Its `-c` is the estimated sensor height.
    pub fn plane(&self) -> Option<GroundPlane> {
        self.plane
    }

    /// Segments a scan: per point, ground or not and the estimated ground height
    /// (sensor-frame z) below it. An empty cloud gives an empty result.
    /// Points with a non-finite coordinate are never ground and get a finite
    /// `ground_z`; a scan with nothing below the sensor gets no ground label.
    /// Both are counted in [`report`](Self::report).
    pub fn segment(&mut self, cloud: &PointCloud) -> Segmentation {
        let mut out = Segmentation::default();
        self.segment_into(cloud, &mut out);
        out
    }

    /// As [`segment`](Self::segment), writing into `out` (its buffers reused).
    pub fn segment_into(&mut self, cloud: &PointCloud, out: &mut Segmentation) {
        let n = cloud.len();
        out.ground.clear();
        out.ground_z.clear();
        self.report = GroundReport {
            points: n,
            ..GroundReport::default()
        };
        if n == 0 {
            self.plane = None;
            return;
        }
        let (bad, below) = self.locate(cloud);
        self.report.dropped_non_finite = bad;
        let plane = self.fit_plane();
        self.plane = Some(plane);
        self.report.implausible = self.check_plausible(plane, below, n - bad);
        // Residual heights above the plane, bucketed by cell (counting sort).
        self.buckets.prefix();
        self.buckets.place_all(
            &self.cell,
            cloud.xyz.iter().map(|p| p.z - plane.z(p.x, p.y)),
        );
        self.buckets.finish();
        let prm = &self.params;
        self.stats
            .fill_lows(&self.grid, &self.buckets, &self.buckets.z);
        let [orig, scratch] = &mut self.scratch;
        self.report.below_ground_outliers = outliers::drop_deep_returns(
            &self.grid,
            &self.buckets,
            &self.buckets.z,
            &mut self.stats.lo,
            prm.outlier_depth,
            orig,
            scratch,
        );
        let walk = WalkParams {
            max_step: prm.max_step,
            tan_slope: prm.max_slope_deg.to_radians().tan(),
            tan_plane: prm.max_plane_deviation_deg.to_radians().tan(),
            smoothing: prm.slope_smoothing,
            band: prm.candidate_band,
            tan_bend: prm.max_bend_deg.to_radians().tan(),
            bend_confirm: prm.bend_confirm_cells,
            tan_steep: prm.steep_slope_deg.to_radians().tan(),
            tall: prm.mixed_cell_height,
        };
        self.stats
            .classify(&self.grid, &self.buckets, &self.buckets.z, &walk);
        self.solve_field();
        self.label(cloud, plane, out);
    }

    /// Number of near-field bins.
    fn near_field_bins(&self) -> usize {
        let g = &self.grid;
        (((self.params.near_field_radius - g.min_range) / g.range_bin)
            .ceil()
            .max(1.0) as usize)
            .min(g.bins)
    }

    /// Pass 1: grid coordinates and cell of every point, counted into the
    /// buckets, and the two lowest returns of every near-field cell. Returns
    /// the number of points with a non-finite coordinate and of finite points
    /// below the sensor (`z < 0`).
    fn locate(&mut self, cloud: &PointCloud) -> (usize, usize) {
        let n = cloud.len();
        let g = self.grid;
        let nf_cells = self.near_field_bins() * g.sectors;
        for v in [&mut self.u, &mut self.v] {
            v.clear();
            v.resize(n, 0.0);
        }
        // Coordinates: a branch-free loop the compiler vectorises.
        for ((p, u), v) in cloud
            .xyz
            .iter()
            .zip(self.u.iter_mut())
            .zip(self.v.iter_mut())
        {
            (*u, *v, _) = g.coords(p.x, p.y);
        }
        self.cell.clear();
        self.cell.resize(n, NO_CELL);
        self.buckets.begin(g.cells());
        self.nf_low.clear();
        self.nf_low.resize(nf_cells, [[0.0, 0.0, f32::INFINITY]; 2]);
        let (mut bad, mut below) = (0, 0);
        for ((p, cell), (&u, &v)) in cloud
            .xyz
            .iter()
            .zip(self.cell.iter_mut())
            .zip(self.u.iter().zip(&self.v))
        {
            let finite = p.is_finite();
            bad += usize::from(!finite);
            below += usize::from(finite && p.z < 0.0);
            let c = g.cell_of_finite(u, v, p.z);
            *cell = c;
            self.buckets.count(c);
            if (c as usize) < nf_cells {
                let lows = &mut self.nf_low[c as usize];
                let q = [p.x, p.y, p.z];
                if p.z < lows[0][2] {
                    lows[1] = lows[0];
                    lows[0] = q;
                } else if p.z < lows[1][2] {
                    lows[1] = q;
                }
            }
        }
        (bad, below)
    }

    /// Near-field samples (lowest return of each near cell, second lowest when
    /// it has 3+) and the plane fit. Between `locate` and `Buckets::prefix`:
    /// `start[c + 1]` is still the count of cell `c`.
    fn fit_plane(&mut self) -> GroundPlane {
        let prm = &self.params;
        let seed = prm.sensor_height.map(|h| -h);
        self.samples.clear();
        for (lows, &k) in self.nf_low.iter().zip(&self.buckets.start[1..]) {
            match k {
                0 => {}
                1 | 2 => self.samples.push(lows[0]),
                _ => self.samples.push(lows[1]),
            }
        }
        plane::fit_near_field(
            &self.samples,
            seed,
            prm.near_field_radius,
            prm.max_tilt_deg,
            &mut self.hist,
        )
        .or_else(|| seed.map(GroundPlane::level))
        .unwrap_or_else(|| GroundPlane::level(self.samples.first().map_or(0.0, |s| s[2])))
    }

    /// Stage 2: measurements into the field, then belief propagation.
    fn solve_field(&mut self) {
        let g = self.grid;
        let prm = &self.params;
        // Bins past the farthest return carry no information: leave them out.
        let last = (0..g.cells())
            .rev()
            .find(|&c| !self.buckets.range(c).is_empty())
            .map_or(0, |c| c / g.sectors);
        self.active_bins = (last + 2).min(g.bins);
        self.mrf
            .reset(g.sectors, self.active_bins, &self.lam_r, &self.lam_a);
        let sat = prm.saturation_points as u32;
        for c in 0..g.sectors * self.active_bins {
            match self.stats.kind[c] {
                CellKind::Ground => {
                    self.mrf.mu0[c] = self.stats.mean[c];
                    self.mrf.w0[c] = prm.data_weight * self.stats.count[c].min(sat) as f32;
                }
                CellKind::Obstacle => self.mrf.ub[c] = self.stats.lo[c],
                CellKind::Empty => {}
            }
        }
        self.mrf.solve(&MrfParams {
            prior_weight: prm.prior_weight,
            upper_bound_weight: prm.upper_bound_weight,
            iterations: prm.lbp_iterations,
            rounds: prm.lbp_rounds,
            outlier: prm.outlier_height,
            discontinuity: prm.discontinuity,
        });
        self.fill_corners();
    }

    /// The corner table of [`residual_at`](Self::residual_at) from the field.
    fn fill_corners(&mut self) {
        let (s_n, b_n) = (self.grid.sectors, self.active_bins);
        let h = &self.mrf.h;
        self.corners.clear();
        self.corners.reserve(s_n * b_n);
        for b0 in 0..b_n {
            let b1 = (b0 + 1).min(b_n - 1);
            let (r0, r1) = (b0 * s_n, b1 * s_n);
            for s0 in 0..s_n {
                let s1 = if s0 + 1 == s_n { 0 } else { s0 + 1 };
                self.corners.push([
                    h[r0 + s0],
                    h[r0 + s1] - h[r0 + s0],
                    h[r1 + s0],
                    h[r1 + s1] - h[r1 + s0],
                ]);
            }
        }
    }

    /// Ground residual at continuous grid coordinates, bilinear over cell centres
    /// (wrapping around in azimuth, clamped in range).
    #[inline(always)]
    fn residual_at(&self, u: f32, v: f32) -> f32 {
        let g = &self.grid;
        let (s_n, b_n) = (g.sectors, self.active_bins);
        // u in [0, sectors), v ≥ 0 for classified points; anything else clamps
        // (the comparisons are false for NaN, which ends at the first cell).
        let top_u = s_n as f32;
        let fu = if u > 0.0 {
            if u < top_u {
                u - 0.5
            } else {
                top_u - 0.5
            }
        } else {
            -0.5
        };
        let top_v = (b_n - 1) as f32;
        let fv = v - 0.5;
        let fv = if fv > 0.0 {
            if fv < top_v {
                fv
            } else {
                top_v
            }
        } else {
            0.0
        };
        // floor(fu) for fu ≥ −0.5, without a libm call.
        let s0i = (fu + 1.0) as i32 as usize;
        let t = fu + 1.0 - s0i as f32;
        let s0 = if s0i == 0 { s_n - 1 } else { s0i - 1 };
        let b0 = fv as i32 as usize;
        let w = fv - b0 as f32;
        let k = &self.corners[b0 * s_n + s0];
        let lo = k[0] + t * k[1];
        let hi = k[2] + t * k[3];
        lo + w * (hi - lo)
    }

    /// Stage 3: per-point labels.
    fn label(&self, cloud: &PointCloud, plane: GroundPlane, out: &mut Segmentation) {
        let thr = self.params.ground_threshold;
        let deep = -self.params.outlier_depth;
        // Not finite only for a non-finite x or y: the plane's height at the foot.
        out.ground_z
            .extend(
                cloud
                    .xyz
                    .iter()
                    .zip(self.u.iter().zip(&self.v))
                    .map(|(p, (&u, &v))| {
                        let gz = plane.z(p.x, p.y) + self.residual_at(u, v);
                        if gz.is_finite() {
                            gz
                        } else {
                            plane.c
                        }
                    }),
            );
        if self.report.implausible.is_some() {
            out.ground.resize(cloud.len(), false);
            return;
        }
        // v ≥ 0 exactly when the range is at least `min_range`; NaN compares false.
        // Cells that also hold an obstacle (a car's lower body, a bush) are
        // labelled more strictly.
        let mixed_thr = thr.min(self.params.mixed_cell_threshold);
        out.ground.extend(
            cloud
                .xyz
                .iter()
                .zip(out.ground_z.iter().zip(&self.v))
                .zip(&self.cell)
                .map(|((p, (&gz, &v)), &c)| {
                    let d = p.z - gz;
                    let mixed = c != NO_CELL && self.stats.mixed[c as usize];
                    let t = if mixed { mixed_thr } else { thr };
                    v >= 0.0 && d <= t && d >= deep && p.x.is_finite() && p.y.is_finite()
                }),
        );
    }

    /// Estimated ground height (sensor-frame z) at horizontal position `(x, y)`
    /// from the last scan, or `None` before any scan.
    ///
    /// Beyond `max_range` the outermost cells' height is extended along the
    /// near-field plane.
    pub fn ground_height_at(&self, x: f32, y: f32) -> Option<f32> {
        let plane = self.plane?;
        let (u, v, _) = self.grid.coords(x, y);
        Some(plane.z(x, y) + self.residual_at(u, v))
    }
}
