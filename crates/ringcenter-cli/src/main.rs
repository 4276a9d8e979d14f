//! `ringcenter`: the command line of the centering station and its digital twin.

mod cmd;
mod exit;
mod out;

use clap::{Parser, Subcommand};

/// Counts the servo thread's allocations (the real-time executor's check that it makes none).
#[global_allocator]
static ALLOCATOR: ringcenter_station::rt::alloc_count::CountingAllocator = ringcenter_station::rt::alloc_count::CountingAllocator;

/// Automatic centering of bearing rings on a rotary table, and its digital twin.
#[derive(Parser)]
#[command(name = "ringcenter", version, about, long_about = None)]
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
    /// Run the station service: cycles on the real-time executor, driven over HTTP and a
    /// WebSocket (docs/protocol.md).
    Serve(cmd::serve::ServeArgs),
    /// Measure the wake-up latency of a real-time loop, or the real-time executor's timing in a
    /// cycle (docs/realtime.md).
    Jitter(cmd::jitter::JitterArgs),
}

fn main() {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(a) => cmd::run::run(a),
        Command::Batch(a) => cmd::batch::run(a),
        Command::Sim(c) => cmd::sim::run(c),
        Command::Fit(a) => cmd::fit::run(a),
        Command::Roundness(a) => cmd::roundness::run(a),
        Command::Pointing(a) => cmd::pointing::run(a),
        Command::Serve(a) => cmd::serve::run(a),
        Command::Jitter(a) => cmd::jitter::run(a),
    };
    std::process::exit(exit::report(result));
}
