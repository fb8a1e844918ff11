//! A background map and one observation fused with the map-priority rule,
//! counted and drawn: the grid crate alone, no LiDAR.
//!
//! Run: `cargo run --release -p cogrid-grid --example fuse_and_draw`
//! (writes `fused.png` into the system's temporary folder).

use cogrid_grid::dst::{rules::MapPriority, FocalSet};
use cogrid_grid::render::{render_categorical, Legend, RenderOptions};
use cogrid_grid::{combine, decision::ClassCounts, CategoricalGrid, Lattice};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // 0.2 m cells; a 12 m × 6 m map: a passable road with an immovable wall
    // along its north side (cells are (col, row), row 0 south).
    let lattice = Lattice::new(0.2)?;
    let mut map = CategoricalGrid::filled(lattice.geometry(0, 0, 60, 30), FocalSet::P);
    for c in 0..60 {
        map[(c, 29)] = FocalSet::I;
    }
    // One observation over the east half: free road with a 4 m × 2 m
    // occupied blob (a car) and the wall seen occupied.
    let mut obs = CategoricalGrid::filled(lattice.geometry(30, 0, 30, 30), FocalSet::F);
    for c in 5..25 {
        for r in 10..20 {
            obs[(c, r)] = FocalSet::O;
        }
        obs[(c, 29)] = FocalSet::O;
    }
    // The map's knowledge wins conflicts: O on passable space is a dynamic
    // object (D), O on the wall stays immovable (I).
    let fused = combine::combine(&map, &obs, &MapPriority)?;
    let counts = ClassCounts::of(&fused);
    println!(
        "D {} cells, I {} cells, F {} cells, P {} cells",
        counts.get(FocalSet::D),
        counts.get(FocalSet::I),
        counts.get(FocalSet::F),
        counts.get(FocalSet::P)
    );
    let opts = RenderOptions {
        scale: 8,
        legend: Legend::Present,
        ..RenderOptions::default()
    };
    let path = std::env::temp_dir().join("fused.png");
    render_categorical(&fused, &opts).save(&path)?;
    println!("picture: {}", path.display());
    Ok(())
}
