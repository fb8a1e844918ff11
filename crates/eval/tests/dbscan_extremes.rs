//! DBSCAN on cells spread over the whole 64-bit lattice (issue 15): the
//! padded bounding box does not fit 64 bits. Checked against a plain O(n²)
//! DBSCAN written here from the definition in the module doc.

use std::collections::BTreeSet;

use cogrid_eval::{CellLabel, Dbscan};
use cogrid_grid::GridGeometry;
use proptest::prelude::*;

/// A lattice as large as `usize` allows (the last index is `usize::MAX - 1`).
fn huge(resolution: f64) -> GridGeometry {
    GridGeometry::new(0.0, 0.0, resolution, usize::MAX, usize::MAX).unwrap()
}

/// An i64 coordinate on the lattice, order kept: `i64::MIN` is column 0.
fn lattice(v: i64) -> usize {
    ((v as u64) ^ (1 << 63)).min(u64::MAX - 1) as usize
}

/// The reference: core cells by counting, clusters as connected components of
/// core cells numbered by their first core in row-major order, border cells
/// to the smallest cluster among their core neighbours.
fn reference(cells: &[(usize, usize)], eps: f64, res: f64, min: usize) -> Vec<CellLabel> {
    let radius = eps * (1.0 + cogrid_eval::EPS_RELATIVE_TOLERANCE) / res;
    let limit = radius * radius;
    let near = |a: (usize, usize), b: (usize, usize)| {
        let dc = a.0 as i128 - b.0 as i128;
        let dr = a.1 as i128 - b.1 as i128;
        (dc as f64).powi(2) + (dr as f64).powi(2) <= limit
    };
    let n = cells.len();
    let core: Vec<bool> = (0..n)
        .map(|i| (0..n).filter(|&j| near(cells[i], cells[j])).count() >= min)
        .collect();
    let mut cluster = vec![usize::MAX; n];
    let mut next = 0;
    for start in 0..n {
        if !core[start] || cluster[start] != usize::MAX {
            continue;
        }
        cluster[start] = next;
        let mut stack = vec![start];
        while let Some(i) = stack.pop() {
            for j in 0..n {
                if core[j] && cluster[j] == usize::MAX && near(cells[i], cells[j]) {
                    cluster[j] = next;
                    stack.push(j);
                }
            }
        }
        next += 1;
    }
    (0..n)
        .map(|i| {
            if core[i] {
                return CellLabel::Core(cluster[i]);
            }
            (0..n)
                .filter(|&j| core[j] && near(cells[i], cells[j]))
                .map(|j| cluster[j])
                .min()
                .map_or(CellLabel::Noise, CellLabel::Border)
        })
        .collect()
}

fn check(cells: &[(usize, usize)], eps: f64, res: f64, min: usize) {
    let g = huge(res);
    let c = Dbscan {
        eps,
        min_points: min,
    }
    .cluster(&g, cells)
    .unwrap();
    let unique: Vec<(usize, usize)> = cells
        .iter()
        .map(|&(c, r)| (r, c))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .map(|(r, c)| (c, r))
        .collect();
    assert_eq!(c.cells(), unique.as_slice());
    let ours: Vec<CellLabel> = c.labels().collect();
    assert_eq!(ours, reference(&unique, eps, res, min), "cells {unique:?}");
}

#[test]
fn cells_at_both_ends_of_the_lattice() {
    let (lo, hi) = (lattice(i64::MIN), lattice(i64::MAX));
    let cells = [
        (lo, lo),
        (lo + 1, lo),
        (lo, lo + 1),
        (hi, hi),
        (hi - 1, hi),
        (hi, hi - 1),
        (lo, hi),
        (hi, lo),
        (lattice(0), lattice(0)),
    ];
    for eps in [1.0, 1.5, 3.0] {
        check(&cells, eps, 1.0, 3);
        check(&cells, eps, 1.0, 1);
    }
    let c = Dbscan {
        eps: 1.0,
        min_points: 3,
    }
    .cluster(&huge(1.0), &cells)
    .unwrap();
    assert_eq!(c.cluster_count(), 2);
    assert_eq!(c.noise().count(), 3);
}

/// A coordinate: an extreme, anything, or near an extreme or zero.
fn coordinate() -> impl Strategy<Value = i64> {
    prop_oneof![
        Just(i64::MIN),
        Just(i64::MAX),
        any::<i64>(),
        (0i64..8).prop_map(|d| i64::MIN + d),
        (0i64..8).prop_map(|d| i64::MAX - d),
        -8i64..8,
    ]
}

/// Blobs of nearby cells around arbitrary anchors.
fn cells() -> impl Strategy<Value = Vec<(usize, usize)>> {
    let blob = (
        coordinate(),
        coordinate(),
        prop::collection::vec((-3i64..=3, -3i64..=3), 1..8),
    );
    prop::collection::vec(blob, 1..6).prop_map(|blobs| {
        blobs
            .into_iter()
            .flat_map(|(ac, ar, offs)| {
                offs.into_iter().map(move |(dc, dr)| {
                    (
                        lattice(ac.saturating_add(dc)),
                        lattice(ar.saturating_add(dr)),
                    )
                })
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn prop_arbitrary_i64_cells_match_the_reference(
        cells in cells(),
        eps in prop::sample::select(vec![0.5, 1.0, 1.5, 2.0, 2.3, 3.0]),
        res in prop::sample::select(vec![1.0, 0.5]),
        min in 1usize..5,
    ) {
        check(&cells, eps, res, min);
    }
}
