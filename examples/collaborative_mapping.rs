//! The main job: simulate the default collaborative scenario (three vehicles
//! with roof LiDARs, one roadside LiDAR), run the whole pipeline on it, and
//! write pictures, grids and metrics.
//!
//! Run: `cargo run --release --example collaborative_mapping -- --help`

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use cogrid::sim::{Scenario, Simulator};
use cogrid::{Pipeline, PipelineConfig, SimFrames, Truth, TruthBoxes};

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
    let which = if args.exact_truth {
        TruthBoxes::Exact
    } else {
        TruthBoxes::Keyframes
    };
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
