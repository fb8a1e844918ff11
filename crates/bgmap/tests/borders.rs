//! Uncertain borders against the direct square-neighbourhood scan it replaced.

use cogrid_bgmap::uncertain_borders;
use cogrid_dst_core::MapSet;
use cogrid_grid::{GridGeometry, MapGrid};
use proptest::prelude::*;

/// The original quadratic rule: every S (I) cell widens the P cells around it.
fn reference(map: &MapGrid, cells: usize) -> MapGrid {
    let mut out = map.clone();
    let (w, h) = (map.width() as isize, map.height() as isize);
    let r = cells as isize;
    for row in 0..h {
        for col in 0..w {
            let extra = match map[(col as usize, row as usize)] {
                s if s == MapSet::S || s == MapSet::I => s,
                _ => continue,
            };
            for dr in -r..=r {
                for dc in -r..=r {
                    let (c, rr) = (col + dc, row + dr);
                    if c < 0 || rr < 0 || c >= w || rr >= h {
                        continue;
                    }
                    let orig = map[(c as usize, rr as usize)];
                    if orig.contains(MapSet::P) && orig != MapSet::THETA {
                        out[(c as usize, rr as usize)] |= extra;
                    }
                }
            }
        }
    }
    out
}

fn map_strategy() -> impl Strategy<Value = MapGrid> {
    let sets = [
        MapSet::P,
        MapSet::P,
        MapSet::P,
        MapSet::S,
        MapSet::I,
        MapSet::THETA,
        MapSet::P | MapSet::S,
    ];
    (1usize..14, 1usize..14).prop_flat_map(move |(w, h)| {
        proptest::collection::vec(proptest::sample::select(sets.to_vec()), w * h).prop_map(
            move |cells| {
                MapGrid::from_vec(GridGeometry::new(0.0, 0.0, 0.2, w, h).unwrap(), cells).unwrap()
            },
        )
    })
}

proptest! {
    #[test]
    fn equals_the_direct_scan(map in map_strategy(), cells in 0usize..20) {
        prop_assert_eq!(uncertain_borders(&map, cells), reference(&map, cells));
    }
}

#[test]
fn a_radius_wider_than_the_map_reaches_every_cell() {
    let g = GridGeometry::new(0.0, 0.0, 0.2, 50, 3).unwrap();
    let mut map = MapGrid::filled(g, MapSet::P);
    map[(0, 0)] = MapSet::I;
    let out = uncertain_borders(&map, 100_000);
    assert_eq!(out[(49, 2)], MapSet::P | MapSet::I);
    assert_eq!(out[(0, 0)], MapSet::I);
}
