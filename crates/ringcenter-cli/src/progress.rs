//! Progress on long work (indicatif): drawn on stderr only when it is a terminal and the
//! command prints text, never on a pipe or under `--json`.

use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::time::Duration;

fn shown(json: bool) -> bool {
    !json && std::io::stderr().is_terminal()
}

/// A bar over `total` items, `what` naming them ("cycles", "PID runs").
pub fn bar(total: u64, what: &str, json: bool) -> ProgressBar {
    if !shown(json) {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(total);
    let template = format!("{{wide_bar}} {{pos}}/{{len}} {what}, {{elapsed}} elapsed, {{eta}} left");
    bar.set_style(ProgressStyle::with_template(&template).unwrap_or_else(|_| ProgressStyle::default_bar()));
    bar
}

/// A spinner with the elapsed time, for work without a count.
pub fn spinner(message: &str, json: bool) -> ProgressBar {
    if !shown(json) {
        return ProgressBar::hidden();
    }
    let s = ProgressBar::new_spinner();
    s.set_style(ProgressStyle::with_template("{spinner} {msg}, {elapsed}").unwrap_or_else(|_| ProgressStyle::default_spinner()));
    s.set_message(message.to_string());
    s.enable_steady_tick(Duration::from_millis(120));
    s
}
