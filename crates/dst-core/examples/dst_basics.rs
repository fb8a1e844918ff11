//! The mass algebra in a page: focal sets, masses, rules, the map frame.
//!
//! Run: `cargo run --release -p cogrid-dst-core --example dst_basics` (builds dst-core only).

use cogrid_dst_core::rules::{Conjunctive, MapPriority, Rule};
use cogrid_dst_core::{decision, FocalSet, MapSet, Mass};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The frame Θ = {F, I, S, D}; named sets are unions of atoms.
    println!(
        "O = {}, P = {}, O ∩ P = {}",
        FocalSet::O,
        FocalSet::P,
        FocalSet::O & FocalSet::P
    );

    // A LiDAR sees occupancy (O) on a cell the background map knows to be passable (P).
    let observation = Mass::simple_support(FocalSet::O, 0.9)?;
    let map = MapSet::P.refine(); // typed refinement Θ_M → Θ: P ↦ {F, D}
    let fused = Conjunctive.combine(&Mass::categorical(map), &observation)?;
    println!("map P ⊕ obs O(0.9) = {fused:?}");
    assert!(
        decision::mostly(&fused, FocalSet::D),
        "occupancy on passable space is dynamic"
    );

    // Two sources that disagree: conflict stays on ∅ with the conjunctive rule ...
    let free = Mass::categorical(FocalSet::F);
    let occupied = Mass::categorical(FocalSet::O);
    let c = Conjunctive.combine(&free, &occupied)?;
    println!("F ⊕ O (conjunctive) = {c:?}, conflict {}", c.conflict());

    // ... while the map-priority rule keeps the map's word (map first).
    let wall = Mass::categorical(MapSet::I.refine());
    let p = MapPriority.combine(&wall, &free)?;
    println!("map I ⊕ obs F (map priority) = {p:?}");

    // Binary masses combine as a bitwise AND of focal sets.
    assert_eq!(
        Conjunctive.combine_categorical(FocalSet::O, FocalSet::P)?,
        FocalSet::D
    );
    Ok(())
}
