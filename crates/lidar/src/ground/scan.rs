//! Stage 1, initial classification along vertical scans: each azimuth sector is
//! walked outward cell by cell; the lowest return of a cell is a ground group if
//! its gradient and height difference from the previous ground group are small.
//!
//! Heights here are residuals above the near-field plane.

use super::polar::{Buckets, PolarGrid};

/// What stage 1 concluded about a cell.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum CellKind {
    /// No return in the cell.
    Empty,
    /// Its lowest returns are ground.
    Ground,
    /// Its lowest return is above the ground: the ground is below it.
    Obstacle,
}

/// Per-cell results of stage 1.
#[derive(Debug, Default, Clone)]
pub(crate) struct CellStats {
    /// Robust lowest residual height (second lowest when the cell has 3+ points).
    pub lo: Vec<f32>,
    pub kind: Vec<CellKind>,
    /// Mean residual of the ground candidates (ground cells).
    pub mean: Vec<f32>,
    /// Number of ground candidates (ground cells).
    pub count: Vec<u32>,
}

/// Thresholds of the walk.
pub(crate) struct WalkParams {
    pub max_step: f32,
    pub tan_slope: f32,
    pub tan_plane: f32,
    pub smoothing: f32,
    pub band: f32,
}

/// Robust lowest value of `z`: the lowest, or the second lowest when there are
/// at least three values (one stray low return tolerated).
#[inline]
pub(crate) fn robust_low(z: &[f32]) -> f32 {
    let (mut a, mut b) = (f32::INFINITY, f32::INFINITY);
    for &v in z {
        // Plain compares (no NaN handling needed: heights are finite here).
        let m = if v > a { v } else { a };
        b = if m < b { m } else { b };
        a = if v < a { v } else { a };
    }
    if z.len() >= 3 {
        b
    } else {
        a
    }
}

impl CellStats {
    /// Lowest returns of every cell (`zres`: residual heights in bucket order).
    pub fn fill_lows(&mut self, grid: &PolarGrid, buckets: &Buckets, zres: &[f32]) {
        let n = grid.cells();
        self.lo.clear();
        self.lo.resize(n, f32::NAN);
        for c in 0..n {
            let rg = buckets.range(c);
            if !rg.is_empty() {
                self.lo[c] = robust_low(&zres[rg]);
            }
        }
    }

    /// Walks every sector outward and classifies its cells, then averages the
    /// ground candidates of ground cells.
    pub fn classify(&mut self, grid: &PolarGrid, buckets: &Buckets, zres: &[f32], p: &WalkParams) {
        let (s_n, b_n) = (grid.sectors, grid.bins);
        let n = grid.cells();
        self.kind.clear();
        self.kind.resize(n, CellKind::Empty);
        self.mean.clear();
        self.mean.resize(n, 0.0);
        self.count.clear();
        self.count.resize(n, 0);
        let max_slope = p.tan_plane;
        for s in 0..s_n {
            let (mut ref_r, mut ref_z, mut slope) = (0.0f32, 0.0f32, 0.0f32);
            for b in 0..b_n {
                let c = b * s_n + s;
                let z = self.lo[c];
                if z.is_nan() {
                    continue;
                }
                let r = grid.bin_centre(b);
                let dr = (r - ref_r).max(0.0);
                let dz = z - (ref_z + slope * dr);
                let tol = p.max_step + dr * p.tan_slope;
                let plausible = z.abs() <= p.max_step + r * p.tan_plane;
                if plausible && dz <= tol {
                    self.kind[c] = CellKind::Ground;
                    if dz < -tol {
                        // Lower than the running ground: that ground was raised by an
                        // obstacle; restart from here.
                        slope = 0.0;
                    } else if dr >= 0.5 * grid.range_bin {
                        let g = (z - ref_z) / dr;
                        slope = (slope + p.smoothing * (g - slope)).clamp(-max_slope, max_slope);
                    }
                    ref_r = r;
                    ref_z = z;
                } else {
                    self.kind[c] = CellKind::Obstacle;
                }
            }
        }
        // Ground candidates: the returns of a ground cell within `band` of its low.
        for c in 0..n {
            if self.kind[c] != CellKind::Ground {
                continue;
            }
            let lo = self.lo[c];
            let (mut sum, mut k) = (0.0f32, 0u32);
            for &z in &zres[buckets.range(c)] {
                if (z - lo).abs() <= p.band {
                    sum += z;
                    k += 1;
                }
            }
            if k > 0 {
                self.mean[c] = sum / k as f32;
                self.count[c] = k;
            } else {
                self.kind[c] = CellKind::Obstacle;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::polar::NO_CELL;

    #[test]
    fn robust_low_skips_one_stray_return() {
        assert_eq!(robust_low(&[0.5, -3.0, 0.0]), 0.0);
        assert_eq!(robust_low(&[-3.0, 0.5, 0.7, 0.0]), 0.0);
        assert_eq!(robust_low(&[0.5, -3.0]), -3.0);
    }

    #[test]
    fn walk_separates_a_wall_from_the_road() {
        // One sector: road at residual 0 out to 9 m, a 2 m wall at 10 m, road again.
        let grid = PolarGrid::new(1, 1.0, 0.0, 20.0);
        let (mut cell, mut z) = (Vec::new(), Vec::new());
        for b in 0..20 {
            let rr = b as f32 + 0.5;
            let zz: &[f32] = if b == 10 {
                &[0.8, 1.2, 2.0]
            } else {
                &[0.0, 0.02, -0.01]
            };
            for &v in zz {
                cell.push(grid.cell_of(0.5, rr));
                z.push(v);
            }
        }
        cell.push(NO_CELL);
        z.push(9.0);
        let mut bk = Buckets::default();
        bk.fill(grid.cells(), &cell, &z);
        let mut st = CellStats::default();
        st.fill_lows(&grid, &bk, &bk.z);
        let p = WalkParams {
            max_step: 0.2,
            tan_slope: 0.09,
            tan_plane: 0.14,
            smoothing: 0.3,
            band: 0.15,
        };
        let zres = bk.z.clone();
        st.classify(&grid, &bk, &zres, &p);
        for b in 0..20 {
            let want = if b == 10 {
                CellKind::Obstacle
            } else {
                CellKind::Ground
            };
            assert_eq!(st.kind[b], want, "bin {b}");
        }
        assert_eq!(st.count[3], 3);
    }
}
