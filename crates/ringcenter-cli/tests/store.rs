//! The results store from the command line: `run --db` and `batch --db` record, `history`,
//! `show`, `export`, `replay` and `drift` read, the report regenerated from the record is the
//! report of the run, and bad input is named before anything runs.

use serde_json::Value;
use std::path::Path;
use std::process::{Command, Output};

fn ringcenter(args: &[&str]) -> Output {
    // A fixed report date, so `run --report` and `show --report` print the same header.
    Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(args).env("SOURCE_DATE_EPOCH", "1797465600").output().expect("the binary runs")
}

fn text(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn err(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn recorded_cycles_are_listed_shown_exported_replayed_and_charted() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("cycles.sqlite");
    let run_report = dir.path().join("run.html");
    let out = ringcenter(&["run", "--seed", "4", "--db", s(&db), "--serial", "SN-0042", "--report", s(&run_report)]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    let said = text(&out);
    let id = said.lines().last().and_then(|l| l.strip_prefix("recorded as ")).and_then(|l| l.split_whitespace().next()).expect(&said).to_string();
    let out = ringcenter(&["batch", "--part", "thesis-part-1", "--cycles", "3", "--seed", "9", "--db", s(&db), "--json"]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));

    let out = ringcenter(&["history", "--db", s(&db), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let cycles = v["cycles"].as_array().unwrap();
    assert_eq!((v["schema_version"].as_u64(), cycles.len()), (Some(1), 4));
    assert_eq!(cycles[0]["id"], id.as_str());
    assert_eq!(cycles[0]["serial"], "SN-0042");
    assert_eq!(cycles.iter().filter(|c| c["seed"].is_u64()).count(), 4);
    let out = ringcenter(&["history", "--db", s(&db), "--limit", "2", "--csv"]);
    assert_eq!(text(&out).lines().count(), 3, "{}", text(&out));
    let out = ringcenter(&["history", "--db", s(&db), "--verdict", "not_decidable"]);
    assert!(text(&out).starts_with("0 cycles in"), "{}", text(&out));
    let out = ringcenter(&["history", "--db", s(&db), "--since", "2000-01-01", "--part", "thesis-part-1"]);
    assert!(text(&out).starts_with("4 cycles in") && text(&out).contains(&id), "{}", text(&out));

    // The report made from the record alone is the report the run wrote.
    let shown = dir.path().join("shown.html");
    let out = ringcenter(&["show", &id, "--db", s(&db), "--report", s(&shown)]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    assert!(text(&out).contains("serial SN-0042") && text(&out).contains("decided by"), "{}", text(&out));
    assert_eq!(std::fs::read(&shown).unwrap(), std::fs::read(&run_report).unwrap());

    let out = ringcenter(&["replay", &id, "--db", s(&db)]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out));
    assert!(text(&out).contains("reproduced exactly"), "{}", text(&out));

    let out = ringcenter(&["export", "--db", s(&db), "--format", "dfq"]);
    assert!(out.stdout.starts_with(b"K0100 5\r\n") && text(&out).contains("K0014/1 SN-0042\r\n"), "{}", text(&out));
    let out = ringcenter(&["export", "--db", s(&db), "--format", "json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["results"][0]["ResultMetaData"]["ResultId"], id.as_str());
    assert_eq!(v["results"][0]["ResultMetaData"]["ResultEvaluation"], "OK");
    let csv_file = dir.path().join("e.csv");
    let out = ringcenter(&["export", "--db", s(&db), "--format", "csv", "--output", s(&csv_file)]);
    assert_eq!(out.status.code(), Some(0), "{}", err(&out));
    assert_eq!(std::fs::read_to_string(&csv_file).unwrap().lines().count(), 5);

    let out = ringcenter(&["drift", "--db", s(&db), "--json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["groups"][0]["cycles"], 4);
    assert_eq!(v["groups"][0]["trends"][0]["metric"], "friction");
    let out = ringcenter(&["drift", "--db", s(&db)]);
    assert!(text(&out).contains("learning (4 of 30)"), "{}", text(&out));
}

#[test]
fn store_errors_name_the_value_and_nothing_runs() {
    let dir = tempfile::tempdir().unwrap();
    let db = dir.path().join("c.sqlite");
    let absent = dir.path().join("absent.sqlite");
    for (args, says) in [
        (vec!["history", "--db", s(&absent)], "no results store at"),
        (vec!["history", "--db", s(&db), "--since", "yesterday"], "--since \"yesterday\""),
        (vec!["history", "--db", s(&db), "--verdict", "good"], "--verdict \"good\""),
        (vec!["history", "--db", s(&db), "--limit", "0"], "--limit 0"),
        (vec!["show", "01MA28212G0003SS1PPV8F4AQ8", "--db", s(&db)], "no cycle 01MA28212G0003SS1PPV8F4AQ8"),
        (vec!["show", "not-an-id", "--db", s(&db)], "\"not-an-id\" is not a cycle id"),
        (vec!["drift", "--db", s(&db), "--baseline", "3"], "--baseline 3"),
        (vec!["run", "--db", "/proc/ringcenter-cli-test.sqlite"], "/proc/ringcenter-cli-test.sqlite"),
        (vec!["run", "--db", s(&db), "--serial", ""], "--serial"),
        (vec!["batch", "--part", "thesis-part-1", "--db", s(&dir.path().join("no/dir/c.sqlite"))], "does not exist"),
    ] {
        if args[0] != "run" && args[0] != "batch" && !db.exists() {
            let out = ringcenter(&["run", "--db", s(&db), "--offset-mm", "2"]);
            assert_eq!(out.status.code(), Some(0), "{}", err(&out));
        }
        let out = ringcenter(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {}", err(&out));
        assert!(err(&out).contains(says), "{args:?}: {}", err(&out));
        if args[0] == "run" || args[0] == "batch" {
            assert!(text(&out).is_empty(), "{args:?} ran: {}", text(&out));
        }
    }
}
