//! Helpers shared by the umbrella's integration tests on the shared data folder.

use std::path::PathBuf;

/// The shared data folder: `$COGRID_SHARED_DATA` when set, else
/// `<project root>/../shared/data`.
pub fn data_root() -> PathBuf {
    std::env::var_os("COGRID_SHARED_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../shared/data")))
}

/// `<shared data>/<sub>`, or `None` (with a printed reason) when it is absent.
#[allow(dead_code)] // not every test binary uses it
pub fn data(sub: &str) -> Option<PathBuf> {
    let p = data_root().join(sub);
    if p.exists() {
        Some(p)
    } else {
        println!(
            "skipped: {} is absent (set COGRID_SHARED_DATA)",
            p.display()
        );
        None
    }
}

/// A scenario of `crates/sim/scenarios/` by file name.
#[allow(dead_code)] // not every test binary uses it
pub fn scenario(file: &str) -> cogrid::sim::Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("crates/sim/scenarios")
        .join(file);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    cogrid::sim::Scenario::from_toml_str(&text)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The default configuration with one filter mode and no pictures: what the
/// scenario tests run.
#[allow(dead_code)] // not every test binary uses it
pub fn quiet_config() -> cogrid::PipelineConfig {
    let mut config = cogrid::PipelineConfig {
        compare_filters: false,
        ..cogrid::PipelineConfig::default()
    };
    config.output.frames = vec![];
    config.output.contact_sheet_every = 0;
    config
}
