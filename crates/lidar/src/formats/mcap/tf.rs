//! `tf2_msgs/msg/TFMessage` (`/tf`, `/tf_static`) and the transform graph a
//! scan's pose is looked up in.
//!
//! Every transform is an edge `parent ← child` holding `T_parent_child` (child
//! frame → parent frame, metres). Static edges are fixed; dynamic edges are
//! time series, interpolated (translation linearly, rotation by slerp) and held
//! at their ends. A lookup walks the shortest chain of edges between two frames,
//! in either direction (inverting where it walks child-wards), so a NavSatFix
//! antenna pose and a `base_link → antenna` mount chain as well as the usual
//! `map → odom → base_link → sensor`.

use std::collections::{BTreeMap, HashMap, VecDeque};

use nalgebra::Isometry3;

use super::cdr::{Cdr, CdrError};
use super::read_header;
use crate::deskew::PoseTrack;
use crate::formats::poses::isometry_from_quaternion;

/// One transform of a message.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Transform {
    pub stamp_ns: i64,
    pub parent: String,
    pub child: String,
    pub pose: Isometry3<f64>,
}

/// Reads `geometry_msgs/Pose`-like translation + quaternion (x, y, z, w).
pub(crate) fn read_pose(r: &mut Cdr<'_>) -> Result<Isometry3<f64>, CdrError> {
    let t = r.f64s::<3>("translation")?;
    let at = r.offset();
    let [x, y, z, w] = r.f64s::<4>("rotation")?;
    isometry_from_quaternion([w, x, y, z], t).map_err(|e| CdrError {
        offset: at,
        what: e.to_string(),
    })
}

/// Parses a TFMessage.
pub(crate) fn parse(msg: &[u8]) -> Result<Vec<Transform>, CdrError> {
    let mut r = Cdr::new(msg)?;
    let n = r.count("transforms", 60)?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let h = read_header(&mut r)?;
        let child = r.string("child_frame_id")?;
        let pose = read_pose(&mut r)?;
        out.push(Transform {
            stamp_ns: h.stamp_ns,
            parent: strip(h.frame_id).to_string(),
            child: strip(child).to_string(),
            pose,
        });
    }
    Ok(out)
}

/// Frame names without a leading `/` (tf1 style).
pub(crate) fn strip(frame: &str) -> &str {
    frame.strip_prefix('/').unwrap_or(frame)
}

/// `(parent, child)` frame pair.
type FramePair = (String, String);

/// Samples of the edges, as read.
#[derive(Debug, Clone, Default)]
pub(crate) struct TfSamples {
    /// `(parent, child)` → fixed pose.
    pub statics: BTreeMap<FramePair, Isometry3<f64>>,
    /// `(parent, child)` → samples `(stamp_ns, pose)` in reading order.
    pub dynamics: BTreeMap<FramePair, Vec<(i64, Isometry3<f64>)>>,
}

impl TfSamples {
    pub(crate) fn add(&mut self, t: Transform, is_static: bool) {
        let key = (t.parent, t.child);
        if is_static {
            self.statics.insert(key, t.pose);
        } else {
            self.dynamics
                .entry(key)
                .or_default()
                .push((t.stamp_ns, t.pose));
        }
    }

    /// Adds the edges of `other` that `self` does not have (a frame pair
    /// already present keeps its own samples).
    pub(crate) fn merge_missing(&mut self, other: &TfSamples) {
        for (k, v) in &other.statics {
            if !self.statics.contains_key(k) && !self.dynamics.contains_key(k) {
                self.statics.insert(k.clone(), *v);
            }
        }
        for (k, v) in &other.dynamics {
            if !self.statics.contains_key(k) && !self.dynamics.contains_key(k) {
                self.dynamics.insert(k.clone(), v.clone());
            }
        }
    }
}

#[derive(Debug, Clone)]
enum EdgePose {
    Static(Isometry3<f64>),
    Dynamic {
        times_ns: Vec<i64>,
        track: PoseTrack,
    },
}

#[derive(Debug, Clone)]
struct Edge {
    parent: String,
    child: String,
    pose: EdgePose,
}

/// A transform graph with time-interpolated edges.
#[derive(Debug, Clone)]
pub(crate) struct TfGraph {
    edges: Vec<Edge>,
    adjacent: HashMap<String, Vec<usize>>,
    origin_ns: i64,
}

/// A chain from a frame to another: edge indices and whether each is walked
/// parent-wards (as stored) or inverted.
#[derive(Debug, Clone)]
pub(crate) struct Chain(Vec<(usize, bool)>);

impl TfGraph {
    /// Builds the graph; dynamic samples are sorted by time and repeats
    /// dropped. Returns the number of samples reordered or dropped per edge
    /// (for warnings).
    pub(crate) fn new(s: &TfSamples, origin_ns: i64) -> (TfGraph, Vec<String>) {
        let mut g = TfGraph {
            edges: Vec::new(),
            adjacent: HashMap::new(),
            origin_ns,
        };
        let mut notes = Vec::new();
        for ((p, c), pose) in &s.statics {
            g.push(p, c, EdgePose::Static(*pose));
        }
        for ((p, c), samples) in &s.dynamics {
            if s.statics.contains_key(&(p.clone(), c.clone())) {
                notes.push(format!(
                    "{p} → {c} is both static and dynamic; the static one is used"
                ));
                continue;
            }
            let mut v = samples.clone();
            let sorted = v.windows(2).all(|w| w[0].0 < w[1].0);
            if !sorted {
                v.sort_by_key(|x| x.0);
                let before = v.len();
                v.dedup_by_key(|x| x.0);
                notes.push(format!(
                    "{p} → {c}: samples out of time order or repeated; sorted, {} repeats dropped",
                    before - v.len()
                ));
            }
            let times: Vec<f64> = v.iter().map(|x| (x.0 - origin_ns) as f64 * 1e-9).collect();
            let track = PoseTrack::new(times, v.iter().map(|x| x.1).collect())
                .expect("sorted, deduplicated, non-empty");
            g.push(
                p,
                c,
                EdgePose::Dynamic {
                    times_ns: v.iter().map(|x| x.0).collect(),
                    track,
                },
            );
        }
        (g, notes)
    }

    fn push(&mut self, p: &str, c: &str, pose: EdgePose) {
        let i = self.edges.len();
        self.edges.push(Edge {
            parent: p.to_string(),
            child: c.to_string(),
            pose,
        });
        self.adjacent.entry(p.to_string()).or_default().push(i);
        self.adjacent.entry(c.to_string()).or_default().push(i);
    }

    /// The frames, sorted (for error messages).
    pub(crate) fn frames(&self) -> Vec<&str> {
        let mut v: Vec<&str> = self.adjacent.keys().map(|s| s.as_str()).collect();
        v.sort();
        v
    }

    /// The shortest chain from `from` to `to` (breadth first), if connected.
    pub(crate) fn chain(&self, from: &str, to: &str) -> Option<Chain> {
        let mut prev: HashMap<&str, (usize, bool, &str)> = HashMap::new();
        let mut queue = VecDeque::from([from]);
        let mut seen = std::collections::HashSet::from([from]);
        while let Some(f) = queue.pop_front() {
            if f == to {
                let mut steps = Vec::new();
                let mut cur = to;
                while cur != from {
                    let (e, up, back) = prev[cur];
                    steps.push((e, up));
                    cur = back;
                }
                steps.reverse();
                return Some(Chain(steps));
            }
            for &e in self.adjacent.get(f).into_iter().flatten() {
                let edge = &self.edges[e];
                // Walking from child to parent applies the edge as stored.
                let (next, up) = if edge.child == f {
                    (edge.parent.as_str(), true)
                } else {
                    (edge.child.as_str(), false)
                };
                if seen.insert(next) {
                    prev.insert(next, (e, up, f));
                    queue.push_back(next);
                }
            }
        }
        None
    }

    /// `T_to_from` at `stamp_ns` along `chain`, and the match residual: the
    /// largest time (s) from `stamp_ns` to the nearest sample of a dynamic edge
    /// of the chain (0 for a static chain).
    pub(crate) fn at(&self, chain: &Chain, stamp_ns: i64) -> (Isometry3<f64>, f64) {
        let t = (stamp_ns - self.origin_ns) as f64 * 1e-9;
        let mut pose = Isometry3::identity();
        let mut residual: f64 = 0.0;
        for &(e, up) in &chain.0 {
            let edge = &self.edges[e];
            let p = match &edge.pose {
                EdgePose::Static(p) => *p,
                EdgePose::Dynamic { times_ns, track } => {
                    let j = times_ns.partition_point(|&x| x < stamp_ns);
                    let near = [j.checked_sub(1), Some(j)]
                        .into_iter()
                        .flatten()
                        .filter_map(|i| times_ns.get(i))
                        .map(|&x| (x - stamp_ns).unsigned_abs())
                        .min()
                        .unwrap_or(0);
                    residual = residual.max(near as f64 * 1e-9);
                    track.at(t).0
                }
            };
            // T_to_from = T_k ⋯ T_1: each step's transform applies after the previous.
            pose = if up { p * pose } else { p.inverse() * pose };
        }
        (pose, residual)
    }

    /// The times (ns) of every dynamic sample along `chain`, sorted, unique.
    pub(crate) fn sample_times(&self, chain: &Chain) -> Vec<i64> {
        let mut v: Vec<i64> = chain
            .0
            .iter()
            .filter_map(|&(e, _)| match &self.edges[e].pose {
                EdgePose::Dynamic { times_ns, .. } => Some(times_ns.iter().copied()),
                EdgePose::Static(_) => None,
            })
            .flatten()
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Point3, Vector3};

    #[test]
    fn chains_invert_and_interpolate() {
        let mut s = TfSamples::default();
        let tr = |p: &str, c: &str, t: i64, iso| Transform {
            stamp_ns: t,
            parent: p.into(),
            child: c.into(),
            pose: iso,
        };
        // map → base_link drives +x at 10 m/s; base_link → velodyne 1.7 m up;
        // base_link → gps 0.5 m back.
        s.add(tr("map", "base_link", 0, Isometry3::identity()), false);
        s.add(
            tr(
                "map",
                "base_link",
                1_000_000_000,
                Isometry3::translation(10.0, 0.0, 0.0),
            ),
            false,
        );
        s.add(
            tr(
                "base_link",
                "velodyne",
                0,
                Isometry3::translation(0.0, 0.0, 1.7),
            ),
            true,
        );
        s.add(
            tr(
                "base_link",
                "gps",
                0,
                Isometry3::translation(-0.5, 0.0, 0.0),
            ),
            true,
        );
        let (g, notes) = TfGraph::new(&s, 0);
        assert!(notes.is_empty());
        let c = g.chain("velodyne", "map").unwrap();
        let (p, res) = g.at(&c, 250_000_000);
        assert!((p.translation.vector - Vector3::new(2.5, 0.0, 1.7)).norm() < 1e-12);
        assert!((res - 0.25).abs() < 1e-12);
        // gps → velodyne walks up to base_link, then down (inverted).
        let c = g.chain("velodyne", "gps").unwrap();
        let (p, res) = g.at(&c, 0);
        assert_eq!(res, 0.0);
        let q = p * Point3::origin();
        assert!(
            (q.coords - Vector3::new(0.5, 0.0, 1.7)).norm() < 1e-12,
            "{q}"
        );
        assert!(g.chain("velodyne", "nowhere").is_none());
    }
}
