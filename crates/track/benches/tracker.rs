//! Tracking + smoothing speed at 50 objects per frame: 100 frames of a
//! 100 m × 100 m final grid at 0.2 m (20 cars, 20 pedestrians, 10 cyclists
//! moving on a lattice of lanes), tracked frame by frame and smoothed at
//! the end. The figure to read is the median divided by 100 (per frame).

use cogrid_dst_core::FocalSet;
use cogrid_grid::{CategoricalGrid, GridGeometry};
use cogrid_track::{FrameInput, OrientedBox, TrackConfig, Tracker};
use criterion::{criterion_group, criterion_main, Criterion};

const FRAMES: usize = 100;
const RES: f64 = 0.2;

/// The objects of frame `k`: (box) for 50 road users on separate lanes.
fn objects(k: usize) -> Vec<OrientedBox> {
    let t = 0.1 * k as f64;
    let mut v = Vec::with_capacity(50);
    for i in 0..20 {
        // cars east- and westbound, 8–12 m/s
        let dir = if i % 2 == 0 { 1.0 } else { -1.0 };
        let speed = 8.0 + (i % 5) as f64;
        let x = 50.0 + dir * (-40.0 + speed * t) + (i / 2) as f64 * 0.5;
        v.push(OrientedBox::new(
            x,
            5.0 + i as f64 * 4.5,
            if dir > 0.0 { 0.0 } else { std::f64::consts::PI },
            4.5,
            1.8,
        ));
    }
    for i in 0..20 {
        // pedestrians northbound, 1.2–1.6 m/s
        let speed = 1.2 + 0.02 * i as f64;
        v.push(OrientedBox::new(
            3.0 + i as f64 * 4.7,
            10.0 + speed * t,
            1.57,
            0.5,
            0.5,
        ));
    }
    for i in 0..10 {
        // cyclists southbound, 5 m/s
        v.push(OrientedBox::new(
            5.5 + i as f64 * 9.0,
            90.0 - 5.0 * t,
            -1.57,
            1.8,
            0.6,
        ));
    }
    v
}

/// A free grid with the outlines of `boxes` as D cells.
fn grid_of(g: GridGeometry, boxes: &[OrientedBox]) -> CategoricalGrid {
    let mut grid = CategoricalGrid::filled(g, FocalSet::F);
    for b in boxes {
        let r = b.length.hypot(b.width) / 2.0 + RES;
        let lo = g.cell_of((b.x - r).max(0.0), (b.y - r).max(0.0));
        let hi = g.cell_of((b.x + r).min(99.9), (b.y + r).min(99.9));
        let (Some((c0, r0)), Some((c1, r1))) = (lo, hi) else {
            continue;
        };
        for row in r0..=r1 {
            for col in c0..=c1 {
                let (x, y) = g.cell_center(col, row);
                let [u, v] = b.to_local(x, y);
                let (du, dv) = (b.length / 2.0 - u.abs(), b.width / 2.0 - v.abs());
                if du >= -RES / 2.0 && dv >= -RES / 2.0 && (du <= RES / 2.0 || dv <= RES / 2.0) {
                    grid[(col, row)] = FocalSet::D;
                }
            }
        }
    }
    grid
}

fn bench(c: &mut Criterion) {
    let g = GridGeometry::new(0.0, 0.0, RES, 500, 500).unwrap();
    let grids: Vec<CategoricalGrid> = (0..FRAMES).map(|k| grid_of(g, &objects(k))).collect();
    let cfg = TrackConfig::default();
    let mut group = c.benchmark_group("tracker");
    group.sample_size(20);
    group.bench_function("track_and_smooth_100_frames_50_objects", |b| {
        b.iter(|| {
            let mut t = Tracker::new(&cfg).unwrap();
            for (k, grid) in grids.iter().enumerate() {
                t.step(&FrameInput {
                    frame: k,
                    time: 0.1 * k as f64,
                    grid,
                    evidence: &[],
                    known: &[],
                })
                .unwrap();
            }
            t.finish().unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
