//! `ringcenter serve` and `ringcenter jitter` as a user starts them: the one startup line with
//! the URL, the refusal to serve beyond loopback without a token, the token enforced when there
//! is one, bad flags. Every server here binds an ephemeral port, is reached over loopback only,
//! and is killed by the test that started it.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Child, Command, Stdio};
use std::time::Duration;

fn ringcenter(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(args).output().expect("the binary runs")
}

/// A running `serve`, killed on drop.
struct Serve {
    child: Child,
    port: u16,
}

impl Serve {
    fn start(args: &[&str]) -> (Serve, String) {
        let mut child = Command::new(env!("CARGO_BIN_EXE_ringcenter")).arg("serve").args(args).stdout(Stdio::piped()).stderr(Stdio::null()).spawn().unwrap();
        let mut line = String::new();
        BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
        let port = line.split("http://").nth(1).and_then(|r| r.split('/').next()).and_then(|a| a.rsplit(':').next()).and_then(|p| p.parse().ok());
        let Some(port) = port else {
            let _ = child.kill();
            panic!("no URL in the startup line: {line:?}");
        };
        (Serve { child, port }, line)
    }

    /// One request; the status code and the body.
    fn request(&self, method: &str, path: &str, body: &str) -> (u16, String) {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        write!(
            s,
            "{method} {path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\nContent-Type: application/json\r\nContent-Length: {}\r\n\r\n{body}",
            body.len()
        )
        .unwrap();
        let mut out = String::new();
        let _ = s.read_to_string(&mut out);
        let code = out.split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0);
        (code, out.split_once("\r\n\r\n").map_or(String::new(), |(_, b)| b.to_string()))
    }

    fn get(&self, path: &str, auth: Option<&str>) -> u16 {
        let mut s = TcpStream::connect(("127.0.0.1", self.port)).unwrap();
        s.set_read_timeout(Some(Duration::from_secs(10))).unwrap();
        let auth = auth.map_or(String::new(), |t| format!("Authorization: Bearer {t}\r\n"));
        write!(s, "GET {path} HTTP/1.1\r\nHost: localhost\r\nConnection: close\r\n{auth}\r\n").unwrap();
        let mut out = String::new();
        let _ = s.read_to_string(&mut out);
        out.split(' ').nth(1).and_then(|c| c.parse().ok()).unwrap_or(0)
    }
}

impl Drop for Serve {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

#[test]
fn serve_prints_one_line_with_the_url_and_answers() {
    let (s, line) = Serve::start(&["--bind", "127.0.0.1:0", "--speed", "50", "--no-record"]);
    assert!(line.starts_with("ringcenter station service on http://127.0.0.1:"), "{line}");
    assert_eq!(s.get("/api/status", None), 200);
    assert_eq!(s.get("/", None), 200);
}

#[test]
fn serve_beyond_loopback_needs_a_token_and_enforces_it() {
    let out = ringcenter(&["serve", "--bind", "0.0.0.0:0"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.contains("refusing to serve on 0.0.0.0:0 without --token-file"), "{err}");
    let dir = std::env::temp_dir().join(format!("ringcenter-serve-token-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("token");
    std::fs::write(&file, "short\n").unwrap();
    let out = ringcenter(&["serve", "--bind", "0.0.0.0:0", "--token-file", file.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "a short token is refused");
    let token = "a-station-token-of-some-length";
    std::fs::write(&file, format!("{token}\n")).unwrap();
    let (s, _) = Serve::start(&["--bind", "0.0.0.0:0", "--token-file", file.to_str().unwrap(), "--speed", "50", "--no-record"]);
    assert_eq!(s.get("/api/status", None), 401);
    assert_eq!(s.get("/api/status", Some("a-station-token-of-other-length")), 401);
    assert_eq!(s.get("/api/status", Some(token)), 200);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn serve_and_jitter_refuse_bad_flags() {
    for args in [
        &["serve", "--speed", "0"][..],
        &["serve", "--speed", "1e9"],
        &["serve", "--bind", "localhost"],
        &["serve", "--station", "nope"],
        &["jitter", "--rate-hz", "0"],
        &["jitter", "--seconds", "1e9"],
    ] {
        let out = ringcenter(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", String::from_utf8_lossy(&out.stderr));
    }
}

#[test]
fn jitter_prints_the_wake_up_histogram() {
    let out = ringcenter(&["jitter", "--rate-hz", "1000", "--seconds", "0.2"]);
    assert_eq!(out.status.code(), Some(0));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.starts_with("200 wake-ups at 1000 Hz"), "{text}");
    assert!(text.contains("wake-up latency") && text.contains("worst case"), "{text}");
    let out = ringcenter(&["jitter", "--rate-hz", "500", "--seconds", "0.2", "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["wake_latency"]["count"], 100);
}

#[test]
fn serve_records_every_finished_cycle_in_the_store() {
    let dir = std::env::temp_dir().join(format!("ringcenter-serve-db-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let db = dir.join("station.sqlite");
    let (s, line) = Serve::start(&["--bind", "127.0.0.1:0", "--speed", "100", "--db", db.to_str().unwrap()]);
    assert!(line.trim_end().ends_with(&format!("recording into {}", db.display())), "{line}");
    let (code, body) = s.request("POST", "/api/cycles", r#"{"part": "thesis-part-1", "seed": 4}"#);
    assert_eq!(code, 201, "{body}");
    let id: serde_json::Value = serde_json::from_str(body.trim()).unwrap();
    let id = id["id"].as_u64().unwrap();
    // About 15 s of station time at 100x; the bound is generous for a loaded machine.
    let t0 = std::time::Instant::now();
    let result = loop {
        let (_, body) = s.request("GET", &format!("/api/cycles/{id}"), "");
        let v: serde_json::Value = serde_json::from_str(body.trim()).unwrap_or_default();
        if v["state"] == "done" {
            break v["result"].clone();
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "the cycle did not end: {body}");
        std::thread::sleep(Duration::from_millis(100));
    };
    // The hook runs on the host side once the cycle has ended: the record follows shortly.
    let listed = loop {
        let out = ringcenter(&["history", "--db", db.to_str().unwrap(), "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap_or_default();
        if v["cycles"].as_array().is_some_and(|c| !c.is_empty()) {
            break v;
        }
        assert!(t0.elapsed() < Duration::from_secs(60), "no cycle recorded: {}", String::from_utf8_lossy(&out.stderr));
        std::thread::sleep(Duration::from_millis(100));
    };
    let cycles = listed["cycles"].as_array().unwrap();
    assert_eq!(cycles.len(), 1, "{listed}");
    assert_eq!(cycles[0]["part"], "thesis-part-1");
    assert_eq!(cycles[0]["verdict"], result["verdict"], "{listed} {result}");
    drop(s);
    let _ = std::fs::remove_dir_all(&dir);
}

/// The servo thread allocates nothing in a cycle (issue 14): the binary counts the servo
/// thread's allocations with its counting allocator. Part 4's controlled moves are streamed
/// through the bandstop (the buffers come with the plans) and part 1's plans are the costliest;
/// both are planned on the modelling thread.
#[test]
fn the_servo_thread_allocates_nothing_in_a_cycle() {
    for (part, seed) in [("thesis-part-1", "2"), ("thesis-part-4", "1")] {
        let out = ringcenter(&["jitter", "--cycle", part, "--speed", "20", "--seed", seed, "--json"]);
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["verdict"], "ok", "{v}");
        assert_eq!(v["timing"]["servo_allocations"], 0, "{part}: {}", v["timing"]);
        assert!(v["timing"]["plan_task"]["count"].as_u64().unwrap() >= 2, "{part}: {}", v["timing"]);
    }
}
