//! Ids for the dynamic objects of consecutive final grids: each frame's
//! objects are associated with the previous frame's tracks by the gated
//! Hungarian assignment of `cogrid-eval` (constant-velocity prediction);
//! an unmatched object starts a new track. The ids make the pseudo ground
//! truth usable for tracking metrics (CLEAR MOT, IDF1, HOTA).

use cogrid_eval::{assign, Gate, Object};

/// A dynamic object of one frame with its track id.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrackedObject {
    /// Frame index.
    pub frame: usize,
    /// Track id, stable while the object is associated frame to frame.
    pub id: u64,
    /// The object (centre, cells, extent; ENU m).
    pub object: Object,
}

#[derive(Debug, Clone, Copy)]
struct Track {
    id: u64,
    x: f64,
    y: f64,
    vx: f64,
    vy: f64,
}

/// Frame-to-frame association of objects.
///
/// ```
/// use cogrid::ObjectTracker;
/// use cogrid::eval::{Gate, Object};
/// use cogrid::grid::Extent;
/// let obj = |x: f64| Object { x, y: 0.0, cells: 10, extent: Extent { min_x: x, min_y: 0.0, max_x: x, max_y: 0.0 } };
/// let mut t = ObjectTracker::new(Gate::new(2.0));
/// let a = t.step(0, &[obj(0.0), obj(10.0)]).unwrap();
/// let b = t.step(1, &[obj(10.8), obj(0.9)]).unwrap();
/// assert_eq!((b[0].id, b[1].id), (a[1].id, a[0].id)); // matched by distance
/// let c = t.step(2, &[obj(30.0)]).unwrap();
/// assert!(c[0].id > a[1].id); // a new track
/// ```
pub struct ObjectTracker {
    gate: Gate,
    tracks: Vec<Track>,
    next_id: u64,
    last_frame: Option<usize>,
}

impl ObjectTracker {
    /// A tracker with association gate `gate` (on predicted positions).
    pub fn new(gate: Gate) -> Self {
        ObjectTracker {
            gate,
            tracks: Vec::new(),
            next_id: 0,
            last_frame: None,
        }
    }

    /// Associates frame `frame`'s objects with the tracks of the previous
    /// step (tracks not seen in the previous step end) and returns them with
    /// their ids, in the order given. A skipped frame number ends every track.
    ///
    /// # Errors
    ///
    /// As [`cogrid_eval::assign`]:
    /// [`EvalError::NonFinite`](cogrid_eval::EvalError::NonFinite) on a
    /// non-finite object centre,
    /// [`EvalError::InvalidParameter`](cogrid_eval::EvalError::InvalidParameter)
    /// on a bad gate.
    pub fn step(
        &mut self,
        frame: usize,
        objects: &[Object],
    ) -> Result<Vec<TrackedObject>, cogrid_eval::EvalError> {
        if self.last_frame.is_some_and(|f| frame != f + 1) {
            self.tracks.clear();
        }
        self.last_frame = Some(frame);
        let predicted: Vec<[f64; 2]> = self
            .tracks
            .iter()
            .map(|t| [t.x + t.vx, t.y + t.vy])
            .collect();
        let centres: Vec<[f64; 2]> = objects.iter().map(|o| [o.x, o.y]).collect();
        let a = assign(&predicted, &centres, self.gate)?;
        let mut matched: Vec<Option<usize>> = vec![None; objects.len()];
        for m in &a.matches {
            matched[m.detection] = Some(m.truth);
        }
        let mut tracks = Vec::with_capacity(objects.len());
        let mut out = Vec::with_capacity(objects.len());
        for (o, m) in objects.iter().zip(matched) {
            let t = match m {
                Some(i) => {
                    let p = self.tracks[i];
                    Track {
                        id: p.id,
                        x: o.x,
                        y: o.y,
                        vx: o.x - p.x,
                        vy: o.y - p.y,
                    }
                }
                None => {
                    self.next_id += 1;
                    Track {
                        id: self.next_id,
                        x: o.x,
                        y: o.y,
                        vx: 0.0,
                        vy: 0.0,
                    }
                }
            };
            tracks.push(t);
            out.push(TrackedObject {
                frame,
                id: t.id,
                object: *o,
            });
        }
        self.tracks = tracks;
        Ok(out)
    }
}
