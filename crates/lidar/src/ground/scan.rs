//! Stage 1, initial classification along vertical scans: each azimuth sector is
//! walked outward cell by cell; the lowest return of a cell is a ground group if
//! its gradient and height difference from the previous ground group are small.
//! Where the ground bends up more steeply than that allows (a ramp starting),
//! the cell is still ground when the next cells confirm the new gradient; on a
//! steep running slope a cell's candidate band widens by its rise.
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
    /// Running ground slope (tangent, outward) where a ground cell was accepted.
    pub slope: Vec<f32>,
    /// The cell also holds a return more than `tall` above its lowest return.
    pub mixed: Vec<bool>,
}

/// Thresholds of the walk.
pub(crate) struct WalkParams {
    pub max_step: f32,
    pub tan_slope: f32,
    pub tan_plane: f32,
    pub smoothing: f32,
    pub band: f32,
    /// Largest change of gradient (as a tangent) at a confirmed bend.
    pub tan_bend: f32,
    /// Following non-empty cells that must lie on the bent line.
    pub bend_confirm: usize,
    /// Running slope (tangent) beyond which the band grows with the rise.
    pub tan_steep: f32,
    /// Height above a cell's low that makes it a mixed cell.
    pub tall: f32,
}

/// A bend starts at most this many bins beyond the last ground group.
const BEND_GAP_BINS: f32 = 2.0;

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
    /// Whether cell `b` of sector `s`, too steep for the running slope, starts a
    /// bend of the ground: its gradient from the last ground group changes the
    /// slope by at most `tan_bend`, and the next `bend_confirm` non-empty cells
    /// (within 3 bins each) lie on that new line within the usual tolerance.
    #[allow(clippy::too_many_arguments)]
    fn confirms_bend(
        &self,
        grid: &PolarGrid,
        s: usize,
        b: usize,
        ref_r: f32,
        ref_z: f32,
        slope: f32,
        p: &WalkParams,
    ) -> bool {
        let s_n = grid.sectors;
        let (r, z) = (grid.bin_centre(b), self.lo[b * s_n + s]);
        let g = (z - ref_z) / (r - ref_r);
        if p.bend_confirm == 0 || g - slope > p.tan_bend {
            return false;
        }
        let (mut last_b, mut seen) = (b, 0);
        for bb in b + 1..grid.bins {
            if bb > last_b + 3 {
                return false;
            }
            let z2 = self.lo[bb * s_n + s];
            if z2.is_nan() {
                continue;
            }
            let dr = grid.bin_centre(bb) - r;
            if (z2 - (z + g * dr)).abs() > p.max_step + dr * p.tan_slope {
                return false;
            }
            seen += 1;
            if seen == p.bend_confirm {
                return true;
            }
            last_b = bb;
        }
        false
    }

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
        self.slope.clear();
        self.slope.resize(n, 0.0);
        self.mixed.clear();
        self.mixed.resize(n, false);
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
                let bend = plausible
                    && dz > tol
                    && dr >= 0.5 * grid.range_bin
                    && dr <= BEND_GAP_BINS * grid.range_bin
                    && self.confirms_bend(grid, s, b, ref_r, ref_z, slope, p);
                if plausible && dz <= tol || bend {
                    self.kind[c] = CellKind::Ground;
                    if bend {
                        // The ground bends up here, as the next cells confirm.
                        slope = ((z - ref_z) / dr).clamp(-max_slope, max_slope);
                    } else if dz < -tol {
                        // Lower than the running ground: that ground was raised by an
                        // obstacle; restart from here.
                        slope = 0.0;
                    } else if dr >= 0.5 * grid.range_bin {
                        let g = (z - ref_z) / dr;
                        slope = (slope + p.smoothing * (g - slope)).clamp(-max_slope, max_slope);
                    }
                    self.slope[c] = slope;
                    ref_r = r;
                    ref_z = z;
                } else {
                    self.kind[c] = CellKind::Obstacle;
                }
            }
        }
        // Ground candidates: the returns of a ground cell within `band` of its low,
        // widened on a slope by the rise across the cell (so their mean is the
        // height at the cell's centre, not near its lower edge).
        for c in 0..n {
            if self.kind[c] != CellKind::Ground {
                continue;
            }
            let lo = self.lo[c];
            let rise = (self.slope[c].abs() - p.tan_steep).max(0.0) * grid.range_bin;
            let band = p.band + rise;
            let (mut sum, mut k) = (0.0f32, 0u32);
            let mut top = f32::NEG_INFINITY;
            for &z in &zres[buckets.range(c)] {
                top = top.max(z);
                if (z - lo).abs() <= band {
                    sum += z;
                    k += 1;
                }
            }
            self.mixed[c] = top > lo + p.tall;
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
            tan_bend: 0.0,
            bend_confirm: 0,
            tan_steep: 0.13,
            tall: 0.3,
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
