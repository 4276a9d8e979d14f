//! The protocol over HTTP and WebSocket (axum on tokio, on the host's own threads). Every
//! answer is JSON; every error is an [`ErrorBody`] with its status. Bodies are limited to
//! [`BODY_LIMIT`] and stream frames from clients to [`FRAME_LIMIT`]; nothing a client sends
//! can panic or hang the service.

use crate::assets;
use crate::error::ApiError;
use crate::host::Host;
use crate::protocol::*;
use axum::body::Bytes;
use axum::extract::ws::{Message, WebSocket, WebSocketUpgrade};
use axum::extract::{DefaultBodyLimit, Path, Request, State};
use axum::http::{header, StatusCode};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::{Json, Router};
use ringcenter_station::executor_rt::HostCommand;
use serde::de::DeserializeOwned;
use std::sync::Arc;
use tokio::sync::broadcast::error::RecvError;

/// The largest request body, bytes: a part preset's TOML text is a few kB.
pub const BODY_LIMIT: usize = 64 * 1024;
/// The largest frame a client may send on the stream, bytes.
pub const FRAME_LIMIT: usize = 4 * 1024;

#[derive(Clone)]
pub struct App {
    pub host: Arc<Host>,
    /// The bearer token, when the service requires one.
    pub token: Option<Arc<str>>,
}

pub fn router(app: App) -> Router {
    let api = Router::new()
        .route("/api/status", get(status))
        .route("/api/cycles", post(start_cycle))
        .route("/api/cycles/{id}", get(cycle))
        .route("/api/cycles/{id}/report", get(report))
        .route("/api/cycles/{id}/roundness", get(roundness))
        .route("/api/stop", post(stop))
        .route("/api/estop", post(estop))
        .route("/api/reset", post(reset))
        .route("/api/schemas", get(schemas))
        .route("/api/stream", get(stream))
        .fallback(not_found)
        .route_layer(middleware::from_fn_with_state(app.clone(), authorise));
    Router::new()
        .route("/", get(assets::index))
        .route("/assets/{*path}", get(assets::asset))
        .merge(api)
        .fallback(not_found)
        .layer(DefaultBodyLimit::max(BODY_LIMIT))
        .with_state(app)
}

/// Compare two byte strings in time that depends on their length only.
pub fn constant_time_eq(a: &[u8], b: &[u8]) -> bool {
    if a.len() != b.len() {
        return false;
    }
    a.iter().zip(b).fold(0u8, |acc, (x, y)| acc | (x ^ y)) == 0
}

/// With a token set, every `/api` request carries it: `Authorization: Bearer TOKEN`, or
/// `access_token=TOKEN` in the query (a browser's WebSocket cannot set headers).
async fn authorise(State(app): State<App>, req: Request, next: Next) -> Response {
    let Some(token) = &app.token else { return next.run(req).await };
    let header = req.headers().get(header::AUTHORIZATION).and_then(|v| v.to_str().ok()).and_then(|v| v.strip_prefix("Bearer ")).map(str::to_string);
    let query = req.uri().query().and_then(|q| q.split('&').find_map(|kv| kv.strip_prefix("access_token=")).map(str::to_string));
    let given = header.or(query);
    match given {
        Some(g) if constant_time_eq(g.as_bytes(), token.as_bytes()) => next.run(req).await,
        _ => ApiError::unauthorized().into_response(),
    }
}

async fn not_found(req: Request) -> ApiError {
    ApiError::not_found(format!("no route for {} {}", req.method(), req.uri().path()))
}

/// A JSON body into `T`, with the field that failed named; an empty body is `{}`.
fn parse<T: DeserializeOwned>(body: &[u8]) -> Result<T, ApiError> {
    let body: &[u8] = if body.iter().all(u8::is_ascii_whitespace) { b"{}" } else { body };
    let de = &mut serde_json::Deserializer::from_slice(body);
    serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        if path.is_empty() || path == "." {
            // A missing field names itself in the message; take it for the field too.
            let msg = inner.to_string();
            let field = msg.strip_prefix("missing field `").and_then(|r| r.split('`').next()).map(str::to_string);
            match field {
                Some(f) => ApiError::bad_field(&f, format!("the request body: {msg}")),
                None => ApiError::bad_request(format!("the request body is not the JSON object this route takes: {msg}")),
            }
        } else {
            ApiError::bad_field(&path, format!("the request body's {path}: {inner}"))
        }
    })
}

/// The body, or the error for one over the limit (or cut off).
fn body_of(body: Result<Bytes, axum::extract::rejection::BytesRejection>) -> Result<Bytes, ApiError> {
    body.map_err(|e| {
        if e.status() == StatusCode::PAYLOAD_TOO_LARGE {
            ApiError::too_large(BODY_LIMIT)
        } else {
            ApiError::bad_request(format!("the request body could not be read: {e}"))
        }
    })
}

async fn status(State(app): State<App>) -> Json<Status> {
    Json(app.host.status())
}

async fn start_cycle(State(app): State<App>, body: Result<Bytes, axum::extract::rejection::BytesRejection>) -> Result<Response, ApiError> {
    let req: StartCycle = parse(&body_of(body)?)?;
    let created = app.host.start_cycle(req)?;
    let code = if created.repeated { StatusCode::OK } else { StatusCode::CREATED };
    Ok((code, Json(created)).into_response())
}

async fn cycle(State(app): State<App>, Path(id): Path<String>) -> Result<Json<CycleView>, ApiError> {
    app.host.cycle(cycle_id(&id)?).map(Json)
}

fn cycle_id(id: &str) -> Result<u64, ApiError> {
    id.parse().map_err(|_| ApiError::bad_field("id", format!("cycle id '{id}' is not a number")))
}

async fn report(State(app): State<App>, Path(id): Path<String>) -> Result<Response, ApiError> {
    let html = app.host.report(cycle_id(&id)?)?;
    Ok(([(header::CONTENT_TYPE, "text/html; charset=utf-8")], html.to_string()).into_response())
}

async fn roundness(State(app): State<App>, Path(id): Path<String>) -> Result<Json<RoundnessSheet>, ApiError> {
    app.host.roundness(cycle_id(&id)?).map(|s| Json((*s).clone()))
}

async fn stop(State(app): State<App>, body: Result<Bytes, axum::extract::rejection::BytesRejection>) -> Result<Json<CommandAccepted>, ApiError> {
    let req: Command = parse(&body_of(body)?)?;
    app.host.command(HostCommand::Stop, req).map(Json)
}

async fn estop(State(app): State<App>, body: Result<Bytes, axum::extract::rejection::BytesRejection>) -> Result<Json<CommandAccepted>, ApiError> {
    let req: Command = parse(&body_of(body)?)?;
    app.host.command(HostCommand::EStop, req).map(Json)
}

async fn reset(State(app): State<App>, body: Result<Bytes, axum::extract::rejection::BytesRejection>) -> Result<Json<CommandAccepted>, ApiError> {
    let req: Command = parse(&body_of(body)?)?;
    app.host.reset(req).map(Json)
}

async fn schemas() -> Json<serde_json::Value> {
    Json(serde_json::Value::Object(crate::protocol::schemas().into_iter().map(|(k, v)| (k.to_string(), v)).collect()))
}

async fn stream(State(app): State<App>, ws: Result<WebSocketUpgrade, axum::extract::ws::rejection::WebSocketUpgradeRejection>) -> Response {
    match ws {
        Ok(ws) => ws.max_message_size(FRAME_LIMIT).max_frame_size(FRAME_LIMIT).on_upgrade(move |socket| client(app.host, socket)),
        Err(e) => ApiError::bad_request(format!("GET /api/stream is a WebSocket: {e}")).into_response(),
    }
}

/// One stream client: the snapshot, then every message; its own frames answered. A client
/// that goes away ends here; the cycle goes on.
async fn client(host: Arc<Host>, mut socket: WebSocket) {
    let (snapshot, mut rx) = host.subscribe();
    if socket.send(Message::Text(snapshot.into())).await.is_err() {
        return;
    }
    loop {
        tokio::select! {
            msg = rx.recv() => {
                let text = match msg {
                    Ok(text) => text.to_string(),
                    Err(RecvError::Lagged(missed)) => {
                        let lagged = host.reply(|seq, t| StreamMessage::Lagged { seq, t, missed });
                        if socket.send(Message::Text(lagged.into())).await.is_err() {
                            return;
                        }
                        let (snapshot, fresh) = host.subscribe();
                        rx = fresh;
                        snapshot
                    }
                    Err(RecvError::Closed) => return,
                };
                if socket.send(Message::Text(text.into())).await.is_err() {
                    return;
                }
            }
            frame = socket.recv() => {
                let reply = match frame {
                    None | Some(Err(_)) | Some(Ok(Message::Close(_))) => return,
                    Some(Ok(Message::Text(text))) => match serde_json::from_str::<ClientMessage>(&text) {
                        Ok(ClientMessage::Ping) => host.reply(|seq, t| StreamMessage::Pong { seq, t }),
                        Err(e) => host.reply(|seq, t| StreamMessage::Error { seq, t, message: format!("not a client message ({{\"type\": \"ping\"}}): {e}") }),
                    },
                    Some(Ok(Message::Binary(_))) => host.reply(|seq, t| StreamMessage::Error { seq, t, message: "binary frames are not taken: send JSON text".into() }),
                    Some(Ok(_)) => continue,
                };
                if socket.send(Message::Text(reply.into())).await.is_err() {
                    return;
                }
            }
        }
    }
}
