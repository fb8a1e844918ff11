//! A small street through all three passes: a wall, a parked car, a car
//! driving by, seen by a sensor whose window moves along the street.

use cogrid_bgmap::{
    accumulate_sequence, filter_sequence, FilterMode, FilterParams, MapFusion, MapParams,
};
use cogrid_dst_core::{FocalSet, MapSet};
use cogrid_grid::{CategoricalGrid, GridGeometry};

const RES: f64 = 0.2;
const W: usize = 60;
const H: usize = 10;
const FRAMES: usize = 240;

fn is_wall(_c: usize, r: usize) -> bool {
    r == H - 1
}
fn is_parked(c: usize, r: usize) -> bool {
    (40..45).contains(&c) && (6..8).contains(&r)
}
/// The moving car covers 4 × 2 cells, one cell further east every 2 frames.
fn is_mover(t: usize, c: usize, r: usize) -> bool {
    let x = t / 2 % (W + 8);
    (x..x + 4).contains(&(c + 4)) && (2..4).contains(&r)
}

/// Frame t: a 30 × 10 window sliding east and back, with a few occluded cells.
fn frame(t: usize) -> CategoricalGrid {
    let phase = t % 60;
    let c0 = if phase < 30 { phase } else { 60 - phase };
    let g = GridGeometry::new(c0 as f64 * RES, 0.0, RES, 30, H).unwrap();
    let mut obs = CategoricalGrid::filled(g, FocalSet::F);
    for r in 0..H {
        for wc in 0..30 {
            let c = c0 + wc;
            let a = if (c * 7 + r * 3 + t).is_multiple_of(23) {
                FocalSet::THETA
            } else if is_wall(c, r) {
                FocalSet::I
            } else if is_parked(c, r) || is_mover(t, c, r) {
                FocalSet::M
            } else {
                FocalSet::F
            };
            obs[(wc, r)] = a;
        }
    }
    obs
}

#[test]
fn the_street_maps_and_fuses_as_the_paper_says() {
    let frames: Vec<CategoricalGrid> = (0..FRAMES).map(frame).collect();
    let acc = accumulate_sequence(&MapParams::default(), || frames.iter().map(Ok)).unwrap();
    let map = acc.classify();
    assert_eq!((map.width(), map.height()), (W, H));
    assert_eq!(map[(10, 9)], MapSet::I, "wall");
    assert_eq!(map[(42, 6)], MapSet::S, "parked car");
    assert_eq!(map[(20, 2)], MapSet::P, "road the car drove over");
    assert_eq!(map[(50, 5)], MapSet::P, "road");

    // A frame with the moving car inside the window.
    let t = (0..FRAMES)
        .find(|&t| {
            let g = frames[t].geometry();
            let c0 = (g.origin_x / RES).round() as usize;
            (c0..c0 + 30).any(|c| is_mover(t, c, 2)) && (c0..c0 + 30).any(|c| is_parked(c, 6))
        })
        .expect("some frame sees both cars");
    let fusion = MapFusion::new(&map);
    let fin = fusion.fuse_categorical(&frames[t]).unwrap();
    let g = frames[t].geometry();
    let c0 = (g.origin_x / RES).round() as usize;
    let mut dynamic = 0;
    for r in 0..H {
        for c in 0..W {
            let seen =
                (c0..c0 + 30).contains(&c) && frames[t][(c - c0.min(c), r)] != FocalSet::THETA;
            if is_mover(t, c, r) && seen && (c0..c0 + 30).contains(&c) {
                assert_eq!(fin[(c, r)], FocalSet::D, "moving car at ({c}, {r})");
                dynamic += 1;
            }
            if is_parked(c, r) {
                assert_eq!(fin[(c, r)], FocalSet::S, "parked car at ({c}, {r})");
            }
            // The street's ends are seen too rarely to be mapped (Θ).
            if is_wall(c, r) && (5..55).contains(&c) {
                assert_eq!(fin[(c, r)], FocalSet::I, "wall at ({c}, {r})");
            }
        }
    }
    assert!(dynamic > 0);
    // Outside the window the final grid is the refined map.
    for r in 0..H {
        for c in (0..W).filter(|c| !(c0..c0 + 30).contains(c)) {
            assert_eq!(fin[(c, r)], map[(c, r)].refine());
        }
    }

    // With the forward filter on, the moving car is still dynamic at frame t.
    let params = FilterParams {
        mode: FilterMode::Forward,
        ..FilterParams::default()
    };
    let mut at_t = None;
    filter_sequence(
        *map.geometry(),
        &params,
        t + 1,
        |i| Ok::<_, cogrid_bgmap::BgmapError>(&frames[i]),
        |i, s| {
            if i == t {
                at_t = Some(fusion.fuse_mass(s).unwrap());
            }
            Ok(())
        },
    )
    .unwrap();
    let fin_f = at_t.unwrap();
    let (c, r) = (0..W)
        .flat_map(|c| (0..H).map(move |r| (c, r)))
        .find(|&(c, r)| is_mover(t, c, r) && fin[(c, r)] == FocalSet::D)
        .unwrap();
    assert!(fin_f[(c, r)].get(FocalSet::D) > 0.5, "{:?}", fin_f[(c, r)]);
    assert!(fin_f.cells().iter().all(|m| m.conflict() == 0.0));
}
