//! The declared `rust-version` is honest: no locked dependency needs a newer
//! compiler. Reads `cargo metadata --locked --offline` (every package of
//! Cargo.lock with the `rust-version` its manifest declares) and compares
//! each with the workspace members' `rust-version`.

use std::process::Command;

/// `"1.90"` or `"1.88.0"` → `(1, 90, 0)`.
fn parse(v: &str) -> (u64, u64, u64) {
    let mut it = v.trim().split('.').map(|x| {
        x.parse::<u64>()
            .unwrap_or_else(|_| panic!("bad version {v:?}"))
    });
    let major = it.next().unwrap_or(0);
    let minor = it.next().unwrap_or(0);
    let patch = it.next().unwrap_or(0);
    (major, minor, patch)
}

#[test]
fn version_parsing_orders_versions() {
    assert!(parse("1.90") > parse("1.88.0"));
    assert_eq!(parse("1.90"), parse("1.90.0"));
    assert!(parse("1.100") > parse("1.99.9"));
}

#[test]
fn locked_dependencies_fit_the_declared_rust_version() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--locked", "--offline"])
        .arg("--manifest-path")
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml"))
        .output()
        .expect("cargo metadata runs");
    assert!(
        out.status.success(),
        "cargo metadata --locked --offline failed (is Cargo.lock up to date?): {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("metadata is JSON");
    let members: Vec<&str> = meta["workspace_members"]
        .as_array()
        .expect("workspace_members")
        .iter()
        .filter_map(|m| m.as_str())
        .collect();
    let packages = meta["packages"].as_array().expect("packages");
    let version_of = |p: &serde_json::Value| p["rust_version"].as_str().map(parse);
    let mut declared = None;
    for p in packages
        .iter()
        .filter(|p| members.contains(&p["id"].as_str().unwrap_or("")))
    {
        let v = version_of(p)
            .unwrap_or_else(|| panic!("member {} declares no rust-version", p["name"]));
        assert!(
            declared.is_none_or(|d| d == v),
            "members disagree on rust-version"
        );
        declared = Some(v);
    }
    let declared = declared.expect("at least one member");
    let too_new: Vec<String> = packages
        .iter()
        .filter(|p| !members.contains(&p["id"].as_str().unwrap_or("")))
        .filter_map(|p| {
            let v = version_of(p)?;
            (v > declared).then(|| {
                format!(
                    "{} {} needs {}",
                    p["name"].as_str().unwrap_or("?"),
                    p["version"].as_str().unwrap_or("?"),
                    p["rust_version"].as_str().unwrap_or("?")
                )
            })
        })
        .collect();
    assert!(
        too_new.is_empty(),
        "declared rust-version {declared:?} but: {}",
        too_new.join(", ")
    );
    // The check reads something: some dependency declares a rust-version.
    assert!(packages
        .iter()
        .filter(|p| !members.contains(&p["id"].as_str().unwrap_or("")))
        .any(|p| version_of(p).is_some()));
}
