//! Fragments of one object (`TrackConfig::adopt_fragments`): a parked car
//! seen by sparse beams comes as two strips across its roof with unobserved
//! cells between them (a roadside unit looking down a sloped street); it is
//! one track. Two people standing a car's length apart with the ground
//! between them seen free stay two tracks.

use cogrid_dst_core::FocalSet;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use cogrid_track::{FrameInput, TrackConfig, Tracker, Tracks};

const RES: f64 = 0.2;

/// A grid seen free everywhere, with `d` rectangles of D cells and `p`
/// rectangles left unobserved (decided P = {F, D}: the map's passable).
/// Rectangles are `[min_x, min_y, max_x, max_y]` in metres.
fn grid(d: &[[f64; 4]], p: &[[f64; 4]]) -> CategoricalGrid {
    let g = GridGeometry::new(0.0, 0.0, RES, 200, 150).unwrap();
    let mut grid = CategoricalGrid::filled(g, FocalSet::F);
    for (rects, set) in [(p, FocalSet::P), (d, FocalSet::D)] {
        for r in rects {
            for row in 0..g.height {
                for col in 0..g.width {
                    let (x, y) = g.cell_center(col, row);
                    if x > r[0] && x < r[2] && y > r[1] && y < r[3] {
                        grid[(col, row)] = set;
                    }
                }
            }
        }
    }
    grid
}

fn run(g: &CategoricalGrid, cfg: &TrackConfig) -> Tracks {
    let mut t = Tracker::new(cfg).unwrap();
    for k in 0..30 {
        t.step(&FrameInput {
            frame: k,
            time: 0.1 * k as f64,
            grid: g,
            evidence: &[],
            known: &[],
        })
        .unwrap();
    }
    t.finish().unwrap()
}

fn track_count(t: &Tracks) -> usize {
    let mut ids: Vec<u64> = t.rows.iter().map(|r| r.id).collect();
    ids.sort_unstable();
    ids.dedup();
    ids.len()
}

#[test]
fn a_car_seen_as_two_strips_is_one_track() {
    // A 4.4 m × 1.8 m car at (20, 15): its rear and front strips are seen,
    // the roof between them is not, except a few cells (a fifth of the gap).
    let strips = [[17.8, 14.1, 18.6, 15.9], [21.4, 14.1, 22.2, 15.9]];
    let mut g = grid(&strips, &[[18.6, 14.1, 21.4, 15.9]]);
    let geo = *g.geometry();
    for (k, col) in (0..geo.width)
        .filter(|&c| (18.6..21.4).contains(&geo.cell_center(c, 0).0))
        .enumerate()
    {
        if k % 5 == 0 {
            let (_, row) = geo.cell_of(20.0, 15.0).unwrap();
            g[(col, row)] = FocalSet::F;
        }
    }
    let on = run(&g, &TrackConfig::default());
    assert_eq!(track_count(&on), 1, "{:?}", on.rows.last());
    let r = on.rows.last().unwrap();
    assert!(
        (r.obox.x - 20.0).abs() < 0.3 && (r.obox.y - 15.0).abs() < 0.3,
        "{r:?}"
    );
    let off = run(
        &g,
        &TrackConfig {
            adopt_fragments: false,
            ..TrackConfig::default()
        },
    );
    assert!(
        track_count(&off) >= 2,
        "without the rule the strips are {} tracks",
        track_count(&off)
    );
}

#[test]
fn two_people_with_free_ground_between_stay_two_tracks() {
    // 2.5 m apart (together they would fit a car's box), ground between seen free.
    let people = [[19.8, 14.8, 20.4, 15.4], [22.3, 14.8, 22.9, 15.4]];
    let t = run(&grid(&people, &[]), &TrackConfig::default());
    assert_eq!(track_count(&t), 2);
}

#[test]
fn neighbours_with_an_unobserved_gap_stay_apart_when_they_are_no_strips_of_one_car() {
    // Everything between them unobserved, together within a car's box: a
    // person 2.2 m ahead of a car's rear strip, and two people in a row.
    // A person is no strip across a car (it spans a third of its width).
    let strip_and_person = grid(
        &[[17.8, 14.1, 18.6, 15.9], [20.8, 14.7, 21.4, 15.3]],
        &[[17.0, 13.0, 23.0, 17.0]],
    );
    assert_eq!(
        track_count(&run(&strip_and_person, &TrackConfig::default())),
        2
    );
    let in_a_row = grid(
        &[[17.8, 14.7, 18.4, 15.3], [19.8, 14.7, 20.4, 15.3]],
        &[[17.0, 14.0, 21.0, 16.0]],
    );
    assert_eq!(track_count(&run(&in_a_row, &TrackConfig::default())), 2);
}
