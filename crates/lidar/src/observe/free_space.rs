//! Free space along the rays: the polar approximation and the per-return
//! reference, both by 2-D lattice traversal.
//!
//! **Reference** ([`FreeSpaceMode::PerPoint`](crate::observe::FreeSpaceMode)):
//! every ray-giving return (ground, in-band obstacle, or below-band point)
//! traces its 2-D segment from `min_range` along the ray to the return, and
//! every cell it crosses before the return's own cell gets free evidence.
//! A dense scan (124 k returns × hundreds of cells) makes that slow.
//!
//! **Polar approximation** ([`FreeSpaceMode::Polar`](super::FreeSpaceMode::Polar), the default): the
//! returns are binned by azimuth (`B` equal bins around the sensor); per bin,
//! one return's segment is traced, with the very same start, end and
//! traversal as the reference: the bin's *nearest in-band obstacle* return if
//! it has one, else its *farthest* ray-giving return (ground or below-band).
//! Free space stops at the first obstacle of its azimuth: a beam that passes
//! over a parked car and lands on the ground behind it says nothing about the
//! car's cells inside the height band, and a 2-D traversal cannot tell the
//! heights apart (the ground return itself still gives its own cell F). So:
//!
//! * the polar free set is a **subset** of the reference free set (it traces
//!   some of the reference's rays, exactly) — it never invents free space, and
//!   hits are identical in both modes;
//! * what it misses are (a) cells beyond a bin's first obstacle that the
//!   reference marks free along rays passing over the obstacle — on purpose,
//!   see above — and (b) cells crossed only by a nearer return's ray of a bin
//!   and by no bin's traced ray. Rays of one bin fan out by at most
//!   `range · 2π/B`; with the default `B = ⌈2π · max_range / r⌉` that is at most
//!   one cell at full reach, so (b) is confined to the one-cell fringe of the
//!   traced rays. The tests bound the loss on real KITTI scans and check
//!   equality where each bin holds one return.
//!
//! Cost: one traversal per bin (≤ `B`, a few thousand) instead of one per return.

use std::f32::consts::PI;

/// The traced return of each azimuth bin (the one with the largest key: see
/// the module doc and the caller's key), as its offset from the sensor
/// (window-local cell units).
pub(crate) struct PolarBins {
    bins: Vec<BinRay>,
    /// Per bin, the best ray of the current pass: key bits << 32 | !index.
    best: Vec<u64>,
    scale: f32,
}

#[derive(Clone, Copy)]
pub(crate) struct BinRay {
    /// Rank of the return (largest is traced); 0 = empty bin. Ground and
    /// below-band returns: squared range clipped at the reach (cell units²);
    /// in-band obstacles: `2·reach² + 1 − range²`, above every ground key, the
    /// nearer obstacle the larger.
    pub key: f32,
    /// Offset of the return from the sensor, x (cell units).
    pub dx: f32,
    /// Offset of the return from the sensor, y (cell units).
    pub dy: f32,
}

impl PolarBins {
    pub(crate) fn new(n: usize) -> Self {
        let n = n.max(1);
        PolarBins {
            bins: vec![
                BinRay {
                    key: 0.0,
                    dx: 0.0,
                    dy: 0.0
                };
                n
            ],
            best: Vec::new(),
            scale: n as f32 / (2.0 * PI),
        }
    }

    /// Offers every `[dx, dy, key]` in turn: each bin keeps the ray with the
    /// largest `key` (the first of equal keys; keys that are not > 0 are never
    /// kept), as if offered one by one.
    ///
    /// Two loops per block of rays: the bins of the block (the `atan2`
    /// vectorises), then a running maximum per bin of `key` packed with the
    /// ray's index into one `u64`. Writing a bin's slot in the same loop that
    /// computes its address made every slot load wait on (or be replayed after)
    /// the previous store, as consecutive returns often share a bin.
    #[inline(never)]
    pub(crate) fn offer_all(&mut self, rays: &[[f32; 3]]) {
        // Indices are u32 (with !index in the low half), so at most 2^32 − 1
        // rays per pass; a larger slice is offered in passes.
        for pass in rays.chunks(u32::MAX as usize) {
            self.offer_pass(pass);
        }
    }

    fn offer_pass(&mut self, rays: &[[f32; 3]]) {
        const BLOCK: usize = 256;
        let last = self.bins.len() as i32 - 1;
        self.best.clear();
        self.best.resize(self.bins.len(), 0);
        let mut bin = [0u32; BLOCK];
        for (k, block) in rays.chunks(BLOCK).enumerate() {
            for (b, &[dx, dy, _]) in bin.iter_mut().zip(block) {
                let a = fast_atan2(dy, dx) + PI;
                *b = ((a * self.scale) as i32).clamp(0, last) as u32;
            }
            let base = (k * BLOCK) as u32;
            for (j, (&b, &[_, _, key])) in bin.iter().zip(block).enumerate() {
                // Keys > 0 order as their bits; !index makes the earlier ray
                // of two equal keys the larger. 0 is an empty slot.
                let packed = ((key.to_bits() as u64) << 32) | !(base + j as u32) as u64;
                let packed = if key > 0.0 { packed } else { 0 };
                let slot = &mut self.best[b as usize];
                *slot = (*slot).max(packed);
            }
        }
        // Merge into the bins (earlier passes win ties, as one by one).
        for (slot, &best) in self.bins.iter_mut().zip(&self.best) {
            if best != 0 {
                let [dx, dy, key] = rays[!(best as u32) as usize];
                if key > slot.key {
                    *slot = BinRay { key, dx, dy };
                }
            }
        }
    }

    /// The non-empty bins' rays.
    pub(crate) fn rays(&self) -> impl Iterator<Item = &BinRay> {
        self.bins.iter().filter(|b| b.key > 0.0)
    }
}

/// `atan2(y, x)` to within about 1e-5 rad (a degree-11 odd minimax polynomial
/// of `atan` on [−1, 1] with octant reduction), branch-free so that a loop of
/// it vectorises. Binning only picks which ray of a bin is traced, so this
/// error moves no free cell off a traced ray. `atan2(0, 0)` gives 0.
#[inline(always)]
pub(crate) fn fast_atan2(y: f32, x: f32) -> f32 {
    let (ax, ay) = (x.abs(), y.abs());
    let (num, den) = (ax.min(ay), ax.max(ay));
    let z = num / den.max(f32::MIN_POSITIVE);
    let z2 = z * z;
    let p = z
        * (0.999_977_26
            + z2 * (-0.332_623_47
                + z2 * (0.193_543_46
                    + z2 * (-0.116_432_87 + z2 * (0.052_653_32 + z2 * -0.011_721_2)))));
    let r = if ay > ax { PI / 2.0 - p } else { p };
    let r = if x < 0.0 { PI - r } else { r };
    if y < 0.0 {
        -r
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        #[test]
        fn fast_atan2_is_close(y in -100.0f32..100.0, x in -100.0f32..100.0) {
            prop_assume!(x != 0.0 || y != 0.0);
            let e = (fast_atan2(y, x) - y.atan2(x)).abs();
            prop_assert!(e < 2e-5, "error {e}");
        }
    }

    /// The one-by-one offer (the implementation before the packed maximum).
    fn offer_one_by_one(b: &mut PolarBins, rays: &[[f32; 3]]) {
        let last = b.bins.len() as i32 - 1;
        for &[dx, dy, key] in rays {
            let a = fast_atan2(dy, dx) + PI;
            let k = ((a * b.scale) as i32).clamp(0, last) as usize;
            let slot = &mut b.bins[k];
            if key > slot.key {
                *slot = BinRay { key, dx, dy };
            }
        }
    }

    fn bits(b: &PolarBins) -> Vec<[u32; 3]> {
        b.rays()
            .map(|r| [r.key.to_bits(), r.dx.to_bits(), r.dy.to_bits()])
            .collect()
    }

    /// A ray from a few integer parameters: directions near bin edges and
    /// the axes, keys from a small set (many ties) including 0, negative,
    /// infinite and NaN keys.
    fn ray(a: u16, r: u8, k: u8) -> [f32; 3] {
        let ang = a as f32 * (std::f32::consts::TAU / 997.0) - PI;
        let d = 0.5 + r as f32;
        let key = match k % 9 {
            0 => 0.0,
            1 => -1.0,
            2 => f32::NAN,
            3 => f32::INFINITY,
            4 => 3.0,
            5 => 3.0,
            6 => f32::MIN_POSITIVE,
            _ => d * d,
        };
        [d * ang.cos(), d * ang.sin(), key]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]
        /// The blocked, packed offer keeps exactly the rays of the one-by-one
        /// offer, also over several calls.
        #[test]
        fn packed_offer_matches_one_by_one(
            n_bins in 1usize..40,
            first in proptest::collection::vec((0u16..997, 0u8..50, 0u8..9), 0..700),
            second in proptest::collection::vec((0u16..997, 0u8..50, 0u8..9), 0..300),
        ) {
            let first: Vec<_> = first.into_iter().map(|(a, r, k)| ray(a, r, k)).collect();
            let second: Vec<_> = second.into_iter().map(|(a, r, k)| ray(a, r, k)).collect();
            let (mut fast, mut slow) = (PolarBins::new(n_bins), PolarBins::new(n_bins));
            fast.offer_all(&first);
            offer_one_by_one(&mut slow, &first);
            prop_assert_eq!(bits(&fast), bits(&slow));
            fast.offer_all(&second);
            offer_one_by_one(&mut slow, &second);
            prop_assert_eq!(bits(&fast), bits(&slow));
        }
    }

    #[test]
    fn first_of_equal_keys_is_kept() {
        let mut b = PolarBins::new(1);
        b.offer_all(&[[1.0, 0.0, 2.0], [2.0, 0.0, 2.0], [3.0, 0.0, 1.0]]);
        b.offer_all(&[[4.0, 0.0, 2.0]]);
        let rays: Vec<_> = b.rays().collect();
        assert_eq!((rays.len(), rays[0].dx), (1, 1.0));
    }

    #[test]
    fn bins_keep_the_farthest() {
        let mut b = PolarBins::new(8);
        b.offer_all(&[[1.0, 0.1, 1.0], [3.0, 0.3, 9.0], [2.0, 0.2, 4.0]]);
        let rays: Vec<_> = b.rays().collect();
        assert_eq!(rays.len(), 1);
        assert_eq!((rays[0].dx, rays[0].key), (3.0, 9.0));
    }
}
