//! `Dbscan::cluster_where` (a raster and a predicate) gives the clustering of
//! the selected cells listed one by one (`Dbscan::cluster`), on rasters of
//! any width, whole blocks of the fast scan and cut ones.

use cogrid_eval::Dbscan;
use cogrid_grid::{GridGeometry, Raster};
use proptest::prelude::*;

proptest! {
    #[test]
    fn cluster_where_is_cluster_of_the_selected_cells(
        (w, h, bits) in (1usize..200, 1usize..5).prop_flat_map(|(w, h)| {
            (Just(w), Just(h), prop::collection::vec(prop::bool::weighted(0.1), w * h))
        }),
    ) {
        let geometry = GridGeometry::new(0.0, 0.0, 0.2, w, h).unwrap();
        let mut raster = Raster::filled(geometry, false);
        let mut listed = Vec::new();
        for row in 0..h {
            for col in 0..w {
                if bits[row * w + col] {
                    raster[(col, row)] = true;
                    listed.push((col, row));
                }
            }
        }
        let d = Dbscan { eps: 0.5, min_points: 2 };
        let a = d.cluster_where(&raster, |&b| b).unwrap();
        let b = d.cluster(&geometry, &listed).unwrap();
        prop_assert_eq!(a.cells(), b.cells());
        prop_assert_eq!(a.members(), b.members());
    }
}
