//! `cogrid simulate [--scenario FILE] [--seed N] [--duration S] --out DIR`:
//! a simulated recording in the on-disk layout real data uses, with its
//! exact truth in `DIR/truth/`.

use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;
use cogrid_sim::{Scenario, Simulator, WriteSummary};

use super::CliError;

/// Arguments of `cogrid simulate`.
#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// Scenario description (TOML; `cogrid scenario default` prints one); the embedded default otherwise.
    #[arg(long)]
    pub scenario: Option<PathBuf>,
    /// Seed (same seed, same data); the scenario's own otherwise (2023 for the default).
    #[arg(long)]
    pub seed: Option<u64>,
    /// Duration (s); the default scenario lasts 50 s.
    #[arg(long)]
    pub duration: Option<f64>,
    /// Output folder: the recording, and its truth in `truth/`.
    #[arg(long)]
    pub out: PathBuf,
}

/// The scenario of `path`, or the default; then `seed` and `duration` applied.
///
/// # Errors
///
/// Errors name the file: [`CliError::File`] if it cannot be read;
/// [`CliError::Scenario`] if it does not parse or validate;
/// [`CliError::Input`] if `duration` is not a positive number of seconds.
///
/// # Examples
///
/// ```
/// let e = cogrid::cli::simulate::load_scenario(Some("no/such.toml".as_ref()), None, None).unwrap_err();
/// assert!(e.to_string().contains("no/such.toml"));
/// ```
pub fn load_scenario(
    path: Option<&Path>,
    seed: Option<u64>,
    duration: Option<f64>,
) -> Result<Scenario, CliError> {
    let mut scenario = match path {
        Some(p) => {
            let text = std::fs::read_to_string(p).map_err(|e| CliError::read(p, e))?;
            Scenario::from_toml_str(&text).map_err(|source| CliError::Scenario {
                path: p.to_path_buf(),
                source,
            })?
        }
        None => Scenario::default(),
    };
    if let Some(s) = seed {
        scenario.seed = s;
    }
    if let Some(d) = duration {
        if !(d.is_finite() && d > 0.0) {
            return Err(CliError::Input(format!(
                "--duration {d}: must be a positive number of seconds"
            )));
        }
        scenario.duration_s = d;
    }
    Ok(scenario)
}

/// Writes `sim` as a recording (and its truth) into `dir`; prints what it wrote.
///
/// # Errors
///
/// [`CliError::Sim`] if the recording or its truth cannot be written.
pub fn write(sim: &Simulator, dir: &Path) -> Result<WriteSummary, CliError> {
    let t = Instant::now();
    let s = cogrid_sim::write_recording(sim, dir)?;
    eprintln!(
        "recording written to {} in {:.1} s: {} frames, {} scans, {} points; truth in {}",
        dir.display(),
        t.elapsed().as_secs_f64(),
        s.frames,
        s.scans,
        s.points,
        dir.join("truth").display()
    );
    Ok(s)
}

/// Runs `cogrid simulate`.
///
/// # Errors
///
/// As [`load_scenario`]; [`CliError::Scenario`] (or [`CliError::Sim`] for
/// the default scenario) if the simulator rejects it; then as [`write()`].
pub fn simulate(args: &SimulateArgs) -> Result<WriteSummary, CliError> {
    let scenario = load_scenario(args.scenario.as_deref(), args.seed, args.duration)?;
    let sim = Simulator::new(&scenario).map_err(|source| match &args.scenario {
        Some(p) => CliError::Scenario {
            path: p.clone(),
            source,
        },
        None => CliError::Sim(source),
    })?;
    write(&sim, &args.out)
}
