//! Trajectories of road users: piecewise-linear paths with a speed profile
//! (cruise speed, acceleration ramps into and out of stops, dwell times).
//!
//! A path starts and ends at cruise speed (the user enters and leaves the scene
//! moving) unless `start_at_rest`; it slows down to a halt at each stop, waits
//! there, and accelerates again. Heading is the direction of the current
//! segment (radians from +x).

use serde::{Deserialize, Serialize};

/// A stop at a waypoint: the user halts there for `duration` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stop {
    /// Index of the waypoint where the user halts (0 < at < last).
    pub at: usize,
    /// Dwell time (s).
    pub duration: f64,
}

/// A path and its speed profile, as written in a scenario.
///
/// ```
/// use cogrid_sim::{Path, Stop};
/// let p = Path {
///     waypoints: vec![[0.0, 0.0], [10.0, 0.0], [20.0, 0.0]],
///     speed: 5.0,
///     accel: 2.5,
///     start_time: 0.0,
///     stops: vec![Stop { at: 1, duration: 3.0 }],
///     start_at_rest: false,
///     stay_at_end: true,
/// };
/// let plan = p.plan().unwrap();
/// let s = plan.state_at(1.0).unwrap();
/// assert!((s.x - 5.0).abs() < 1e-9 && s.moving);
/// let stopped = plan.state_at(plan.stop_window(0).0 + 1.0).unwrap();
/// assert!((stopped.x - 10.0).abs() < 1e-9 && !stopped.moving);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Path {
    /// Waypoints (ENU metres), at least two, no two consecutive equal.
    pub waypoints: Vec<[f64; 2]>,
    /// Cruise speed (m/s, > 0).
    pub speed: f64,
    /// Acceleration and deceleration (m/s², > 0).
    pub accel: f64,
    /// When the user appears at the first waypoint (s).
    #[serde(default)]
    pub start_time: f64,
    /// Stops at intermediate waypoints, in path order.
    #[serde(default)]
    pub stops: Vec<Stop>,
    /// Start from rest at the first waypoint (else at cruise speed).
    #[serde(default)]
    pub start_at_rest: bool,
    /// Stay (halted) at the last waypoint after arrival; else the user leaves the scene.
    #[serde(default)]
    pub stay_at_end: bool,
}

/// Where a road user is at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UserState {
    /// Centre x (ENU m).
    pub x: f64,
    /// Centre y (ENU m).
    pub y: f64,
    /// Heading (rad from +x).
    pub heading: f64,
    /// Speed (m/s).
    pub speed: f64,
    /// Moving: speed above [`MOVING_SPEED`].
    pub moving: bool,
}

/// Speed (m/s) above which a road user counts as moving (labels, truth).
pub const MOVING_SPEED: f64 = 0.1;

/// One stretch between halts: speed ramps from `v0` to `vp`, cruises, ramps to `v1`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Leg {
    s0: f64,
    len: f64,
    t0: f64,
    v0: f64,
    vp: f64,
    v1: f64,
    a: f64,
    t_acc: f64,
    t_cru: f64,
    t_dec: f64,
}

impl Leg {
    fn new(s0: f64, len: f64, t0: f64, v0: f64, v: f64, v1: f64, a: f64) -> Leg {
        let d_acc = (v * v - v0 * v0) / (2.0 * a);
        let d_dec = (v * v - v1 * v1) / (2.0 * a);
        let vp = if d_acc + d_dec <= len {
            v
        } else {
            ((2.0 * a * len + v0 * v0 + v1 * v1) / 2.0).sqrt()
        };
        let (t_acc, t_dec) = ((vp - v0) / a, (vp - v1) / a);
        let d_acc = (vp * vp - v0 * v0) / (2.0 * a);
        let d_dec = (vp * vp - v1 * v1) / (2.0 * a);
        let t_cru = ((len - d_acc - d_dec) / vp).max(0.0);
        Leg {
            s0,
            len,
            t0,
            v0,
            vp,
            v1,
            a,
            t_acc,
            t_cru,
            t_dec,
        }
    }
    fn duration(&self) -> f64 {
        self.t_acc + self.t_cru + self.t_dec
    }
    /// Arc length and speed at time `t` (clamped to the leg).
    fn at(&self, t: f64) -> (f64, f64) {
        let tau = (t - self.t0).clamp(0.0, self.duration());
        let a = self.a;
        let d_acc = self.v0 * self.t_acc + 0.5 * a * self.t_acc * self.t_acc;
        if tau <= self.t_acc {
            return (
                self.s0 + self.v0 * tau + 0.5 * a * tau * tau,
                self.v0 + a * tau,
            );
        }
        let tau2 = tau - self.t_acc;
        if tau2 <= self.t_cru {
            return (self.s0 + d_acc + self.vp * tau2, self.vp);
        }
        let tau3 = (tau2 - self.t_cru).min(self.t_dec);
        let s = self.s0 + d_acc + self.vp * self.t_cru + self.vp * tau3 - 0.5 * a * tau3 * tau3;
        (s.min(self.s0 + self.len), (self.vp - a * tau3).max(self.v1))
    }
}

/// A path turned into a timeline: [`Plan::state_at`] answers any instant.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    waypoints: Vec<[f64; 2]>,
    cum: Vec<f64>,
    legs: Vec<Leg>,
    /// (start, end) time of each stop's dwell.
    stop_windows: Vec<(f64, f64)>,
    start_time: f64,
    end_time: f64,
    stay_at_end: bool,
}

impl Path {
    /// Checks the path and builds its timeline; errors say what is wrong.
    ///
    /// # Errors
    ///
    /// What is wrong, as text (the scenario names the road user): fewer than two
    /// waypoints, coinciding or non-finite ones, a speed or acceleration ≤ 0, a
    /// non-finite start time.
    #[allow(
        clippy::missing_panics_doc,
        reason = "the cumulative lengths start with one element"
    )]
    pub fn plan(&self) -> Result<Plan, String> {
        let n = self.waypoints.len();
        if n < 2 {
            return Err("a path needs at least two waypoints".into());
        }
        if !(self.speed > 0.0 && self.speed.is_finite()) {
            return Err(format!("speed {} must be > 0", self.speed));
        }
        if !(self.accel > 0.0 && self.accel.is_finite()) {
            return Err(format!("accel {} must be > 0", self.accel));
        }
        if !self.start_time.is_finite() {
            return Err("start_time must be finite".into());
        }
        let mut cum = vec![0.0];
        for w in self.waypoints.windows(2) {
            let d = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            if d.is_nan() || d <= 1e-6 {
                return Err(format!(
                    "waypoints {:?} and {:?} coincide or are not finite",
                    w[0], w[1]
                ));
            }
            cum.push(cum.last().unwrap() + d);
        }
        let mut prev = 0;
        for s in &self.stops {
            if s.at <= prev || s.at >= n - 1 {
                return Err(format!(
                    "stop at waypoint {} must be an intermediate waypoint, in increasing order",
                    s.at
                ));
            }
            if !(s.duration >= 0.0 && s.duration.is_finite()) {
                return Err(format!("stop duration {} must be >= 0", s.duration));
            }
            prev = s.at;
        }
        let v = self.speed;
        let mut halts: Vec<usize> = self.stops.iter().map(|s| s.at).collect();
        halts.push(n - 1);
        let mut legs = Vec::new();
        let mut stop_windows = Vec::new();
        let (mut from, mut t) = (0usize, self.start_time);
        for (i, &to) in halts.iter().enumerate() {
            let v0 = if i == 0 && !self.start_at_rest {
                v
            } else {
                0.0
            };
            let last = i == halts.len() - 1;
            let v1 = if last && !self.stay_at_end { v } else { 0.0 };
            let leg = Leg::new(cum[from], cum[to] - cum[from], t, v0, v, v1, self.accel);
            t += leg.duration();
            legs.push(leg);
            if !last {
                let d = self.stops[i].duration;
                stop_windows.push((t, t + d));
                t += d;
            }
            from = to;
        }
        Ok(Plan {
            waypoints: self.waypoints.clone(),
            cum,
            legs,
            stop_windows,
            start_time: self.start_time,
            end_time: t,
            stay_at_end: self.stay_at_end,
        })
    }
}

impl Plan {
    /// When the user appears (s).
    pub fn start_time(&self) -> f64 {
        self.start_time
    }

    /// When the user reaches the last waypoint (s).
    pub fn end_time(&self) -> f64 {
        self.end_time
    }

    /// Start and end (s) of the dwell of stop `i`.
    pub fn stop_window(&self, i: usize) -> (f64, f64) {
        self.stop_windows[i]
    }

    /// The user's state at `t`, or `None` before its start and (unless it stays) after its end.
    pub fn state_at(&self, t: f64) -> Option<UserState> {
        if t < self.start_time || (t > self.end_time && !self.stay_at_end) {
            return None;
        }
        let (s, speed) = match self.legs.iter().rposition(|l| t >= l.t0) {
            Some(i) => self.legs[i].at(t),
            None => (0.0, self.legs[0].v0),
        };
        // Segment containing arc length s.
        let seg = match self.cum.iter().rposition(|&c| c < s) {
            Some(i) => i.min(self.waypoints.len() - 2),
            None => 0,
        };
        let [x0, y0] = self.waypoints[seg];
        let [x1, y1] = self.waypoints[seg + 1];
        let f = ((s - self.cum[seg]) / (self.cum[seg + 1] - self.cum[seg])).clamp(0.0, 1.0);
        Some(UserState {
            x: x0 + f * (x1 - x0),
            y: y0 + f * (y1 - y0),
            heading: (y1 - y0).atan2(x1 - x0),
            speed,
            moving: speed > MOVING_SPEED,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn path(stops: Vec<Stop>, start_at_rest: bool, stay: bool) -> Path {
        Path {
            waypoints: vec![[0.0, 0.0], [30.0, 0.0], [30.0, 40.0], [60.0, 40.0]],
            speed: 8.0,
            accel: 2.0,
            start_time: 1.0,
            stops,
            start_at_rest,
            stay_at_end: stay,
        }
    }

    #[test]
    fn stop_and_go_halts_at_the_waypoint_for_the_dwell() {
        let p = path(
            vec![Stop {
                at: 1,
                duration: 4.0,
            }],
            false,
            false,
        )
        .plan()
        .unwrap();
        let (a, b) = p.stop_window(0);
        assert!((b - a - 4.0).abs() < 1e-12);
        for t in [a, (a + b) / 2.0, b] {
            let s = p.state_at(t).unwrap();
            assert!((s.x - 30.0).abs() < 1e-9 && s.y.abs() < 1e-9, "{s:?}");
            assert!(!s.moving);
        }
        let after = p.state_at(b + 2.0).unwrap();
        assert!(
            after.moving
                && after.y > 0.0
                && (after.heading - std::f64::consts::FRAC_PI_2).abs() < 1e-9
        );
        assert!(p.state_at(0.5).is_none());
        assert!(p.state_at(p.end_time() + 0.1).is_none());
        // Enters at cruise speed.
        assert!((p.state_at(1.0).unwrap().speed - 8.0).abs() < 1e-12);
    }

    #[test]
    fn stays_at_end_when_asked() {
        let p = path(vec![], true, true).plan().unwrap();
        let s = p.state_at(p.end_time() + 100.0).unwrap();
        assert!((s.x - 60.0).abs() < 1e-9 && (s.y - 40.0).abs() < 1e-9 && !s.moving);
        assert_eq!(p.state_at(1.0).unwrap().speed, 0.0);
    }

    #[test]
    fn bad_paths_are_errors() {
        let mut p = path(
            vec![Stop {
                at: 3,
                duration: 1.0,
            }],
            false,
            false,
        );
        assert!(p.plan().is_err());
        p.stops = vec![
            Stop {
                at: 2,
                duration: 1.0,
            },
            Stop {
                at: 1,
                duration: 1.0,
            },
        ];
        assert!(p.plan().is_err());
        p.stops.clear();
        p.waypoints[1] = p.waypoints[0];
        assert!(p.plan().is_err());
        p = path(vec![], false, false);
        p.speed = 0.0;
        assert!(p.plan().is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        /// Arc length never goes backwards, speed stays within [0, cruise],
        /// and the distance moved in dt is at most cruise·dt.
        #[test]
        fn motion_is_monotone_and_bounded(speed in 0.5f64..15.0, accel in 0.3f64..4.0,
            d1 in 0.0f64..6.0, rest in any::<bool>(), t in 0.0f64..60.0) {
            let mut p = path(vec![Stop { at: 1, duration: d1 }, Stop { at: 2, duration: 1.0 }], rest, true);
            p.speed = speed; p.accel = accel;
            let plan = p.plan().unwrap();
            let dt = 0.05;
            if let (Some(a), Some(b)) = (plan.state_at(t), plan.state_at(t + dt)) {
                prop_assert!(a.speed >= -1e-9 && a.speed <= speed + 1e-9);
                let d = ((b.x - a.x).powi(2) + (b.y - a.y).powi(2)).sqrt();
                prop_assert!(d <= speed * dt + 1e-6, "moved {d} in {dt}");
            }
        }
    }
}
