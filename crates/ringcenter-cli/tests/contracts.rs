//! The contracts a script builds on (issue 17): each command's `--json` output against the
//! JSON Schema `ringcenter schema` prints, the exit codes, errors as one JSON object under
//! `--json`, the software version in every document, a cycle's trace read back by `fit` and
//! `roundness`, and messages that name the value and what to do.

use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

fn ringcenter(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(args).output().expect("the binary runs")
}

fn stdout_json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("stdout is not one JSON object ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// Validates `instance` against `ringcenter schema DOCUMENT`.
fn check_schema(document: &str, instance: &Value) {
    let out = ringcenter(&["schema", document]);
    assert_eq!(out.status.code(), Some(0), "schema {document}: {}", stderr(&out));
    let schema = stdout_json(&out);
    let validator = jsonschema::validator_for(&schema).unwrap_or_else(|e| panic!("schema {document} is not a valid schema: {e}"));
    let errors: Vec<String> = validator.iter_errors(instance).map(|e| format!("{} at {}", e, e.instance_path())).collect();
    assert!(errors.is_empty(), "{document} output does not match its schema:\n{}\n{instance}", errors.join("\n"));
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ringcenter-contracts-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn version() -> String {
    let out = ringcenter(&["--version"]);
    String::from_utf8(out.stdout).unwrap().trim().strip_prefix("ringcenter ").expect("`ringcenter VERSION`").to_string()
}

const EXAMPLE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/roundness-example.csv");

#[test]
fn every_json_output_matches_its_schema_and_names_the_software() {
    let version = version();
    assert!(version.starts_with(env!("CARGO_PKG_VERSION")), "{version}");
    let cases: Vec<(&str, Vec<&str>, i32)> = vec![
        ("run", vec!["run", "--json", "--offset-mm", "3", "--direction-deg", "40"], 0),
        // A fault: the cycle's timeout (exit 3), its figures in the fault record.
        ("run", vec!["run", "--json", "--timeout-s", "3"], 3),
        ("batch", vec!["batch", "--json", "--part", "thesis-part-1", "--part", "thesis-part-2", "--cycles", "2"], 0),
        ("sim-push", vec!["sim", "push", "--json"], 0),
        ("sim-push", vec!["sim", "push", "--json", "--bandstop-hz", "auto", "--gap-um", "20"], 0),
        ("fit", vec!["fit", EXAMPLE, "--json"], 0),
        ("fit", vec!["fit", EXAMPLE, "--json", "--method", "geometric", "--validity"], 0),
        ("roundness", vec!["roundness", EXAMPLE, "--json"], 0),
        ("roundness", vec!["roundness", EXAMPLE, "--json", "--roller-radius-mm", "3.75", "--part-radius-mm", "61.94", "--band-upr", "2,50"], 0),
        ("roundness", vec!["roundness", EXAMPLE, "--json", "--filter", "none"], 0),
        ("pointing", vec!["pointing", "--json", "--step-mm", "0.1,-0.05"], 0),
        ("pointing-tune-pid", vec!["pointing", "--tune-pid", "--json", "--step-mm", "0.1", "--duration-s", "1"], 0),
    ];
    for (document, args, code) in cases {
        let out = ringcenter(&args);
        assert_eq!(out.status.code(), Some(code), "{args:?}: {}", stderr(&out));
        let v = stdout_json(&out);
        check_schema(document, &v);
        assert_eq!(v["schema_version"], 1, "{args:?}");
        assert_eq!(v["software_version"], version.as_str(), "{args:?}");
    }
}

#[test]
fn every_push_record_has_every_key() {
    // Seed 2 has pushes with and without a friction estimate.
    let v = stdout_json(&ringcenter(&["run", "--json", "--seed", "2"]));
    let log = v["pushes_log"].as_array().unwrap();
    let keys = |r: &Value| r.as_object().unwrap().keys().cloned().collect::<Vec<_>>();
    assert!(log.len() >= 2);
    assert!(log.iter().all(|r| keys(r) == keys(&log[0])), "pushes differ in their keys");
    assert!(log.iter().any(|r| r["mu_static_estimate"].is_null()) && log.iter().any(|r| r["mu_static_estimate"].is_number()));
}

#[test]
fn exit_codes_say_how_the_job_ended() {
    // 1: a step that never settles (a PID with no gain never moves).
    let out = ringcenter(&["pointing", "--controller", "pid", "--kp", "0", "--ki", "0", "--kd", "0", "--step-mm", "0.1"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(String::from_utf8_lossy(&out.stdout).contains("never"));
    // 1: --validity on a short noisy arc that no band validates.
    let arc = temp("arc.csv");
    let rows: String = (0..20).map(|k| format!("{k},{}\n", 50.0 + 0.01 * ((k * 7) % 5) as f64)).collect();
    std::fs::write(&arc, format!("angle_deg,radius_mm\n{rows}")).unwrap();
    let out = ringcenter(&["fit", arc.to_str().unwrap(), "--validity", "--floor-um", "0.001", "--epsilon", "0.0001", "--json"]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(stdout_json(&out)["valid_after_deg"].is_null());
    // 3: the cycle's timeout is a fault, not bad input.
    let out = ringcenter(&["run", "--timeout-s", "3"]);
    assert_eq!(out.status.code(), Some(3));
    assert!(String::from_utf8_lossy(&out.stdout).contains("not ok: FAULT timeout (after_s 3.0)"), "{}", String::from_utf8_lossy(&out.stdout));
    // 3: an output that cannot be written, the cycle having run.
    let out = ringcenter(&["run", "--json", "--trace", "/nonexistent-dir/t.csv"]);
    assert_eq!(out.status.code(), Some(3));
    let e: Value = serde_json::from_str(stderr(&out).trim()).unwrap();
    assert_eq!(e["error"]["kind"], "io");
    assert!(e["error"]["message"].as_str().unwrap().starts_with("--trace /nonexistent-dir/t.csv: cannot write"), "{e}");
    // Every command's --help states the codes.
    for cmd in [&["run"][..], &["batch"], &["sim", "push"], &["fit"], &["roundness"], &["pointing"], &["schema"], &[]] {
        let out = ringcenter(&[cmd, &["--help"]].concat());
        let help = String::from_utf8_lossy(&out.stdout);
        assert!(help.contains("Exit codes:") && help.contains("2  bad input") && help.contains("3  a fault"), "{cmd:?}: {help}");
    }
}

#[test]
fn under_json_an_error_is_one_object_on_stderr() {
    for (args, kind, code, needle) in [
        (vec!["run", "--json", "--offset-mm", "70"], "bad_input", 2, "--offset-mm 70"),
        (vec!["fit", "/nonexistent.csv", "--json"], "bad_input", 2, "/nonexistent.csv: cannot read"),
        (vec!["run", "--json", "--no-such-flag"], "bad_input", 2, "--no-such-flag"),
        (vec!["sim", "push", "--json", "--seed", "-1"], "bad_input", 2, "0 to 18446744073709551615"),
    ] {
        let out = ringcenter(&args);
        assert_eq!(out.status.code(), Some(code), "{args:?}");
        assert!(out.stdout.is_empty(), "{args:?} printed on stdout");
        let text = stderr(&out);
        assert_eq!(text.trim().lines().count(), 1, "{args:?}: not one line: {text}");
        let e: Value = serde_json::from_str(text.trim()).unwrap_or_else(|err| panic!("{args:?}: not JSON ({err}): {text}"));
        check_schema("error", &e);
        assert_eq!((e["error"]["kind"].as_str(), e["error"]["exit_code"].as_i64()), (Some(kind), Some(code as i64)), "{args:?}");
        assert!(e["error"]["message"].as_str().unwrap().contains(needle), "{args:?}: {e}");
    }
}

#[test]
fn a_cycle_trace_is_read_by_fit_and_roundness() {
    let trace = temp("trace.csv");
    let t = trace.to_str().unwrap();
    let run = stdout_json(&ringcenter(&["run", "--json", "--part", "thesis-part-3", "--seed", "4", "--trace", t]));
    assert_eq!(run["centered"], true);
    // The whole trace fits (the part moved between pushes, so the figure is a blend of them).
    let out = ringcenter(&["fit", t]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    // The final revolution is the part as the cycle left it: centred.
    let fit = stdout_json(&ringcenter(&["fit", t, "--last-revolution", "--json"]));
    check_schema("fit", &fit);
    assert_eq!(fit["rows"], "last_revolution");
    let ff = &run["feedforward"];
    // The probe's radius, before the record's correction for the gauging force's deflection of
    // the part (well under a micrometre), so within 1 um of the record's least-squares radius.
    assert!((fit["radius_mm"].as_f64().unwrap() - ff["lsc"]["radius_mm"].as_f64().unwrap()).abs() < 1e-3, "{fit} {ff}");
    assert!(fit["offset_um"].as_f64().unwrap() < 2.5, "{fit}");
    // Roundness of the same turn with the roller's runout removed, as the feed-forward record
    // does: the trace's 1 nm and 1e-4 deg quantisation leaves the minimum zone within 0.01 um.
    let mean_radius = fit["radius_mm"].as_f64().unwrap().to_string();
    let args = ["roundness", t, "--last-revolution", "--json", "--roller-radius-mm", "3.75", "--part-radius-mm", &mean_radius];
    let out = ringcenter(&args);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let round = stdout_json(&out);
    check_schema("roundness", &round);
    assert_eq!(round["points"], ff["points"]);
    let (a, b) = (round["mzc"]["ront_um"].as_f64().unwrap(), ff["mzc"]["ront_um"].as_f64().unwrap());
    assert!((a - b).abs() < 0.01, "RONt from the trace {a} um, in the record {b} um");
    // Without --last-revolution the many turns of the trace are refused, with the way out.
    let out = ringcenter(&["roundness", t]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("more than one revolution") && stderr(&out).contains("--last-revolution"), "{}", stderr(&out));
}

#[test]
fn messages_name_the_value_and_what_to_do() {
    let out = ringcenter(&["run", "--part", "thesis-part-1.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("--part thesis-part-1.toml: no such file") && stderr(&out).contains("--part thesis-part-1 (without .toml)"),
        "{}",
        stderr(&out)
    );
    let out = ringcenter(&["run", "--seed", "-1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("'-1' for '--seed") && stderr(&out).contains("whole number from 0 to 18446744073709551615"), "{}", stderr(&out));
    let out = ringcenter(&["pointing", "--controller", "ppr", "--ki", "3"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--ki 3 is a PID gain") && stderr(&out).contains("--controller pid"), "{}", stderr(&out));
    let out = ringcenter(&["pointing", "--tune-pid", "--kp", "2"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("--kp 2: not used by --tune-pid"), "{}", stderr(&out));
    let out = ringcenter(&["push"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("ringcenter sim push"), "{}", stderr(&out));
    // A shaped push starts at the part unless told otherwise, and a gap is warned about.
    let v = stdout_json(&ringcenter(&["sim", "push", "--json", "--bandstop-hz", "auto"]));
    assert_eq!((v["gap_um"].as_f64(), v["warnings"].as_array().map(Vec::len)), (Some(0.0), Some(0)), "{v}");
    let out = ringcenter(&["sim", "push", "--bandstop-hz", "auto", "--gap-um", "200"]);
    assert_eq!(out.status.code(), Some(0));
    assert!(stderr(&out).starts_with("warning: --bandstop-hz auto with --gap-um 200"), "{}", stderr(&out));
}
