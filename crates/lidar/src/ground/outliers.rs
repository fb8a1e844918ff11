//! Isolated returns far below their neighbours (reflections: a beam mirrored by
//! a wet road or a car's side lands metres "below" the road).
//!
//! A cell's lowest return decides whether the cell is ground and, for an
//! obstacle cell, bounds the ground from above. One such return 10 m below the
//! road turns its cell into an obstacle whose bound drags the surface of the
//! neighbouring cells down. Here a cell's lowest return is compared with the
//! median lowest return of its (up to eight) neighbouring cells; returns more
//! than `depth` below that median *and* more than `depth` below the scan's
//! ground plane are left out of the cell's lowest return. The second condition
//! keeps real ground beside tall obstacles: around a parked car most
//! neighbouring cells' lowest returns lie on its body, and the road beside it
//! is then "far below the neighbours" without being below the ground.
//! A cell holding only such returns is left empty when it has one or two of
//! them (isolated), kept as it is when it has more (a real lower surface).

use super::polar::{Buckets, PolarGrid};
use super::scan::robust_low;

/// Recomputes `lo` (per cell, NaN for empty cells) without the returns far
/// below the neighbouring cells; `orig` and `scratch` are reused buffers.
/// Returns the number of returns left out.
pub(crate) fn drop_deep_returns(
    grid: &PolarGrid,
    buckets: &Buckets,
    zres: &[f32],
    lo: &mut [f32],
    depth: f32,
    orig: &mut Vec<f32>,
    scratch: &mut Vec<f32>,
) -> usize {
    let (s_n, b_n) = (grid.sectors, grid.bins);
    let mut dropped = 0;
    // Decisions read the original lows: the result does not depend on order.
    orig.clear();
    orig.extend_from_slice(lo);
    for b in 0..b_n {
        for s in 0..s_n {
            let c = b * s_n + s;
            let z = orig[c];
            // The floor below is at most `-depth` (`min` ignores a NaN side):
            // a low at or above `-depth` is never deep, whatever its neighbours.
            if z.is_nan() || z >= -depth {
                continue;
            }
            let mut nb = [0f32; 8];
            let mut k = 0;
            let (left, right) = (
                if s == 0 { s_n - 1 } else { s - 1 },
                if s + 1 == s_n { 0 } else { s + 1 },
            );
            for bb in b.saturating_sub(1)..(b + 2).min(b_n) {
                for ss in [left, s, right] {
                    let cc = bb * s_n + ss;
                    if cc != c && !orig[cc].is_nan() {
                        nb[k] = orig[cc];
                        k += 1;
                    }
                }
            }
            if k < 2 {
                continue;
            }
            let nb = &mut nb[..k];
            nb.sort_unstable_by(f32::total_cmp);
            // Lows are heights above the scan's ground plane.
            let floor = (nb[k / 2] - depth).min(-depth);
            if z >= floor {
                continue;
            }
            let rg = buckets.range(c);
            scratch.clear();
            scratch.extend(zres[rg.clone()].iter().copied().filter(|&v| v >= floor));
            let deep = rg.len() - scratch.len();
            if !scratch.is_empty() {
                lo[c] = robust_low(scratch);
                dropped += deep;
            } else if deep <= 2 {
                lo[c] = f32::NAN;
                dropped += deep;
            }
        }
    }
    dropped
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_reflection_below_the_road_is_left_out() {
        // Three sectors, five bins of road at 0; bin 2 of sector 1 also holds two
        // returns 10 m below, bin 3 of sector 1 only one.
        let grid = PolarGrid::new(3, 1.0, 0.0, 5.0);
        let (mut cell, mut z) = (Vec::new(), Vec::new());
        for c in 0..grid.cells() {
            for v in [0.0, 0.02, 0.05] {
                if c != 3 * 3 + 1 {
                    cell.push(c as u32);
                    z.push(v);
                }
            }
        }
        for (c, v) in [(2 * 3 + 1, -10.0), (2 * 3 + 1, -10.1), (3 * 3 + 1, -9.0)] {
            cell.push(c);
            z.push(v);
        }
        let mut bk = Buckets::default();
        bk.fill(grid.cells(), &cell, &z);
        let mut lo: Vec<f32> = (0..grid.cells())
            .map(|c| robust_low(&bk.z[bk.range(c)]))
            .collect();
        assert!(lo[7] < -9.0 && lo[10] < -8.0);
        let n = drop_deep_returns(
            &grid,
            &bk,
            &bk.z.clone(),
            &mut lo,
            2.0,
            &mut Vec::new(),
            &mut Vec::new(),
        );
        assert_eq!(n, 3);
        assert_eq!(lo[7], 0.02);
        assert!(
            lo[10].is_nan(),
            "a cell with one stray return only is empty"
        );
        assert_eq!(lo[4], 0.02);
    }
}
