//! Speed of the L-shape box fit (100 points, 1° steps) and of the BEV IoU.
use cogrid_track::boxfit::{fit_box, BoxFitParams, Criterion as Crit};
use cogrid_track::OrientedBox;
use criterion::{black_box, criterion_group, criterion_main, Criterion};

/// 100 points on an L (4.5 m and 1.8 m sides) at 0.4 rad, with a little jitter.
fn points() -> Vec<[f64; 2]> {
    let (s, c) = 0.4f64.sin_cos();
    (0..100)
        .map(|i| {
            let j = 0.02 * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
            if i < 70 {
                let t = 4.5 * i as f64 / 69.0;
                [t * c - j * s, t * s + j * c]
            } else {
                let t = 1.8 * (i - 70) as f64 / 29.0;
                [-t * s + j * c, t * c + j * s]
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let pts = points();
    for (name, crit) in [
        ("fit_box_100_closeness", Crit::Closeness),
        ("fit_box_100_area", Crit::Area),
        ("fit_box_100_variance", Crit::Variance),
    ] {
        let p = BoxFitParams {
            criterion: crit,
            ..BoxFitParams::default()
        };
        c.bench_function(name, |b| {
            b.iter(|| fit_box(black_box(&pts), 0.1, &p).unwrap())
        });
    }
    let a = OrientedBox::new(0.0, 0.0, 0.3, 4.5, 1.8);
    let o = OrientedBox::new(1.0, 0.5, 0.8, 4.0, 2.0);
    c.bench_function("iou", |b| b.iter(|| black_box(&a).iou(black_box(&o))));
}

criterion_group!(benches, bench);
criterion_main!(benches);
