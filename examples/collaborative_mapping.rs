//! The main job: simulate the default collaborative scenario (three vehicles
//! with roof LiDARs, one roadside LiDAR), run the whole pipeline on it, and
//! write pictures, grids and metrics.
//!
//! Run: `cargo run --release --example collaborative_mapping -- --help`.
//! With `--recording DIR` it runs on a recording folder instead (the layout
//! `cogrid-sim` writes, real data arranged the same way), scored against
//! `DIR/truth/` when there is one. The same code as the `cogrid` binary
//! (`cogrid run`, `cogrid simulate`), in [`cogrid::cli`].

use std::path::PathBuf;
use std::time::Instant;

use clap::Parser;
use cogrid::cli;
use cogrid::sim::Simulator;
use cogrid::{Pipeline, SimFrames, Truth, TruthBoxes};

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

fn main() -> std::process::ExitCode {
    match run(Args::parse()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprint!("{}", cli::report_error(&e));
            std::process::ExitCode::FAILURE
        }
    }
}

fn run(args: Args) -> Result<(), cli::CliError> {
    let config = cli::run::load_config(args.config.as_deref())?;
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
        cli::run::run_recording(dir, config, which, &args.out, true)?;
        return Ok(());
    }
    let scenario =
        cli::simulate::load_scenario(args.scenario.as_deref(), args.seed, args.duration)?;
    let sim = Simulator::new(&scenario)?;
    if let Some(dir) = &args.write_recording {
        cli::simulate::write(&sim, dir)?;
        // Deprecated copy kept for existing users: the truth files also in the
        // recording's top folder, as this flag always wrote them (`truth/` is
        // the place to read them; `cogrid simulate` writes only that).
        cogrid::sim::write_truth(&sim, dir)?;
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
