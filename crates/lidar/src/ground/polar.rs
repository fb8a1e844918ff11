//! The polar (cylindrical) grid of the segmenter and the counting sort that buckets
//! a scan's points into its cells without per-point allocation.
//!
//! Cells are indexed bin-major, `cell = bin × sectors + sector`, so a pass over one
//! range bin of every sector reads contiguous memory.

use std::f32::consts::{FRAC_PI_2, PI, TAU};

/// `atan2(y, x)` to about 1e-5 rad, several times faster than the libm call.
#[inline]
pub(crate) fn fast_atan2(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let mn = ax.min(ay);
    let mx = ax.max(ay);
    // mx = 0 only at the origin: a = 0 there (not NaN).
    let a = mn / mx.max(f32::MIN_POSITIVE);
    let s = a * a;
    // Minimax polynomial for atan on [0, 1].
    let r = ((((0.0208351 * s - 0.085133) * s + 0.180141) * s - 0.3302995) * s + 0.999866) * a;
    let r = if ay > ax { FRAC_PI_2 - r } else { r };
    let r = if x < 0.0 { PI - r } else { r };
    r.copysign(y)
}

/// Marks a point that is in no cell (too close, too far, or not finite).
pub(crate) const NO_CELL: u32 = u32::MAX;

/// Geometry of the polar grid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct PolarGrid {
    pub sectors: usize,
    pub bins: usize,
    pub range_bin: f32,
    pub min_range: f32,
}

impl PolarGrid {
    pub fn new(sectors: usize, range_bin: f32, min_range: f32, max_range: f32) -> Self {
        let bins = (((max_range - min_range) / range_bin).ceil() as usize).max(1);
        PolarGrid {
            sectors,
            bins,
            range_bin,
            min_range,
        }
    }

    pub fn cells(&self) -> usize {
        self.sectors * self.bins
    }

    /// Angular width of a sector (rad).
    pub fn sector_angle(&self) -> f32 {
        TAU / self.sectors as f32
    }

    /// Centre range (m) of bin `b`.
    pub fn bin_centre(&self, b: usize) -> f32 {
        self.min_range + (b as f32 + 0.5) * self.range_bin
    }

    /// Continuous grid coordinates of a point at horizontal position `(x, y)`:
    /// `u` in `[0, sectors)`, `v = (range − min_range) / range_bin`, and the range.
    #[inline]
    pub fn coords(&self, x: f32, y: f32) -> (f32, f32, f32) {
        let r = (x * x + y * y).sqrt();
        let sn = self.sectors as f32;
        let u = (fast_atan2(y, x) + PI) * (sn / TAU);
        let u = if u >= sn { u - sn } else { u };
        // NaN input: u NaN, becomes 0 here (max ignores NaN).
        let u = u.max(0.0);
        (u, (r - self.min_range) / self.range_bin, r)
    }

    /// The cell of continuous coordinates `(u, v)` of a point at height `z`, or
    /// [`NO_CELL`] if out of the grid or `z` is not finite. Branch-free.
    #[inline(always)]
    pub fn cell_of_finite(&self, u: f32, v: f32, z: f32) -> u32 {
        let valid = v >= 0.0 && v < self.bins as f32 && z.is_finite();
        let s = (u as i32).clamp(0, self.sectors as i32 - 1) as u32;
        // Clamped so a huge or infinite range cannot overflow (debug builds
        // panicked on it); out-of-grid points are NO_CELL anyway.
        let b = (v as i32).clamp(0, self.bins as i32 - 1) as u32;
        let c = b * self.sectors as u32 + s;
        if valid {
            c
        } else {
            NO_CELL
        }
    }

    /// The cell of continuous coordinates `(u, v)`, or [`NO_CELL`].
    #[cfg(test)]
    pub fn cell_of(&self, u: f32, v: f32) -> u32 {
        if v.is_nan() || v < 0.0 || v >= self.bins as f32 {
            return NO_CELL;
        }
        let s = (u as usize).min(self.sectors - 1);
        (v as usize * self.sectors + s) as u32
    }
}

/// Points bucketed by cell: `z[start[c]..start[c + 1]]` are the heights of the
/// points in cell `c`.
///
/// Filled in steps so the caller can fuse the counting with its own pass:
/// [`begin`](Self::begin), [`count`](Self::count) per point,
/// [`prefix`](Self::prefix), [`place_all`](Self::place_all) (same point
/// order), [`finish`](Self::finish).
#[derive(Debug, Default, Clone)]
pub(crate) struct Buckets {
    pub start: Vec<u32>,
    pub z: Vec<f32>,
}

impl Buckets {
    pub fn begin(&mut self, cells: usize) {
        self.start.clear();
        self.start.resize(cells + 1, 0);
    }

    /// Counts a point of cell `c` (none for [`NO_CELL`]).
    #[inline(always)]
    pub fn count(&mut self, c: u32) {
        if c != NO_CELL {
            self.start[c as usize + 1] += 1;
        }
    }

    pub fn prefix(&mut self) {
        let cells = self.start.len() - 1;
        for i in 0..cells {
            self.start[i + 1] += self.start[i];
        }
        let total = self.start[cells] as usize;
        self.z.clear();
        self.z.resize(total, 0.0);
    }

    /// Places every point (`cell[i]` and `z` in point order; [`NO_CELL`] left
    /// out), `start[c]` serving as the running cursor until `finish`.
    /// (Tracking runs of points in one cell to keep the cursor in a register
    /// measured slower on KITTI: the run ends are mispredicted branches.)
    pub fn place_all(&mut self, cell: &[u32], z: impl Iterator<Item = f32>) {
        for (&c, v) in cell.iter().zip(z) {
            if c != NO_CELL {
                let k = self.start[c as usize] as usize;
                self.z[k] = v;
                self.start[c as usize] += 1;
            }
        }
    }

    pub fn finish(&mut self) {
        let cells = self.start.len() - 1;
        for i in (1..=cells).rev() {
            self.start[i] = self.start[i - 1];
        }
        self.start[0] = 0;
    }

    /// Counting sort of the points by `cell` (entries equal to [`NO_CELL`] left out).
    #[cfg(test)]
    pub fn fill(&mut self, cells: usize, cell: &[u32], z: &[f32]) {
        self.begin(cells);
        for &c in cell {
            self.count(c);
        }
        self.prefix();
        self.place_all(cell, z.iter().copied());
        self.finish();
    }

    /// Range of bucket positions of cell `c`.
    #[inline]
    pub fn range(&self, c: usize) -> std::ops::Range<usize> {
        self.start[c] as usize..self.start[c + 1] as usize
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_atan2_matches_libm() {
        let mut worst = 0.0f32;
        for i in 0..2000 {
            for j in 0..20 {
                let a = i as f32 / 2000.0 * TAU;
                let r = 0.01 + j as f32 * 7.3;
                let (y, x) = (r * a.sin(), r * a.cos());
                let d = (fast_atan2(y, x) - y.atan2(x)).abs();
                worst = worst.max(d.min(TAU - d));
            }
        }
        assert!(worst < 2e-5, "worst error {worst}");
        assert_eq!(fast_atan2(0.0, 0.0), 0.0);
    }

    #[test]
    fn buckets_group_points_by_cell() {
        let cell = [2u32, NO_CELL, 0, 2, 1, 0];
        let z = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0];
        let mut b = Buckets::default();
        b.fill(3, &cell, &z);
        assert_eq!(b.start, vec![0, 2, 3, 5]);
        assert_eq!(&b.z[b.range(0)], &[2.0, 5.0]);
        assert_eq!(&b.z[b.range(1)], &[4.0]);
        assert_eq!(&b.z[b.range(2)], &[0.0, 3.0]);
        // Reuse with fewer cells.
        b.fill(1, &[0, 0], &[1.0, 2.0]);
        assert_eq!(b.start, vec![0, 2]);
    }

    #[test]
    fn cells_and_gaps_bucket_like_a_stable_sort() {
        let cell = [
            1u32, 1, NO_CELL, NO_CELL, 1, 0, 0, NO_CELL, 2, 2, 2, 0, NO_CELL,
        ];
        let z: Vec<f32> = (0..cell.len()).map(|i| i as f32).collect();
        let mut b = Buckets::default();
        b.begin(3);
        for &c in &cell {
            b.count(c);
        }
        b.prefix();
        b.place_all(&cell, z.iter().copied());
        b.finish();
        assert_eq!(b.start, vec![0, 3, 6, 9]);
        assert_eq!(b.z, vec![5.0, 6.0, 11.0, 0.0, 1.0, 4.0, 8.0, 9.0, 10.0]);
    }

    #[test]
    fn grid_coordinates() {
        let g = PolarGrid::new(4, 1.0, 1.0, 11.0);
        assert_eq!(g.bins, 10);
        let (u, v, r) = g.coords(0.0, 5.0); // azimuth +90°: u = (π/2 + π)/(2π)·4 = 3
        assert!((u - 3.0).abs() < 1e-4 && (v - 4.0).abs() < 1e-6 && (r - 5.0).abs() < 1e-6);
        assert_eq!(
            g.cell_of(u, v),
            (4 * 4 + 2) as u32 + if u >= 3.0 { 1 } else { 0 }
        );
        assert_eq!(g.cell_of(0.5, -0.1), NO_CELL);
        assert_eq!(g.cell_of(0.5, 10.0), NO_CELL);
    }
}
