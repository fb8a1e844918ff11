//! Swept space: static-looking cells whose neighbourhood was occupied at
//! other times.
//!
//! A fixed sensor sees the far lane behind a parked car only when something
//! tall is in it: a passing car's roof shows over the parked one, the cells
//! under it read "static" for the few frames the car covers them, and no ray
//! ever reaches them free. The paper's rule then makes them S: false static
//! objects strung along every path in the shadow.
//!
//! What tells them apart from a parked car is time. The cells of a parked car
//! are occupied *together*; those of a car's path one after the other. With
//! each S cell's longest occupied run as an interval of observation indices
//! ([`OccupiedSpan`](crate::OccupiedSpan)), an S cell is **swept** when fewer
//! than `swept_overlap_percent` % of the S cells within `swept_radius_cells`
//! (Chebyshev, itself included) were occupied at some instant of its own
//! interval. Swept cells become Θ_M: something occupied them and moved on, so
//! they are not static — and, never seen free, they are not known passable
//! either.
//!
//! Under [`PassableRule::MotionEvidence`](crate::PassableRule::MotionEvidence)
//! only. Cost: per S cell, a scan of its neighbourhood's S cells.

use cogrid_dst_core::MapSet;
use cogrid_grid::MapGrid;

use crate::OccupiedSpan;

/// Is the S cell with interval `own` swept, given the intervals of the S cells
/// around it (itself included)? See the module doc.
pub(crate) fn is_swept(own: (u32, u32), around: &[(u32, u32)], percent: u32) -> bool {
    if around.is_empty() {
        return false;
    }
    let overlapping = around
        .iter()
        .filter(|&&(a, b)| a <= own.1 && own.0 <= b)
        .count();
    (overlapping as u64) * 100 < u64::from(percent) * around.len() as u64
}

/// Turns the swept S cells of `map` into Θ_M; returns how many changed.
pub(crate) fn clear_swept(
    map: &mut MapGrid,
    spans: &[OccupiedSpan],
    radius: u32,
    percent: u32,
) -> usize {
    let (w, h) = (map.width(), map.height());
    let r = radius as usize;
    let s_cells: Vec<usize> = (0..w * h)
        .filter(|&i| map.cells()[i] == MapSet::S)
        .collect();
    let mut around = Vec::new();
    let mut swept = Vec::new();
    for &i in &s_cells {
        let Some(own) = spans[i].longest() else {
            continue;
        };
        let (c, row) = (i % w, i / w);
        around.clear();
        for rr in row.saturating_sub(r)..(row + r + 1).min(h) {
            for cc in c.saturating_sub(r)..(c + r + 1).min(w) {
                let j = rr * w + cc;
                if map.cells()[j] == MapSet::S {
                    around.extend(spans[j].longest());
                }
            }
        }
        if is_swept(own, &around, percent) {
            swept.push(i);
        }
    }
    for &i in &swept {
        map.cells_mut()[i] = MapSet::THETA;
    }
    swept.len()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Category;
    use cogrid_grid::GridGeometry;

    fn spans_of(seqs: &[Vec<Category>]) -> Vec<OccupiedSpan> {
        seqs.iter()
            .map(|seq| {
                let mut s = OccupiedSpan::default();
                for (t, &c) in seq.iter().enumerate() {
                    s.push(c, t as u32);
                }
                s
            })
            .collect()
    }

    /// A row of 20 S cells: a car 2 cells long drives through it, one cell per
    /// frame (swept), or parked cars cover it all the time (kept).
    #[test]
    fn a_path_is_cleared_parked_cars_are_kept() {
        let g = GridGeometry::new(0.0, 0.0, 0.2, 20, 1).unwrap();
        let n = 24;
        let path: Vec<Vec<Category>> = (0..20)
            .map(|c| {
                (0..n)
                    .map(|t| match t >= c && t < c + 2 {
                        true => Category::Static,
                        false => Category::Unknown,
                    })
                    .collect()
            })
            .collect();
        let mut map = MapGrid::filled(g, MapSet::S);
        assert_eq!(clear_swept(&mut map, &spans_of(&path), 10, 50), 20);
        assert!(map.cells().iter().all(|&s| s == MapSet::THETA));

        let parked: Vec<Vec<Category>> = (0..20).map(|_| vec![Category::Static; n]).collect();
        let mut map = MapGrid::filled(g, MapSet::S);
        assert_eq!(clear_swept(&mut map, &spans_of(&parked), 10, 50), 0);
        // Percent 0 keeps everything.
        let mut map = MapGrid::filled(g, MapSet::S);
        assert_eq!(clear_swept(&mut map, &spans_of(&path), 10, 0), 0);
    }

    #[test]
    fn overlap_is_inclusive() {
        assert!(!is_swept((0, 2), &[(0, 2), (2, 4)], 100));
        assert!(is_swept((0, 1), &[(0, 1), (2, 4)], 51));
        assert!(!is_swept((0, 1), &[], 50));
    }

    #[test]
    fn doc_path_and_parked() {
        use crate::swept::is_swept;
        // A car's path: each piece occupied for 5 frames, one after the other.
        let path = [(0, 4), (3, 7), (6, 10), (9, 13), (12, 16)];
        assert!(is_swept((0, 4), &path, 50));
        // A parked car: all its cells occupied the whole time.
        assert!(!is_swept((0, 99), &[(0, 99); 5], 50));
    }
}
