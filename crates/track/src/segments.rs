//! Splitting a cluster that is larger than any single object: its cells are
//! cut into 8-connected segments on the lattice, and segments are merged
//! back, nearest first, while the merged box still fits the largest single
//! object (`priors.max_length` × `priors.max_width`) and their gap is
//! within the clustering radius. Four cars parked 0.8 m apart are four
//! objects, not one 20 m object; a van 0.4 m beside a car is two.

use std::collections::HashMap;

use crate::boxfit::fit_box;
use crate::{OrientedBox, SizePriors};

/// `true` if `b` fits the largest single object.
fn fits(b: &OrientedBox, p: &SizePriors) -> bool {
    b.length <= p.max_length && b.width <= p.max_width
}

/// Splits `points` (cell centres on a lattice of `resolution` metres) into
/// single objects, as the module doc says; a cluster that fits one object
/// comes back whole. `gap` is the largest gap (m) merged segments may have.
///
/// ```
/// use cogrid_track::{split_oversized, SizePriors};
/// // Two 4.4 m × 1.8 m blocks of cells 0.8 m apart along x: one 9.6 m cluster.
/// let mut cells = Vec::new();
/// for (x0, x1) in [(0.1, 4.5), (5.3, 9.7)] {
///     let mut x = x0;
///     while x < x1 {
///         for j in 0..9 {
///             cells.push([x, 0.1 + 0.2 * j as f64]);
///         }
///         x += 0.2;
///     }
/// }
/// let parts = split_oversized(&cells, 0.2, 1.0, &SizePriors::default());
/// assert_eq!(parts.len(), 2);
/// assert_eq!(parts[0].len() + parts[1].len(), cells.len());
/// ```
pub fn split_oversized(
    points: &[[f64; 2]],
    resolution: f64,
    gap: f64,
    priors: &SizePriors,
) -> Vec<Vec<[f64; 2]>> {
    let params = crate::measure::FIT;
    match fit_box(points, 0.0, &params) {
        Some(f) if !fits(&f.obox, priors) => {}
        _ => return vec![points.to_vec()],
    }
    if !(resolution.is_finite() && resolution > 0.0) {
        return vec![points.to_vec()];
    }
    // 8-connected segments on the lattice.
    let key = |p: &[f64; 2]| {
        (
            (p[0] / resolution).floor() as i64,
            (p[1] / resolution).floor() as i64,
        )
    };
    let mut index: HashMap<(i64, i64), usize> = HashMap::with_capacity(points.len());
    for (i, p) in points.iter().enumerate() {
        index.insert(key(p), i);
    }
    let mut seg = vec![usize::MAX; points.len()];
    let mut segments: Vec<Vec<usize>> = Vec::new();
    for start in 0..points.len() {
        if seg[start] != usize::MAX {
            continue;
        }
        let s = segments.len();
        let mut members = vec![start];
        seg[start] = s;
        let mut i = 0;
        while i < members.len() {
            let (cx, cy) = key(&points[members[i]]);
            for dy in -1..=1 {
                for dx in -1..=1 {
                    if let Some(&j) = index.get(&(cx + dx, cy + dy)) {
                        if seg[j] == usize::MAX {
                            seg[j] = s;
                            members.push(j);
                        }
                    }
                }
            }
            i += 1;
        }
        segments.push(members);
    }
    // Merge nearest segments first while the merged box fits one object.
    let mut groups: Vec<Vec<[f64; 2]>> = segments
        .into_iter()
        .map(|m| m.into_iter().map(|i| points[i]).collect())
        .collect();
    let n = groups.len();
    let mut dist = vec![f64::INFINITY; n * n];
    for a in 0..n {
        for b in a + 1..n {
            let d = min_distance(&groups[a], &groups[b]);
            dist[a * n + b] = d;
            dist[b * n + a] = d;
        }
    }
    let mut alive = vec![true; n];
    loop {
        let mut pairs: Vec<(f64, usize, usize)> = (0..n)
            .filter(|&a| alive[a])
            .flat_map(|a| (a + 1..n).filter(|&b| alive[b]).map(move |b| (a, b)))
            .map(|(a, b)| (dist[a * n + b], a, b))
            .filter(|&(d, _, _)| d <= gap)
            .collect();
        pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
        let merge = pairs.into_iter().find(|&(_, a, b)| {
            let mut merged = groups[a].clone();
            merged.extend_from_slice(&groups[b]);
            fit_box(&merged, 0.0, &params).is_some_and(|f| fits(&f.obox, priors))
        });
        let Some((_, a, b)) = merge else { break };
        let gb = std::mem::take(&mut groups[b]);
        groups[a].extend(gb);
        alive[b] = false;
        for c in 0..n {
            let d = dist[a * n + c].min(dist[b * n + c]);
            dist[a * n + c] = d;
            dist[c * n + a] = d;
        }
    }
    groups
        .into_iter()
        .zip(alive)
        .filter_map(|(g, a)| a.then_some(g))
        .collect()
}

/// The smallest distance between a point of `a` and a point of `b`.
fn min_distance(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    let mut d = f64::INFINITY;
    for p in a {
        for q in b {
            d = d.min((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    d
}

/// A static object of the background map: its cells' cluster, split into
/// single objects, with its box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StaticBox {
    /// The cluster as eval's object: centre = the mean of its cell centres,
    /// cell count, the cells' extent (edges included).
    pub object: cogrid_eval::Object,
    /// The box fitted to its cells (ENU m).
    pub obox: OrientedBox,
}

/// The static objects of a background map: DBSCAN clusters of its S cells,
/// each split into single objects by [`split_oversized`] (gap `dbscan.eps`).
///
/// # Errors
///
/// [`crate::TrackError::Eval`] on bad DBSCAN parameters.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::MapSet;
/// use cogrid_eval::Dbscan;
/// use cogrid_grid::{GridGeometry, MapGrid};
/// use cogrid_track::{static_objects, SizePriors};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 120, 30).unwrap();
/// let mut map = MapGrid::filled(g, MapSet::P);
/// // four cars (4.4 m × 1.8 m) in a row, 0.8 m apart
/// for car in 0..4 {
///     for c in 0..22 {
///         for r in 5..14 {
///             map[(2 + car * 26 + c, r)] = MapSet::S;
///         }
///     }
/// }
/// let objects = static_objects(&map, Dbscan { eps: 1.0, min_points: 3 }, &SizePriors::default()).unwrap();
/// assert_eq!(objects.len(), 4);
/// assert!((objects[0].obox.length - 4.2).abs() < 0.05);
/// ```
pub fn static_objects(
    map: &cogrid_grid::MapGrid,
    dbscan: cogrid_eval::Dbscan,
    priors: &SizePriors,
) -> Result<Vec<StaticBox>, crate::TrackError> {
    use cogrid_dst_core::MapSet;
    let c = dbscan.cluster_where(map, |s| *s == MapSet::S)?;
    let g = *map.geometry();
    let mut out = Vec::new();
    for members in c.members() {
        let cells: Vec<[f64; 2]> = members
            .iter()
            .map(|&i| {
                let (col, row) = c.cells()[i];
                let (x, y) = g.cell_center(col, row);
                [x, y]
            })
            .collect();
        for part in split_oversized(&cells, g.resolution, dbscan.eps, priors) {
            let Some(fit) = fit_box(&part, 0.0, &crate::measure::FIT) else {
                continue;
            };
            let h = g.resolution / 2.0;
            let fold = |f: fn(f64, f64) -> f64, a: usize, init: f64| {
                part.iter().map(|p| p[a]).fold(init, f)
            };
            let n = part.len() as f64;
            out.push(StaticBox {
                object: cogrid_eval::Object {
                    x: part.iter().map(|p| p[0]).sum::<f64>() / n,
                    y: part.iter().map(|p| p[1]).sum::<f64>() / n,
                    cells: part.len(),
                    extent: cogrid_grid::Extent {
                        min_x: fold(f64::min, 0, f64::INFINITY) - h,
                        min_y: fold(f64::min, 1, f64::INFINITY) - h,
                        max_x: fold(f64::max, 0, f64::NEG_INFINITY) + h,
                        max_y: fold(f64::max, 1, f64::NEG_INFINITY) + h,
                    },
                },
                obox: fit.obox,
            });
        }
    }
    Ok(out)
}
