//! The operator page end to end in real headless browsers (issue 15: "current Chromium and
//! Firefox"): one walk, `tests/page/scenario.mjs`, run by a thin driver per browser
//! (`chromium.mjs`: Playwright's core package driving Debian's `chromium`; `firefox.mjs`:
//! Puppeteer's core package driving Debian's `firefox-esr` over WebDriver BiDi). It starts
//! `ringcenter serve` on a loopback ephemeral port and walks the page through a cycle to `ok`,
//! an E-stop mid-push and its reset, and a lost connection; screenshots go to
//! `target/page-screenshots/<browser>/`.
//!
//! It needs node, the browser and `npm ci` in `tests/page/` (`.ci/run` provides them all).
//! Where one is missing the test says which and passes, unless `RINGCENTER_REQUIRE_BROWSER=1`
//! (as `.ci/run` sets): then a missing browser or package fails it.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The whole walk takes about 20 s; this bounds a hung browser or service.
const LIMIT: Duration = Duration::from_secs(150);

/// The walks take turns: two browsers and two services at once on a small machine would
/// squeeze the 1.5x service's pushes, which the E-stop has to land in.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

struct Browser {
    /// Its name in messages and its screenshots' folder.
    name: &'static str,
    /// The driver script in `tests/page/`.
    script: &'static str,
    /// The variable that names its executable, to the test and to the script.
    env: &'static str,
    /// Where Debian puts it, tried in order when `env` is not set.
    paths: &'static [&'static str],
    /// The Debian package that installs it.
    package: &'static str,
    /// The npm package the script drives it with.
    npm: &'static str,
}

const CHROMIUM: Browser = Browser {
    name: "chromium",
    script: "chromium.mjs",
    env: "CHROMIUM",
    paths: &["/usr/bin/chromium", "/usr/bin/chromium-browser"],
    package: "chromium",
    npm: "playwright-core",
};

const FIREFOX: Browser = Browser {
    name: "firefox",
    script: "firefox.mjs",
    env: "FIREFOX",
    paths: &["/usr/bin/firefox-esr", "/usr/bin/firefox"],
    package: "firefox-esr",
    npm: "puppeteer-core",
};

fn executable(b: &Browser) -> Option<PathBuf> {
    let given = std::env::var_os(b.env).map(PathBuf::from);
    given.into_iter().chain(b.paths.iter().map(PathBuf::from)).find(|p| p.is_file())
}

fn node_works() -> bool {
    Command::new("node").arg("--version").stdout(Stdio::null()).stderr(Stdio::null()).status().is_ok_and(|s| s.success())
}

/// Why the browser test cannot run here, if it cannot.
fn missing(b: &Browser, dir: &Path) -> Option<String> {
    if !node_works() {
        return Some("node is not installed (apt-get install nodejs npm)".into());
    }
    if executable(b).is_none() {
        return Some(format!("{} is not installed (apt-get install {}, or set {} to its path)", b.name, b.package, b.env));
    }
    if !dir.join("node_modules").join(b.npm).join("package.json").is_file() {
        return Some(format!("{} is not installed (npm ci --prefix {})", b.npm, dir.display()));
    }
    None
}

fn walk(b: &Browser) {
    let manifest = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = manifest.join("tests/page");
    if let Some(why) = missing(b, &dir) {
        let required = std::env::var("RINGCENTER_REQUIRE_BROWSER").is_ok_and(|v| v == "1");
        assert!(!required, "RINGCENTER_REQUIRE_BROWSER=1 but the {} browser test cannot run: {why}", b.name);
        eprintln!("SKIPPED the operator page's {} browser test: {why}", b.name);
        return;
    }
    // A walk that failed in another test must not stop this one: the lock guards no data.
    let _turn = ONE_AT_A_TIME.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    let shots = manifest.join("../../target/page-screenshots").join(b.name);
    let mut cmd = Command::new("node");
    cmd.arg(dir.join(b.script)).current_dir(&dir).env("RINGCENTER_BIN", env!("CARGO_BIN_EXE_ringcenter")).env("SCREENSHOTS", &shots);
    if let Some(exe) = executable(b) {
        cmd.env(b.env, exe);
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
            panic!("the {} browser test did not end within {LIMIT:?}", b.name);
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    assert!(status.success(), "the {} browser test failed ({status}); its output is above, its screenshots in {}", b.name, shots.display());
    eprintln!("{} browser test passed in {:.1} s; screenshots in {}", b.name, start.elapsed().as_secs_f64(), shots.display());
}

#[test]
fn the_operator_page_runs_a_cycle_an_estop_and_a_reconnection_in_chromium() {
    walk(&CHROMIUM);
}

#[test]
fn the_operator_page_runs_a_cycle_an_estop_and_a_reconnection_in_firefox() {
    walk(&FIREFOX);
}
