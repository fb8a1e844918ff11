//! Shared bench code: a seeded generator, random rasters drawn from a list of
//! values, and the 1- and 2-thread rayon pools the benches compare.

// Each bench binary uses a different part of this module.
#![allow(dead_code)]

use cogrid_grid::{GridGeometry, Raster};

/// A 64-bit linear congruential step; returns the high 31 bits.
pub fn lcg(seed: &mut u64) -> u64 {
    *seed = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    *seed >> 33
}

/// A raster over `g` whose cells are drawn uniformly from `values`, row-major,
/// advancing `seed` once per cell.
pub fn random_raster<T: Copy>(g: GridGeometry, values: &[T], seed: &mut u64) -> Raster<T> {
    Raster::from_vec(
        g,
        (0..g.len())
            .map(|_| values[lcg(seed) as usize % values.len()])
            .collect(),
    )
    .unwrap()
}

/// Rayon pools of 1 and 2 threads, with their thread counts.
pub fn pools() -> Vec<(usize, rayon::ThreadPool)> {
    [1, 2]
        .into_iter()
        .map(|n| {
            (
                n,
                rayon::ThreadPoolBuilder::new()
                    .num_threads(n)
                    .build()
                    .unwrap(),
            )
        })
        .collect()
}
