//! Shared proptest strategies (the crate's `strategies` kit) and textbook (f64)
//! definitions for the tests.
#![allow(dead_code, unused_imports)]

use cogrid_dst_core::Mass;
use proptest::prelude::*;

/// Proptest cases per property: moderate, the machine is shared.
pub const CASES: u32 = 256;

/// Proptest configuration of every property: [`CASES`] cases, no failure files
/// (a failing input is printed; tests stay reproducible from the seed).
pub fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

pub use cogrid_dst_core::strategies::{focal_set as focal, map_mass, map_set, mass, normal_mass};

/// A mass with at most 3 focal sets and m(∅) = 0 (often highly conflicting with another).
pub fn sparse_normal_mass() -> impl Strategy<Value = Mass> {
    cogrid_dst_core::strategies::sparse_normal_mass(3)
}

/// Textbook double sum in f64 over all 16 × 16 pairs: m(A) = Σ_{t(B,C)=A} a(B)b(C).
pub fn textbook(a: &Mass, b: &Mass, target: impl Fn(usize, usize) -> usize) -> [f64; 16] {
    let mut out = [0.0f64; 16];
    for (i, &x) in a.as_array().iter().enumerate() {
        for (j, &y) in b.as_array().iter().enumerate() {
            out[target(i, j)] += x as f64 * y as f64;
        }
    }
    out
}

/// max_A |m(A) − t(A)|.
pub fn max_diff(m: &Mass, t: &[f64; 16]) -> f64 {
    m.as_array()
        .iter()
        .zip(t)
        .map(|(&x, &y)| (x as f64 - y).abs())
        .fold(0.0, f64::max)
}

/// max_A |x(A) − y(A)| for two arrays.
pub fn max_diff_arr(x: &[f32; 16], y: &[f32; 16]) -> f32 {
    x.iter()
        .zip(y)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f32::max)
}

/// The mass m'(A) = m(Θ ∖ A) (De Morgan complement of a mass).
pub fn complement(m: &Mass) -> Mass {
    let v = m.as_array();
    let mut out = [0.0f32; 16];
    for (i, o) in out.iter_mut().enumerate() {
        *o = v[!i & 15];
    }
    Mass::from_array_unchecked(out)
}
