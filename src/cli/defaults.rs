//! `cogrid scenario default` and `cogrid config default`: the embedded
//! defaults as TOML, ready to edit and pass back with `--scenario` / `--config`.

use clap::Subcommand;

use super::CliError;

/// Which form to print.
#[derive(Debug, Clone, Copy, Subcommand)]
pub enum Which {
    /// The embedded default.
    Default,
}

/// The default scenario as TOML (what `cogrid scenario default` prints).
///
/// ```
/// let text = cogrid::cli::defaults::scenario_toml();
/// assert_eq!(cogrid::sim::Scenario::from_toml_str(&text).unwrap(), cogrid::sim::Scenario::default());
/// ```
pub fn scenario_toml() -> String {
    cogrid_sim::Scenario::default().to_toml_string()
}

/// The default configuration as TOML (what `cogrid config default` prints).
pub fn config_toml() -> String {
    crate::PipelineConfig::default().to_toml_string()
}

pub(super) fn print_scenario(_: Which) -> Result<(), CliError> {
    print!("{}", scenario_toml());
    Ok(())
}

pub(super) fn print_config(_: Which) -> Result<(), CliError> {
    print!("{}", config_toml());
    Ok(())
}
