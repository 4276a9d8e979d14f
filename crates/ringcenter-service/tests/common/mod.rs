//! A service on an ephemeral loopback port and plain clients for it: HTTP/1.1 over a
//! `TcpStream` (so malformed requests can be sent as they are) and a blocking WebSocket.
//! Everything is bounded in time and stays on 127.0.0.1.

#![allow(dead_code)]

use ringcenter_presets::load_station;
use ringcenter_service::protocol::Realtime;
use ringcenter_service::{ServeConfig, Service, TestHooks};
use serde_json::Value;
use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::{Duration, Instant};

#[global_allocator]
static ALLOCATOR: ringcenter_station::rt::alloc_count::CountingAllocator = ringcenter_station::rt::alloc_count::CountingAllocator;

/// One service at a time: on two cores, two cycles' real-time threads would take each other's
/// time and the timing (and the deadline rule) would judge the test harness, not the service.
static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());

pub struct Served {
    _turn: std::sync::MutexGuard<'static, ()>,
    pub rt: tokio::runtime::Runtime,
    pub service: Option<Service>,
    pub addr: SocketAddr,
}

impl Served {
    pub fn start(speed: f64, hooks: TestHooks) -> Served {
        Served::start_with("127.0.0.1:0", None, speed, hooks)
    }

    pub fn start_with(bind: &str, token: Option<&str>, speed: f64, hooks: TestHooks) -> Served {
        Served::start_full(bind, token, speed, hooks, None)
    }

    pub fn start_full(bind: &str, token: Option<&str>, speed: f64, hooks: TestHooks, on_finished: Option<ringcenter_service::FinishedHook>) -> Served {
        let turn = ONE_AT_A_TIME.lock().unwrap_or_else(|p| p.into_inner());
        let rt = tokio::runtime::Builder::new_multi_thread().worker_threads(2).enable_all().build().unwrap();
        let cfg = ServeConfig {
            station: load_station("thesis-prototype").unwrap(),
            bind: bind.parse().unwrap(),
            speed,
            token: token.map(str::to_string),
            realtime: Realtime { granted: true, warning: None },
            hooks,
            on_finished,
            report: None,
        };
        let service = rt.block_on(ringcenter_service::start(cfg)).unwrap();
        let port = service.addr.port();
        Served { _turn: turn, rt, service: Some(service), addr: SocketAddr::from(([127, 0, 0, 1], port)) }
    }

    pub fn host(&self) -> &ringcenter_service::Host {
        &self.service.as_ref().unwrap().host
    }

    /// One request; returns the status code and the body (JSON when it parses, else a string).
    pub fn request(&self, method: &str, path: &str, body: Option<&str>, headers: &[(&str, &str)]) -> (u16, Value) {
        let mut extra = String::new();
        for (k, v) in headers {
            extra.push_str(&format!("{k}: {v}\r\n"));
        }
        let body = body.unwrap_or("");
        let head = format!(
            "{method} {path} HTTP/1.1\r\nHost: {}\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n{extra}\r\n",
            self.addr,
            body.len()
        );
        let mut raw = head.into_bytes();
        raw.extend_from_slice(body.as_bytes());
        let (code, text) = self.raw(&raw);
        (code, serde_json::from_str(&text).unwrap_or(Value::String(text)))
    }

    pub fn get(&self, path: &str) -> (u16, Value) {
        self.request("GET", path, None, &[])
    }

    pub fn post(&self, path: &str, body: &str) -> (u16, Value) {
        self.request("POST", path, Some(body), &[])
    }

    /// Send bytes as they are; the status code (0: none) and the body.
    pub fn raw(&self, bytes: &[u8]) -> (u16, String) {
        let mut s = TcpStream::connect_timeout(&self.addr, Duration::from_secs(5)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        s.set_write_timeout(Some(Duration::from_secs(10))).unwrap();
        // The server may answer (and close) before it has read everything it was sent.
        let _ = s.write_all(bytes);
        let mut out = Vec::new();
        let _ = s.read_to_end(&mut out);
        let text = String::from_utf8_lossy(&out).to_string();
        let code = text.split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
        let body = text.split_once("\r\n\r\n").map(|(_, b)| b.to_string()).unwrap_or_default();
        (code, dechunk(&body))
    }

    /// Poll a cycle until it is done, at most `limit`.
    pub fn wait_done(&self, id: u64, limit: Duration) -> Value {
        let until = Instant::now() + limit;
        loop {
            let (code, v) = self.get(&format!("/api/cycles/{id}"));
            assert_eq!(code, 200, "{v}");
            if v["state"] == "done" {
                return v;
            }
            assert!(Instant::now() < until, "cycle {id} not done within {limit:?}: {v}");
            std::thread::sleep(Duration::from_millis(50));
        }
    }

    pub fn ws(&self, query: &str) -> Ws {
        let stream = TcpStream::connect_timeout(&self.addr, Duration::from_secs(5)).unwrap();
        stream.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let url = format!("ws://{}/api/stream{query}", self.addr);
        let (socket, _) = tungstenite::client::client(url.as_str(), stream).unwrap();
        Ws { socket }
    }
}

impl Drop for Served {
    fn drop(&mut self) {
        if let Some(s) = self.service.take() {
            let _ = self.rt.block_on(s.shutdown(Duration::from_secs(30)));
        }
    }
}

/// Bodies of `Transfer-Encoding: chunked` answers, joined.
fn dechunk(body: &str) -> String {
    let mut out = String::new();
    let mut rest = body;
    loop {
        let Some((size, after)) = rest.split_once("\r\n") else { return if out.is_empty() { body.to_string() } else { out } };
        let Ok(n) = usize::from_str_radix(size.trim(), 16) else { return if out.is_empty() { body.to_string() } else { out } };
        if n == 0 || after.len() < n {
            return out;
        }
        out.push_str(&after[..n]);
        rest = after[n..].trim_start_matches("\r\n");
    }
}

pub struct Ws {
    pub socket: tungstenite::WebSocket<TcpStream>,
}

impl Ws {
    /// The next text message as JSON.
    pub fn next(&mut self) -> Value {
        loop {
            match self.socket.read().expect("a stream message within 10 s") {
                tungstenite::Message::Text(t) => return serde_json::from_str(t.as_str()).unwrap(),
                tungstenite::Message::Close(_) => panic!("the service closed the stream"),
                _ => continue,
            }
        }
    }

    /// Read until `pred` holds for a message (returned), at most `limit`.
    pub fn until(&mut self, limit: Duration, mut pred: impl FnMut(&Value) -> bool) -> Value {
        let until = Instant::now() + limit;
        loop {
            assert!(Instant::now() < until, "no such stream message within {limit:?}");
            let m = self.next();
            if pred(&m) {
                return m;
            }
        }
    }

    pub fn send(&mut self, text: &str) {
        self.socket.send(tungstenite::Message::Text(text.into())).unwrap();
    }
}
