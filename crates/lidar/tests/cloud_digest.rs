//! `PointCloud::digest`: equal clouds digest equally, and changing any one
//! coordinate or intensity (any bit) changes the digest. Every step of the
//! digest is a bijection of the word it reads, so the second law holds for
//! every input, not only with high probability; the property test checks it.

use cogrid_lidar::PointCloud;
use glam::Vec3;
use proptest::prelude::*;

fn cloud(points: &[(f32, f32, f32, f32)]) -> PointCloud {
    let mut c = PointCloud::default();
    for &(x, y, z, i) in points {
        c.push(Vec3::new(x, y, z), i);
    }
    c
}

proptest! {
    #[test]
    fn one_changed_word_changes_the_digest(
        points in prop::collection::vec((-100f32..100.0, -100f32..100.0, -5f32..5.0, 0f32..1.0), 1..40),
        which in 0usize..1000,
        field in 0usize..4,
        bit in 0u32..32,
    ) {
        let a = cloud(&points);
        prop_assert_eq!(a.digest(), a.clone().digest());
        let mut b = a.clone();
        let k = which % b.len();
        let flip = |v: &mut f32| *v = f32::from_bits(v.to_bits() ^ (1 << bit));
        match field {
            0 => flip(&mut b.xyz[k].x),
            1 => flip(&mut b.xyz[k].y),
            2 => flip(&mut b.xyz[k].z),
            _ => flip(&mut b.intensity[k]),
        }
        prop_assert_ne!(a.digest(), b.digest());
    }

    #[test]
    fn swapping_two_points_changes_the_digest(
        points in prop::collection::vec((-100f32..100.0, -100f32..100.0, -5f32..5.0, 0f32..1.0), 2..40),
    ) {
        let a = cloud(&points);
        let mut b = a.clone();
        b.xyz.swap(0, 1);
        b.intensity.swap(0, 1);
        prop_assume!(a.xyz[0] != a.xyz[1] || a.intensity[0] != a.intensity[1]);
        prop_assert_ne!(a.digest(), b.digest());
    }
}

#[test]
fn an_extra_point_changes_the_digest() {
    let a = cloud(&[(1.0, 2.0, 3.0, 0.5)]);
    let b = cloud(&[(1.0, 2.0, 3.0, 0.5), (0.0, 0.0, 0.0, 0.0)]);
    assert_ne!(a.digest(), b.digest());
    assert_ne!(PointCloud::default().digest(), b.digest());
}
