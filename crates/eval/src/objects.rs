//! Objects from clusters: centre (mean of cell centres), cell count and extent;
//! and the cell selections the paper clusters (static map cells, dynamic grid cells).

use cogrid_dst_core::{decision, FocalSet, MapMass, MapSet, Mass};
use cogrid_grid::{Extent, Raster};

use crate::{Clustering, Dbscan, EvalError};

/// An object extracted from a grid: one DBSCAN cluster.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Object {
    /// ENU x of the centre: mean of the cluster's cell centres (m).
    pub x: f64,
    /// ENU y of the centre (m).
    pub y: f64,
    /// Number of cells (core and border).
    pub cells: usize,
    /// The union of the cluster's cells, cell edges included (m).
    pub extent: Extent,
}

/// One object per cluster, in cluster order (noise cells are dropped).
///
/// ```
/// use cogrid_eval::{objects_of, Dbscan};
/// use cogrid_grid::GridGeometry;
/// let g = GridGeometry::new(0.0, 0.0, 1.0, 10, 10).unwrap();
/// let c = Dbscan { eps: 1.0, min_points: 2 }.cluster(&g, &[(1, 1), (2, 1), (7, 7)]).unwrap();
/// let objects = objects_of(&c);
/// assert_eq!(objects.len(), 1);
/// assert_eq!((objects[0].x, objects[0].y, objects[0].cells), (2.0, 1.5, 2));
/// assert_eq!(objects[0].extent.max_x, 3.0);
/// ```
pub fn objects_of(clustering: &Clustering) -> Vec<Object> {
    let g = clustering.geometry();
    let cells = clustering.cells();
    clustering
        .members()
        .into_iter()
        .map(|members| {
            let (mut sx, mut sy) = (0.0, 0.0);
            let (mut c0, mut r0, mut c1, mut r1) = (usize::MAX, usize::MAX, 0, 0);
            for &i in &members {
                let (c, r) = cells[i];
                let (x, y) = g.cell_center(c, r);
                sx += x;
                sy += y;
                c0 = c0.min(c);
                r0 = r0.min(r);
                c1 = c1.max(c);
                r1 = r1.max(r);
            }
            let n = members.len() as f64;
            let res = g.resolution;
            Object {
                x: sx / n,
                y: sy / n,
                cells: members.len(),
                extent: Extent {
                    min_x: g.origin_x + c0 as f64 * res,
                    min_y: g.origin_y + r0 as f64 * res,
                    max_x: g.origin_x + (c1 + 1) as f64 * res,
                    max_y: g.origin_y + (r1 + 1) as f64 * res,
                },
            }
        })
        .collect()
}

/// Clusters the cells of `raster` that satisfy `select` and returns the objects.
///
/// # Errors
///
/// [`EvalError::InvalidParameter`] on bad DBSCAN parameters.
///
/// # Examples
///
/// ```
/// use cogrid_eval::{extract_objects, is_dynamic, Dbscan};
/// use cogrid_dst_core::FocalSet;
/// use cogrid_grid::{CategoricalGrid, GridGeometry};
/// let g = GridGeometry::new(0.0, 0.0, 0.5, 20, 20).unwrap();
/// let mut grid = CategoricalGrid::filled(g, FocalSet::F);
/// for c in 4..8 {
///     grid[(c, 3)] = FocalSet::D;
/// }
/// let objects = extract_objects(&grid, is_dynamic, Dbscan { eps: 0.5, min_points: 3 }).unwrap();
/// assert_eq!(objects.len(), 1);
/// assert_eq!((objects[0].x, objects[0].y), (3.0, 1.75));
/// ```
pub fn extract_objects<T>(
    raster: &Raster<T>,
    select: impl FnMut(&T) -> bool,
    dbscan: Dbscan,
) -> Result<Vec<Object>, EvalError> {
    Ok(objects_of(&dbscan.cluster_where(raster, select)?))
}

/// A final-grid cell (binary mass) is dynamic when its focal set is exactly D.
pub fn is_dynamic(set: &FocalSet) -> bool {
    *set == FocalSet::D
}

/// A final-grid cell (dense mass) is dynamic when it is mostly D: Bel(D) > 0.5.
pub fn is_mostly_dynamic(m: &Mass) -> bool {
    decision::mostly(m, FocalSet::D)
}

/// A background-map cell (map frame) is static when its decision is exactly S.
pub fn is_static(set: &MapSet) -> bool {
    *set == MapSet::S
}

/// A background-map cell (dense map mass) is static when m(S) > 0.5 (mostly S).
pub fn is_mostly_static(m: &MapMass) -> bool {
    m.get(MapSet::S) > decision::MOSTLY_THRESHOLD
}
