//! The operator page end to end in a real headless Chromium (issue 15): `tests/page/page.mjs`
//! (Playwright's core package driving Debian's `chromium`) starts `ringcenter serve` on a
//! loopback ephemeral port and walks the page through a cycle to `ok`, an E-stop mid-push and
//! its reset, and a lost connection; screenshots go to `target/page-screenshots/`.
//!
//! It needs node, chromium and `npm install` in `tests/page/` (`.ci/run` provides all three).
//! Where one is missing the test says which and passes, unless `RINGCENTER_REQUIRE_BROWSER=1`
//! (as `.ci/run` sets): then a missing browser fails it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The whole walk takes about 30 s; this bounds a hung browser or service.
const LIMIT: Duration = Duration::from_secs(150);

fn chromium() -> Option<PathBuf> {
    let given = std::env::var_os("CHROMIUM").map(PathBuf::from);
    given.into_iter().chain(["/usr/bin/chromium", "/usr/bin/chromium-browser"].map(PathBuf::from)).find(|p| p.is_file())
}

fn node_works() -> bool {
    Command::new("node").arg("--version").stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok_and(|s| s.success())
}

/// Why the browser test cannot run here, if it cannot.
fn missing(dir: &Path) -> Option<String> {
    if !node_works() {
        return Some("node is not installed (apt-get install nodejs npm)".into());
    }
    if chromium().is_none() {
        return Some("chromium is not installed (apt-get install chromium, or set CHROMIUM to its path)".into());
    }
    if !dir.join("node_modules/playwright-core/package.json").is_file() {
        return Some(format!("playwright-core is not installed (npm install --prefix {})", dir.display()));
    }
    None
}

#[test]
fn the_operator_page_runs_a_cycle_an_estop_and_a_reconnection_in_chromium() {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = manifest.join("tests/page");
    if let Some(why) = missing(&dir) {
        let required = std::env::var("RINGCENTER_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        assert!(!required, "RINGCENTER_REQUIRE_BROWSER=1 but the browser test cannot run: {why}");
        eprintln!("SKIPPED the operator page's browser test: {why}");
        return;
    }
    let shots = manifest.join("../../target/page-screenshots");
    let mut cmd = Command::new("node");
    cmd.arg(dir.join("page.mjs")).current_dir(&dir).env("RINGCENTER_BIN", env!("CARGO_BIN_EXE_ringcenter")).env("SCREENSHOTS", &shots);
    if let Some(c) = chromium() {
        cmd.env("CHROMIUM", c);
    }
    let mut child = cmd.spawn().expect("node starts");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("waiting for node") {
            break s;
        }
        if start.elapsed() > LIMIT {
            let _ = child.kill();
            let _ = child.wait();
            panic!("the browser test did not end within {LIMIT:?}");
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(status.success(), "the browser test failed ({status}); its output is above, its screenshots in {}", shots.display());
    eprintln!("browser test passed in {:.1} s; screenshots in {}", start.elapsed().as_secs_f64(), shots.display());
}
