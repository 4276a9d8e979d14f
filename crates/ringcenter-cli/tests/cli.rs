//! The `ringcenter` binary as a user meets it: exit codes, one JSON object on stdout, clear
//! errors naming the value and where it came from, determinism.

use serde_json::Value;
use std::process::{Command, Output};

fn ringcenter(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(args).output().expect("the binary runs")
}

fn json(out: &Output) -> Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("not one JSON object ({e}): {}", String::from_utf8_lossy(&out.stdout)))
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn run_json_has_the_documented_keys_and_exit_code_follows_the_outcome() {
    let out = ringcenter(&["run", "--json", "--offset-mm", "3", "--direction-deg", "40"]);
    let v = json(&out);
    for k in [
        "centered",
        "fault",
        "final_offset_true_um",
        "final_offset_estimated_um",
        "cycle_time_s",
        "pushes",
        "overshoots",
        "wall_time_s",
        "pushes_log",
        "feedforward",
    ] {
        assert!(v.get(k).is_some(), "missing key {k}");
    }
    let code = out.status.code().unwrap();
    match (v["fault"].is_null(), v["centered"].as_bool().unwrap()) {
        (false, _) => assert_eq!(code, 3),
        (true, true) => assert_eq!(code, 0),
        (true, false) => assert_eq!(code, 1),
    }
    if v["centered"].as_bool().unwrap() {
        // A centred part is within tolerance by the simulator's truth too.
        assert!(v["final_offset_true_um"].as_f64().unwrap() <= 2.5);
    }
}

#[test]
fn same_seed_same_json_apart_from_the_wall_clock() {
    let strip = |o: &Output| {
        let mut v = json(o);
        v.as_object_mut().unwrap().remove("wall_time_s");
        serde_json::to_string(&v).unwrap()
    };
    let a = ringcenter(&["run", "--json", "--seed", "5"]);
    let b = ringcenter(&["run", "--json", "--seed", "5"]);
    assert!(strip(&a) == strip(&b), "two runs with seed 5 differ");
    let c = ringcenter(&["sim", "push", "--json", "--part", "thesis-part-2", "--velocity-mm-per-min", "900"]);
    let d = ringcenter(&["sim", "push", "--json", "--part", "thesis-part-2", "--velocity-mm-per-min", "900"]);
    assert_eq!(c.stdout, d.stdout);
}

#[test]
fn impossible_flags_exit_2_before_anything_runs() {
    for (args, needle) in [
        (vec!["run", "--offset-mm", "70"], "--offset-mm 70"),
        (vec!["run", "--tolerance-um", "-1"], "--tolerance-um -1"),
        (vec!["run", "--part", "thesis-part-9"], "thesis-part-9"),
        (vec!["run", "--fixed-velocity-mm-per-min", "99999"], "--fixed-velocity-mm-per-min"),
        (vec!["batch", "--part", "thesis-part-1", "--cycles", "0"], "--cycles"),
        (vec!["sim", "push", "--velocity-mm-per-min", "9000"], "9000"),
        (vec!["sim", "push", "--bandstop-hz", "40,5"], "--bandstop-hz"),
    ] {
        let out = ringcenter(&args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
        assert!(out.stdout.is_empty(), "{args:?} printed to stdout");
    }
}

#[test]
fn a_bad_preset_file_names_file_line_and_key() {
    let dir = std::env::temp_dir().join(format!("ringcenter-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad-part.toml");
    std::fs::write(&path, "mass_kg = 0.8\nouter_diameter_mm = 100\nmu_static = -0.2\n").unwrap();
    let p = path.to_str().unwrap();
    let out = ringcenter(&["run", "--part", p]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("bad-part.toml") && e.contains("line 3") && e.contains("mu_static"), "{e}");
    std::fs::write(&path, "mass_kg = 0.8\nouter_diameter_mm = 100\nmu_static = 0.2\ncolor = 1\n").unwrap();
    let out = ringcenter(&["sim", "push", "--part", p]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("line 4") && stderr(&out).contains("color"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sim_push_json_keys() {
    let v = json(&ringcenter(&["sim", "push", "--json", "--part", "thesis-part-4", "--velocity-mm-per-min", "600"]));
    for k in [
        "max_free_sliding_um",
        "final_free_sliding_um",
        "contact_losses",
        "peak_force_n",
        "force_dominant_hz",
        "part_displacement_um",
        "force_swing_n",
        "contact_losses_after_first_contact",
        "position_fluctuation_um",
    ] {
        assert!(v[k].is_number(), "missing {k}");
    }
}

#[test]
fn fit_and_roundness_read_the_example_profile() {
    let csv = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/roundness-example.csv");
    let v = json(&ringcenter(&["fit", csv, "--method", "geometric", "--json"]));
    assert_eq!(v["method"], "geometric");
    assert!(v["radius_mm"].as_f64().unwrap() > 61.9 && v["radius_mm"].as_f64().unwrap() < 62.0);
    let v = json(&ringcenter(&["roundness", csv, "--json"]));
    for k in ["lsc", "mzc", "mcc", "mic"] {
        assert!(v[k]["ront_um"].as_f64().unwrap() > 0.0, "{k}");
    }
    // The minimum zone is the smallest zone of all references.
    let mzc = v["mzc"]["ront_um"].as_f64().unwrap();
    assert!(["lsc", "mcc", "mic"].iter().all(|k| v[k]["ront_um"].as_f64().unwrap() >= mzc - 1e-9));
}

#[test]
fn fit_names_the_bad_line() {
    let dir = std::env::temp_dir().join(format!("ringcenter-fit-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("bad.csv");
    std::fs::write(&path, "angle_deg,radius_mm\n0,50\n10,50.001\nten,50\n").unwrap();
    let out = ringcenter(&["fit", path.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("line 4"), "{}", stderr(&out));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn report_is_one_self_contained_html_file() {
    let path = std::env::temp_dir().join(format!("ringcenter-report-{}.html", std::process::id()));
    let out = ringcenter(&["run", "--seed", "2", "--report", path.to_str().unwrap()]);
    assert!(out.status.code().unwrap() <= 1);
    let html = std::fs::read_to_string(&path).unwrap();
    assert!(html.starts_with("<!DOCTYPE html>") && html.contains("<svg") && !html.contains("src=\"http"));
    assert!(html.contains("Centering history") && html.contains("Feed-forward record"));
    std::fs::remove_file(&path).ok();
}

#[test]
fn feedforward_mmc_matches_the_true_largest_radius() {
    // Issue 7 item 5: the record's MMC (about the part's own centre, runout removed, the
    // probe's presliding deflection of the part added back) within 1 um of the simulator's truth.
    for part in ["thesis-part-1", "thesis-part-3", "rondcom-ring-123.88"] {
        let v = json(&ringcenter(&["run", "--json", "--part", part, "--seed", "1", "--offset-mm", "4"]));
        let f = &v["feedforward"];
        assert!(f.is_object(), "{part}: no feed-forward record");
        let err_um = (f["mmc_radius_about_centre_mm"].as_f64().unwrap() - f["mmc_radius_true_mm"].as_f64().unwrap()) * 1e3;
        assert!(err_um.abs() < 1.0, "{part}: MMC off the truth by {err_um} um");
        assert!(f["runout"]["peak_agrees"].as_bool().unwrap(), "{part}: runout peak not where R / R_tip puts it");
    }
}

#[test]
fn roundness_refuses_bad_profiles_naming_the_line() {
    let dir = std::env::temp_dir().join(format!("ringcenter-round-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let write = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).unwrap();
        p.to_str().unwrap().to_string()
    };
    let full: String = (0..36).map(|k| format!("{},{}\n", k * 10, 50.0 + 0.001 * ((k * 7) % 5) as f64)).collect();
    let few = write("few.csv", "angle_deg,radius_mm\n0,50\n90,50\n180,50\n");
    let dup = write("dup.csv", &format!("angle_deg,radius_mm\n{full}30,50.002\n"));
    let nan = write("nan.csv", &format!("angle_deg,radius_mm\n{}", full.replacen("50.001", "NaN", 1)));
    let half: String = (0..18).map(|k| format!("{},{}\n", k * 10, 50.0)).collect();
    let half = write("half.csv", &format!("angle_deg,radius_mm\n{half}"));
    for (file, needle) in [(&few, "8"), (&dup, "line"), (&nan, "line"), (&half, "revolution")] {
        let out = ringcenter(&["roundness", file]);
        assert_eq!(out.status.code(), Some(2), "{file}: {}", stderr(&out));
        assert!(stderr(&out).contains(needle), "{file}: {}", stderr(&out));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_part_the_station_cannot_hold_is_refused_before_motion_with_exit_2() {
    let dir = std::env::temp_dir().join(format!("ringcenter-refuse-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let part = dir.join("feather.toml");
    std::fs::write(&part, "mass_kg = 0.1\nouter_diameter_mm = 80\nmu_static = 0.15\n").unwrap();
    let out = ringcenter(&["run", "--part", part.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    let e = stderr(&out);
    // One line naming the part's force budget, the probe's force and what would make it work.
    assert_eq!(e.trim().lines().count(), 1, "{e}");
    assert!(e.contains("0.1 kg") && e.contains("0.14 N") && e.contains("a gauge of at most"), "{e}");
    assert!(out.stdout.is_empty());
}
