//! Key-frame boxes brought to every frame: centre and size linearly, heading
//! along the shorter arc.
//!
//! Each object (id) is interpolated only between its first and last key frame:
//! there is no extrapolation, so an object exists in the output exactly on the
//! frames from its first to its last key frame, inclusive. Between two
//! consecutive key boxes `a` (at parameter `t0`) and `b` (at `t1`), with
//! `w = (t − t0) / (t1 − t0)`: `x, y, length, width` are `a + w·(b − a)`; the
//! heading is `a.heading + w·Δ` with `Δ` the difference wrapped to `(−π, π]`
//! (the shorter arc; a half-turn goes counter-clockwise), the result wrapped to
//! `(−π, π]`. `class` and `moving` are those of `a`, the key at or before `t`;
//! at a key frame itself the key box is returned unchanged.
//!
//! The parameter `t` is the frame index ([`interpolate_frames`]) or the time
//! ([`interpolate_times`], for irregular frame times).

use std::collections::BTreeMap;
use std::f64::consts::PI;

use crate::truth::{TruthBox, TruthSequence};
use crate::EvalError;

/// Wraps an angle to `(−π, π]`.
///
/// ```
/// use cogrid_eval::interpolate::wrap_angle;
/// use std::f64::consts::PI;
/// assert!((wrap_angle(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-12);
/// assert_eq!(wrap_angle(-PI), PI);
/// ```
pub fn wrap_angle(a: f64) -> f64 {
    let mut w = a.rem_euclid(2.0 * PI); // [0, 2π)
    if w > PI {
        w -= 2.0 * PI;
    }
    if w <= -PI {
        w += 2.0 * PI;
    }
    w
}

/// Interpolates two boxes of one object at `w ∈ [0, 1]` (0 gives `a`, 1 gives `b`).
pub fn lerp_box(a: &TruthBox, b: &TruthBox, w: f64) -> TruthBox {
    let l = |p: f64, q: f64| p + w * (q - p);
    TruthBox {
        frame: a.frame,
        time: l(a.time, b.time),
        id: a.id,
        class: a.class.clone(),
        x: l(a.x, b.x),
        y: l(a.y, b.y),
        heading: wrap_angle(a.heading + w * wrap_angle(b.heading - a.heading)),
        length: l(a.length, b.length),
        width: l(a.width, b.width),
        moving: a.moving,
    }
}

/// Checks that every number of every key is finite, naming the key by its
/// index in `keys` (and its id and frame).
fn check_keys(keys: &[TruthBox]) -> Result<(), EvalError> {
    for (i, k) in keys.iter().enumerate() {
        let fields = [
            ("time", k.time),
            ("x", k.x),
            ("y", k.y),
            ("heading", k.heading),
            ("length", k.length),
            ("width", k.width),
        ];
        for (name, v) in fields {
            crate::error::finite(v, || {
                format!("{name} of key {i} (id {}, frame {})", k.id, k.frame)
            })?;
        }
    }
    Ok(())
}

/// Key boxes grouped by id, sorted by `param`, checked for duplicates.
fn tracks(
    keys: &[TruthBox],
    param: impl Fn(&TruthBox) -> f64,
) -> Result<BTreeMap<u64, Vec<&TruthBox>>, EvalError> {
    check_keys(keys)?;
    let mut by_id: BTreeMap<u64, Vec<&TruthBox>> = BTreeMap::new();
    for k in keys {
        by_id.entry(k.id).or_default().push(k);
    }
    for v in by_id.values_mut() {
        v.sort_by(|a, b| param(a).total_cmp(&param(b)).then(a.frame.cmp(&b.frame)));
        if let Some(w) = v
            .windows(2)
            .find(|w| w[0].frame == w[1].frame || param(w[0]) == param(w[1]))
        {
            return Err(EvalError::DuplicateBox {
                id: w[0].id,
                frame: w[1].frame,
            });
        }
    }
    Ok(by_id)
}

/// The box of one track at a finite parameter `t`: the nearest key's if it is
/// within `tol` of `t` (the earlier key on a tie), else the interpolation
/// between the keys bracketing `t`, else (outside the key range) `None`.
///
/// The nearest key, not the first within `tol`: keys closer together than
/// `tol` each keep their own box at their own time.
fn at(
    track: &[&TruthBox],
    t: f64,
    param: &impl Fn(&TruthBox) -> f64,
    tol: f64,
) -> Option<TruthBox> {
    // track[j - 1] < t ≤ track[j]
    let j = track.partition_point(|k| param(k) < t);
    let before = j.checked_sub(1).map(|i| (track[i], t - param(track[i])));
    let after = track.get(j).map(|k| (*k, param(k) - t));
    let nearest = match (before, after) {
        (Some(b), Some(a)) => Some(if a.1 < b.1 { a } else { b }),
        (b, a) => b.or(a),
    };
    if let Some((k, d)) = nearest {
        if d <= tol {
            return Some(k.clone());
        }
    }
    let ((a, _), (b, _)) = (before?, after?);
    let (ta, tb) = (param(a), param(b));
    let mut w = (t - ta) / (tb - ta);
    if !w.is_finite() {
        // keys more than f64::MAX apart: the same ratio on halves
        w = (t / 2.0 - ta / 2.0) / (tb / 2.0 - ta / 2.0);
    }
    Some(lerp_box(a, b, w))
}

/// Frame times within this many seconds of a key frame's time are that key
/// frame ([`interpolate_times`]; the nearest key when several are): times
/// computed in two places (a clock's ticks, a text file) differ in their last
/// bits.
pub const TIME_TOLERANCE: f64 = 1e-6;

/// Interpolates key-frame boxes to the given frames, by frame index.
///
/// Output boxes carry the target frame and an interpolated time.
///
/// # Errors
///
/// [`EvalError::NonFinite`] on a non-finite number in a key (naming the key's
/// index), [`EvalError::DuplicateBox`] on two keys of one object at one frame.
///
/// # Examples
///
/// ```
/// use cogrid_eval::interpolate::interpolate_frames;
/// use cogrid_eval::truth::TruthBox;
/// let key = |frame: u64, x: f64| TruthBox { frame, time: frame as f64 / 10.0, id: 1,
///     class: "car".into(), x, y: 0.0, heading: 0.0, length: 4.0, width: 2.0, moving: true };
/// let seq = interpolate_frames(&[key(0, 0.0), key(10, 5.0)], 0..=12).unwrap();
/// assert_eq!(seq.at(4)[0].x, 2.0);
/// assert!(seq.at(11).is_empty()); // no extrapolation
/// ```
pub fn interpolate_frames(
    keys: &[TruthBox],
    frames: impl IntoIterator<Item = u64>,
) -> Result<TruthSequence, EvalError> {
    let param = |b: &TruthBox| b.frame as f64;
    let tracks = tracks(keys, param)?;
    let mut out = Vec::new();
    for f in frames {
        for track in tracks.values() {
            if let Some(mut b) = at(track, f as f64, &param, 0.0) {
                b.frame = f;
                out.push(b);
            }
        }
    }
    TruthSequence::from_boxes(out)
}

/// Interpolates key-frame boxes to the given `(frame, time)` pairs, by time (s).
///
/// Output boxes carry the target frame and time. A frame time within
/// [`TIME_TOLERANCE`] of a key's time takes the key's box (so the last key
/// frame is not lost to rounding); of several keys within the tolerance, the
/// nearest (so keys closer together than the tolerance each keep their own
/// box at their own time). Beyond the first and last keys there is no
/// extrapolation.
///
/// # Errors
///
/// [`EvalError::NonFinite`] on a non-finite frame time or a non-finite number in
/// a key (naming the key's index, id and frame), [`EvalError::DuplicateBox`] on
/// two keys of one object at one time or frame.
///
/// # Examples
///
/// ```
/// use cogrid_eval::interpolate::interpolate_times;
/// use cogrid_eval::truth::TruthBox;
/// let key = |frame: u64, time: f64, x: f64| TruthBox { frame, time, id: 1,
///     class: "car".into(), x, y: 0.0, heading: 0.0, length: 4.0, width: 2.0, moving: true };
/// // 29 × 0.1 is 2.9000000000000004: the frame at 2.9 still gets the last key.
/// let keys = [key(0, 0.0, 0.0), key(29, 29.0 * 0.1, 29.0)];
/// let seq = interpolate_times(&keys, &[(10, 1.0), (29, 2.9), (30, 3.0)]).unwrap();
/// assert!((seq.at(10)[0].x - 10.0).abs() < 1e-9);
/// assert_eq!(seq.at(29)[0].x, 29.0);
/// assert!(seq.at(30).is_empty()); // no extrapolation
/// ```
pub fn interpolate_times(
    keys: &[TruthBox],
    frames: &[(u64, f64)],
) -> Result<TruthSequence, EvalError> {
    let param = |b: &TruthBox| b.time;
    let tracks = tracks(keys, param)?;
    let mut out = Vec::new();
    for &(f, t) in frames {
        crate::error::finite(t, || format!("time of frame {f}"))?;
        for track in tracks.values() {
            if let Some(mut b) = at(track, t, &param, TIME_TOLERANCE) {
                b.frame = f;
                b.time = t;
                out.push(b);
            }
        }
    }
    TruthSequence::from_boxes(out)
}
