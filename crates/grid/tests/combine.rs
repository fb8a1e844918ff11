//! Fusion of grids equals the rule applied cell by cell.

use cogrid_dst_core::rules::reference as textbook;
use cogrid_dst_core::rules::{
    Conjunctive, Dempster, Disjunctive, DuboisPrade, MapPriority, Rule, Yager,
};
use cogrid_dst_core::{FocalSet, Mass, MassError};
use cogrid_grid::combine::{combine, combine_in_place, combine_into, fold, PARALLEL_MIN_CELLS};
use cogrid_grid::{CategoricalGrid, GridError, GridGeometry, Lattice, MassGrid, Raster};
use proptest::prelude::*;

fn lat() -> Lattice {
    Lattice::new(0.5).unwrap()
}

fn cat_grid() -> impl Strategy<Value = CategoricalGrid> {
    (-20i64..20, -20i64..20, 1usize..40, 1usize..40).prop_flat_map(|(c, r, w, h)| {
        proptest::collection::vec(0u8..16, w * h).prop_map(move |v| {
            let g = lat().geometry(c, r, w, h);
            Raster::from_vec(g, v.into_iter().map(FocalSet::from_bits_retain).collect()).unwrap()
        })
    })
}

/// Up to three random focal sets plus a little mass on Θ.
fn mass() -> impl Strategy<Value = Mass> {
    cogrid_dst_core::strategies::sparse_mass(3)
}

fn dense_grid() -> impl Strategy<Value = MassGrid> {
    (-6i64..6, -6i64..6, 1usize..12, 1usize..12).prop_flat_map(|(c, r, w, h)| {
        proptest::collection::vec(mass(), w * h)
            .prop_map(move |v| Raster::from_vec(lat().geometry(c, r, w, h), v).unwrap())
    })
}

/// Reference: cell by cell through world coordinates.
fn reference<T: Copy>(a: &Raster<T>, b: &Raster<T>, f: impl Fn(&T, &T) -> T) -> Raster<T> {
    let mut out = a.clone();
    for row in 0..a.height() {
        for col in 0..a.width() {
            let (x, y) = a.geometry().cell_center(col, row);
            if let Some((bc, br)) = b.geometry().cell_of(x, y) {
                out[(col, row)] = f(&a[(col, row)], &b[(bc, br)]);
            }
        }
    }
    out
}

fn close(a: &Mass, b: &Mass) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() <= 1e-5)
}

/// Every cell of `a` is [`close`] to the same cell of `b`.
fn all_close(a: &MassGrid, b: &MassGrid) -> bool {
    a.cells().iter().zip(b.cells()).all(|(x, y)| close(x, y))
}

/// Reference fold at world point `(x, y)`: the left fold of the cells of the
/// grids covering it, in order; Θ if none does.
fn fold_at<R: Rule + ?Sized>(gs: &[CategoricalGrid], rule: &R, x: f64, y: f64) -> FocalSet {
    let mut want: Option<FocalSet> = None;
    for g in gs {
        if let Some(c) = g.geometry().cell_of(x, y) {
            let v = g[c];
            want = Some(match want {
                None => v,
                Some(w) => rule.combine_categorical(w, v).unwrap(),
            });
        }
    }
    want.unwrap_or(FocalSet::THETA)
}

fn check_categorical<R: Rule + ?Sized>(
    rule: &R,
    a: &CategoricalGrid,
    b: &CategoricalGrid,
) -> Result<(), TestCaseError> {
    let want = reference(a, b, |x, y| rule.combine_categorical(*x, *y).unwrap());
    prop_assert_eq!(&combine(a, b, rule).unwrap(), &want);
    let mut inplace = a.clone();
    combine_in_place(&mut inplace, b, rule).unwrap();
    prop_assert_eq!(&inplace, &want);
    let mut out = Raster::filled(*a.geometry(), FocalSet::EMPTY);
    combine_into(&mut out, a, b, rule).unwrap();
    prop_assert_eq!(&out, &want);
    Ok(())
}

/// Checks the three fusion entry points against `textbook` (dst-core's
/// double sums) applied cell by cell.
fn check_dense<R: Rule + ?Sized>(
    rule: &R,
    textbook: fn(&Mass, &Mass) -> Mass,
    a: &MassGrid,
    b: &MassGrid,
) -> Result<(), TestCaseError> {
    let want = reference(a, b, textbook);
    let got = combine(a, b, rule).unwrap();
    prop_assert_eq!(got.geometry(), want.geometry());
    prop_assert!(all_close(&got, &want));
    let mut inplace = a.clone();
    combine_in_place(&mut inplace, b, rule).unwrap();
    prop_assert!(all_close(&inplace, &want));
    let mut out = a.clone();
    combine_into(&mut out, a, b, rule).unwrap();
    prop_assert!(all_close(&out, &want));
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn categorical_fusion_is_per_cell(a in cat_grid(), b in cat_grid()) {
        // Concrete or `dyn`, the rule's batch methods run (byte kernels where overridden).
        check_categorical(&Conjunctive, &a, &b)?;
        check_categorical(&MapPriority, &a, &b)?;
        check_categorical(&Disjunctive, &a, &b)?;
        check_categorical(&Conjunctive as &dyn Rule, &a, &b)?;
        check_categorical(&MapPriority as &dyn Rule, &a, &b)?;
        // Rules without batch kernels run the default per-cell loop.
        check_categorical(&Yager, &a, &b)?;
        check_categorical(&DuboisPrade as &dyn Rule, &a, &b)?;
    }

    #[test]
    fn dense_fusion_is_per_cell(a in dense_grid(), b in dense_grid()) {
        check_dense(&Conjunctive, textbook::conjunctive, &a, &b)?;
        check_dense(&MapPriority, textbook::map_priority, &a, &b)?;
        check_dense(&Conjunctive as &dyn Rule, textbook::conjunctive, &a, &b)?;
    }

    #[test]
    fn fold_is_left_fold_of_covering_grids(gs in proptest::collection::vec(cat_grid(), 1..4)) {
        let target = lat().map_size(gs.iter().map(|g| g.geometry())).unwrap().unwrap();
        // Concrete and `dyn` rules give the same fold.
        prop_assert_eq!(fold(target, &gs, &Conjunctive).unwrap(), fold(target, &gs, &Conjunctive as &dyn Rule).unwrap());
        prop_assert_eq!(fold(target, &gs, &MapPriority).unwrap(), fold(target, &gs, &MapPriority as &dyn Rule).unwrap());
        let dense: Vec<MassGrid> = gs.iter().map(cogrid_grid::convert::to_dense).collect();
        let dense_fold = fold(target, &dense, &Conjunctive).unwrap();
        prop_assert_eq!(cogrid_grid::convert::to_categorical(&dense_fold).unwrap(), fold(target, &gs, &Conjunctive).unwrap());
        for rule in [&Conjunctive as &dyn Rule, &MapPriority] {
            let got = fold(target, &gs, rule).unwrap();
            for row in 0..target.height {
                for col in 0..target.width {
                    let (x, y) = target.cell_center(col, row);
                    prop_assert_eq!(got[(col, row)], fold_at(&gs, rule, x, y));
                }
            }
        }
    }
}

#[test]
fn large_grids_take_the_parallel_path_and_agree() {
    // 300 × 300 > PARALLEL_MIN_CELLS: the rayon path.
    const { assert!(300 * 300 > PARALLEL_MIN_CELLS) };
    let g = lat().geometry(0, 0, 300, 300);
    let a = Raster::from_vec(
        g,
        (0..g.len())
            .map(|i| FocalSet::from_bits_retain((i * 7 % 16) as u8))
            .collect(),
    )
    .unwrap();
    let gb = lat().geometry(17, -5, 300, 290);
    let b = Raster::from_vec(
        gb,
        (0..gb.len())
            .map(|i| FocalSet::from_bits_retain((i * 11 % 16) as u8))
            .collect(),
    )
    .unwrap();
    let want = reference(&a, &b, |x, y| {
        MapPriority.combine_categorical(*x, *y).unwrap()
    });
    assert_eq!(combine(&a, &b, &MapPriority).unwrap(), want);
    let dense_a = cogrid_grid::convert::to_dense(&a);
    let dense_b = cogrid_grid::convert::to_dense(&b);
    let got = combine(&dense_a, &dense_b, &MapPriority).unwrap();
    assert_eq!(cogrid_grid::convert::to_categorical(&got).unwrap(), want);
}

#[test]
fn rule_errors_and_lattice_mismatch_are_reported() {
    // Dempster's rule fails on disjoint sets (total conflict) and has no row
    // kernel, so the error comes through the table's checked per-cell path.
    let g = lat().geometry(0, 0, 300, 300);
    let a = CategoricalGrid::filled(g, FocalSet::F);
    let mut b = CategoricalGrid::filled(g, FocalSet::P);
    assert!(combine(&a, &b, &Dempster).is_ok());
    b[(299, 150)] = FocalSet::I;
    assert!(matches!(
        combine(&a, &b, &Dempster),
        Err(GridError::Mass(MassError::TotalConflict))
    ));
    let mut acc = a.clone();
    assert!(matches!(
        combine_in_place(&mut acc, &b, &Dempster),
        Err(GridError::Mass(MassError::TotalConflict))
    ));
    let target = *a.geometry();
    assert!(fold(target, [&a, &b], &Dempster).is_err());
    assert!(fold(target, [&a, &a], &Dempster).is_ok());
    let off = CategoricalGrid::filled(GridGeometry::new(0.1, 0.0, 0.5, 3, 3).unwrap(), FocalSet::F);
    assert!(matches!(
        combine(&a, &off, &Conjunctive),
        Err(GridError::LatticeMismatch(_))
    ));
    let mut small = CategoricalGrid::filled(lat().geometry(0, 0, 2, 2), FocalSet::F);
    assert!(matches!(
        combine_into(&mut small, &a, &b, &Conjunctive),
        Err(GridError::SizeMismatch { .. })
    ));
}

#[test]
fn disjoint_grids_leave_a_unchanged() {
    let a = CategoricalGrid::filled(lat().geometry(0, 0, 4, 4), FocalSet::F);
    let b = CategoricalGrid::filled(lat().geometry(10, 10, 4, 4), FocalSet::I);
    assert_eq!(combine(&a, &b, &Conjunctive).unwrap(), a);
}

#[test]
fn large_fold_takes_the_parallel_path_and_agrees() {
    let mk = |c: i64, r: i64, w: usize, h: usize, k: usize| {
        let g = lat().geometry(c, r, w, h);
        Raster::from_vec(
            g,
            (0..g.len())
                .map(|i| FocalSet::from_bits_retain(((i * k + i / 7) % 16) as u8))
                .collect(),
        )
        .unwrap()
    };
    let gs = [
        mk(0, 0, 300, 250, 3),
        mk(40, 30, 280, 300, 5),
        mk(-20, 100, 200, 200, 11),
    ];
    let target = lat()
        .map_size(gs.iter().map(|g| g.geometry()))
        .unwrap()
        .unwrap();
    let got = fold(target, &gs, &MapPriority).unwrap();
    let dense: Vec<MassGrid> = gs.iter().map(cogrid_grid::convert::to_dense).collect();
    let got_dense = fold(target, &dense, &MapPriority).unwrap();
    assert_eq!(
        cogrid_grid::convert::to_categorical(&got_dense).unwrap(),
        got
    );
    for row in (0..target.height).step_by(7) {
        for col in (0..target.width).step_by(5) {
            let (x, y) = target.cell_center(col, row);
            assert_eq!(got[(col, row)], fold_at(&gs, &MapPriority, x, y));
        }
    }
}

/// A rule that borrows its parameters (a table of where each pair of sets
/// goes): grid fusion takes it without a `'static` bound, by value or `dyn`.
struct Borrowed<'t> {
    to: &'t [[FocalSet; 16]; 16],
}

impl Rule for Borrowed<'_> {
    fn combine(&self, a: &Mass, b: &Mass) -> Result<Mass, MassError> {
        Ok(cogrid_dst_core::rules::reference::double_sum(
            a,
            b,
            |x, y| self.to[x.index()][y.index()],
        ))
    }
    fn combine_categorical(&self, a: FocalSet, b: FocalSet) -> Result<FocalSet, MassError> {
        Ok(self.to[a.index()][b.index()])
    }
}

#[test]
fn a_rule_borrowing_its_parameters_fuses_grids() {
    // The union, except that anything with D gives D: not a rule of dst-core.
    let mut to = [[FocalSet::EMPTY; 16]; 16];
    for a in FocalSet::subsets() {
        for b in FocalSet::subsets() {
            to[a.index()][b.index()] = if (a | b).contains(FocalSet::D) {
                FocalSet::D
            } else {
                a | b
            };
        }
    }
    let rule = Borrowed { to: &to };
    let a = CategoricalGrid::filled(lat().geometry(0, 0, 3, 1), FocalSet::F);
    let mut b = CategoricalGrid::filled(lat().geometry(1, 0, 2, 1), FocalSet::I);
    b[(1, 0)] = FocalSet::D;
    let want = [FocalSet::F, FocalSet::F | FocalSet::I, FocalSet::D];
    assert_eq!(combine(&a, &b, &rule).unwrap().cells(), &want);
    assert_eq!(combine(&a, &b, &rule as &dyn Rule).unwrap().cells(), &want);
    let dense = cogrid_grid::convert::to_dense(&a);
    let fused = combine(&dense, &cogrid_grid::convert::to_dense(&b), &rule).unwrap();
    assert_eq!(
        cogrid_grid::convert::to_categorical(&fused)
            .unwrap()
            .cells(),
        &want
    );
}
