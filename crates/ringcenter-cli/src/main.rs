//! `ringcenter`: the command line of the centering station and its digital twin.

mod cmd;
mod exit;
mod out;
mod probe_csv;
mod progress;
mod values;

use clap::{CommandFactory, FromArgMatches, Parser, Subcommand};
use exit::ErrorKind;

/// Counts the servo thread's allocations (the real-time executor's check that it makes none).
#[global_allocator]
static ALLOCATOR: ringcenter_station::rt::alloc_count::CountingAllocator = ringcenter_station::rt::alloc_count::CountingAllocator;

/// Automatic centering of bearing rings on a rotary table, and its digital twin.
#[derive(Parser)]
#[command(name = "ringcenter", version = ringcenter_runner::output::SOFTWARE_VERSION, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Centre a part on the simulated station: follow, measure, plan, push, adapt, until the
    /// validated offset is within tolerance (thesis ch. 3 to 6). The main job.
    Run(cmd::run::RunArgs),
    /// Run many seeded cycles per part in parallel and tabulate them (thesis Table 5.4).
    Batch(cmd::batch::BatchArgs),
    /// Exercise the simulated plant without the centering controller.
    #[command(subcommand)]
    Sim(cmd::sim::SimCommand),
    /// Fit a part's centre to recorded probe data with any estimator.
    Fit(cmd::fit::FitArgs),
    /// Roundness of one revolution per ISO 12181: LSC, MZC, MCC, MIC with RONt/p/v/q,
    /// harmonics, MMC, optional roller-tip runout removal (thesis ch. 6).
    Roundness(cmd::roundness::RoundnessArgs),
    /// Point a friction-afflicted axis (the PPR paper's ball-screw table) with PPR or PID.
    Pointing(cmd::pointing::PointingArgs),
    /// List the cycles a results store keeps (`run --db`, `batch --db`, `serve`).
    History(cmd::history::HistoryArgs),
    /// Print one recorded cycle; `--report` regenerates its HTML report from the record.
    Show(cmd::show::ShowArgs),
    /// Run a recorded simulated cycle again and check it reproduces exactly.
    Replay(cmd::replay::ReplayArgs),
    /// Export recorded cycles for quality systems: CSV, JSON (OPC UA result objects) or Q-DAS DFQ.
    Export(cmd::export::ExportArgs),
    /// Trends across recorded cycles against limits learnt from a baseline, and the alerts.
    Drift(cmd::drift::DriftArgs),
    /// Run the station service: cycles on the real-time executor, driven over HTTP and a
    /// WebSocket (docs/protocol.md).
    Serve(cmd::serve::ServeArgs),
    /// Measure the wake-up latency of a real-time loop, or the real-time executor's timing in a
    /// cycle (docs/realtime.md).
    Jitter(cmd::jitter::JitterArgs),
    /// Print the JSON Schema of a command's --json output.
    Schema(cmd::schema::SchemaArgs),
}

/// Every command's `--help` ends with the exit codes.
fn with_exit_codes(c: clap::Command) -> clap::Command {
    c.after_help(exit::HELP).mut_subcommands(with_exit_codes)
}

/// The path of a subcommand nested under another (`push` -> `sim push`), for the hint when it
/// is given at the top level.
fn nested_path(name: &str) -> Option<String> {
    Cli::command().get_subcommands().find_map(|parent| parent.find_subcommand(name).map(|_| format!("{} {name}", parent.get_name())))
}

/// A usage error from clap: help and version print as usual; errors get the nested-command
/// hint and, under `--json`, become the JSON error document. Returns the exit code.
fn usage_error(mut e: clap::Error, json: bool) -> i32 {
    use clap::error::{ContextKind, ContextValue, ErrorKind as Clap};
    if matches!(e.kind(), Clap::DisplayHelp | Clap::DisplayVersion | Clap::DisplayHelpOnMissingArgumentOrSubcommand) {
        e.exit();
    }
    if e.kind() == Clap::InvalidSubcommand {
        if let Some(ContextValue::String(name)) = e.get(ContextKind::InvalidSubcommand) {
            if let Some(path) = nested_path(name) {
                let hint = format!("`{name}` is under another command: ringcenter {path} (see ringcenter {path} --help)");
                e.insert(ContextKind::Suggested, ContextValue::StyledStrs(vec![hint.into()]));
            }
        }
    }
    if json {
        let text = e.render().to_string();
        exit::print_error(ErrorKind::BadInput, text.trim().trim_start_matches("error: "), true)
    } else {
        let _ = e.print();
        ErrorKind::BadInput.code()
    }
}

fn main() {
    let args: Vec<std::ffi::OsString> = std::env::args_os().collect();
    let json = args.iter().any(|a| a == "--json");
    let cli = match with_exit_codes(Cli::command()).try_get_matches_from(&args).and_then(|m| Cli::from_arg_matches(&m)) {
        Ok(cli) => cli,
        Err(e) => std::process::exit(usage_error(e, json)),
    };
    let result = match cli.command {
        Command::Run(a) => cmd::run::run(a),
        Command::Batch(a) => cmd::batch::run(a),
        Command::Sim(c) => cmd::sim::run(c),
        Command::Fit(a) => cmd::fit::run(a),
        Command::Roundness(a) => cmd::roundness::run(a),
        Command::Pointing(a) => cmd::pointing::run(a),
        Command::History(a) => cmd::history::run(a),
        Command::Show(a) => cmd::show::run(a),
        Command::Replay(a) => cmd::replay::run(a),
        Command::Export(a) => cmd::export::run(a),
        Command::Drift(a) => cmd::drift::run(a),
        Command::Serve(a) => cmd::serve::run(a),
        Command::Jitter(a) => cmd::jitter::run(a),
        Command::Schema(a) => cmd::schema::run(a),
    };
    std::process::exit(exit::report(result, json));
}
