//! Degenerate regions of interest (issue 15): zero area, repeated vertices,
//! non-finite vertices are refused; real polygons are kept.

use std::f64::consts::TAU;

use cogrid_eval::{EvalError, Roi};
use proptest::prelude::*;

fn refused(polygon: Vec<[f64; 2]>) -> String {
    match Roi::new(polygon.clone()) {
        Err(e @ EvalError::BadRoi { .. }) => e.to_string(),
        other => panic!("{polygon:?} gave {other:?}"),
    }
}

#[test]
fn degenerate_polygons_are_refused() {
    let (a, b, c) = ([0.0, 0.0], [4.0, 0.0], [4.0, 3.0]);
    let msg = refused(vec![a, b, a, b]);
    assert!(msg.contains("distinct"), "{msg}");
    assert!(refused(vec![a, a, a]).contains("distinct"));
    assert!(refused(vec![a, b, b, a]).contains("distinct"));
    // three distinct vertices on one line: no area
    let msg = refused(vec![a, [1.0, 1.0], [2.0, 2.0]]);
    assert!(msg.contains("area"), "{msg}");
    let msg = refused(vec![[0.1, 0.1], [0.2, 0.2], [0.3, 0.3], [0.7, 0.7]]);
    assert!(msg.contains("area"), "{msg}");
    // collinear far from the origin, and huge coordinates
    refused(vec![
        [1e6, 1e6],
        [1e6 + 0.1, 1e6 + 0.1],
        [1e6 + 0.3, 1e6 + 0.3],
    ]);
    refused(vec![[-1e308, 0.0], [0.0, 0.0], [1e308, 0.0]]);
    // non-finite vertices, named
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let msg = refused(vec![a, [bad, 1.0], c]);
        assert!(msg.contains("vertex 1"), "{msg}");
    }
    // from text, too
    assert!(Roi::parse(r#"{"polygon": [[0,0],[1,0],[0,0],[1,0]]}"#).is_err());
}

#[test]
fn valid_polygons_are_kept() {
    let (a, b, c) = ([0.0, 0.0], [4.0, 0.0], [4.0, 3.0]);
    assert_eq!(Roi::new(vec![a, b, c]).unwrap().polygon().len(), 3);
    // a closing vertex is dropped, a repeated vertex inside is kept
    assert_eq!(Roi::new(vec![a, b, c, a]).unwrap().polygon().len(), 3);
    assert_eq!(Roi::new(vec![a, b, b, c]).unwrap().polygon().len(), 4);
    // clockwise, concave, thin, huge, tiny
    assert!(Roi::new(vec![c, b, a]).is_ok());
    let l = vec![
        [0.0, 0.0],
        [10.0, 0.0],
        [10.0, 4.0],
        [4.0, 4.0],
        [4.0, 10.0],
        [0.0, 10.0],
    ];
    assert!(Roi::new(l).is_ok());
    assert!(Roi::new(vec![[0.0, 0.0], [1000.0, 0.0], [1000.0, 1e-6], [0.0, 1e-6]]).is_ok());
    assert!(Roi::new(vec![[-1e300, -1e300], [1e300, -1e300], [0.0, 1e300]]).is_ok());
    assert!(Roi::new(vec![[0.0, 0.0], [1e-300, 0.0], [0.0, 1e-300]]).is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// A convex polygon (vertices on a circle, at increasing angles) is accepted
    /// and contains its centre.
    #[test]
    fn prop_random_convex_polygon_is_accepted(
        cx in -1e6f64..1e6,
        cy in -1e6f64..1e6,
        radius in 1e-2f64..1e4,
        gaps in prop::collection::vec(0.1f64..1.0, 3..12),
        phase in 0.0f64..TAU,
        close in any::<bool>(),
    ) {
        let total: f64 = gaps.iter().sum();
        // no gap reaches half a turn: the centre is strictly inside
        prop_assume!(gaps.iter().all(|g| g / total < 0.45));
        let mut angle = phase;
        let mut polygon: Vec<[f64; 2]> = gaps
            .iter()
            .map(|g| {
                angle += g / total * TAU;
                [cx + radius * angle.cos(), cy + radius * angle.sin()]
            })
            .collect();
        if close {
            polygon.push(polygon[0]);
        }
        let roi = Roi::new(polygon.clone());
        prop_assert!(roi.is_ok(), "{:?}: {:?}", polygon, roi);
        prop_assert!(roi.unwrap().contains(cx, cy));
    }
}
