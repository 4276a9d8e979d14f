//! The workspace's declared `rust-version` is one that builds it: no locked dependency asks for
//! a newer Rust. (Our own code against that Rust is checked by building with it:
//! `cargo +1.88 check --workspace --all-targets`, README "Set up".)

use serde_json::Value;

/// `1.88` and `1.88.0` alike, as [major, minor, patch].
fn version(text: &str) -> [u64; 3] {
    let mut v = [0; 3];
    for (slot, part) in v.iter_mut().zip(text.split('.')) {
        *slot = part.parse().unwrap_or_else(|_| panic!("rust-version `{text}`"));
    }
    v
}

#[test]
fn no_locked_dependency_needs_a_newer_rust_than_the_workspace_declares() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    // Not offline: a build downloads only its own target's crates, and the lock also holds
    // other targets' (r-efi for UEFI), whose manifests cargo must fetch to list them.
    let out = std::process::Command::new(cargo).args(["metadata", "--format-version", "1", "--locked"]).current_dir(root).output().expect("cargo runs");
    assert!(out.status.success(), "cargo metadata: {}", String::from_utf8_lossy(&out.stderr));
    let meta: Value = serde_json::from_slice(&out.stdout).unwrap();
    let packages = meta["packages"].as_array().unwrap();
    let ours: Vec<&Value> = packages.iter().filter(|p| p["source"].is_null()).collect();
    let declared = ours[0]["rust_version"].as_str().expect("the workspace declares rust-version");
    assert!(ours.iter().all(|p| p["rust_version"] == declared), "every crate takes rust-version from the workspace");
    // Every package the lock resolves, for any target and feature: an upper bound on what a build needs.
    let (needed, by) = packages
        .iter()
        .filter_map(|p| Some((version(p["rust_version"].as_str()?), p["name"].as_str()?.to_string())))
        .max()
        .expect("dependencies state their rust-version");
    assert!(version(declared) >= needed, "{by} needs Rust {needed:?}, the workspace declares {declared}");
}
