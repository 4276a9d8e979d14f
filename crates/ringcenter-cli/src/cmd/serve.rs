//! `ringcenter serve`: the station service (docs/protocol.md). The twin runs cycles on the
//! real-time executor; clients drive it over HTTP and watch it over a WebSocket.

use crate::cmd::store_flags::{open_for_writing, DbArg};
use crate::exit::{bad_input, Finished, Outcome};
use crate::out::outln;
use clap::Args;
use ringcenter_presets::load_station;
use ringcenter_service::host::{FinishedCycle, FinishedHook};
use ringcenter_service::protocol::DriftNotice;
use ringcenter_service::protocol::Realtime;
use ringcenter_service::{check_bind, read_token, ServeConfig, TestHooks, DEFAULT_BIND};
use ringcenter_station::executor_rt::MAX_SPEED;
use ringcenter_station::rt::privileges;
use ringcenter_store::drift::{self, Signal};
use ringcenter_store::{utc, NewCycle};
use std::net::SocketAddr;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Run the station service until interrupted (Ctrl-C).
///
/// Binds 127.0.0.1:7878 by default. Any other address beyond loopback needs --token-file:
/// every /api request must then carry `Authorization: Bearer TOKEN`.
#[derive(Args)]
pub struct ServeArgs {
    /// Station preset name or path to a station TOML file.
    #[arg(long, default_value = "thesis-prototype")]
    pub station: String,
    /// Address and port to listen on (port 0: any free port; the startup line says which).
    #[arg(long, default_value = DEFAULT_BIND, value_name = "ADDR:PORT")]
    pub bind: String,
    /// Pace the twin at this many station seconds per wall second (1 = real time), above 0
    /// and up to 1000.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// File whose first line is the bearer token (one word, at least 16 characters).
    #[arg(long, value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// The results store every finished cycle is recorded into (docs/records.md). Default:
    /// cycles.sqlite in the platform's data directory (~/.local/share/ringcenter on Linux).
    #[arg(long, value_name = "PATH", conflicts_with = "no_record")]
    pub db: Option<PathBuf>,
    /// Record nothing.
    #[arg(long)]
    pub no_record: bool,
}

pub fn run(a: ServeArgs) -> Outcome {
    let station = load_station(&a.station).map_err(|e| bad_input(e.to_string()))?;
    let bind: SocketAddr = a.bind.parse().map_err(|e| bad_input(format!("--bind {}: {e} (give ADDR:PORT, for example 127.0.0.1:7878)", a.bind)))?;
    if !(a.speed > 0.0 && a.speed <= MAX_SPEED) {
        return Err(bad_input(format!("--speed {} must lie in (0, {MAX_SPEED}]", a.speed)));
    }
    let token = match &a.token_file {
        Some(p) => Some(read_token(p).map_err(bad_input)?),
        None => None,
    };
    check_bind(&bind, token.as_deref()).map_err(bad_input)?;
    let warning = privileges::prepare();
    if let Some(w) = &warning {
        eprintln!("{w}");
    }
    let realtime = Realtime { granted: warning.is_none(), warning };
    // The store is opened before the service starts: a place that cannot be written is found
    // out now, not after the first cycle.
    let (on_finished, recording) = if a.no_record {
        (None, "recording nothing".to_string())
    } else {
        let path = DbArg { db: a.db.clone() }.path()?;
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).map_err(|e| bad_input(format!("--db {}: cannot create the folder {}: {e}", path.display(), dir.display())))?;
        }
        let store = Mutex::new(open_for_writing(&path)?);
        let recording = format!("recording into {}", path.display());
        let hook: FinishedHook = Arc::new(move |c: &FinishedCycle| {
            let Ok(mut s) = store.lock() else {
                eprintln!("cycle {} was not recorded: the store's lock was poisoned", c.id);
                return Vec::new();
            };
            // The station goes on; the record of this cycle is lost, and said so.
            let id = match s.record(&NewCycle::of_run(c.spec, c.outcome, None, utc::now_ms())) {
                Ok(id) => id,
                Err(e) => {
                    eprintln!("cycle {} was not recorded: {e}", c.id);
                    return Vec::new();
                }
            };
            match drift::alerts_raised_by(&s, &id.to_string(), &drift::Rules::default()) {
                Ok(alerts) => alerts
                    .into_iter()
                    .map(|a| DriftNotice { metric: a.metric.name().to_string(), signal: signal_name(a.signal).to_string(), message: a.message })
                    .collect(),
                Err(e) => {
                    eprintln!("cycle {}: its drift figures could not be read: {e}", c.id);
                    Vec::new()
                }
            }
        });
        (Some(hook), recording)
    };
    let cfg = ServeConfig {
        station,
        bind,
        speed: a.speed,
        token,
        realtime,
        hooks: TestHooks::default(),
        on_finished,
        report: Some(Arc::new(crate::cmd::run_report::render)),
    };
    let rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build()?;
    rt.block_on(async move {
        let service = ringcenter_service::start(cfg).await.map_err(bad_input)?;
        outln!(
            "ringcenter station service on {} (station {}, speed {}, protocol {}), {recording}",
            service.url(),
            a.station,
            a.speed,
            ringcenter_service::protocol::PROTOCOL_VERSION
        )?;
        let _ = tokio::signal::ctrl_c().await;
        service.shutdown(std::time::Duration::from_secs(5)).await.map_err(bad_input)?;
        Ok(Finished::Good)
    })
}

fn signal_name(s: Signal) -> &'static str {
    match s {
        Signal::EwmaBeyondLimit => "ewma_beyond_limit",
        Signal::RunOnOneSide => "run_on_one_side",
    }
}
