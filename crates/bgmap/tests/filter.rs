//! Temporal filtering: forward streaming, forward + backward smoothing against
//! a naive reference that stores every state, and the behaviour on moving
//! objects.

use cogrid_bgmap::{
    discount_dynamic, filter_sequence, BgmapError, DynamicDecay, FilterCombination, FilterMode,
    FilterParams, ForwardFilter, MapFusion,
};
use cogrid_dst_core::discount::DiscountRates;
use cogrid_dst_core::rules::{Conjunctive, MapPriority, Rule};
use cogrid_dst_core::{FocalSet, MapSet, Mass};
use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid, Raster};
use proptest::prelude::*;

const RES: f64 = 0.2;
const W: usize = 4;
const H: usize = 3;

fn geom() -> GridGeometry {
    GridGeometry::new(0.0, 0.0, RES, W, H).unwrap()
}

fn params(mode: FilterMode, comb: FilterCombination, k: usize, to_free: bool) -> FilterParams {
    FilterParams {
        mode,
        discount: 0.2,
        dynamic_discount: 0.6,
        dynamic_decay: if to_free {
            DynamicDecay::TowardsFree
        } else {
            DynamicDecay::TowardsIgnorance
        },
        combination: comb,
        backward_checkpoint: k,
    }
}

/// Steps 1–2 written from their definitions.
fn age(p: &FilterParams, m: &Mass) -> Mass {
    match p.dynamic_decay {
        DynamicDecay::TowardsFree => discount_dynamic(m, p.discount, p.dynamic_discount),
        DynamicDecay::TowardsIgnorance => {
            let keep_d = (1.0 - p.discount) * (1.0 - p.dynamic_discount);
            DiscountRates::dynamic(p.discount, 1.0 - keep_d)
                .unwrap()
                .apply(m)
        }
    }
}

/// Runs `filter_sequence` and collects every emitted grid.
fn run(p: &FilterParams, frames: &[CategoricalGrid]) -> Vec<MassGrid> {
    let mut out = Vec::new();
    filter_sequence(
        geom(),
        p,
        frames.len(),
        |t| Ok::<_, BgmapError>(&frames[t]),
        |t, s| {
            assert_eq!(t, out.len());
            out.push(s.clone());
            Ok(())
        },
    )
    .unwrap();
    out
}

/// Frame t's mass at map cell (c, r) (vacuous outside its window).
fn obs_mass(frame: &CategoricalGrid, c: usize, r: usize) -> Mass {
    let g = frame.geometry();
    let oc = c as i64 - (g.origin_x / RES).round() as i64;
    let or = r as i64 - (g.origin_y / RES).round() as i64;
    if oc < 0 || or < 0 {
        return Mass::vacuous();
    }
    frame
        .get(oc as usize, or as usize)
        .map_or(Mass::vacuous(), |&a| Mass::categorical(a))
}

fn step(p: &FilterParams, prev: &Mass, obs: &Mass) -> Mass {
    let d = age(p, prev);
    match p.combination {
        FilterCombination::ObservationPriority => MapPriority.combine(obs, &d).unwrap(),
        FilterCombination::Conjunctive => Conjunctive.combine(&d, obs).unwrap(),
    }
}

/// Naive smoothing: every forward and backward state kept, per cell.
fn naive_smooth(p: &FilterParams, frames: &[CategoricalGrid]) -> Vec<Vec<Mass>> {
    let n = frames.len();
    let mut out = vec![vec![Mass::vacuous(); W * H]; n];
    for r in 0..H {
        for c in 0..W {
            let o: Vec<Mass> = frames.iter().map(|f| obs_mass(f, c, r)).collect();
            let mut f = vec![Mass::vacuous(); n];
            let mut prev = Mass::vacuous();
            for t in 0..n {
                prev = step(p, &prev, &o[t]);
                f[t] = prev;
            }
            let mut b = vec![Mass::vacuous(); n + 1];
            for t in (0..n).rev() {
                b[t] = step(p, &b[t + 1], &o[t]);
            }
            for t in 0..n {
                let pred = age(p, &b[t + 1]);
                out[t][r * W + c] = match p.combination {
                    FilterCombination::ObservationPriority => {
                        MapPriority.combine(&f[t], &pred).unwrap()
                    }
                    FilterCombination::Conjunctive => Conjunctive.combine(&f[t], &pred).unwrap(),
                };
            }
        }
    }
    out
}

fn arb_frame() -> impl Strategy<Value = CategoricalGrid> {
    (-2i64..4, -2i64..3, 1usize..5, 1usize..4).prop_flat_map(|(c, r, w, h)| {
        let set = prop_oneof![
            Just(1u8),
            Just(2),
            Just(8),
            Just(12),
            Just(14),
            Just(15),
            0u8..16
        ];
        proptest::collection::vec(set, w * h).prop_map(move |v| {
            let g = GridGeometry::new(c as f64 * RES, r as f64 * RES, RES, w, h).unwrap();
            CategoricalGrid::from_vec(g, v.into_iter().map(FocalSet::from_bits_retain).collect())
                .unwrap()
        })
    })
}

fn close(a: &Mass, b: &Mass) -> bool {
    a.as_array()
        .iter()
        .zip(b.as_array())
        .all(|(x, y)| (x - y).abs() < 1e-5)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn smoothing_equals_the_naive_two_pass(
        frames in proptest::collection::vec(arb_frame(), 1..20),
        k in 0usize..7,
        conj in any::<bool>(),
        to_free in any::<bool>(),
    ) {
        let comb = if conj { FilterCombination::Conjunctive } else { FilterCombination::ObservationPriority };
        let p = params(FilterMode::ForwardBackward, comb, k, to_free);
        let got = run(&p, &frames);
        let want = naive_smooth(&p, &frames);
        prop_assert_eq!(got.len(), frames.len());
        for (t, (g, w)) in got.iter().zip(&want).enumerate() {
            for (i, (a, b)) in g.cells().iter().zip(w).enumerate() {
                prop_assert!(close(a, b), "frame {} cell {}: {:?} vs {:?}", t, i, a, b);
            }
        }
    }

    #[test]
    fn forward_sequence_equals_streaming_steps(
        frames in proptest::collection::vec(arb_frame(), 1..15),
        conj in any::<bool>(),
        to_free in any::<bool>(),
    ) {
        let comb = if conj { FilterCombination::Conjunctive } else { FilterCombination::ObservationPriority };
        let p = params(FilterMode::Forward, comb, 0, to_free);
        let got = run(&p, &frames);
        let mut f = ForwardFilter::new(geom(), p).unwrap();
        for (t, frame) in frames.iter().enumerate() {
            let s = f.step(frame).unwrap();
            prop_assert_eq!(s, &got[t]);
            // And equals the per-cell definition.
            let last = naive_forward(&p, &frames[..=t]);
            for (a, b) in s.cells().iter().zip(&last) {
                prop_assert!(close(a, b));
            }
        }
    }
}

fn naive_forward(p: &FilterParams, frames: &[CategoricalGrid]) -> Vec<Mass> {
    let mut out = vec![Mass::vacuous(); W * H];
    for r in 0..H {
        for c in 0..W {
            let mut m = Mass::vacuous();
            for f in frames {
                m = step(p, &m, &obs_mass(f, c, r));
            }
            out[r * W + c] = m;
        }
    }
    out
}

#[test]
fn off_mode_passes_observations_through() {
    let g = GridGeometry::new(0.2, 0.2, RES, 2, 1).unwrap();
    let frames = vec![
        CategoricalGrid::filled(g, FocalSet::O),
        CategoricalGrid::filled(geom(), FocalSet::F),
    ];
    let out = run(&FilterParams::default(), &frames);
    assert_eq!(out[0][(1, 1)], Mass::categorical(FocalSet::O));
    assert_eq!(out[0][(0, 0)], Mass::vacuous());
    assert!(out[1]
        .cells()
        .iter()
        .all(|m| *m == Mass::categorical(FocalSet::F)));
}

/// A cell seen free for 10 frames, then a car arrives on it (occupancy).
fn car_arrives(comb: FilterCombination) -> (Mass, FocalSet) {
    let g = GridGeometry::new(0.0, 0.0, RES, 1, 1).unwrap();
    let p = FilterParams {
        combination: comb,
        ..FilterParams::default()
    };
    let mut f = ForwardFilter::new(g, p).unwrap();
    for _ in 0..10 {
        f.step(&CategoricalGrid::filled(g, FocalSet::F)).unwrap();
    }
    let s = f
        .step(&CategoricalGrid::filled(g, FocalSet::O))
        .unwrap()
        .clone();
    let fin = MapFusion::new(&Raster::filled(g, MapSet::P))
        .fuse_mass(&s)
        .unwrap();
    let m = fin[(0, 0)];
    let best = FocalSet::subsets()
        .max_by(|a, b| m.get(*a).total_cmp(&m.get(*b)))
        .unwrap();
    (s[(0, 0)], best)
}

#[test]
fn a_car_arriving_on_free_space_stays_dynamic_with_observation_priority() {
    let (s, fin) = car_arrives(FilterCombination::ObservationPriority);
    assert_eq!(s.as_categorical(), Some(FocalSet::O));
    assert_eq!(fin, FocalSet::D);
    // The plain conjunctive filter turns it into conflict, and the final
    // grid into passable: the dynamic object is lost.
    let (s, fin) = car_arrives(FilterCombination::Conjunctive);
    assert!((s.conflict() - 0.9).abs() < 1e-5, "{s:?}");
    assert_eq!(fin, FocalSet::P);
}

#[test]
fn dynamic_evidence_fades_faster_than_immovable() {
    let g = GridGeometry::new(0.0, 0.0, RES, 2, 1).unwrap();
    let mut f = ForwardFilter::new(g, FilterParams::default()).unwrap();
    let mut first = CategoricalGrid::filled(g, FocalSet::D);
    first[(1, 0)] = FocalSet::I;
    f.step(&first).unwrap();
    for _ in 0..3 {
        f.step(&CategoricalGrid::filled(g, FocalSet::THETA))
            .unwrap();
    }
    let s = f.state();
    let (d, i) = (s[(0, 0)].get(FocalSet::D), s[(1, 0)].get(FocalSet::I));
    assert!((i - 0.9f32.powi(3)).abs() < 1e-5);
    assert!((d - (0.9f32 * 0.5).powi(3)).abs() < 1e-5);
    // The faded dynamic mass went to "passable", not to ignorance only.
    assert!(s[(0, 0)].get(FocalSet::P) > 0.3);
    assert_eq!(f.steps(), 4);
    f.reset();
    assert!(f.state().cells().iter().all(|m| *m == Mass::vacuous()));
}

#[test]
fn smoothing_fills_an_occlusion_from_both_sides() {
    let g = GridGeometry::new(0.0, 0.0, RES, 1, 1).unwrap();
    let seq = [
        FocalSet::I,
        FocalSet::THETA,
        FocalSet::THETA,
        FocalSet::THETA,
        FocalSet::I,
    ];
    let frames: Vec<CategoricalGrid> = seq.iter().map(|&a| CategoricalGrid::filled(g, a)).collect();
    let get = |mode| {
        let p = FilterParams {
            mode,
            ..FilterParams::default()
        };
        let mut v = vec![];
        filter_sequence(
            g,
            &p,
            frames.len(),
            |t| Ok::<_, BgmapError>(&frames[t]),
            |_, s| {
                v.push(s[(0, 0)].get(FocalSet::I));
                Ok(())
            },
        )
        .unwrap();
        v
    };
    let (fwd, both) = (get(FilterMode::Forward), get(FilterMode::ForwardBackward));
    assert!(fwd[3] < 0.75);
    assert!(both[3] > 0.95, "{both:?}");
    assert_eq!(both[4], fwd[4]);
}

#[test]
fn empty_sequence_and_source_errors() {
    let p = FilterParams {
        mode: FilterMode::ForwardBackward,
        ..FilterParams::default()
    };
    let mut called = false;
    filter_sequence::<&CategoricalGrid, _, _, BgmapError>(
        geom(),
        &p,
        0,
        |_| unreachable!(),
        |_, _| {
            called = true;
            Ok(())
        },
    )
    .unwrap();
    assert!(!called);
    let err = filter_sequence::<&CategoricalGrid, _, _, BgmapError>(
        geom(),
        &p,
        3,
        |t| {
            Err(cogrid_bgmap::BgmapError::Source(
                format!("frame {t} missing").into(),
            ))
        },
        |_, _| Ok(()),
    )
    .unwrap_err();
    // The cause is in the chain, printed once (not repeated in the message).
    let cause = std::error::Error::source(&err).expect("the source's error is the cause");
    assert!(cause.to_string().contains("missing"), "{cause}");
    assert!(!err.to_string().contains("missing"), "{err}");

    // A caller's own error type goes through unchanged.
    #[derive(Debug, PartialEq)]
    enum Mine {
        Gone(usize),
        Filter(String),
    }
    impl From<BgmapError> for Mine {
        fn from(e: BgmapError) -> Self {
            Mine::Filter(e.to_string())
        }
    }
    let mine = filter_sequence(
        geom(),
        &p,
        3,
        |t| Err::<&CategoricalGrid, _>(Mine::Gone(t)),
        |_, _| Ok(()),
    );
    assert_eq!(mine, Err(Mine::Gone(2))); // forward + backward reads the last frame first
    let bad = FilterParams { discount: 2.0, ..p };
    let mine = filter_sequence(
        geom(),
        &bad,
        3,
        |t| Err::<&CategoricalGrid, _>(Mine::Gone(t)),
        |_, _| Ok(()),
    );
    assert!(matches!(mine, Err(Mine::Filter(m)) if m.contains("discount")));
}

fn arb_dense_frame() -> impl Strategy<Value = MassGrid> {
    (-2i64..4, -2i64..3, 1usize..5, 1usize..4).prop_flat_map(|(c, r, w, h)| {
        let mass = proptest::collection::vec((0usize..16, 0.01f32..1.0), 1..4).prop_map(|pairs| {
            let s: f32 = pairs.iter().map(|p| p.1).sum();
            let mut a = [0.0f32; 16];
            for (i, x) in pairs {
                a[i] += x / s;
            }
            Mass::from_array_unchecked(a)
        });
        proptest::collection::vec(mass, w * h).prop_map(move |v| {
            let g = GridGeometry::new(c as f64 * RES, r as f64 * RES, RES, w, h).unwrap();
            MassGrid::from_vec(g, v).unwrap()
        })
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn dense_observations_follow_the_definition(
        frames in proptest::collection::vec(arb_dense_frame(), 1..12),
        conj in any::<bool>(),
        to_free in any::<bool>(),
    ) {
        let comb = if conj { FilterCombination::Conjunctive } else { FilterCombination::ObservationPriority };
        let p = params(FilterMode::Forward, comb, 0, to_free);
        let mut f = ForwardFilter::new(geom(), p).unwrap();
        let mut want = vec![Mass::vacuous(); W * H];
        for frame in &frames {
            let s = f.step(frame).unwrap();
            let g = frame.geometry();
            for r in 0..H {
                for c in 0..W {
                    let oc = c as i64 - (g.origin_x / RES).round() as i64;
                    let or = r as i64 - (g.origin_y / RES).round() as i64;
                    let o = if oc < 0 || or < 0 {
                        None
                    } else {
                        frame.get(oc as usize, or as usize).copied()
                    };
                    let cell = &mut want[r * W + c];
                    *cell = step(&p, cell, &o.unwrap_or_else(Mass::vacuous));
                    prop_assert!(close(&s[(c, r)], cell), "{:?} vs {:?}", s[(c, r)], cell);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]
    /// Checkpoints on disk and a capped block change no emitted grid: the
    /// same bits as the in-memory run, for any length and checkpoint step.
    #[test]
    fn spilled_smoothing_emits_the_same_bits(
        frames in prop::collection::vec(arb_frame(), 1..40),
        k in prop_oneof![Just(0usize), 1usize..7],
    ) {
        let p = params(FilterMode::ForwardBackward, FilterCombination::ObservationPriority, k, false);
        let dir = tempfile::tempdir().unwrap();
        let mut spilled = Vec::new();
        cogrid_bgmap::filter_sequence_spilled(
            geom(),
            &p,
            frames.len(),
            Some(dir.path()),
            |t| Ok::<_, cogrid_bgmap::BgmapError>(&frames[t]),
            |_, g| {
                spilled.push(g.clone());
                Ok(())
            },
        )
        .unwrap();
        // in memory with the default step (⌈√n⌉ frames): the step changes nothing
        let memory = run(&FilterParams { backward_checkpoint: 0, ..p }, &frames);
        prop_assert_eq!(spilled.len(), memory.len());
        for (a, b) in spilled.iter().zip(&memory) {
            let bits = |g: &MassGrid| -> Vec<[u32; 16]> {
                g.cells().iter().map(|m| m.as_array().map(f32::to_bits)).collect()
            };
            prop_assert_eq!(bits(a), bits(b));
        }
        // the checkpoint folder is gone
        prop_assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }
}
