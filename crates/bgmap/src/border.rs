//! Uncertain borders: passable map cells next to static or immovable cells
//! become {P, S} or {P, I}.
//!
//! Why: poses and cells are not exact. Parked cars and walls are seen a cell
//! further in one frame than another, so their border cells hold long free
//! runs (P) and, in other frames, occupancy. With the map-priority rule that
//! occupancy on P becomes a dynamic object D: a phantom beside every parked
//! car. Within `cells` of static (immovable) evidence the map says "passable
//! or static (immovable)", and occupancy there fuses to {S, D} ({I, D}) —
//! ambiguous, not dynamic — while free space still fuses to F.
//!
//! Cost: linear in map cells whatever `cells` is — the square neighbourhood
//! is a separable dilation, computed with running counts along rows and then
//! columns.

use cogrid_dst_core::MapSet;
use cogrid_grid::MapGrid;

/// Widens every cell that allows P (other than Θ_M) by S when it lies within
/// `cells` (Chebyshev distance) of an S cell, and by I when within `cells` of
/// an I cell; 0 leaves the map unchanged.
///
/// ```
/// use cogrid_bgmap::uncertain_borders;
/// use cogrid_dst_core::MapSet;
/// use cogrid_grid::{GridGeometry, MapGrid};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 4, 1).unwrap();
/// let mut map = MapGrid::filled(g, MapSet::P);
/// map[(0, 0)] = MapSet::S;
/// let m = uncertain_borders(&map, 1);
/// assert_eq!(m.cells(), &[MapSet::S, MapSet::P | MapSet::S, MapSet::P, MapSet::P]);
/// ```
pub fn uncertain_borders(map: &MapGrid, cells: usize) -> MapGrid {
    let mut out = map.clone();
    if cells == 0 {
        return out;
    }
    let (w, h) = (map.width(), map.height());
    let near_s = dilate(&mask(map, MapSet::S), w, h, cells);
    let near_i = dilate(&mask(map, MapSet::I), w, h, cells);
    for (i, cell) in out.cells_mut().iter_mut().enumerate() {
        if cell.contains(MapSet::P) && *cell != MapSet::THETA {
            if near_s[i] {
                *cell |= MapSet::S;
            }
            if near_i[i] {
                *cell |= MapSet::I;
            }
        }
    }
    out
}

fn mask(map: &MapGrid, s: MapSet) -> Vec<bool> {
    map.cells().iter().map(|&c| c == s).collect()
}

/// Square dilation of radius `r` of a row-major `w × h` mask: rows, then columns.
fn dilate(m: &[bool], w: usize, h: usize, r: usize) -> Vec<bool> {
    let mut rows = vec![false; m.len()];
    for y in 0..h {
        dilate_line(&m[y * w..(y + 1) * w], &mut rows[y * w..(y + 1) * w], r);
    }
    let mut out = vec![false; m.len()];
    let (mut col, mut res) = (vec![false; h], vec![false; h]);
    for x in 0..w {
        for y in 0..h {
            col[y] = rows[y * w + x];
        }
        dilate_line(&col, &mut res, r);
        for y in 0..h {
            out[y * w + x] = res[y];
        }
    }
    out
}

/// `out[i]` = any of `line[i − r ..= i + r]`, by a running count.
fn dilate_line(line: &[bool], out: &mut [bool], r: usize) {
    let n = line.len();
    let mut count = 0usize;
    // Window [i - r, i + r]: add i + r entering, drop i - r - 1 leaving.
    for &v in line.iter().take(r.min(n)) {
        count += usize::from(v);
    }
    for i in 0..n {
        if let Some(&v) = line.get(i + r) {
            count += usize::from(v);
        }
        if i > r {
            count -= usize::from(line[i - r - 1]);
        }
        out[i] = count > 0;
    }
}
