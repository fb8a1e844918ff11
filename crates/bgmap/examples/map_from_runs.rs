//! A background map from run lengths: a road cell seen free for longer than
//! t_f becomes passable (P), a wall seen immovable is I, and a cell where a
//! parked car (a static object, S) stood for longer than t_o and then left
//! for fewer than t_f frames is S: it never was free long enough to be P.
//!
//! Run: `cargo run --release -p cogrid-bgmap --example map_from_runs`

use cogrid_bgmap::{MapParams, RunAccumulator};
use cogrid_dst_core::{FocalSet, MapSet};
use cogrid_grid::{CategoricalGrid, Lattice};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let params = MapParams::default();
    let lattice = Lattice::new(0.2)?;
    let geometry = lattice.geometry(0, 0, 3, 1);
    let mut acc = RunAccumulator::new(geometry, params)?;
    let frames = params.t_f as usize + 10;
    for k in 0..frames {
        // cell 0: road, always free; cell 1: wall; cell 2: a car parked for
        // the first half, then free for fewer than t_f frames.
        let mut obs = CategoricalGrid::filled(geometry, FocalSet::F);
        obs[(1, 0)] = FocalSet::I;
        if k < frames / 2 {
            obs[(2, 0)] = FocalSet::S;
        }
        acc.add(&obs)?;
    }
    let map = acc.classify();
    let names = ["road", "wall", "parking spot"];
    for (c, name) in names.iter().enumerate() {
        let set: MapSet = map[(c, 0)];
        println!(
            "{name}: {set:?} (after {frames} frames, t_f = {})",
            params.t_f
        );
    }
    assert_eq!(map[(0, 0)], MapSet::P);
    assert_eq!(map[(1, 0)], MapSet::I);
    Ok(())
}
