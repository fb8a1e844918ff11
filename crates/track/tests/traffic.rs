//! Static objects that were traffic (`occupied_by_traffic`): the hard cases
//! of a roadside unit beside a busy lane, with a parked car next to it: a
//! queue, a cyclist along the car's edge, a phantom on the car, and a lane
//! seen over parked cars, occupied by many cars passing a frame or two each.

use cogrid_eval::Object;
use cogrid_grid::Extent;
use cogrid_track::{occupied_by_traffic, ObjectClass, OrientedBox, StaticBox, TrackRow, Tracks};

fn parked(x: f64, y: f64) -> StaticBox {
    let obox = OrientedBox::new(x, y, 0.0, 4.4, 2.4);
    let e = Extent {
        min_x: x - 2.2,
        min_y: y - 1.2,
        max_x: x + 2.2,
        max_y: y + 1.2,
    };
    StaticBox {
        object: Object {
            x,
            y,
            cells: 260,
            extent: e,
        },
        obox,
    }
}

/// A track of `id` through the positions `path(k)` for frames `0..n`.
fn track(id: u64, n: usize, size: (f64, f64), path: impl Fn(usize) -> (f64, f64)) -> Vec<TrackRow> {
    (0..n)
        .map(|k| {
            let (x, y) = path(k);
            TrackRow {
                frame: k,
                time: 0.1 * k as f64,
                id,
                class: ObjectClass::Vehicle,
                obox: OrientedBox::new(x, y, 0.0, size.0, size.1),
                velocity: [0.0; 2],
                cells: 40,
                sources: 1,
                hits: 40,
                interpolated: false,
                known: false,
            }
        })
        .collect()
}

fn tracks(mut rows: Vec<TrackRow>) -> Tracks {
    rows.sort_by_key(|r| (r.frame, r.id));
    Tracks {
        rows,
        ..Default::default()
    }
}

#[test]
fn a_queued_car_is_traffic_a_cyclist_along_the_edge_and_a_phantom_are_not() {
    // Lane cells a queue kept occupied (at y = -1.75); a parked car at y = 4.5
    // whose S cells reach into the lane side (their box is centred at y = 4.2).
    let statics = [parked(10.0, -1.75), parked(22.0, 4.2)];
    // A car drives in, queues on the lane object for 3 s, and drives on.
    let queued = track(1, 80, (4.6, 1.85), |k| {
        let x = match k {
            0..20 => 0.5 * k as f64,
            20..50 => 10.0,
            _ => 10.0 + 0.5 * (k - 50) as f64,
        };
        (x, -1.75)
    });
    // A cyclist along the parked car's lane-side edge: its centre is inside the
    // static box (which reaches y = 3.0), its box never covers the box's centre.
    let cyclist = track(2, 80, (1.8, 0.66), |k| (10.0 + 0.3 * k as f64, 3.1));
    // A phantom on the parked car: it jitters by 0.3 m, it does not travel.
    let phantom = track(3, 80, (4.4, 1.8), |k| (22.0 + 0.3 * (k % 2) as f64, 4.5));
    let all = tracks([queued, cyclist, phantom].concat());
    assert_eq!(occupied_by_traffic(&statics, &all, 5), [true, false]);
    // Off.
    assert_eq!(occupied_by_traffic(&statics, &all, 0), [false, false]);
    // Only the phantom: nothing was traffic.
    let phantom = track(3, 80, (4.4, 1.8), |k| (22.0 + 0.3 * (k % 2) as f64, 4.5));
    assert_eq!(
        occupied_by_traffic(&statics, &tracks(phantom), 5),
        [false, false]
    );
}

#[test]
fn passes_of_a_frame_or_two_each_add_up() {
    // Lane cells behind parked cars: each of 4 cars covers the object's
    // centre on 2 frames only, 8 frames in all.
    let statics = [parked(30.0, 2.0)];
    let rows: Vec<TrackRow> = (0..4u64)
        .flat_map(|c| {
            let t0 = 30 * c as usize;
            track(10 + c, 8, (4.6, 1.9), move |k| {
                // 1.5 m per frame: the box (4.6 m) covers x = 30 on 2 or 3 frames.
                (24.0 + 1.5 * k as f64, 1.6)
            })
            .into_iter()
            .map(move |mut r| {
                r.frame += t0;
                r
            })
        })
        .collect();
    let all = tracks(rows);
    let covering: usize = all
        .rows
        .iter()
        .filter(|r| r.obox.contains(30.0, 2.0))
        .count();
    assert!((8..=12).contains(&covering), "{covering}");
    assert_eq!(occupied_by_traffic(&statics, &all, 5), [true]);
    // One pass alone is not enough.
    let one = tracks(all.rows.iter().copied().filter(|r| r.id == 10).collect());
    assert_eq!(occupied_by_traffic(&statics, &one, 5), [false]);
}
