//! The streaming accumulator against a plain reference that keeps every
//! observation of every cell and counts runs directly from the history.

use cogrid_bgmap::{
    classify_cell, Category, CellRuns, MapParams, RunAccumulator, RunKind, UnclassifiedOccupancy,
};
use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid, Raster};
use proptest::prelude::*;

/// Does category `c` belong to run kind `k`? (Written out, not taken from the crate.)
fn belongs(c: Category, k: RunKind) -> bool {
    matches!(
        (c, k),
        (Category::Passable, RunKind::Passable)
            | (Category::Immovable, RunKind::Immovable)
            | (Category::Static, RunKind::Static)
            | (
                Category::Immovable | Category::Static | Category::Occupied,
                RunKind::Occupied
            )
    )
}

/// (longest, current) run of kind `k` in a full history: drop unknowns
/// unless they break, split at every observation not of kind `k`.
fn reference_runs(history: &[Category], k: RunKind, unknown_breaks: bool) -> (u16, u16) {
    let seq: Vec<Category> = history
        .iter()
        .copied()
        .filter(|&c| unknown_breaks || c != Category::Unknown)
        .collect();
    let segments: Vec<usize> = seq.split(|&c| !belongs(c, k)).map(|s| s.len()).collect();
    let longest = segments.iter().copied().max().unwrap_or(0);
    let current = segments.last().copied().unwrap_or(0);
    let cap = |n: usize| n.min(u16::MAX as usize) as u16;
    (cap(longest), cap(current))
}

/// The paper's equation written on the reference counts.
fn reference_class(history: &[Category], p: &MapParams) -> MapSet {
    let l = |k| u32::from(reference_runs(history, k, p.unknown_breaks_runs).0);
    let (w_f, w_i, w_s, w_o) = (
        l(RunKind::Passable),
        l(RunKind::Immovable),
        l(RunKind::Static),
        l(RunKind::Occupied),
    );
    if w_f >= p.t_f {
        MapSet::P
    } else if w_o >= p.t_o
        && w_i == 0
        && w_s == 0
        && p.unclassified == UnclassifiedOccupancy::ImmovableOrStatic
    {
        MapSet::I | MapSet::S
    } else if w_o >= p.t_o && w_i >= w_s {
        MapSet::I
    } else if w_o >= p.t_o {
        MapSet::S
    } else {
        MapSet::THETA
    }
}

fn check_cell(c: &CellRuns, history: &[Category], brk: bool) -> Result<(), TestCaseError> {
    for k in RunKind::ALL {
        let (longest, current) = reference_runs(history, k, brk);
        prop_assert_eq!(c.longest(k), longest, "longest {:?} of {:?}", k, history);
        prop_assert_eq!(c.current(k), current, "current {:?} of {:?}", k, history);
    }
    Ok(())
}

fn arb_category() -> impl Strategy<Value = Category> {
    prop_oneof![
        3 => Just(Category::Unknown),
        3 => Just(Category::Passable),
        2 => Just(Category::Immovable),
        2 => Just(Category::Static),
        2 => Just(Category::Occupied),
    ]
}

/// Histories made of runs, so that long runs (and thresholds) are reached.
fn arb_history() -> impl Strategy<Value = Vec<Category>> {
    proptest::collection::vec((arb_category(), 1usize..40), 0..30).prop_map(|runs| {
        runs.into_iter()
            .flat_map(|(c, n)| std::iter::repeat_n(c, n))
            .collect()
    })
}

fn arb_params() -> impl Strategy<Value = MapParams> {
    (1u32..60, 1u32..20, any::<bool>(), any::<bool>()).prop_map(|(t_f, t_o, brk, unc)| MapParams {
        t_f,
        t_o,
        unknown_breaks_runs: brk,
        unclassified: if unc {
            UnclassifiedOccupancy::ImmovableOrStatic
        } else {
            UnclassifiedOccupancy::Immovable
        },
        ..MapParams::default()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn cell_counters_equal_the_reference(history in arb_history(), p in arb_params()) {
        let mut c = CellRuns::default();
        for &cat in &history {
            c.push(cat, p.unknown_breaks_runs);
        }
        check_cell(&c, &history, p.unknown_breaks_runs)?;
        prop_assert_eq!(classify_cell(&c, &p), reference_class(&history, &p));
    }
}

/// One random observation window: its geometry (on the map's lattice, maybe
/// sticking out of the map) and a focal set per cell.
#[derive(Debug, Clone)]
struct Window {
    col: i64,
    row: i64,
    width: usize,
    height: usize,
    sets: Vec<u8>,
}

fn arb_window() -> impl Strategy<Value = Window> {
    (-3i64..8, -3i64..7, 1usize..7, 1usize..6).prop_flat_map(|(col, row, width, height)| {
        // Weighted toward sets with a category.
        let set = prop_oneof![
            Just(1u8),
            Just(2),
            Just(4),
            Just(8),
            Just(12),
            Just(14),
            Just(15),
            0u8..16
        ];
        proptest::collection::vec(set, width * height).prop_map(move |sets| Window {
            col,
            row,
            width,
            height,
            sets,
        })
    })
}

const RES: f64 = 0.2;
const MAP_W: usize = 6;
const MAP_H: usize = 5;

fn map_geometry() -> GridGeometry {
    GridGeometry::new(-1.0, 2.0, RES, MAP_W, MAP_H).unwrap()
}

fn window_geometry(w: &Window) -> GridGeometry {
    let m = map_geometry();
    GridGeometry::new(
        m.origin_x + w.col as f64 * RES,
        m.origin_y + w.row as f64 * RES,
        RES,
        w.width,
        w.height,
    )
    .unwrap()
}

/// The reference: per map cell, the full list of categories seen.
fn reference_histories(
    windows: &[Window],
    category: impl Fn(u8) -> Category,
) -> Vec<Vec<Category>> {
    let mut h = vec![Vec::new(); MAP_W * MAP_H];
    for w in windows {
        for r in 0..w.height {
            for c in 0..w.width {
                let (mc, mr) = (w.col + c as i64, w.row + r as i64);
                if (0..MAP_W as i64).contains(&mc) && (0..MAP_H as i64).contains(&mr) {
                    h[mr as usize * MAP_W + mc as usize].push(category(w.sets[r * w.width + c]));
                }
            }
        }
    }
    h
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn grid_accumulation_equals_the_reference(
        windows in proptest::collection::vec(arb_window(), 1..40),
        p in arb_params(),
        dense in any::<bool>(),
    ) {
        let mut acc = RunAccumulator::new(map_geometry(), p).unwrap();
        let mut covered = 0;
        for w in &windows {
            let g = window_geometry(w);
            let sets: Vec<FocalSet> = w.sets.iter().map(|&b| FocalSet::from_bits_retain(b)).collect();
            covered += if dense {
                let masses = sets.iter().map(|&a| Mass::categorical(a)).collect();
                acc.add(&MassGrid::from_vec(g, masses).unwrap()).unwrap()
            } else {
                acc.add(&CategoricalGrid::from_vec(g, sets).unwrap()).unwrap()
            };
        }
        let hist = reference_histories(&windows, |b| Category::of_set(FocalSet::from_bits_retain(b)));
        prop_assert_eq!(covered, hist.iter().map(Vec::len).sum::<usize>());
        let map: Raster<MapSet> = acc.classify();
        for r in 0..MAP_H {
            for c in 0..MAP_W {
                let h = &hist[r * MAP_W + c];
                check_cell(acc.cell(c, r).unwrap(), h, p.unknown_breaks_runs)?;
                prop_assert_eq!(map[(c, r)], reference_class(h, &p));
            }
        }
    }
}

#[test]
fn categories_are_hand_checked_in_the_reference() {
    // The reference's own category reading for a few sets, written out.
    assert_eq!(Category::of_set(FocalSet::D), Category::Passable);
    assert_eq!(
        Category::of_set(FocalSet::I | FocalSet::D),
        Category::Occupied
    );
    assert_eq!(
        Category::of_set(FocalSet::F | FocalSet::S),
        Category::Unknown
    );
}

#[test]
fn a_map_cell_takes_at_most_16_bytes() {
    assert!(
        std::mem::size_of::<CellRuns>() <= 16,
        "{}",
        std::mem::size_of::<CellRuns>()
    );
    assert_eq!(
        RunAccumulator::BYTES_PER_CELL,
        std::mem::size_of::<CellRuns>()
    );
    // The accumulator stores exactly one CellRuns per cell, nothing per observation.
    let mut acc = RunAccumulator::new(map_geometry(), MapParams::default()).unwrap();
    let before = acc.cells().len();
    let obs = CategoricalGrid::filled(map_geometry(), FocalSet::F);
    for _ in 0..100 {
        acc.add(&obs).unwrap();
    }
    assert_eq!(acc.cells().len(), before);
    assert_eq!(before, MAP_W * MAP_H);
    assert_eq!(acc.observations(), 100);
}

#[test]
fn off_lattice_observation_is_a_typed_error() {
    let mut acc = RunAccumulator::new(map_geometry(), MapParams::default()).unwrap();
    let off = GridGeometry::new(-0.95, 2.0, RES, 2, 2).unwrap();
    let err = acc
        .add(&CategoricalGrid::filled(off, FocalSet::F))
        .unwrap_err();
    assert!(
        matches!(err, cogrid_bgmap::BgmapError::LatticeMismatch(_)),
        "{err}"
    );
    let coarse = GridGeometry::new(-1.0, 2.0, 0.4, 2, 2).unwrap();
    assert!(acc
        .add(&CategoricalGrid::filled(coarse, FocalSet::F))
        .is_err());
    assert_eq!(
        acc.cells()
            .iter()
            .filter(|c| **c != CellRuns::default())
            .count(),
        0
    );
}
