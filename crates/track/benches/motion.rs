//! Speed of the Kalman filters and RTS smoothers over a 500-step track.
use cogrid_track::motion::{filter, smooth, ConstantTurn, ConstantVelocity, Measurement, Step};
use criterion::{black_box, criterion_group, criterion_main, Criterion};

/// A 500-step turning track at 10 Hz, every fifth step a gap.
fn steps() -> Vec<Step> {
    let r = [[0.04, 0.0], [0.0, 0.04]];
    (0..500)
        .map(|k| {
            let t = k as f64 * 0.1;
            let (s, c) = (0.1 * t).sin_cos();
            if k % 5 == 4 {
                Step::Predict(t)
            } else {
                Step::Measured(Measurement {
                    time: t,
                    position: [50.0 * s, 50.0 * (1.0 - c)],
                    cov: r,
                })
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let st = steps();
    let cv = ConstantVelocity { accel_sigma: 1.0 };
    let ct = ConstantTurn {
        accel_sigma: 1.0,
        yaw_accel_sigma: 0.5,
    };
    c.bench_function("cv_filter_500", |b| {
        b.iter(|| filter(&cv, black_box(&st), [5.0, 0.0], 5.0).unwrap())
    });
    c.bench_function("cv_smooth_500", |b| {
        b.iter(|| smooth(&cv, black_box(&st), [5.0, 0.0], 5.0).unwrap())
    });
    c.bench_function("ct_smooth_500", |b| {
        b.iter(|| smooth(&ct, black_box(&st), [5.0, 0.0], 5.0).unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
