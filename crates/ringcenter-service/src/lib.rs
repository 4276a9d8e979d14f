//! The station service behind `ringcenter serve` (issue 14; thesis ch. 3's host/target split):
//! the twin runs cycles on the real-time executor (`ringcenter_station::executor_rt`), and
//! this crate is the host side: the protocol over HTTP and WebSocket ([`http`], [`protocol`],
//! docs/protocol.md), the commands to the target and the 10 Hz communication task ([`host`]),
//! bearer-token auth for any bind beyond loopback, and the operator's page compiled in
//! ([`assets`]). It runs on tokio's threads, never on a real-time one.

pub mod assets;
pub mod document;
pub mod error;
pub mod host;
pub mod http;
pub mod protocol;

pub use host::{FinishedCycle, FinishedHook, Host, HostConfig, OracleSample, ReportHook, TestHooks};

use ringcenter_presets::StationPreset;
use std::net::SocketAddr;
use std::sync::Arc;

/// The default address: loopback only, so nothing beyond this machine can reach it.
pub const DEFAULT_BIND: &str = "127.0.0.1:7878";
/// The shortest bearer token taken: 16 characters.
pub const MIN_TOKEN_LEN: usize = 16;

/// How to run the service.
#[derive(Clone)]
pub struct ServeConfig {
    pub station: StationPreset,
    pub bind: SocketAddr,
    /// Station seconds per wall second.
    pub speed: f64,
    /// The bearer token; required for a bind beyond loopback.
    pub token: Option<String>,
    /// What the process got of real-time scheduling.
    pub realtime: protocol::Realtime,
    pub hooks: TestHooks,
    pub on_finished: Option<FinishedHook>,
    /// Renders each finished cycle's HTML report (`GET /api/cycles/{id}/report`).
    pub report: Option<ReportHook>,
}

/// A bind beyond loopback without a token is refused: the protocol moves machinery.
pub fn check_bind(bind: &SocketAddr, token: Option<&str>) -> Result<(), String> {
    if !bind.ip().is_loopback() && token.is_none() {
        return Err(format!("refusing to serve on {bind} without --token-file: a bind beyond loopback needs a bearer token"));
    }
    Ok(())
}

/// The token in a token file: its first line, trimmed, at least [`MIN_TOKEN_LEN`] characters.
pub fn read_token(path: &std::path::Path) -> Result<String, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read the token file {}: {e}", path.display()))?;
    let token = text.lines().next().unwrap_or("").trim().to_string();
    if token.chars().count() < MIN_TOKEN_LEN || token.chars().any(char::is_whitespace) {
        return Err(format!("the token in {} must be one word of at least {MIN_TOKEN_LEN} characters on its first line", path.display()));
    }
    Ok(token)
}

/// A running service.
pub struct Service {
    /// The address it listens on (the port is the real one when 0 was asked for).
    pub addr: SocketAddr,
    pub host: Arc<Host>,
    shutdown: tokio::sync::oneshot::Sender<()>,
    task: tokio::task::JoinHandle<Result<(), std::io::Error>>,
}

impl Service {
    pub fn url(&self) -> String {
        format!("http://{}/", self.addr)
    }

    /// Stop listening; a running cycle is let finish first (at most `limit`).
    pub async fn shutdown(self, limit: std::time::Duration) -> Result<(), String> {
        let _ = self.shutdown.send(());
        self.host.idle(limit).await;
        self.task.await.map_err(|e| e.to_string())?.map_err(|e| e.to_string())
    }
}

/// Bind and serve, on the calling tokio runtime.
pub async fn start(cfg: ServeConfig) -> Result<Service, String> {
    check_bind(&cfg.bind, cfg.token.as_deref())?;
    if !(cfg.speed > 0.0 && cfg.speed <= ringcenter_station::executor_rt::MAX_SPEED) {
        return Err(format!("--speed {} must lie in (0, {}]", cfg.speed, ringcenter_station::executor_rt::MAX_SPEED));
    }
    let listener = tokio::net::TcpListener::bind(cfg.bind).await.map_err(|e| format!("cannot listen on {}: {e}", cfg.bind))?;
    let addr = listener.local_addr().map_err(|e| e.to_string())?;
    let host = Host::new(HostConfig {
        station: cfg.station,
        speed: cfg.speed,
        realtime: cfg.realtime,
        hooks: cfg.hooks,
        on_finished: cfg.on_finished,
        report: cfg.report,
    });
    let app = http::App { host: host.clone(), token: cfg.token.map(Arc::from) };
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let router = http::router(app);
    let task = tokio::spawn(async move {
        axum::serve(listener, router)
            .with_graceful_shutdown(async move {
                let _ = rx.await;
            })
            .await
    });
    Ok(Service { addr, host, shutdown: tx, task })
}
