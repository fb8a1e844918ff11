//! The whole pipeline on the default scenario (500 frames, 4 sources),
//! simulation excluded: every frame is simulated once into memory
//! ([`MemoryFrames`]), then each iteration runs observe → accumulate → final
//! grids → objects → scores → pictures, with scoring against the truth.
//!
//! `off_only`: the configured filter mode only (`compare_filters = false`,
//! mode off: what a user runs to make ground truth); `three_modes`: the
//! default configuration (off, forward, forward + backward side by side, as
//! the README's first command). Both stream pass 1 to disk (the default);
//! `off_only_in_memory` is `off_only` with `stream_to_disk = false`, for the
//! cost of streaming. Throughput is in frames. The per-pass times of the last
//! iteration are printed.
//!
//! `cargo bench --bench pipeline` (about 10 minutes); `COGRID_BENCH_SECONDS=10`
//! benches the first 10 s only; `-- off_only` runs one variant.

use std::time::{Duration, Instant};

use cogrid::sim::{Scenario, Simulator};
use cogrid::{FrameSource, MemoryFrames, Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};

fn pipeline(c: &mut Criterion) {
    let mut scenario = Scenario::default();
    if let Some(s) = std::env::var("COGRID_BENCH_SECONDS")
        .ok()
        .and_then(|v| v.parse::<f64>().ok())
    {
        scenario.duration_s = s;
    }
    let sim = Simulator::new(&scenario).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let t = Instant::now();
    let frames = MemoryFrames::load(&SimFrames::new(&sim)).unwrap();
    eprintln!(
        "simulated {} frames, {} points, in {:.1} s (not measured below)",
        frames.frame_count(),
        frames.points(),
        t.elapsed().as_secs_f64()
    );
    let out = tempfile::tempdir().unwrap();
    let mut group = c.benchmark_group("pipeline_default_scenario");
    group.throughput(Throughput::Elements(frames.frame_count() as u64));
    group.sample_size(10);
    group.warm_up_time(Duration::from_secs(1));
    group.measurement_time(Duration::from_secs(30));
    for (name, compare, stream) in [
        ("off_only", false, true),
        ("off_only_in_memory", false, false),
        ("three_modes", true, true),
    ] {
        let config = PipelineConfig {
            compare_filters: compare,
            stream_to_disk: stream,
            ..PipelineConfig::default()
        };
        let p = Pipeline::new(config).unwrap().with_progress(false);
        let mut last = None;
        group.bench_function(name, |b| {
            b.iter(|| last = Some(p.run(&frames, Some(&truth), out.path()).unwrap()))
        });
        if let Some(r) = last {
            let t = r.times;
            eprintln!(
                "{name}: observe {:.2} s, accumulate {:.2} s, final {:.2} s, total {:.2} s ({:.1} frames/s)",
                t.observe_s,
                t.accumulate_s,
                t.final_s,
                t.total_s,
                r.frames as f64 / t.total_s
            );
        }
    }
    group.finish();
}

criterion_group!(benches, pipeline);
criterion_main!(benches);
