//! The station service driven over HTTP and WebSocket on an ephemeral loopback port, the twin
//! behind it on the real-time executor (issue 14's "what it must show"). Each test is bounded
//! in time; the speed factors are chosen so a cycle takes a second or two of wall time.

mod common;

use common::Served;
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_service::TestHooks;
use ringcenter_station::executor_rt::ModelStall;
use ringcenter_station::CycleConfig;
use serde_json::Value;
use std::time::Duration;

const LIMIT: Duration = Duration::from_secs(90);

/// The same cycle on the virtual executor: what the service must reproduce.
fn virtual_run(part: &str, seed: u64) -> ringcenter_runner::RunOutcome {
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(part).unwrap();
    let config = CycleConfig::new(&station, &part);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    run_cycle(&RunSpec { station, part, true_part: None, config, seed, offset, direction, pacing: Default::default(), injections: Vec::new() }).unwrap()
}

fn verdict_of(out: &ringcenter_runner::RunOutcome) -> String {
    serde_json::to_value(out.result.verdict).unwrap().as_str().unwrap().to_string()
}

#[test]
fn a_full_cycle_at_speed_20_ends_ok_with_the_run_document() {
    // The results store's hook: called once per finished cycle, with its document.
    let finished = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let seen = finished.clone();
    let hook: ringcenter_service::FinishedHook = std::sync::Arc::new(move |f: &ringcenter_service::FinishedCycle| {
        seen.lock().unwrap().push((f.id, f.document["verdict"].clone(), f.outcome.result.pushes));
        Vec::new()
    });
    let s = Served::start_full("127.0.0.1:0", None, 20.0, TestHooks::default(), Some(hook));
    let (code, status) = s.get("/api/status");
    assert_eq!(code, 200);
    assert_eq!(status["phase"], "idle");
    assert_eq!(status["protocol_version"], 1);
    let (code, v) = s.post("/api/cycles", r#"{"part": "thesis-part-1", "seed": 1}"#);
    assert_eq!(code, 201, "{v}");
    let id = v["id"].as_u64().unwrap();
    let running = s.get(&format!("/api/cycles/{id}")).1;
    assert_eq!(running["state"], "running", "{running}");
    assert!(running["result"].is_null());
    let done = s.wait_done(id, LIMIT);
    let doc = &done["result"];
    let virt = virtual_run("thesis-part-1", 1);
    assert_eq!(doc["verdict"], "ok", "{done}");
    assert_eq!(doc["verdict"], verdict_of(&virt));
    assert!(doc["final_offset_true_um"].as_f64().unwrap() < 2.5, "{doc}");
    for key in ["final_offset_estimated_um", "final_offset_uncertainty_um", "pushes", "pushes_log", "cycle_time_s", "decided_by"] {
        assert!(!doc[key].is_null(), "the run document has {key}: {doc}");
    }
    assert_eq!(doc["pushes_log"].as_array().unwrap().len() as u64, doc["pushes"].as_u64().unwrap());
    assert_eq!(*finished.lock().unwrap(), vec![(id, doc["verdict"].clone(), doc["pushes"].as_u64().unwrap() as usize)]);
    let status = s.get("/api/status").1;
    assert_eq!(status["phase"], "idle");
    let timing = &status["timing"];
    assert!(timing["ticks"].as_u64().unwrap() > 500, "{timing}");
    assert_eq!(timing["deadline_misses"], 0, "{timing}");
    assert!(timing["wake_latency"]["p99_us"].as_f64().unwrap() > 0.0);
}

#[test]
fn a_repeated_post_with_one_client_id_starts_one_cycle() {
    let s = Served::start(50.0, TestHooks::default());
    let body = r#"{"part": "thesis-part-4", "seed": 2, "client_id": "op-7f3a"}"#;
    let (c1, a) = s.post("/api/cycles", body);
    let (c2, b) = s.post("/api/cycles", body);
    assert_eq!((c1, c2), (201, 200), "{a} {b}");
    assert_eq!(a["id"], b["id"]);
    assert_eq!(b["repeated"], true);
    // Another client while it runs: 409.
    let (c3, e) = s.post("/api/cycles", r#"{"part": "thesis-part-4"}"#);
    assert_eq!(c3, 409, "{e}");
    assert_eq!(e["error"], "conflict");
    s.wait_done(a["id"].as_u64().unwrap(), LIMIT);
    assert_eq!(s.post("/api/cycles", body).1["id"], a["id"], "still the same cycle after its end");
}

/// E-stop during a push: from the tick the command reaches the target, the slide travels no
/// further than the E-stop deceleration's stopping distance v0^2 / (2 a) plus one servo period
/// at v0 (the tick in which the drives take the command), and is at rest (within 10 um of its
/// final position from then on) within v0 / a plus a servo period. The truth is the twin's
/// oracle, recorded for tests only.
#[test]
fn estop_mid_push_stops_the_slide_within_the_estop_distance() {
    // Half real time: the 10 Hz stream and the request reach the target within 60 ms of
    // station time, inside the first push's 110 ms controlled move.
    let s = Served::start(0.5, TestHooks { record_oracle: true, ..TestHooks::default() });
    let mut ws = s.ws("");
    assert_eq!(ws.next()["type"], "snapshot");
    let id = s.post("/api/cycles", r#"{"part": "thesis-part-1", "seed": 3}"#).1["id"].as_u64().unwrap();
    // The live stream shows the push's phases: E-stop in its controlled move.
    ws.until(LIMIT, |m| m["type"] == "live" && m["samples"].as_array().is_some_and(|a| a.iter().any(|x| x["phase"] == "controlled_move")));
    let (code, a) = s.post("/api/estop", r#"{"client_id": "estop-1"}"#);
    assert_eq!(code, 200, "{a}");
    assert_eq!(a["cycle_id"], id);
    let done = s.wait_done(id, LIMIT);
    assert_eq!(done["result"]["verdict"], "not_ok", "{done}");
    assert_eq!(done["result"]["fault"]["reason"], "estop", "{done}");
    let t_c = done["estop_at_s"].as_f64().expect("the E-stop reached the target");
    let trace = s.host().oracle_trace(id).unwrap();
    let station = load_station("thesis-prototype").unwrap();
    let a_e = station.slide.estop_decel_mm_per_s2 * 1e-3;
    let dt = 0.01;
    let at = trace.iter().position(|o| o.t >= t_c - 1e-9).expect("the oracle at the command");
    let (x0, v0) = (trace[at].slide_position, trace[at].slide_velocity.abs());
    assert!(v0 > 1e-3, "the slide moves when the E-stop comes (mid-push): v0 = {v0} m/s");
    // At rest: from then on within 10 um of where it ends (the disabled carriage rings there by
    // a few micrometres at up to 1.5 mm/s, about 80 Hz, and travels no further).
    let x_end = trace[trace.len() - 1].slide_position;
    let rest = (at..trace.len()).find(|&i| trace[i..].iter().all(|o| (o.slide_position - x_end).abs() < 10e-6)).expect("the slide comes to rest");
    let took = trace[rest].t - t_c;
    assert!(took <= v0 / a_e + dt + 1e-9, "at rest {took} s after the command, bound {} s", v0 / a_e + dt);
    let bound = v0 * v0 / (2.0 * a_e) + v0 * dt;
    let farthest = trace[at..].iter().map(|o| (o.slide_position - x0).abs()).fold(0.0, f64::max);
    assert!(farthest <= bound, "the slide went {farthest:e} m past where the E-stop found it, bound {bound:e} m (v0 {v0} m/s)");
    // It came mid-push: in the jump-in, pause or controlled move.
    let snap = s.ws("").next();
    let events = snap["cycle"]["events"].as_array().unwrap().clone();
    // (The cycle enters `faulted` in the command's own tick: the phase before it.)
    let phase_then = events.iter().filter(|e| e["event"] == "phase" && e["t"].as_f64().unwrap() < t_c - 1e-9).last().unwrap()["phase"].clone();
    assert!(["jump_in", "pause", "controlled_move"].contains(&phase_then.as_str().unwrap()), "the E-stop came in {phase_then}");
    // The station holds the fault until reset; then a new cycle may start.
    let status = s.get("/api/status").1;
    assert_eq!(status["phase"], "faulted", "{status}");
    assert_eq!(s.post("/api/cycles", r#"{"part": "thesis-part-1"}"#).0, 409);
    let (code, r) = s.post("/api/reset", "");
    assert_eq!((code, &r["cleared"]), (200, &Value::Bool(true)), "{r}");
    assert_eq!(s.get("/api/status").1["phase"], "idle");
}

#[test]
fn a_controlled_stop_retracts_and_keeps_the_station_ready() {
    let s = Served::start(20.0, TestHooks::default());
    let id = s.post("/api/cycles", r#"{"part": "thesis-part-2", "seed": 4}"#).1["id"].as_u64().unwrap();
    std::thread::sleep(Duration::from_millis(200));
    let (code, a) = s.post("/api/stop", "{}");
    assert_eq!(code, 200, "{a}");
    let done = s.wait_done(id, LIMIT);
    assert_eq!(done["result"]["fault"]["reason"], "stop_requested", "{done}");
    assert!(done["stop_at_s"].as_f64().is_some());
    assert_eq!(s.get("/api/status").1["phase"], "idle", "category 2 keeps power: no reset needed");
    assert_eq!(s.post("/api/stop", "{}").0, 409, "nothing to stop");
}

/// A client that goes away mid-cycle changes nothing: the cycle ends as on the virtual
/// executor. A client that comes back gets a snapshot, then the stream from the snapshot's seq.
#[test]
fn disconnect_and_reconnect_mid_cycle() {
    let s = Served::start(10.0, TestHooks::default());
    let mut ws = s.ws("");
    assert_eq!(ws.next()["type"], "snapshot");
    let id = s.post("/api/cycles", r#"{"part": "thesis-part-3", "seed": 5}"#).1["id"].as_u64().unwrap();
    ws.until(LIMIT, |m| m["type"] == "events");
    drop(ws);
    std::thread::sleep(Duration::from_millis(300));
    let mut again = s.ws("");
    let snap = again.next();
    assert_eq!(snap["type"], "snapshot", "{snap}");
    let seq = snap["seq"].as_u64().unwrap();
    let cycle = &snap["cycle"]["cycle"];
    assert_eq!(cycle["id"], id);
    assert!(snap["cycle"]["events"].as_array().unwrap().iter().any(|e| e["event"] == "phase"), "the snapshot holds the cycle's events so far");
    let next = again.next();
    assert_eq!(next["seq"].as_u64().unwrap(), seq + 1, "the stream goes on from the snapshot: {next}");
    let end = again.until(LIMIT, |m| m["type"] == "cycle_ended");
    assert_eq!(end["cycle_id"], id);
    let virt = virtual_run("thesis-part-3", 5);
    assert_eq!(end["verdict"], verdict_of(&virt));
    assert_eq!(end["result"]["decided_by"], virt.result.decided_by);
}

/// A stalled modelling thread: the servo holds (no push starts while a model is overdue) and,
/// the stall lasting, stops the cycle under control with `planning_overrun`.
#[test]
fn a_stalled_modeller_makes_the_servo_hold_then_stop() {
    let stall = ModelStall { at: 3.0, lasts: Duration::from_millis(1500) };
    let s = Served::start(10.0, TestHooks { record_oracle: true, model_stall: Some(stall) });
    let mut ws = s.ws("");
    let id = s.post("/api/cycles", r#"{"part": "thesis-part-1", "seed": 6}"#).1["id"].as_u64().unwrap();
    let end = ws.until(LIMIT, |m| m["type"] == "cycle_ended");
    let doc = &end["result"];
    assert_eq!(doc["fault"]["reason"], "planning_overrun", "{doc}");
    let waited = doc["fault"]["cost_s"].as_f64().unwrap();
    assert!(waited > 1.0, "stopped once a request waited 1 s: {waited}");
    // No push started after the stall began (the hold), and the slide went back (category 2).
    let snap = s.ws("").next();
    let events = snap["cycle"]["events"].as_array().unwrap();
    let fault_t = events.iter().find(|e| e["event"] == "fault").unwrap()["t"].as_f64().unwrap();
    assert!(events.iter().filter(|e| e["event"] == "push_started").all(|e| e["t"].as_f64().unwrap() < stall.at), "a push started during the stall: {events:?}");
    assert!(fault_t > stall.at + 1.0 && fault_t < stall.at + 1.5, "the stall is found 1 s after it begins: {fault_t}");
    // The controlled stop retracts only as far as loading needs: to the part's park position
    // (issue 13, lever 1), where the next part's approach starts, not back to the far home.
    let trace = s.host().oracle_trace(id).unwrap();
    let last = trace[trace.len() - 1];
    let (station, part) = (load_station("thesis-prototype").unwrap(), load_part("thesis-part-1").unwrap());
    let park = CycleConfig::new(&station, &part).park_position(&ringcenter_sim::SimParams::new(&station, &part).info());
    assert!((last.slide_position - park).abs() < 1e-3, "retracted to the park position {park} m: {} m", last.slide_position);
    assert_eq!(s.get("/api/status").1["phase"], "idle");
}

#[test]
fn bad_requests_get_errors_naming_what_is_wrong() {
    let s = Served::start(50.0, TestHooks::default());
    let field = |body: &str| {
        let (code, v) = s.post("/api/cycles", body);
        assert_eq!(code, 400, "{body}: {v}");
        assert_eq!(v["error"], "bad_request");
        v["field"].as_str().unwrap_or("").to_string()
    };
    assert_eq!(field(r#"{"part": "thesis-part-1", "seed": -1}"#), "seed");
    assert_eq!(field(r#"{"part": "thesis-part-1", "offset_mm": -2}"#), "offset_mm");
    assert_eq!(field(r#"{"part": "thesis-part-1", "offset_mm": 500}"#), "offset_mm");
    assert_eq!(field(r#"{"part": "thesis-part-1", "direction_deg": 1e300}"#), "direction_deg");
    assert_eq!(field(r#"{"part": "no-such-part"}"#), "part");
    assert_eq!(field(r#"{"part": "/etc/passwd"}"#), "part");
    assert_eq!(field(r#"{"part": "name = \"x\"\nmass_kg = \"heavy\""}"#), "part");
    assert_eq!(field(r#"{"seed": 3}"#), "part");
    assert_eq!(field(r#"{"part": "thesis-part-1", "sead": 3}"#), "sead");
    let (code, v) = s.post("/api/cycles", "{not json");
    assert_eq!(code, 400, "{v}");
    let (code, v) = s.post("/api/cycles", &format!(r#"{{"part": "{}"}}"#, "x".repeat(100_000)));
    assert_eq!(code, 413, "{v}");
    assert_eq!(s.get("/api/cycles/abc").0, 400);
    assert_eq!(s.get("/api/cycles/99").0, 404);
    assert_eq!(s.get("/api/nothing").0, 404);
    assert_eq!(s.get("/api/stream").0, 400, "the stream is a WebSocket");
    assert_eq!(s.post("/api/reset", r#"{"client": 1}"#).0, 400);
    // Not HTTP at all, and a request cut short: answered or closed, never a hang.
    let (code, _) = s.raw(b"\x00\x01\x02 garbage\r\n\r\n");
    assert!(code == 400 || code == 0, "{code}");
    let (code, _) = s.raw(b"POST /api/cycles HTTP/1.1\r\nHost: x\r\nContent-Length: 50\r\nConnection: close\r\n\r\n{\"part\"");
    assert!(code == 400 || code == 0, "{code}");
    // Stream frames: text that is not a client message, binary, an oversized frame.
    let mut ws = s.ws("");
    ws.next();
    ws.send("hello");
    assert_eq!(ws.next()["type"], "error");
    ws.send(r#"{"type": "ping"}"#);
    assert_eq!(ws.next()["type"], "pong");
    ws.socket.send(tungstenite::Message::Binary(vec![1u8, 2, 3].into())).unwrap();
    assert_eq!(ws.next()["type"], "error");
    let _ = ws.socket.send(tungstenite::Message::Text("x".repeat(100_000).into()));
    let closed = (0..5).any(|_| !matches!(ws.socket.read(), Ok(tungstenite::Message::Text(_))));
    assert!(closed, "an oversized frame closes that stream");
    // The service is still there.
    assert_eq!(s.get("/api/status").0, 200);
}

#[test]
fn a_token_is_required_and_enforced_beyond_loopback() {
    let token = "s3cret-token-0123456789";
    assert!(ringcenter_service::check_bind(&"0.0.0.0:7878".parse().unwrap(), None).is_err());
    assert!(ringcenter_service::check_bind(&"127.0.0.1:7878".parse().unwrap(), None).is_ok());
    assert!(ringcenter_service::check_bind(&"[::1]:7878".parse().unwrap(), None).is_ok());
    // Bound to every address, reached here over loopback only.
    let s = Served::start_with("0.0.0.0:0", Some(token), 50.0, TestHooks::default());
    let (code, v) = s.get("/api/status");
    assert_eq!(code, 401, "{v}");
    assert_eq!(v["error"], "unauthorized");
    assert_eq!(s.request("GET", "/api/status", None, &[("Authorization", "Bearer wrong-token-0123456789")]).0, 401);
    assert_eq!(s.request("GET", "/api/status", None, &[("Authorization", &format!("Bearer {token}"))]).0, 200);
    assert_eq!(s.get(&format!("/api/status?access_token={token}")).0, 200);
    assert_eq!(s.post("/api/estop", "").0, 401, "commands too");
    assert_eq!(s.get("/").0, 200, "the page itself holds nothing to protect");
    let mut ws = s.ws(&format!("?access_token={token}"));
    assert_eq!(ws.next()["type"], "snapshot");
    assert!(ringcenter_service::http::constant_time_eq(b"abc", b"abc"));
    assert!(!ringcenter_service::http::constant_time_eq(b"abc", b"abd"));
    assert!(!ringcenter_service::http::constant_time_eq(b"abc", b"abcd"));
}

#[test]
fn the_page_is_served_from_the_binary() {
    let s = Served::start(50.0, TestHooks::default());
    let (code, body) = s.get("/");
    assert_eq!(code, 200);
    assert!(body.as_str().unwrap().contains("<title>ringcenter station</title>"));
    assert_eq!(s.get("/assets/none.js").0, 404);
    let (code, schemas) = s.get("/api/schemas");
    assert_eq!(code, 200);
    assert!(schemas["stream_message"].is_object());
}

#[test]
fn the_results_stores_drift_alerts_go_out_on_the_stream() {
    // The hook is the store's (the CLI's `serve` records the cycle and returns the alerts
    // `drift::alerts_raised_by` finds); here it raises one for every cycle.
    let hook: ringcenter_service::FinishedHook = std::sync::Arc::new(|_: &ringcenter_service::FinishedCycle| {
        vec![ringcenter_service::protocol::DriftNotice {
            metric: "friction".into(),
            signal: "ewma_beyond_limit".into(),
            message: "friction up 30 % over the last 12 cycles: clean the table or check the part's surface".into(),
        }]
    });
    let s = Served::start_full("127.0.0.1:0", None, 50.0, TestHooks::default(), Some(hook));
    let mut ws = s.ws("");
    let (code, v) = s.post("/api/cycles", r#"{"part": "thesis-part-1", "seed": 2}"#);
    assert_eq!(code, 201, "{v}");
    let id = v["id"].as_u64().unwrap();
    let ended = ws.until(LIMIT, |m| m["type"] == "cycle_ended");
    assert_eq!(ended["cycle_id"].as_u64(), Some(id));
    let alert = ws.until(Duration::from_secs(10), |m| m["type"] == "drift_alert");
    assert_eq!(alert["cycle_id"].as_u64(), Some(id));
    assert_eq!(alert["alert"]["metric"], "friction");
    assert!(alert["seq"].as_u64() > ended["seq"].as_u64(), "{alert} after {ended}");
}

/// Amplitude of harmonic `k` in evenly spaced bins (the least-squares fit of A cos(k psi +
/// phi), as the form map's own projection).
fn harmonic(bins: &[(f64, f64)], k: f64) -> f64 {
    let n = bins.len() as f64;
    let (mut a, mut b) = (0.0, 0.0);
    for &(deg, v) in bins {
        let (s, c) = (k * deg.to_radians()).sin_cos();
        a += v * c;
        b += v * s;
    }
    2.0 * a.hypot(b) / n
}

/// The part's form reaches the host once the first full-turn model has taught it: a `form`
/// message with the map's 36 bins, the same in the snapshot a client connecting later gets,
/// the last one the cycle's own map at its end, and every model after the first window that
/// subtracts it flagged so.
#[test]
fn the_stream_and_the_snapshot_carry_the_learnt_form_after_the_first_full_turn() {
    // The cycle's own map at its end, from the finished cycle's record.
    let kept = std::sync::Arc::new(std::sync::Mutex::new(None));
    let keep = kept.clone();
    let hook: ringcenter_service::FinishedHook = std::sync::Arc::new(move |f: &ringcenter_service::FinishedCycle| {
        *keep.lock().unwrap() = Some(f.outcome.form.clone());
        Vec::new()
    });
    let s = Served::start_full("127.0.0.1:0", None, 20.0, TestHooks::default(), Some(hook));
    let mut ws = s.ws("");
    assert_eq!(ws.next()["type"], "snapshot");
    // A cycle with pushes well after its first full turn (virtual run: the full-turn model at
    // 7.65 s, four pushes ending from 8.6 s). A light part pushes on its first partial model, so
    // the first full turn is one it turns without a push; most cycles centre on it, and one
    // whose last push ended just after it could, on a loaded machine, get the threaded
    // modeller's answer too late to leave a window after the form was learnt (1 run in 4
    // under a parallel batch with a push 0.35 s after it; 3 in 6 with none after it once
    // light parts pushed up to the slide's speed).
    let id = s.post("/api/cycles", r#"{"part": "thesis-part-1", "seed": 2, "offset_mm": 18.0, "direction_deg": 40.107}"#).1["id"].as_u64().unwrap();
    let mut events: Vec<Value> = Vec::new();
    let mut forms: Vec<Value> = Vec::new();
    // Up to the first form message, then a second client: its snapshot holds the newest form.
    let first = ws.until(LIMIT, |m| {
        if m["type"] == "events" {
            events.extend(m["events"].as_array().unwrap().iter().cloned());
        }
        m["type"] == "form"
    });
    assert_eq!(first["cycle_id"].as_u64(), Some(id));
    forms.push(first.clone());
    let snap = s.ws("").next();
    assert_eq!(snap["type"], "snapshot");
    let snap_seq = snap["seq"].as_u64().unwrap();
    let end = ws.until(LIMIT, |m| {
        if m["type"] == "events" {
            events.extend(m["events"].as_array().unwrap().iter().cloned());
        }
        if m["type"] == "form" {
            forms.push(m.clone());
        }
        m["type"] == "cycle_ended"
    });
    assert_eq!(end["verdict"], "ok", "{end}");
    let newest_then = forms.iter().rfind(|f| f["seq"].as_u64().unwrap() <= snap_seq).unwrap();
    assert_eq!(snap["cycle"]["form"], newest_then["form"], "the snapshot's form is the newest the stream had sent");

    // Learnt from the first valid model over a full turn: the form comes with or after it.
    let models: Vec<&Value> = events.iter().filter(|e| e["event"] == "model").collect();
    // A model covers its span plus one sample spacing (`Estimate::covered`: span n / (n - 1));
    // a light part may push on the very model that completes the turn (issue 13, lever 2), whose
    // span is then a step short of 360 deg.
    let covered = |m: &Value| {
        let n = m["points"].as_f64().unwrap();
        m["span_deg"].as_f64().unwrap() * n / (n - 1.0)
    };
    let teacher = models.iter().find(|m| m["valid"] == true && covered(m) >= 360.0 - 1e-6).expect("a full-turn model");
    assert!(first["t"].as_f64().unwrap() >= teacher["t"].as_f64().unwrap(), "the form at {} before the model that taught it at {}", first["t"], teacher["t"]);
    let bins_of = |form: &Value| -> Vec<(f64, f64)> {
        form["bins"].as_array().unwrap().iter().map(|b| (b["angle_deg"].as_f64().unwrap(), b["form_um"].as_f64().unwrap())).collect()
    };
    let form = &first["form"];
    assert_eq!(form["revolutions"], 1);
    assert_eq!(form["step_deg"].as_f64(), Some(10.0));
    let bins = bins_of(form);
    assert_eq!(bins.len(), 36);
    for (k, (deg, _)) in bins.iter().enumerate() {
        assert!((deg - (k as f64 + 0.5) * 10.0).abs() < 1e-9, "bin {k} at {deg} deg");
    }
    // It is the part's form: thesis-part-1 has 2 and 3 UPR (presets/parts/thesis-part-1.toml)
    // and nothing else below its roughness (50 UPR and up); those two are the map's strongest
    // orders. Its offset and radius are projected out.
    let mut orders: Vec<(f64, usize)> = (2..18).map(|k| (harmonic(&bins, k as f64), k)).collect();
    orders.sort_by(|a, b| b.0.total_cmp(&a.0));
    eprintln!("learnt form, strongest orders (um, UPR): {:?}", &orders[..4]);
    let mut top: Vec<usize> = orders[..2].iter().map(|o| o.1).collect();
    top.sort();
    assert_eq!(top, vec![2, 3], "{orders:?}");
    let mean = bins.iter().map(|b| b.1).sum::<f64>() / 36.0;
    assert!(harmonic(&bins, 1.0) < 1e-9 && mean.abs() < 1e-9, "the map's offset and radius are projected out");
    // The last message is the cycle's own map at its end, bin for bin.
    let map = kept.lock().unwrap().clone().expect("the finished cycle's record");
    let last = forms.last().unwrap();
    assert_eq!(last["form"]["revolutions"].as_u64(), Some(map.revolutions() as u64));
    let sent = bins_of(&last["form"]);
    assert_eq!(sent.len(), map.profile().len());
    // (To the last digit or so: JSON text read back.)
    for ((deg, um), held) in sent.iter().zip(map.profile()) {
        assert!((um - held * 1e6).abs() < 1e-12, "bin at {deg} deg: {um} um sent, the map holds {} um", held * 1e6);
    }

    // The models say what their fit is about: as measured up to the first window that
    // starts with the form learnt (at a push's end), with the form subtracted after it.
    let pushes: Vec<f64> = events.iter().filter(|e| e["event"] == "push_done").map(|e| e["t"].as_f64().unwrap()).collect();
    let after = last["form"]["subtracted_after_s"].as_f64().expect("the windows after the first push subtract the form");
    assert!(pushes.contains(&after), "the first corrected window starts at a push's end ({after} s; pushes ended at {pushes:?})");
    assert!(after >= teacher["t"].as_f64().unwrap());
    for m in &models {
        let t = m["t"].as_f64().unwrap();
        assert_eq!(m["form_subtracted"], Value::Bool(t > after), "model at {t} s, form subtracted after {after} s");
    }
    assert!(models.iter().any(|m| m["form_subtracted"] == true));
}

/// The servo thread's hand-over of the form is a copy: making the frame allocates nothing
/// (this binary counts allocations, tests/common), and the latest-value buffer it is written
/// to moves it in.
#[test]
fn the_form_frame_is_made_without_allocating() {
    use ringcenter_station::executor_rt::FormFrame;
    use ringcenter_station::form::{FormMap, BINS};
    use ringcenter_station::rt::alloc_count;
    let mut map = FormMap::new(BINS);
    let empty = alloc_count::counting(|| FormFrame::of(&map, None));
    assert_eq!(empty.1, 0);
    assert!(!empty.0.complete && empty.0.revolutions == 0);
    map.add_revolution((0..720).map(|k| {
        let t = std::f64::consts::TAU * k as f64 / 720.0;
        (t, 1e-6 * (3.0 * t).cos())
    }));
    let (frame, allocations) = alloc_count::counting(|| FormFrame::of(&map, Some(1.5)));
    assert!(alloc_count::installed());
    assert_eq!(allocations, 0, "making the frame allocated");
    assert!(frame.complete && frame.revolutions == 1 && frame.subtracted_after == Some(1.5));
    assert_eq!(&frame.profile[..], map.profile());
}
