//! Puts the software version into the build: the package version and, where the source is a git
//! checkout, the commit it was built from (`0.1.0 (git 8ff691b)`); just the package version
//! where git or the checkout is absent (a source tarball, a vendored copy).
//!
//! The script reruns only when HEAD or the branch it names moves. Cargo reruns a script on every
//! build if a watched path does not exist, so only paths that exist are watched.

use std::path::PathBuf;
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().ok()?;
    let text = String::from_utf8(out.stdout).ok()?.trim().to_string();
    (out.status.success() && !text.is_empty()).then_some(text)
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    let version = env!("CARGO_PKG_VERSION");
    let commit = git(&["rev-parse", "--short=12", "HEAD"]);
    if commit.is_some() {
        let mut watched = vec!["HEAD".to_string(), "packed-refs".to_string()];
        if let Some(branch) = git(&["symbolic-ref", "-q", "HEAD"]) {
            watched.push(branch);
        }
        for name in watched {
            // Relative paths are relative to the directory git ran in.
            if let Some(path) = git(&["rev-parse", "--git-path", &name]).map(|p| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(p)) {
                if path.exists() {
                    println!("cargo:rerun-if-changed={}", path.display());
                }
            }
        }
    }
    let full = match commit {
        Some(c) => format!("{version} (git {c})"),
        None => version.to_string(),
    };
    println!("cargo:rustc-env=RINGCENTER_SOFTWARE_VERSION={full}");
}
