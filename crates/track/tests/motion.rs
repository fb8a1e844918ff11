//! Kalman filters and RTS smoothers: exact tracks, variance, noise, errors.

use cogrid_track::motion::{
    filter, smooth, ConstantTurn, ConstantVelocity, Filter, Measurement, MotionError, MotionModel,
    State, Step,
};
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cov(var: f64) -> [[f64; 2]; 2] {
    [[var, 0.0], [0.0, var]]
}

fn meas(time: f64, position: [f64; 2], var: f64) -> Measurement {
    Measurement {
        time,
        position,
        cov: cov(var),
    }
}

/// Steps at `times`; `gap[i]` turns step i (never the first) into a gap.
fn steps(times: &[f64], gap: &[bool], pos: impl Fn(f64) -> [f64; 2], var: f64) -> Vec<Step> {
    times
        .iter()
        .enumerate()
        .map(|(i, &t)| {
            if i > 0 && gap[i] {
                Step::Predict(t)
            } else {
                Step::Measured(meas(t, pos(t), var))
            }
        })
        .collect()
}

fn times_from(dts: &[f64]) -> Vec<f64> {
    let mut t = 0.0;
    dts.iter()
        .map(|dt| {
            t += dt;
            t
        })
        .collect()
}

/// Time span (s) without a measurement that touches step `k`: for a gap, the
/// time between the measurements around it (or to the last step); for a
/// measurement, the wider of its two neighbouring intervals.
fn gap_span(times: &[f64], gap: &[bool], k: usize) -> f64 {
    let n = times.len();
    let measured = |j: usize| j == 0 || !gap[j];
    let prev = |k: usize| (0..=k).rev().find(|&j| measured(j)).unwrap_or(0);
    let next = |k: usize| (k..n).find(|&j| measured(j)).unwrap_or(n - 1);
    if !measured(k) {
        times[next(k)] - times[prev(k)]
    } else {
        let l = if k > 0 {
            times[k] - times[prev(k - 1)]
        } else {
            0.0
        };
        let r = if k + 1 < n {
            times[next(k + 1)] - times[k]
        } else {
            0.0
        };
        l.max(r)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Exact in the limit: a noiseless straight track has zero residuals and
    /// zero process noise, so it is the smoother's MAP path for any Q; the only
    /// pull away from it is the prior on the initial velocity, traded against
    /// the velocity information of the measurements. With σ_v = 1e3 m/s
    /// (information 1e-6), measurements of σ = 1e-4 m and σ_a = 0.01 (process
    /// position noise ≤ 3e-11 m² at the shortest step 0.01 s, below R), the
    /// relative weight of the prior is ≤ 1e-9: a bias ≤ 3e-8 m/s, far below the
    /// 1e-6 m / 1e-5 m/s checked. (With σ_a = 0.5 the process noise, not R,
    /// bounds the velocity information of a 0.01 s step, and the bias reaches
    /// ~3e-5 m/s on two-step tracks: still exact in the limit, not at 1e-5.)
    #[test]
    fn cv_smoother_is_exact_on_a_straight_track(
        x0 in -100.0..100.0f64, y0 in -100.0..100.0f64, vx in -20.0..20.0f64, vy in -20.0..20.0f64,
        steps_in in prop::collection::vec((0.01..1.0f64, prop::bool::weighted(0.3)), 2..200),
    ) {
        let (dts, mut gap): (Vec<f64>, Vec<bool>) = steps_in.into_iter().unzip();
        // The last step is measured too: two measurements fix the velocity.
        *gap.last_mut().unwrap() = false;
        let times = times_from(&dts);
        let pos = |t: f64| [x0 + vx * t, y0 + vy * t];
        let st = steps(&times, &gap, pos, 1e-8);
        let out = smooth(&ConstantVelocity { accel_sigma: 0.01 }, &st, [0.0, 0.0], 1e3).unwrap();
        prop_assert_eq!(out.len(), st.len());
        for (s, &t) in out.iter().zip(&times) {
            let p = pos(t);
            prop_assert_eq!(s.time, t);
            prop_assert!((s.position[0] - p[0]).abs() < 1e-6 && (s.position[1] - p[1]).abs() < 1e-6, "{:?} vs {:?}", s.position, p);
            prop_assert!((s.velocity[0] - vx).abs() < 1e-5 && (s.velocity[1] - vy).abs() < 1e-5, "{:?}", s.velocity);
            prop_assert_eq!(s.yaw_rate, 0.0);
        }
    }

    /// A noiseless circle: the extended smoother is not iterated; it keeps the
    /// linearisation error of the forward pass, which starts straight (ω = 0)
    /// and may open with gaps. So the bounds depend on where the step lies:
    /// - at a measurement (σ = 1e-4 m) the position is within 1 mm;
    /// - inside a gap of span T the position is within 0.1·a·T² + 1 mm, where
    ///   a = v·|ω| is the lateral acceleration: better than the chord between
    ///   the measurements around the gap, which sags by a·T²/8;
    /// - the velocity is within 0.04 m/s + 0.25·a·T (T: the longest span
    ///   without a measurement touching the step), the turn rate within 0.05 rad/s.
    ///
    /// Measured (a sweep of 3 × 100,000 random circles, 10 Hz, 1–15 m/s, up to
    /// 0.5 rad/s, 20–120 steps, a fifth or two fifths of the steps gaps): 1.5e-4 m
    /// at measurements, 0.049·a·T² in gaps; velocity 0.018 m/s away from gaps and
    /// 0.02 + 0.13·a·T near them; turn rate 0.033 rad/s. (A single 5 cm bound
    /// held for 99.8 % of the circles, but not for a car at 15 m/s turning
    /// at 0.45 rad/s across a gap at its first steps.)
    #[test]
    fn ct_smoother_follows_a_circle(
        cx in -50.0..50.0f64, cy in -50.0..50.0f64, speed in 1.0..15.0f64, omega in -0.5..0.5f64,
        psi0 in -3.0..3.0f64, n in 20usize..120, gaps in prop::collection::vec(prop::bool::weighted(0.2), 120),
    ) {
        let times: Vec<f64> = (0..n).map(|k| 0.1 * k as f64).collect();
        let state = |t: f64| {
            let psi = psi0 + omega * t;
            // Integrate exactly: position = start + ∫ v (cos ψ, sin ψ).
            let (p, v) = if omega.abs() < 1e-9 {
                ([cx + speed * t * psi0.cos(), cy + speed * t * psi0.sin()], [speed * psi.cos(), speed * psi.sin()])
            } else {
                let r = speed / omega;
                ([cx + r * (psi.sin() - psi0.sin()), cy - r * (psi.cos() - psi0.cos())], [speed * psi.cos(), speed * psi.sin()])
            };
            (p, v)
        };
        let st = steps(&times, &gaps, |t| state(t).0, 1e-8);
        let model = ConstantTurn { accel_sigma: 0.1, yaw_accel_sigma: 0.05 };
        let out = smooth(&model, &st, state(0.0).1, 1.0).unwrap();
        let a = speed * omega.abs();
        for (k, (s, &t)) in out.iter().zip(&times).enumerate() {
            let (p, v) = state(t);
            let span = gap_span(&times, &gaps[..n], k);
            let in_gap = k > 0 && gaps[k];
            let ep = (s.position[0] - p[0]).hypot(s.position[1] - p[1]);
            let ev = (s.velocity[0] - v[0]).hypot(s.velocity[1] - v[1]);
            let tol_p = if in_gap { 0.1 * a * span * span + 1e-3 } else { 1e-3 };
            prop_assert!(ep < tol_p, "step {}: position off by {} m (bound {}, span {} s)", k, ep, tol_p, span);
            let tol_v = 0.04 + 0.25 * a * span;
            prop_assert!(ev < tol_v, "step {}: velocity off by {} m/s (bound {})", k, ev, tol_v);
            prop_assert!((s.yaw_rate - omega).abs() < 0.05, "step {}: turn rate {} vs {}", k, s.yaw_rate, omega);
        }
    }

    #[test]
    fn smoothing_never_increases_position_variance(
        seed in 0u64..1000, n in 2usize..80, turn in prop::bool::ANY,
        gaps in prop::collection::vec(prop::bool::weighted(0.3), 80),
    ) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let dts: Vec<f64> = (0..n).map(|_| rng.gen_range(0.05..0.5)).collect();
        let times = times_from(&dts);
        let noise: Vec<[f64; 2]> = (0..n).map(|_| [gauss(&mut rng) * 0.3, gauss(&mut rng) * 0.3]).collect();
        let st = steps(&times, &gaps, |t| {
            let i = times.iter().position(|&u| u == t).unwrap();
            [3.0 * t + noise[i][0], (0.3 * t).sin() * 5.0 + noise[i][1]]
        }, 0.09);
        let check = |f: Vec<State>, s: Vec<State>| -> Result<(), TestCaseError> {
            for (a, b) in f.iter().zip(&s) {
                let (tf, ts) = (a.cov_position[0][0] + a.cov_position[1][1], b.cov_position[0][0] + b.cov_position[1][1]);
                prop_assert!(ts <= tf + 1e-12, "smoothed {} > filtered {}", ts, tf);
                prop_assert!(b.cov_position[0][0] >= 0.0 && b.cov_position[1][1] >= 0.0);
            }
            Ok(())
        };
        if turn {
            let m = ConstantTurn { accel_sigma: 1.0, yaw_accel_sigma: 0.3 };
            check(filter(&m, &st, [3.0, 0.0], 2.0).unwrap(), smooth(&m, &st, [3.0, 0.0], 2.0).unwrap())?;
        } else {
            let m = ConstantVelocity { accel_sigma: 1.0 };
            check(filter(&m, &st, [3.0, 0.0], 2.0).unwrap(), smooth(&m, &st, [3.0, 0.0], 2.0).unwrap())?;
        }
    }
}

/// Standard normal by Box–Muller.
fn gauss(rng: &mut ChaCha8Rng) -> f64 {
    let (u, v): (f64, f64) = (rng.gen_range(f64::EPSILON..1.0), rng.gen());
    (-2.0 * u.ln()).sqrt() * (2.0 * std::f64::consts::PI * v).cos()
}

#[test]
fn smoothing_beats_filtering_and_raw_measurements() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let sigma = 0.5;
    let truth = |t: f64| [2.0 + 4.0 * t, -1.0 + 1.5 * t];
    let times: Vec<f64> = (0..200).map(|k| 0.1 * k as f64).collect();
    let st: Vec<Step> = times
        .iter()
        .map(|&t| {
            let p = truth(t);
            Step::Measured(meas(
                t,
                [
                    p[0] + sigma * gauss(&mut rng),
                    p[1] + sigma * gauss(&mut rng),
                ],
                sigma * sigma,
            ))
        })
        .collect();
    let rms = |pos: &mut dyn Iterator<Item = [f64; 2]>| {
        let e: Vec<f64> = pos
            .zip(&times)
            .map(|(p, &t)| (p[0] - truth(t)[0]).powi(2) + (p[1] - truth(t)[1]).powi(2))
            .collect();
        (e.iter().sum::<f64>() / e.len() as f64).sqrt()
    };
    let raw = rms(&mut st.iter().map(|s| match s {
        Step::Measured(m) => m.position,
        Step::Predict(_) => unreachable!(),
    }));
    for model_turn in [false, true] {
        let (f, s) = if model_turn {
            let m = ConstantTurn {
                accel_sigma: 0.3,
                yaw_accel_sigma: 0.1,
            };
            (
                filter(&m, &st, [0.0, 0.0], 10.0).unwrap(),
                smooth(&m, &st, [0.0, 0.0], 10.0).unwrap(),
            )
        } else {
            let m = ConstantVelocity { accel_sigma: 0.3 };
            (
                filter(&m, &st, [0.0, 0.0], 10.0).unwrap(),
                smooth(&m, &st, [0.0, 0.0], 10.0).unwrap(),
            )
        };
        let (ef, es) = (
            rms(&mut f.iter().map(|s| s.position)),
            rms(&mut s.iter().map(|s| s.position)),
        );
        eprintln!("turn {model_turn}: raw {raw:.3} m, filtered {ef:.3} m, smoothed {es:.3} m");
        assert!(
            es < ef && es < raw,
            "raw {raw}, filtered {ef}, smoothed {es}"
        );
    }
}

#[test]
fn errors() {
    let cv = ConstantVelocity { accel_sigma: 1.0 };
    let ok = Step::Measured(meas(0.0, [0.0, 0.0], 0.1));
    let nan = Step::Measured(meas(1.0, [f64::NAN, 0.0], 0.1));
    assert!(matches!(
        smooth(&cv, &[ok, nan], [0.0; 2], 1.0),
        Err(MotionError::NonFinite { .. })
    ));
    assert!(matches!(
        smooth(&cv, &[ok, Step::Predict(f64::INFINITY)], [0.0; 2], 1.0),
        Err(MotionError::NonFinite { .. })
    ));
    let back = Step::Measured(meas(-1.0, [0.0, 0.0], 0.1));
    assert!(matches!(
        smooth(&cv, &[ok, back], [0.0; 2], 1.0),
        Err(MotionError::TimeNotIncreasing {
            previous: 0.0,
            next: -1.0
        })
    ));
    assert!(matches!(
        filter(&cv, &[], [0.0; 2], 1.0),
        Err(MotionError::NoMeasurement)
    ));
    assert!(matches!(
        smooth(&cv, &[Step::Predict(0.0), ok], [0.0; 2], 1.0),
        Err(MotionError::NoMeasurement)
    ));
    let bad_cov = Step::Measured(Measurement {
        time: 0.0,
        position: [0.0; 2],
        cov: [[1.0, 2.0], [2.0, 1.0]],
    });
    assert!(matches!(
        smooth(&cv, &[bad_cov], [0.0; 2], 1.0),
        Err(MotionError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        smooth(&cv, &[ok], [0.0; 2], 0.0),
        Err(MotionError::NotPositiveDefinite { .. })
    ));
    assert!(matches!(
        smooth(&cv, &[ok], [f64::NAN, 0.0], 1.0),
        Err(MotionError::NonFinite { .. })
    ));
    // Equal times are allowed (two measurements of one instant).
    assert_eq!(smooth(&cv, &[ok, ok], [0.0; 2], 1.0).unwrap().len(), 2);

    let m0 = meas(1.0, [0.0, 0.0], 0.1);
    let mut f = Filter::new(cv, &m0, [1.0, 0.0], 1.0).unwrap();
    assert!(matches!(
        f.predict(0.5),
        Err(MotionError::TimeNotIncreasing { .. })
    ));
    assert!(matches!(
        f.update(&meas(2.0, [f64::NAN, 0.0], 0.1)),
        Err(MotionError::NonFinite { .. })
    ));
    assert_eq!(
        f.state().time,
        1.0,
        "a failed update leaves the filter unchanged"
    );
    assert!(Filter::new(cv, &meas(f64::NAN, [0.0; 2], 0.1), [0.0; 2], 1.0).is_err());
    assert_eq!(f.mahalanobis2(&meas(0.0, [0.0; 2], 0.1)), f64::INFINITY);
}

#[test]
fn online_filter() {
    for model_turn in [false, true] {
        let m0 = meas(0.0, [1.0, 2.0], 0.04);
        let run = |f: &mut dyn FnMut(&Measurement) -> f64| {
            for k in 1..=20 {
                let t = 0.1 * k as f64;
                f(&meas(t, [1.0 + 5.0 * t, 2.0], 0.04));
            }
        };
        let check = |s: State, p: State, d0: f64| {
            assert!(
                (s.velocity[0] - 5.0).abs() < 0.5 && s.velocity[1].abs() < 0.5,
                "{s:?}"
            );
            assert!(
                (p.position[0] - (s.position[0] + 0.5 * s.velocity[0])).abs() < 0.1,
                "{p:?}"
            );
            assert!(p.cov_position[0][0] > s.cov_position[0][0]);
            assert!(d0.abs() < 1e-18, "mahalanobis at the prediction: {d0}");
        };
        if model_turn {
            let mut f = Filter::new(
                ConstantTurn {
                    accel_sigma: 1.0,
                    yaw_accel_sigma: 0.5,
                },
                &m0,
                [4.0, 0.0],
                2.0,
            )
            .unwrap();
            assert_eq!(f.model().state_dim(), 5);
            run(&mut |m| {
                f.update(m).unwrap();
                0.0
            });
            let p = f.predicted_at(2.5);
            let d0 = f.mahalanobis2(&Measurement {
                time: 2.5,
                position: p.position,
                cov: cov(0.04),
            });
            assert!(f.mahalanobis2(&meas(2.5, [p.position[0] + 3.0, p.position[1]], 0.04)) > 4.0);
            check(f.state(), p, d0);
            assert_eq!(f.state().time, 2.0, "predicted_at leaves the filter");
        } else {
            let mut f =
                Filter::new(ConstantVelocity { accel_sigma: 1.0 }, &m0, [4.0, 0.0], 2.0).unwrap();
            run(&mut |m| {
                f.update(m).unwrap();
                0.0
            });
            let p = f.predicted_at(2.5);
            let d0 = f.mahalanobis2(&Measurement {
                time: 2.5,
                position: p.position,
                cov: cov(0.04),
            });
            check(f.state(), p, d0);
            f.predict(2.5).unwrap();
            assert_eq!(f.state(), p);
        }
    }
}

#[test]
fn ct_straight_line_limit() {
    // ω ≡ 0 must not divide by zero, and a straight track stays straight.
    let st: Vec<Step> = (0..50)
        .map(|k| Step::Measured(meas(0.1 * k as f64, [2.0 * 0.1 * k as f64, 0.0], 1e-6)))
        .collect();
    let out = smooth(
        &ConstantTurn {
            accel_sigma: 0.1,
            yaw_accel_sigma: 0.1,
        },
        &st,
        [2.0, 0.0],
        0.5,
    )
    .unwrap();
    for s in &out {
        assert!(s.position.iter().chain(&s.velocity).all(|v| v.is_finite()));
        assert!(
            (s.velocity[0] - 2.0).abs() < 1e-3 && s.yaw_rate.abs() < 1e-3,
            "{s:?}"
        );
    }
}
