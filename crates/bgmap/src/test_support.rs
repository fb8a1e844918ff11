//! Generators shared by the unit tests of several modules.

use cogrid_dst_core::Mass;
use proptest::prelude::*;

/// A random mass with up to `max_sets − 1` focal sets drawn at random, plus a
/// little mass on Θ (so it is never empty), summing to 1.
pub(crate) fn sparse_mass(max_sets: usize) -> impl Strategy<Value = Mass> {
    proptest::collection::vec((0usize..16, 0.0f32..1.0), 1..max_sets).prop_map(|pairs| {
        let s: f32 = pairs.iter().map(|p| p.1).sum::<f32>() + 1e-3;
        let mut a = [0.0f32; 16];
        for (i, w) in pairs {
            a[i] += w / s;
        }
        a[15] += 1e-3 / s;
        Mass::from_array_unchecked(a)
    })
}
