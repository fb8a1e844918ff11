//! The offline half of the object level: the whole sequence is known, so each
//! track's size is fixed from all its measurements, every measured box is
//! grown to that size from its seen faces again, and the centres go through
//! a forward filter and a backward Rauch–Tung–Striebel smoother (constant
//! turn rate for vehicles, constant velocity otherwise). Gaps in a track up
//! to `bridge_max_s` are bridged by the smoothed trajectory and marked
//! `interpolated`; tracks too short or too weakly supported are dropped.

use crate::config::MotionKind;
use crate::measure::Measurement;
use crate::motion::{smooth, ConstantTurn, ConstantVelocity, Measurement as Fix, State, Step};
use crate::output::{ObjectClass, TrackRow, Tracks};
use crate::tracker::track_size;
use crate::{OrientedBox, TrackConfig, TrackError};

/// A run of a track whose centres stay within this distance (m) of its first
/// centre stood still (the centre of a static object's unstable border
/// wanders by up to a car's half width).
const STILL_RADIUS_M: f64 = 1.0;
/// A still run whose cells touch the static scene this often (mean fraction
/// of cells next to static-scene cells) is the border of a static object.
const GLUED_FRACTION: f64 = 0.3;

/// One measured frame of a track.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Measured {
    /// Index into the tracker's frames.
    pub frame: usize,
    /// The fitted box (or the known box).
    pub obox: OrientedBox,
    /// The centre used online (grown to the online size).
    pub centre: [f64; 2],
    /// The heading the track had then.
    pub heading: f64,
    /// Free fractions of the fitted box's faces.
    pub free: [f64; 4],
    pub cells: usize,
    pub sources: u32,
    pub hits: u32,
    /// Fraction of its cells next to static-scene cells.
    pub touch: f64,
    /// The first measurement after the track was split from a group: the
    /// size is measured anew from here, earlier rows keep their online centres.
    pub resized: bool,
}

/// What a track measured over its life.
#[derive(Debug, Clone)]
pub(crate) struct TrackHistory {
    pub id: u64,
    pub rows: Vec<Measured>,
}

/// An equipped vehicle's rows (boxes from its pose and body).
#[derive(Debug, Clone)]
pub(crate) struct KnownTrack {
    pub key: u64,
    pub id: u64,
    pub rows: Vec<Measured>,
}

/// The median of `v` (0 when empty).
fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Headings per step: along the velocity when faster than `moving`, else
/// held from the nearest moving step (before, else after); a track that
/// never moves keeps the median of its measured axes (mod π).
fn headings(states: &[State], measured_axes: &[Option<f64>], moving: f64) -> Vec<f64> {
    let n = states.len();
    let mut h: Vec<Option<f64>> = states
        .iter()
        .map(|s| {
            let v = s.velocity;
            (v[0].hypot(v[1]) > moving).then(|| v[1].atan2(v[0]))
        })
        .collect();
    if h.iter().all(Option::is_none) {
        let axes: Vec<f64> = measured_axes
            .iter()
            .flatten()
            .map(|a| a.rem_euclid(std::f64::consts::PI))
            .collect();
        let a = crate::boxfit::wrap_angle(median(axes));
        return vec![a; n];
    }
    let mut last = None;
    for x in h.iter_mut() {
        match x {
            Some(v) => last = Some(*v),
            None => *x = last,
        }
    }
    let first = h.iter().flatten().next().copied().unwrap_or(0.0);
    h.into_iter().map(|x| x.unwrap_or(first)).collect()
}

/// The longest run of `rows` (from the start when `head`, else from the end)
/// that stays within `STILL_RADIUS_M` of its first row and clings to the
/// static scene (mean touch above `GLUED_FRACTION`): its length.
fn glued_run(rows: &[Measured], head: bool) -> usize {
    let n = rows.len();
    let at = |i: usize| if head { &rows[i] } else { &rows[n - 1 - i] };
    let Some(first) = (n > 0).then(|| at(0).centre) else {
        return 0;
    };
    let mut len = 0;
    while len < n {
        let c = at(len).centre;
        if (c[0] - first[0]).hypot(c[1] - first[1]) > STILL_RADIUS_M {
            break;
        }
        len += 1;
    }
    // the longest prefix of that run whose mean touch is high enough
    let mut sum = 0.0;
    let mut best = 0;
    for i in 0..len {
        sum += at(i).touch;
        if sum / (i + 1) as f64 > GLUED_FRACTION {
            best = i + 1;
        }
    }
    best
}

/// A track without the runs at its ends where it stood still on the static
/// scene: dynamic cells that never move and cling to a static object are its
/// unstable border, and a track that reaches such a border after its object
/// left would otherwise stay on it.
fn trimmed(t: &TrackHistory) -> TrackHistory {
    let head = glued_run(&t.rows, true);
    let rest = &t.rows[head..];
    let tail = glued_run(rest, false);
    TrackHistory {
        id: t.id,
        rows: rest[..rest.len() - tail].to_vec(),
    }
}

fn smooth_one(
    cfg: &TrackConfig,
    frames: &[(usize, f64)],
    t: &TrackHistory,
) -> Result<Option<(Vec<TrackRow>, usize)>, TrackError> {
    let t = &trimmed(t);
    let measured = t.rows.len();
    let mean_cells = t.rows.iter().map(|r| r.cells as f64).sum::<f64>() / measured.max(1) as f64;
    if measured < cfg.min_track_frames || mean_cells < cfg.min_mean_cells {
        return Ok(None);
    }
    // Size from every measurement since the last split, in the frame of the
    // heading it had then.
    let since = t.rows.iter().rposition(|r| r.resized).unwrap_or(0);
    let (mut ls, mut ws) = (Vec::new(), Vec::new());
    let mut ms = Vec::with_capacity(measured);
    for (i, r) in t.rows.iter().enumerate() {
        let m = Measurement {
            cells: Vec::new(),
            fit: r.obox,
            free: r.free,
            sources: r.sources,
            hits: r.hits,
            touch: r.touch,
        };
        if i >= since {
            let a = m.anchor(r.heading, [0.0, 0.0]);
            ls.push(a.dims[0]);
            ws.push(a.dims[1]);
        }
        ms.push(m);
    }
    let first = t.rows[0].frame;
    let last = t.rows[measured - 1].frame;
    let dt_total = frames[last].1 - frames[first].1;
    let path = t
        .rows
        .windows(2)
        .map(|w| (w[1].centre[0] - w[0].centre[0]).hypot(w[1].centre[1] - w[0].centre[1]))
        .sum::<f64>();
    let mean_speed = if dt_total > 0.0 { path / dt_total } else { 0.0 };
    let size = track_size(&ls, &ws, mean_speed, cfg);
    let class = ObjectClass::of(size[0], size[1], mean_speed);

    let s0 = cfg.measurement_sigma;
    let mut steps = Vec::with_capacity(last - first + 1);
    let mut axes = Vec::with_capacity(last - first + 1);
    let mut by_frame: Vec<Option<usize>> = vec![None; last - first + 1];
    for (i, r) in t.rows.iter().enumerate() {
        by_frame[r.frame - first] = Some(i);
    }
    for (k, row) in by_frame.iter().enumerate() {
        let time = frames[first + k].1;
        match *row {
            Some(i) => {
                let mut a = ms[i].anchor(t.rows[i].heading, size);
                if i < since {
                    // before the split: the centre it had online, as a group
                    a.centre = t.rows[i].centre;
                }
                let s2 = s0 * s0 + (0.25 * a.grown[0]).powi(2) + (0.25 * a.grown[1]).powi(2);
                steps.push(Step::Measured(Fix {
                    time,
                    position: a.centre,
                    cov: [[s2, 0.0], [0.0, s2]],
                }));
                axes.push(Some(a.axis));
            }
            None => {
                steps.push(Step::Predict(time));
                axes.push(None);
            }
        }
    }
    let states = match (cfg.motion, class) {
        (MotionKind::TurnForVehicles, ObjectClass::Vehicle) => smooth(
            &ConstantTurn {
                accel_sigma: cfg.accel_sigma,
                yaw_accel_sigma: cfg.yaw_accel_sigma,
            },
            &steps,
            [0.0, 0.0],
            10.0,
        ),
        _ => smooth(
            &ConstantVelocity {
                accel_sigma: cfg.accel_sigma,
            },
            &steps,
            [0.0, 0.0],
            10.0,
        ),
    }
    .map_err(|e| TrackError::Motion {
        track: t.id,
        source: e,
    })?;
    let hs = headings(&states, &axes, cfg.moving_speed);
    // A pedestrian's box is about square: its heading is the walking
    // direction, with the longer extent put along it (so that `length ≥
    // width` does not turn the box by 90°).
    let row_size = match class {
        ObjectClass::Pedestrian => [size[0].max(size[1]), size[0].min(size[1])],
        _ => size,
    };
    let mut bridged = 0;
    let rows = states
        .iter()
        .zip(&hs)
        .zip(&by_frame)
        .enumerate()
        .map(|(k, ((s, &h), &i))| {
            let r = i.map(|i| &t.rows[i]);
            if r.is_none() {
                bridged += 1;
            }
            TrackRow {
                frame: frames[first + k].0,
                time: frames[first + k].1,
                id: t.id,
                class,
                obox: OrientedBox::new(s.position[0], s.position[1], h, row_size[0], row_size[1]),
                velocity: s.velocity,
                cells: r.map_or(0, |r| r.cells),
                sources: r.map_or(0, |r| r.sources),
                hits: r.map_or(0, |r| r.hits),
                interpolated: r.is_none(),
                known: false,
            }
        })
        .collect();
    Ok(Some((rows, bridged)))
}

/// Smooths every track and adds the known ones; see the module doc.
pub(crate) fn smooth_tracks(
    cfg: &TrackConfig,
    frames: &[(usize, f64)],
    done: Vec<TrackHistory>,
    known: Vec<KnownTrack>,
) -> Result<Tracks, TrackError> {
    let mut out = Tracks::default();
    for t in &done {
        match smooth_one(cfg, frames, t)? {
            Some((rows, bridged)) => {
                out.tracks += 1;
                out.bridged_frames += bridged;
                out.rows.extend(rows);
            }
            None => out.dropped += 1,
        }
    }
    for k in &known {
        out.tracks += 1;
        for (i, r) in k.rows.iter().enumerate() {
            // velocity by central differences of the known centres
            let (a, b) = (
                &k.rows[i.saturating_sub(1)],
                &k.rows[(i + 1).min(k.rows.len() - 1)],
            );
            let dt = frames[b.frame].1 - frames[a.frame].1;
            let velocity = if dt > 0.0 {
                [(b.obox.x - a.obox.x) / dt, (b.obox.y - a.obox.y) / dt]
            } else {
                [0.0, 0.0]
            };
            out.rows.push(TrackRow {
                frame: frames[r.frame].0,
                time: frames[r.frame].1,
                id: k.id,
                class: ObjectClass::Vehicle,
                obox: r.obox,
                velocity,
                cells: r.cells,
                sources: r.sources,
                hits: r.hits,
                interpolated: false,
                known: true,
            });
        }
    }
    out.rows
        .sort_by(|a, b| a.frame.cmp(&b.frame).then(a.id.cmp(&b.id)));
    suppress_duplicates(&mut out);
    Ok(out)
}

/// Two tracks on one object: per frame, a row whose centre lies inside the
/// box of a stronger row (or whose box holds the stronger row's centre) is
/// a duplicate (by a stronger row that is not a vehicle, only when their
/// boxes also overlap by more than 0.3 IoU); a track that is a duplicate in
/// at least half its rows loses those rows. Strength: known boxes first, then the number
/// of measured rows of the track. Tracks left without rows are no longer counted.
fn suppress_duplicates(out: &mut Tracks) {
    use std::collections::HashMap;
    let mut measured: HashMap<u64, usize> = HashMap::new();
    for r in &out.rows {
        *measured.entry(r.id).or_default() += usize::from(!r.interpolated);
    }
    let before: std::collections::HashSet<u64> = out.rows.iter().map(|r| r.id).collect();
    let strength = |r: &TrackRow| (r.known, measured[&r.id], std::cmp::Reverse(r.id));
    // Per frame, the rows that duplicate a stronger one.
    let mut dup = vec![false; out.rows.len()];
    let mut start = 0;
    while start < out.rows.len() {
        let frame = out.rows[start].frame;
        let end = start + out.rows[start..].partition_point(|r| r.frame == frame);
        let mut order: Vec<usize> = (start..end).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(strength(&out.rows[i])));
        let mut kept: Vec<usize> = Vec::with_capacity(order.len());
        for i in order {
            let r = &out.rows[i];
            let is_dup = kept.iter().any(|&j| {
                let k = &out.rows[j];
                let inside =
                    k.obox.contains(r.obox.x, r.obox.y) || r.obox.contains(k.obox.x, k.obox.y);
                // inside a vehicle's box nothing else fits; small road users
                // side by side are told apart by overlap, not by a centre
                let vehicle = k.known || k.class == ObjectClass::Vehicle;
                inside && (vehicle || k.obox.iou(&r.obox) > 0.3)
            });
            if is_dup {
                dup[i] = true;
            } else {
                kept.push(i);
            }
        }
        start = end;
    }
    // A track that duplicates another for at least half its rows loses those rows.
    let mut count: HashMap<u64, (usize, usize)> = HashMap::new();
    for (r, &d) in out.rows.iter().zip(&dup) {
        let c = count.entry(r.id).or_default();
        c.0 += usize::from(d);
        c.1 += 1;
    }
    let kept: Vec<TrackRow> = out
        .rows
        .iter()
        .zip(&dup)
        .filter(|(r, &d)| {
            let (n, all) = count[&r.id];
            !(d && 2 * n >= all)
        })
        .map(|(r, _)| *r)
        .collect();
    out.rows = kept;
    let after: std::collections::HashSet<u64> = out.rows.iter().map(|r| r.id).collect();
    let gone = before.len() - after.len();
    out.tracks -= gone.min(out.tracks);
    out.dropped += gone;
    out.bridged_frames = out.rows.iter().filter(|r| r.interpolated).count();
}
