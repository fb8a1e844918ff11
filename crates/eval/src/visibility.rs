//! Which truth objects the sources could see: returns per object and frame,
//! and the "observable" test of the observable-truth protocol (an object is
//! observable at frame t when some source got at least `min_returns` returns
//! on it within ±`window_s` of t). Truth that is not observable is scored
//! as "don't care", as nuScenes drops boxes without LiDAR points.

use std::collections::BTreeMap;

/// Returns per truth object (id) and frame: the largest count any one source got.
///
/// ```
/// use cogrid_eval::Visibility;
/// let mut v = Visibility::new(vec![0.0, 0.1, 0.2, 0.3, 1.5]);
/// v.add(1, 7, 12); // frame 1: 12 returns on object 7
/// assert!(v.observable(0, 7, 1, 0.15)); // frame 1 is 0.1 s away
/// assert!(!v.observable(3, 7, 1, 0.15)); // 0.2 s away
/// assert!(!v.observable(1, 7, 13, 0.0)); // too few returns
/// assert!(!v.observable(1, 8, 1, 1.0)); // never hit
/// ```
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Visibility {
    times: Vec<f64>,
    /// Per object id: (frame, returns) in increasing frame order.
    hits: BTreeMap<u64, Vec<(usize, u64)>>,
}

impl Visibility {
    /// An empty record over frames with these times (s, non-decreasing).
    pub fn new(times: Vec<f64>) -> Self {
        Visibility {
            times,
            hits: BTreeMap::new(),
        }
    }

    /// Records that one source got `returns` returns on object `id` at frame
    /// `frame` (frames in any order); a frame keeps its best source's count.
    pub fn add(&mut self, frame: usize, id: u64, returns: u64) {
        if returns == 0 {
            return;
        }
        let v = self.hits.entry(id).or_default();
        match v.binary_search_by_key(&frame, |e| e.0) {
            Ok(i) => v[i].1 = v[i].1.max(returns),
            Err(i) => v.insert(i, (frame, returns)),
        }
    }

    /// The best source's returns on object `id` at frame `frame`.
    pub fn returns(&self, frame: usize, id: u64) -> u64 {
        self.hits.get(&id).map_or(0, |v| {
            v.binary_search_by_key(&frame, |e| e.0)
                .map_or(0, |i| v[i].1)
        })
    }

    /// `true` if some frame within `window_s` seconds of `frame` has at least
    /// `min_returns` returns on `id`.
    pub fn observable(&self, frame: usize, id: u64, min_returns: u64, window_s: f64) -> bool {
        let (Some(v), Some(&t)) = (self.hits.get(&id), self.times.get(frame)) else {
            return false;
        };
        v.iter().any(|&(k, n)| {
            n >= min_returns.max(1)
                && self
                    .times
                    .get(k)
                    .is_some_and(|&tk| (tk - t).abs() <= window_s + 1e-9)
        })
    }

    /// Objects with at least one return somewhere.
    pub fn objects(&self) -> usize {
        self.hits.len()
    }
}
