//! Fuzzing the command line (issue 12): presets mutated key by key with hostile numbers, probe
//! CSV files with hostile rows, and hostile flag values, on a fixed seed and a bounded number of
//! cases (PROPTEST_CASES explores more). Every run must end without a panic, within a time
//! bound, and never exit 0 with a non-finite figure. The regression corpus
//! (tests/fuzz-corpus.txt) and the cases (named tests below) run every time.

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// No run may take longer, s (a full default cycle takes under a second of wall time).
const TIME_BOUND: Duration = Duration::from_secs(60);

/// Numbers that broke something once, or could.
const HOSTILE: &[&str] = &["0", "-1", "1e308", "-1e308", "5e-324", "1e-12", "4294967295", "4294967296", "nan", "inf", "-inf", "1.7e308"];

/// Figures an exit 0 must give as finite numbers when its JSON has them.
const KEY_FIGURES: &[&str] = &["offset_um", "radius_mm", "offset_uncertainty_um", "final_offset_true_um", "cycle_time_s", "total_time_s", "mmc_radius_mm"];

struct Ran {
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

fn ringcenter(args: &[String]) -> Ran {
    let mut child = Command::new(env!("CARGO_BIN_EXE_ringcenter"))
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let start = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            let (mut stdout, mut stderr) = (String::new(), String::new());
            child.stdout.take().unwrap().read_to_string(&mut stdout).unwrap();
            child.stderr.take().unwrap().read_to_string(&mut stderr).unwrap();
            return Ran { code: status.code(), stdout, stderr };
        }
        if start.elapsed() > TIME_BOUND {
            let _ = child.kill();
            panic!("ringcenter {args:?} still running after {TIME_BOUND:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The properties every run must have.
fn check(args: &[String]) -> Ran {
    let r = ringcenter(args);
    assert!(!r.stderr.contains("panicked"), "ringcenter {args:?} panicked:\n{}", r.stderr);
    // 0 good, 1 negative, 2 bad input, 3 a fault (src/exit.rs): anything else is a crash.
    assert!(matches!(r.code, Some(0..=3)), "ringcenter {args:?} ended with {:?}:\n{}", r.code, r.stderr);
    if r.code == Some(0) {
        assert!(!r.stdout.contains("NaN") && !r.stdout.contains("inf"), "ringcenter {args:?} exited 0 with a non-finite figure:\n{}", r.stdout);
        // JSON writes a non-finite number as null: the key figures must be numbers.
        if let Ok(v) = serde_json::from_str::<serde_json::Value>(&r.stdout) {
            for key in KEY_FIGURES {
                if let Some(x) = v.get(key) {
                    assert!(x.as_f64().is_some_and(f64::is_finite), "ringcenter {args:?} exited 0 with {key} = {x}");
                }
            }
        }
    }
    r
}

fn temp(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("ringcenter-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(str::to_string).collect()
}

fn good_csv() -> PathBuf {
    let rows: String = (0..360).map(|i| format!("{i},{}\n", 50.0 + 0.01 * (i as f64).to_radians().cos() + 1e-5 * ((i * 7919) % 13) as f64)).collect();
    temp("good.csv", &format!("angle_deg,radius_mm\n{rows}"))
}

fn seeded(cases: u32) -> Config {
    let mut c = Config::default();
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = RngSeed::Fixed(20261217);
    }
    c.cases = std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(cases);
    c.failure_persistence = None;
    c
}

#[test]
fn the_corpus() {
    let csv = good_csv();
    let corpus = include_str!("fuzz-corpus.txt");
    for line in corpus.lines().filter(|l| !l.trim().is_empty() && !l.starts_with('#')) {
        let r = check(&args(&line.replace("{csv}", &csv.display().to_string())));
        assert_eq!(r.code, Some(2), "{line}: every corpus line is bad input: {}", r.stderr);
    }
}

/// A numeric `key = value` line of a preset, mutated to a hostile value: refused at load with
/// the key named, or run to an end.
#[test]
fn mutated_presets() {
    let station = ringcenter_presets::BUILTIN_STATIONS[0].1;
    let part = ringcenter_presets::BUILTIN_PARTS[0].1;
    let numeric = |text: &str| -> Vec<usize> {
        text.lines()
            .enumerate()
            .filter(|(_, l)| l.split_once(" = ").is_some_and(|(_, v)| v.trim_start().starts_with(|c: char| c.is_ascii_digit() || c == '-')))
            .map(|(i, _)| i)
            .collect()
    };
    let (s_lines, p_lines) = (numeric(station), numeric(part));
    let mut runner = TestRunner::new(seeded(16));
    let strategy = (any::<bool>(), any::<prop::sample::Index>(), prop::sample::select(HOSTILE));
    runner
        .run(&strategy, |(in_station, line, value)| {
            let (text, lines) = if in_station { (station, &s_lines) } else { (part, &p_lines) };
            let i = lines[line.index(lines.len())];
            let mutated: Vec<String> =
                text.lines().enumerate().map(|(k, l)| if k == i { format!("{} = {value}", l.split_once(" = ").unwrap().0) } else { l.to_string() }).collect();
            let file = temp(if in_station { "station.toml" } else { "part.toml" }, &mutated.join("\n"));
            let flag = if in_station { "--station" } else { "--part" };
            let r = check(&[s("run"), s(flag), file.display().to_string(), s("--timeout-s"), s("20"), s("--json")]);
            if r.code == Some(2) && r.stdout.is_empty() {
                prop_assert!(r.stderr.contains(".toml"), "the error names the file: {}", r.stderr);
            }
            Ok(())
        })
        .unwrap();
}

fn s(x: &str) -> String {
    x.to_string()
}

/// Probe CSV files with hostile rows: a clear error or a finite answer.
#[test]
fn hostile_csv_files() {
    let mut runner = TestRunner::new(seeded(24));
    let row = prop_oneof![
        (0u32..360, prop::sample::select(HOSTILE)).prop_map(|(a, r)| format!("{a},{r}")),
        (prop::sample::select(HOSTILE), 49.0f64..51.0).prop_map(|(a, r)| format!("{a},{r}")),
        (0u32..360, 49.0f64..51.0).prop_map(|(a, r)| format!("{a},{r}")),
        Just(",".to_string()),
        Just("1,2,3".to_string()),
    ];
    let strategy = (prop::collection::vec(row, 0..40), prop::sample::select(&["lsq", "rls", "kalman", "kasa", "geometric", "prls"][..]), any::<bool>());
    runner
        .run(&strategy, |(rows, method, roundness)| {
            let file = temp("hostile.csv", &format!("angle_deg,radius_mm\n{}\n", rows.join("\n")));
            let cmd = if roundness {
                vec![s("roundness"), file.display().to_string(), s("--json")]
            } else {
                vec![s("fit"), file.display().to_string(), s("--method"), s(method), s("--json")]
            };
            check(&cmd);
            Ok(())
        })
        .unwrap();
}

/// Hostile values for every numeric flag of `run`, `batch` and `fit`.
#[test]
fn hostile_flags() {
    let csv = good_csv();
    let flags: &[(&str, &str)] = &[
        ("run", "--seed"),
        ("run", "--offset-mm"),
        ("run", "--direction-deg"),
        ("run", "--realtime"),
        ("run", "--tolerance-um"),
        ("run", "--fixed-velocity-mm-per-min"),
        ("run", "--following-gap-error-um"),
        ("run", "--timeout-s"),
        ("run", "--servo-rate-hz"),
        ("batch", "--cycles"),
        ("batch", "--jobs"),
        ("batch", "--offset-mm-min"),
        ("fit", "--confidence"),
        ("fit", "--epsilon"),
        ("fit", "--floor-um"),
        ("fit", "--min-span-deg"),
        ("fit", "--probe-offset-mm"),
    ];
    let mut runner = TestRunner::new(seeded(24));
    runner
        .run(&(prop::sample::select(flags), prop::sample::select(HOSTILE)), |((cmd, flag), value)| {
            let mut a = vec![s(cmd), format!("{flag}={value}")];
            match cmd {
                "batch" => a.extend(args("--part thesis-part-1 --cycles 1 --json")),
                "fit" => a.push(csv.display().to_string()),
                _ => a.extend(args("--json --timeout-s 20")),
            }
            if cmd == "batch" && flag == "--cycles" {
                a.truncate(2);
                a.extend(args("--part thesis-part-1 --json"));
            }
            check(&a);
            Ok(())
        })
        .unwrap();
}

// The regression cases, by name.

#[test]
fn run_json_to_a_full_disk_is_an_error_not_a_panic() {
    let full = std::fs::File::create("/dev/full");
    let Ok(full) = full else { return };
    let out = Command::new(env!("CARGO_BIN_EXE_ringcenter")).args(["run", "--json"]).stdout(full).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    // An output not written: exit 3 (src/exit.rs).
    assert_eq!(out.status.code(), Some(3), "{err}");
    assert!(err.contains("cannot write to standard output") && !err.contains("panicked"), "{err}");
}

#[test]
fn realtime_1e_300_is_refused() {
    let r = check(&args("run --realtime 1e-300"));
    assert!(r.code == Some(2) && r.stderr.contains("--realtime"), "{}", r.stderr);
}

#[test]
fn batch_cycles_9223372036854775807_is_refused() {
    let r = check(&args("batch --part thesis-part-1 --cycles 9223372036854775807"));
    assert!(r.code == Some(2) && r.stderr.contains("--cycles"), "{}", r.stderr);
}

#[test]
fn fixed_velocity_0_1_mm_per_min_is_refused_not_a_hang() {
    let r = check(&args("run --fixed-velocity-mm-per-min 0.1"));
    assert!(r.code == Some(2) && r.stderr.contains("--fixed-velocity-mm-per-min"), "{}", r.stderr);
}

#[test]
fn pusher_stiffness_4294967295_and_1e_308_are_refused() {
    for v in ["4294967295", "1e-308"] {
        let text = ringcenter_presets::BUILTIN_STATIONS[0].1.replace("stiffness_n_per_mm = 1200", &format!("stiffness_n_per_mm = {v}"));
        let f = temp("stiff.toml", &text);
        let r = check(&[s("run"), s("--station"), f.display().to_string()]);
        assert!(r.code == Some(2) && r.stderr.contains("pusher.stiffness_n_per_mm") && r.stderr.contains(v), "{}", r.stderr);
    }
}

#[test]
fn a_form_order_of_100000_is_refused() {
    let text = format!("{}\n[[form]]\norder = 100000\namplitude_um = 1\nphase_deg = 0\n", ringcenter_presets::BUILTIN_PARTS[0].1);
    let f = temp("order.toml", &text);
    let r = check(&[s("run"), s("--part"), f.display().to_string()]);
    assert!(r.code == Some(2) && r.stderr.contains("form[") && r.stderr.contains("180"), "{}", r.stderr);
}

fn fit_csv(name: &str, rows: impl Iterator<Item = String>) -> Ran {
    let f = temp(name, &format!("angle_deg,radius_mm\n{}\n", rows.collect::<Vec<_>>().join("\n")));
    check(&[s("fit"), f.display().to_string(), s("--json")])
}

#[test]
fn an_all_zero_radius_csv_is_not_decidable() {
    let r = fit_csv("zero.csv", (0..360).map(|i| format!("{i},0")));
    assert!(r.code == Some(2) && r.stderr.contains("not decidable"), "{}", r.stderr);
}

#[test]
fn negative_radii_are_not_decidable() {
    let r = fit_csv("neg.csv", (0..360).map(|i| format!("{i},{}", -50.0 + 0.01 * (i as f64).to_radians().cos())));
    assert!(r.code == Some(2) && r.stderr.contains("not positive"), "{}", r.stderr);
}

#[test]
fn two_distinct_angles_are_not_decidable() {
    let r = fit_csv("two.csv", (0..40).map(|i| format!("{},{}", (i % 2) * 90, 50.0 + 0.01 * (i % 2) as f64)));
    assert!(r.code == Some(2) && r.stderr.contains("2 distinct angles"), "{}", r.stderr);
}

#[test]
fn a_0_036_deg_arc_gives_no_offset_beyond_the_radius() {
    for method in ["kasa", "geometric", "lsq"] {
        let f = temp(
            "arc.csv",
            &format!(
                "angle_deg,radius_mm\n{}\n",
                (0..37).map(|i| format!("{},{}", i as f64 * 0.001, 50.0 + 0.001 * (i as f64).sin())).collect::<Vec<_>>().join("\n")
            ),
        );
        let r = check(&[s("fit"), f.display().to_string(), s("--method"), s(method), s("--json")]);
        assert_eq!(r.code, Some(2), "{method}: {}", r.stdout);
    }
}

#[test]
fn a_preset_with_1e308_is_refused_at_load() {
    let text = ringcenter_presets::BUILTIN_PARTS[0]
        .1
        .lines()
        .map(|l| if l.starts_with("mass_kg") { "mass_kg = 1e308".to_string() } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n");
    let f = temp("heavy.toml", &text);
    let r = check(&[s("run"), s("--part"), f.display().to_string()]);
    assert!(r.code == Some(2) && r.stderr.contains("mass_kg"), "{}", r.stderr);
}
