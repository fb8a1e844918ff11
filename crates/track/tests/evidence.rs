//! `collect_evidence` (block scan of each source's grid) against its
//! definition written plainly: every cell whose set is a non-empty subset of
//! O = {I, S, D}, per source, merged by lattice cell.

use std::collections::BTreeMap;

use cogrid_dst_core::FocalSet;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use cogrid_track::{collect_evidence, lattice_cell};
use proptest::prelude::*;

fn grid_strategy() -> impl Strategy<Value = CategoricalGrid> {
    (1usize..140, 1usize..5, -20i64..20, -20i64..20).prop_flat_map(|(w, h, ox, oy)| {
        prop::collection::vec(
            prop_oneof![6 => Just(1u8), 3 => Just(15u8), 1 => 0u8..16],
            w * h,
        )
        .prop_map(move |bytes| {
            let geometry = GridGeometry::new(ox as f64 * 0.2, oy as f64 * 0.2, 0.2, w, h).unwrap();
            let mut g = CategoricalGrid::filled(geometry, FocalSet::THETA);
            for (i, b) in bytes.into_iter().enumerate() {
                g[(i % w, i / w)] = FocalSet::from_bits_truncate(b);
            }
            g
        })
    })
}

proptest! {
    #[test]
    fn block_scan_gives_the_plain_evidence(grids in prop::collection::vec(grid_strategy(), 1..4)) {
        let mut plain: BTreeMap<[i64; 2], (u32, u32)> = BTreeMap::new();
        for (source, g) in grids.iter().enumerate() {
            let geo = *g.geometry();
            for row in 0..geo.height {
                for col in 0..geo.width {
                    let s = g[(col, row)];
                    if !s.is_empty() && FocalSet::O.contains(s) {
                        let e = plain.entry(lattice_cell(&geo, col, row)).or_default();
                        e.0 |= 1 << source;
                        e.1 += 1;
                    }
                }
            }
        }
        let got = collect_evidence(grids.iter().enumerate());
        let got: Vec<([i64; 2], (u32, u32))> = got.iter().map(|e| (e.cell, (e.sources, e.hits))).collect();
        let want: Vec<([i64; 2], (u32, u32))> = plain.into_iter().collect();
        prop_assert_eq!(got, want);
    }
}
