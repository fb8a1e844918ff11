//! Static objects that were traffic: a static cluster of the background map
//! whose centre travelling tracks covered.
//!
//! The paper's map makes a cell S when it stayed occupied for `t_o` frames
//! and was never free for `t_f` frames in a row. A fixed sensor beside a busy
//! lane sees that in the lane itself: cars queue or pass one after another,
//! and the cells behind a parked car are seen only when a passing car's roof
//! shows over it. Those cells were occupied, but by road users that the
//! object level tracked as they came and went. A parked car is never such a
//! track: its cells are S, so they never give the D cells tracks are born
//! from, and a phantom standing on one jitters without travelling.

use std::collections::{BTreeSet, HashMap};

use cogrid_dst_core::MapSet;
use cogrid_grid::MapGrid;

use crate::{StaticBox, Tracks};

/// A track has travelled when its centre got this far (m) from where it was
/// first seen: as far as weak continuation asks of a track.
pub const TRAFFIC_MIN_TRAVEL: f64 = 3.0;

/// For each static object, whether tracks that travelled at least
/// [`TRAFFIC_MIN_TRAVEL`] stood on it on `min_frames` frames or more, counted
/// over all such tracks: a frame counts when a track's box covers the
/// object's centre. `min_frames = 0` marks nothing.
///
/// Counting over all tracks matters for a lane a fixed sensor sees only over
/// parked cars: each passing car keeps it occupied for a frame or two, and the
/// map's runs add those passes up (unknown frames do not break them). Covering
/// the centre, not touching the box, keeps a cyclist riding along a parked
/// car's edge from making the car traffic.
///
/// # Examples
///
/// ```
/// use cogrid_eval::Object;
/// use cogrid_track::{occupied_by_traffic, ObjectClass, OrientedBox, StaticBox, TrackRow, Tracks};
/// let obox = OrientedBox::new(10.0, 0.0, 0.0, 4.5, 1.8);
/// let object = Object { x: 10.0, y: 0.0, cells: 200, extent: cogrid_grid::Extent { min_x: 7.8, min_y: -0.9, max_x: 12.2, max_y: 0.9 } };
/// let statics = [StaticBox { object, obox }];
/// // A car that drives in along x, waits on the object for 2 s, and leaves.
/// let rows: Vec<TrackRow> = (0..60)
///     .map(|k| {
///         let x = if k < 20 { 0.5 * k as f64 } else if k < 40 { 10.0 } else { 10.0 + 0.5 * (k - 40) as f64 };
///         TrackRow {
///             frame: k, time: 0.1 * k as f64, id: 1, class: ObjectClass::Vehicle,
///             obox: OrientedBox::new(x, 0.0, 0.0, 4.5, 1.8), velocity: [0.0; 2],
///             cells: 50, sources: 1, hits: 50, interpolated: false, known: false,
///         }
///     })
///     .collect();
/// let tracks = Tracks { rows, tracks: 1, ..Default::default() };
/// assert_eq!(occupied_by_traffic(&statics, &tracks, 5), [true]);
/// assert_eq!(occupied_by_traffic(&statics, &tracks, 0), [false]);
/// ```
pub fn occupied_by_traffic(statics: &[StaticBox], tracks: &Tracks, min_frames: usize) -> Vec<bool> {
    if min_frames == 0 {
        return vec![false; statics.len()];
    }
    // Per track: where it was first seen, and how far it got from there.
    let mut travel: HashMap<u64, ([f64; 2], f64)> = HashMap::new();
    for r in &tracks.rows {
        let (first, far) = travel.entry(r.id).or_insert(([r.obox.x, r.obox.y], 0.0));
        *far = far.max((r.obox.x - first[0]).hypot(r.obox.y - first[1]));
    }
    // Frames on which some travelling track covered each object's centre.
    let mut frames_on = vec![BTreeSet::new(); statics.len()];
    for r in &tracks.rows {
        if travel[&r.id].1 < TRAFFIC_MIN_TRAVEL {
            continue;
        }
        for (on, s) in frames_on.iter_mut().zip(statics) {
            if r.obox.contains(s.obox.x, s.obox.y) {
                on.insert(r.frame);
            }
        }
    }
    frames_on.iter().map(|on| on.len() >= min_frames).collect()
}

/// Turns the S cells of `map` inside each of `boxes` (cell centres within
/// half a cell of the box) into {P, S}: the cells stayed occupied, but by
/// traffic, so the map cannot tell passable from static there. Returns the
/// number of cells changed.
///
/// # Examples
///
/// ```
/// use cogrid_dst_core::MapSet;
/// use cogrid_eval::Object;
/// use cogrid_grid::{GridGeometry, MapGrid};
/// use cogrid_track::{demote_traffic, OrientedBox, StaticBox};
/// let mut map = MapGrid::filled(GridGeometry::new(0.0, 0.0, 0.2, 100, 100).unwrap(), MapSet::S);
/// let obox = OrientedBox::new(10.0, 10.0, 0.0, 1.9, 0.9);
/// let object = Object { x: 10.0, y: 10.0, cells: 50, extent: cogrid_grid::Extent { min_x: 9.0, min_y: 9.5, max_x: 11.0, max_y: 10.5 } };
/// let n = demote_traffic(&mut map, &[StaticBox { object, obox }]);
/// assert_eq!(n, 10 * 6); // cell centres within half a cell of the box
/// let g = *map.geometry();
/// let at = |x, y| { let (c, r) = g.cell_of(x, y).unwrap(); map[(c, r)] };
/// assert_eq!(at(10.0, 10.0), MapSet::P | MapSet::S);
/// assert_eq!(at(12.0, 10.0), MapSet::S);
/// ```
pub fn demote_traffic(map: &mut MapGrid, boxes: &[StaticBox]) -> usize {
    let g = *map.geometry();
    let half = 0.5 * g.resolution;
    let mut changed = 0;
    for b in boxes {
        let grown = crate::OrientedBox::new(
            b.obox.x,
            b.obox.y,
            b.obox.heading,
            b.obox.length + 2.0 * half,
            b.obox.width + 2.0 * half,
        );
        let reach = 0.5 * grown.length.hypot(grown.width);
        // Cell index range of the box's bounding square, clipped to the grid.
        let span = |v: f64, origin: f64, n: usize| {
            let lo = ((v - reach - origin) / g.resolution).floor().max(0.0);
            let hi = ((v + reach - origin) / g.resolution)
                .floor()
                .min(n as f64 - 1.0);
            (lo as usize, hi as usize, lo <= hi)
        };
        let (c0, c1, cols) = span(b.obox.x, g.origin_x, g.width);
        let (r0, r1, rows) = span(b.obox.y, g.origin_y, g.height);
        if !(cols && rows) {
            continue;
        }
        for row in r0..=r1 {
            for col in c0..=c1 {
                let (x, y) = g.cell_center(col, row);
                if grown.contains(x, y) && map[(col, row)] == MapSet::S {
                    map[(col, row)] = MapSet::P | MapSet::S;
                    changed += 1;
                }
            }
        }
    }
    changed
}
