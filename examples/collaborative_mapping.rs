//! The main job: simulate the default collaborative scenario (three vehicles
//! with roof LiDARs, one roadside LiDAR), run the whole pipeline on it, and
//! write pictures, grids and metrics.
//!
//! Run: `cargo run --release --example collaborative_mapping -- --help`.
//! With `--recording DIR` it runs on a recording folder instead (the layout
//! `cogrid-sim` writes, real data arranged the same way), scored against
//! `DIR/truth/` when there is one.

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use cogrid::sim::{Scenario, Simulator};
use cogrid::{
    FrameSource, Pipeline, PipelineConfig, RecordingFrames, SimFrames, Truth, TruthBoxes,
};

/// Collaborative evidential grid mapping on a simulated scenario.
#[derive(Parser)]
struct Args {
    /// Scenario seed (same seed, same data); the scenario's own otherwise (2023 for the default).
    #[arg(long)]
    seed: Option<u64>,
    /// Duration (s); the default scenario lasts 50 s.
    #[arg(long)]
    duration: Option<f64>,
    /// Output folder.
    #[arg(long, default_value = "out/collaborative_mapping")]
    out: PathBuf,
    /// Pipeline configuration (TOML); defaults otherwise.
    #[arg(long)]
    config: Option<PathBuf>,
    /// Scenario description (TOML); the embedded default otherwise.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Score against every frame's exact boxes instead of interpolated key frames.
    #[arg(long)]
    exact_truth: bool,
    /// Print the pipeline configuration (defaults or --config) and exit.
    #[arg(long)]
    print_config: bool,
    /// Also write the recording to this folder (the on-disk layout real data uses).
    #[arg(long)]
    write_recording: Option<PathBuf>,
    /// Run on this recording folder instead of simulating (scenario flags are ignored).
    #[arg(long, conflicts_with_all = ["write_recording", "scenario", "seed", "duration"])]
    recording: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args = Args::parse();
    let config = match &args.config {
        Some(p) => PipelineConfig::from_file(p)?,
        None => PipelineConfig::default(),
    };
    if args.print_config {
        print!("{}", config.to_toml_string());
        return Ok(());
    }
    let which = if args.exact_truth {
        TruthBoxes::Exact
    } else {
        TruthBoxes::Keyframes
    };
    if let Some(dir) = &args.recording {
        return run_recording(dir, config, which, &args.out);
    }
    let mut scenario = match &args.scenario {
        Some(p) => Scenario::from_toml_str(&std::fs::read_to_string(p)?)?,
        None => Scenario::default(),
    };
    if let Some(seed) = args.seed {
        scenario.seed = seed;
    }
    if let Some(d) = args.duration {
        scenario.duration_s = d;
    }
    let sim = Simulator::new(&scenario)?;
    if let Some(dir) = &args.write_recording {
        let t = Instant::now();
        let s = cogrid::sim::write_recording(&sim, dir)?;
        cogrid::sim::write_truth(&sim, dir)?;
        eprintln!(
            "recording written to {} in {:.1} s: {s:?}",
            dir.display(),
            t.elapsed().as_secs_f64()
        );
    }
    let truth = Truth::from_sim(&sim, which)?;
    eprintln!(
        "scenario: {} frames, {} sources, {} rays per frame (seed {})",
        sim.frame_count(),
        sim.sources().len(),
        sim.rays_per_frame(),
        scenario.seed
    );
    let t = Instant::now();
    let report = Pipeline::new(config)?.run(&SimFrames::new(&sim), Some(&truth), &args.out)?;
    println!("{}", report.table());
    println!(
        "simulation + pipeline: {:.1} s; outputs in {}",
        t.elapsed().as_secs_f64(),
        args.out.display()
    );
    Ok(())
}

/// The pipeline on a recording folder, scored against its `truth/` folder if any.
fn run_recording(
    dir: &std::path::Path,
    config: PipelineConfig,
    which: TruthBoxes,
    out: &std::path::Path,
) -> Result<(), Box<dyn std::error::Error>> {
    let t = Instant::now();
    let frames = RecordingFrames::open(dir, &config.frames)?;
    let truth_dir = dir.join("truth");
    let truth = if truth_dir.is_dir() {
        let times: Vec<(u64, f64)> = (0..frames.frame_count())
            .map(|k| (k as u64, frames.frame_time(k)))
            .collect();
        Some(Truth::from_dir(&truth_dir, &times, which)?)
    } else {
        eprintln!("{}: no truth folder, nothing is scored", dir.display());
        None
    };
    let report = Pipeline::new(config)?.run(&frames, truth.as_ref(), out)?;
    println!("{}", report.table());
    println!(
        "pipeline: {:.1} s; outputs in {}",
        t.elapsed().as_secs_f64(),
        out.display()
    );
    Ok(())
}
