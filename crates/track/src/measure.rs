//! Measurements of one frame: the dynamic cells of the final grid, clustered,
//! split where the tracks' predictions or the shape say that a cluster holds
//! several objects, and fitted with oriented boxes. A measurement also knows
//! which of its faces were seen (free space right outside them), so that a
//! one-sided view can be grown to a track's size from its visible side.

use cogrid_dst_core::FocalSet;
use cogrid_eval::Dbscan;
use cogrid_grid::{CategoricalGrid, GridGeometry};

use crate::boxfit::{fit_box, wrap_angle, BoxFitParams};
use crate::input::lattice_cell;
use crate::{FrameInput, OrientedBox, TrackError};

/// How the object level fits boxes: a 3° search (its local refinement and
/// least-squares polish make the heading finer than the step), twice as fast
/// as the 1° default.
pub(crate) const FIT: BoxFitParams = BoxFitParams {
    angle_step_deg: 3.0,
    ..BoxFitParams::DEFAULT
};

/// Faces of a box in its own frame: front (+u), back (−u), left (+v), right (−v).
pub(crate) const FRONT: usize = 0;
pub(crate) const BACK: usize = 1;
pub(crate) const LEFT: usize = 2;
pub(crate) const RIGHT: usize = 3;

/// One candidate object of a frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Centres of its cells (ENU m).
    pub cells: Vec<[f64; 2]>,
    /// The box fitted to the cells.
    pub fit: OrientedBox,
    /// Per face of `fit` (front, back, left, right): the fraction of the cells
    /// just outside it that are free in the final grid (seen empty).
    pub free: [f64; 4],
    /// Bit mask of the sources that saw its cells occupied.
    pub sources: u32,
    /// Occupied observations of its cells, summed over sources.
    pub hits: u32,
    /// The fraction of its cells next to (8-neighbourhood) a static-scene cell
    /// of the final grid (occupied, not only dynamic): glued to the static scene.
    pub touch: f64,
}

/// A measurement's box seen in a track's frame and grown to the track's size.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Anchored {
    /// The centre of the grown box (ENU m).
    pub centre: [f64; 2],
    /// The fitted extents along the track's heading and across it (m).
    pub dims: [f64; 2],
    /// The fitted axis nearest to the track's heading (rad).
    pub axis: f64,
    /// How much was added (m) along and across: unseen extent.
    pub grown: [f64; 2],
    /// Free fractions of the faces in the track's frame (front, back, left, right).
    pub free: [f64; 4],
}

impl Measurement {
    /// Builds a measurement from cell centres (with their box when already
    /// fitted); `None` without a cell.
    pub(crate) fn new(
        cells: Vec<[f64; 2]>,
        fit: Option<OrientedBox>,
        input: &FrameInput<'_>,
    ) -> Option<Measurement> {
        let fit = match fit {
            Some(f) => f,
            None => fit_box(&cells, 0.0, &FIT)?.obox,
        };
        let free = free_faces(&fit, input.grid);
        let touch = touching(&cells, input.grid);
        let (sources, hits) = evidence_of(&cells, input);
        Some(Measurement {
            cells,
            fit,
            free,
            sources,
            hits,
            touch,
        })
    }

    /// The box in the frame of a track heading `heading`, grown to `size`
    /// (`[length, width]`) away from the faces seen.
    pub(crate) fn anchor(&self, heading: f64, size: [f64; 2]) -> Anchored {
        let f = &self.fit;
        let h = f.heading;
        // The fitted axis nearest to the heading (mod π), then its sign.
        let d0 = wrap_angle(heading - h).abs();
        let d0 = d0.min(std::f64::consts::PI - d0);
        let (mut axis, mut dims, mut free) = if d0 <= std::f64::consts::FRAC_PI_4 {
            (h, [f.length, f.width], self.free)
        } else {
            let fr = self.free;
            (
                h + std::f64::consts::FRAC_PI_2,
                [f.width, f.length],
                [fr[LEFT], fr[RIGHT], fr[BACK], fr[FRONT]],
            )
        };
        if wrap_angle(heading - axis).cos() < 0.0 {
            axis += std::f64::consts::PI;
            free = [free[BACK], free[FRONT], free[RIGHT], free[LEFT]];
        }
        dims = [dims[0].max(0.0), dims[1].max(0.0)];
        let mut shift = [0.0; 2];
        let mut grown = [0.0; 2];
        for k in 0..2 {
            let g = (size[k] - dims[k]).max(0.0);
            grown[k] = g;
            let (plus, minus) = (free[2 * k], free[2 * k + 1]);
            // Grow away from the face seen: its free space fixes it.
            let at_plus = if minus > plus + 0.25 {
                g
            } else if plus > minus + 0.25 {
                0.0
            } else {
                g / 2.0
            };
            shift[k] = at_plus - g / 2.0;
        }
        let (s, c) = axis.sin_cos();
        Anchored {
            centre: [
                f.x + c * shift[0] - s * shift[1],
                f.y + s * shift[0] + c * shift[1],
            ],
            dims,
            axis: wrap_angle(axis),
            grown,
            free,
        }
    }
}

/// The sources (bit mask) and hits behind `cells` (cell centres).
pub(crate) fn evidence_of(cells: &[[f64; 2]], input: &FrameInput<'_>) -> (u32, u32) {
    let g = input.grid.geometry();
    let (mut sources, mut hits) = (0u32, 0u32);
    if !input.evidence.is_empty() {
        for c in cells {
            if let Some((col, row)) = g.cell_of(c[0], c[1]) {
                if let Some(e) = input.evidence_at(lattice_cell(g, col, row)) {
                    sources |= e.sources;
                    hits = hits.saturating_add(e.hits);
                }
            }
        }
    }
    (sources, hits)
}

/// The fraction of free cells just outside each face of `b` (front, back, left, right).
pub(crate) fn free_faces(b: &OrientedBox, grid: &CategoricalGrid) -> [f64; 4] {
    let g = grid.geometry();
    let r = g.resolution;
    let (hl, hw) = (b.length / 2.0, b.width / 2.0);
    let out = r * 1.5;
    let mut res = [0.0; 4];
    // (face, normal offset along u, along v, half length of the face, face along u?)
    let faces = [
        (FRONT, hl + out, 0.0, hw, false),
        (BACK, -hl - out, 0.0, hw, false),
        (LEFT, 0.0, hw + out, hl, true),
        (RIGHT, 0.0, -hw - out, hl, true),
    ];
    for (face, u0, v0, half, along_u) in faces {
        let n = ((2.0 * half / r).ceil() as usize).max(1);
        let (mut free, mut seen) = (0usize, 0usize);
        for i in 0..n {
            let t = if n == 1 {
                0.0
            } else {
                -half + 2.0 * half * i as f64 / (n - 1) as f64
            };
            let (u, v) = if along_u { (u0 + t, v0) } else { (u0, v0 + t) };
            let p = b.from_local(u, v);
            if let Some((col, row)) = g.cell_of(p[0], p[1]) {
                seen += 1;
                if grid[(col, row)] == FocalSet::F {
                    free += 1;
                }
            }
        }
        res[face] = if seen == 0 {
            0.0
        } else {
            free as f64 / seen as f64
        };
    }
    res
}

/// The fraction of `cells` with a static-scene cell among their eight
/// neighbours: occupied (inside O = {I, S, D}) but not only dynamic (I, S,
/// M = {S, D}, {I, S}, O).
pub(crate) fn touching(cells: &[[f64; 2]], grid: &CategoricalGrid) -> f64 {
    let g = grid.geometry();
    if cells.is_empty() {
        return 0.0;
    }
    let glued = cells
        .iter()
        .filter(|c| {
            let Some((col, row)) = g.cell_of(c[0], c[1]) else {
                return false;
            };
            (-1i64..=1).any(|dr| {
                (-1i64..=1).any(|dc| {
                    let (cc, rr) = (col as i64 + dc, row as i64 + dr);
                    cc >= 0 && rr >= 0 && (cc as usize) < g.width && (rr as usize) < g.height && {
                        let s = grid[(cc as usize, rr as usize)];
                        !s.is_empty() && FocalSet::O.contains(s) && s != FocalSet::D
                    }
                })
            })
        })
        .count();
    glued as f64 / cells.len() as f64
}

/// The D cells of `grid` as `(col, row)`, row-major.
pub(crate) fn dynamic_cells(grid: &CategoricalGrid) -> Vec<(usize, usize)> {
    grid.cells_where(|&s| s == FocalSet::D)
}

/// Centres of the occupied cells whose decision leaves "dynamic" open without
/// choosing it: {S,D}, {I,D} and O = {I,S,D} (beside parked cars and walls,
/// where the map is uncertain).
pub(crate) fn ambiguous_cells(grid: &CategoricalGrid) -> Vec<[f64; 2]> {
    let g = grid.geometry();
    // D with I or S or both, without F: exactly {I,D}, {S,D} and {I,S,D}.
    let fd = FocalSet::F | FocalSet::D;
    grid.cells_where(|&s| s & fd == FocalSet::D && s != FocalSet::D)
        .into_iter()
        .map(|(col, row)| {
            let (x, y) = g.cell_center(col, row);
            [x, y]
        })
        .collect()
}

/// Clusters of `cells` (DBSCAN), as lists of indices into `cells`; noise is dropped.
pub(crate) fn clusters(
    geometry: &GridGeometry,
    cells: &[(usize, usize)],
    dbscan: Dbscan,
) -> Result<Vec<Vec<usize>>, TrackError> {
    if cells.is_empty() {
        return Ok(Vec::new());
    }
    let c = dbscan.cluster(geometry, cells)?;
    // `Clustering` keeps the unique cells in row-major order, as `cells` is given.
    let members = c.members();
    let order = c.cells();
    let mut index = std::collections::HashMap::with_capacity(cells.len());
    for (i, cell) in cells.iter().enumerate() {
        index.insert(*cell, i);
    }
    Ok(members
        .into_iter()
        .map(|m| m.into_iter().map(|i| index[&order[i]]).collect())
        .collect())
}

/// Splits `points` into `k` groups along the axis of heading `axis`: the
/// extent is cut near its `k` equal parts (people side by side are of a
/// size), each cut at the widest gap between consecutive projections within
/// a quarter part of the ideal cut; groups keep their order. `None` when one
/// of those gaps is narrower than `min_gap` (m): a continuous surface, not
/// several objects side by side.
pub(crate) fn split_along(
    points: &[[f64; 2]],
    axis: f64,
    k: usize,
    min_gap: f64,
) -> Option<Vec<Vec<[f64; 2]>>> {
    if k <= 1 || points.len() < k {
        return Some(vec![points.to_vec()]);
    }
    let (s, c) = axis.sin_cos();
    let mut proj: Vec<(f64, [f64; 2])> = points.iter().map(|p| (c * p[0] + s * p[1], *p)).collect();
    proj.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (lo, hi) = (proj[0].0, proj[proj.len() - 1].0);
    let part = (hi - lo) / k as f64;
    let mut cuts = Vec::with_capacity(k - 1);
    for j in 1..k {
        let ideal = lo + part * j as f64;
        let best = proj
            .windows(2)
            .enumerate()
            .filter(|(_, w)| ((w[0].0 + w[1].0) / 2.0 - ideal).abs() <= part / 4.0)
            .map(|(i, w)| (w[1].0 - w[0].0, i + 1))
            .max_by(|a, b| a.0.total_cmp(&b.0))?;
        if best.0 < min_gap || best.0 <= 0.0 {
            return None;
        }
        cuts.push(best.1);
    }
    cuts.dedup();
    let mut out = Vec::with_capacity(k);
    let mut start = 0;
    for cut in cuts.into_iter().chain(std::iter::once(proj.len())) {
        out.push(proj[start..cut].iter().map(|p| p.1).collect());
        start = cut;
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Grids of any size (blocks cut mid-row included), mostly passable with
    /// occupied cells of every kind scattered.
    fn grid() -> impl Strategy<Value = CategoricalGrid> {
        (1usize..150, 1usize..6).prop_flat_map(|(w, h)| {
            prop::collection::vec(prop_oneof![8 => Just(9u8), 1 => 0u8..16], w * h).prop_map(
                move |bytes| {
                    let geometry = GridGeometry {
                        origin_x: -3.0,
                        origin_y: 2.0,
                        resolution: 0.2,
                        width: w,
                        height: h,
                    };
                    let mut g = CategoricalGrid::filled(geometry, FocalSet::THETA);
                    for (i, b) in bytes.into_iter().enumerate() {
                        g[(i % w, i / w)] = FocalSet::from_bits_truncate(b);
                    }
                    g
                },
            )
        })
    }

    proptest! {
        /// The block scan finds exactly the cells a plain scan finds, in order.
        #[test]
        fn block_scan_matches_the_plain_definitions(g in grid()) {
            let geo = *g.geometry();
            let mut dynamic = Vec::new();
            let mut ambiguous = Vec::new();
            for row in 0..geo.height {
                for col in 0..geo.width {
                    let v = g[(col, row)];
                    if v == FocalSet::D {
                        dynamic.push((col, row));
                    }
                    if [FocalSet::M, FocalSet::I | FocalSet::D, FocalSet::O].contains(&v) {
                        let (x, y) = geo.cell_center(col, row);
                        ambiguous.push([x, y]);
                    }
                }
            }
            prop_assert_eq!(dynamic_cells(&g), dynamic);
            prop_assert_eq!(ambiguous_cells(&g), ambiguous);
        }
    }
}
