//! Verdict rates of the four thesis parts on the real-time executor, driven through the
//! service at a high speed factor, against the virtual executor on the same seeds. The two
//! run the same tasks on the same twin; what may differ is when a model comes back (the
//! threads' interleaving), so a rate may differ by chance but not by more than noise: each
//! part's two counts must not differ at the 5 % level by Fisher's exact test.
//!
//! The push planner runs on the modelling thread (docs/realtime.md): the servo tick asks for a
//! plan and keeps following until it is back, so no tick does the planner's 8 to 46 ms of
//! work and the deadline rule (one period of station time late) has nothing to catch. The
//! test asserts that no cycle missed a deadline and that the rates match within noise.
//!
//! The suite runs 3 cycles per part (about 10 s); `--ignored` runs the 30-cycle comparison
//! whose figures docs/realtime.md records.

mod common;

use common::Served;
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::batch::cycle_seed;
use ringcenter_runner::run::{random_offset, run_cycle, RunSpec};
use ringcenter_service::TestHooks;
use ringcenter_station::CycleConfig;
use std::time::Duration;

const PARTS: [&str; 4] = ["thesis-part-1", "thesis-part-2", "thesis-part-3", "thesis-part-4"];
/// A fast pacing this 2-core machine keeps: the twin's step (about 75 us) within the 200 us
/// paced period.
const SPEED: f64 = 50.0;

/// Two-sided Fisher exact test of a 2x2 table (a of n1 against b of n2): the probability of a
/// table at most as likely as this one, with the margins fixed.
fn fisher(a: u64, n1: u64, b: u64, n2: u64) -> f64 {
    let ln_choose = |n: u64, k: u64| -> f64 { (1..=k).map(|i| ((n - k + i) as f64).ln() - (i as f64).ln()).sum() };
    let k = a + b;
    let n = n1 + n2;
    let p = |x: u64| (ln_choose(n1, x) + ln_choose(n2, k - x) - ln_choose(n, k)).exp();
    let lo = k.saturating_sub(n2);
    let hi = k.min(n1);
    let here = p(a);
    (lo..=hi).map(p).filter(|&q| q <= here * (1.0 + 1e-9)).sum::<f64>().min(1.0)
}

fn compare(cycles: usize) {
    let s = Served::start(SPEED, TestHooks::default());
    let station = load_station("thesis-prototype").unwrap();
    for name in PARTS {
        let part = load_part(name).unwrap();
        let (mut ok_rt, mut ok_virtual, mut same) = (0u64, 0u64, 0usize);
        for k in 0..cycles {
            let seed = cycle_seed(1000, &part.name, k);
            let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
            let spec = RunSpec {
                station: station.clone(),
                part: part.clone(),
                true_part: None,
                config: CycleConfig::new(&station, &part),
                seed,
                offset,
                direction,
                pacing: Default::default(),
                injections: Vec::new(),
            };
            let virt = run_cycle(&spec).unwrap();
            let v_ok = virt.result.centered;
            let (code, created) = s.post("/api/cycles", &format!(r#"{{"part": "{name}", "seed": {seed}}}"#));
            assert_eq!(code, 201, "{created}");
            let done = s.wait_done(created["id"].as_u64().unwrap(), Duration::from_secs(120));
            let r_ok = done["result"]["verdict"] == "ok";
            assert_ne!(done["result"]["fault"]["reason"], "deadline_missed", "{name} cycle {k} seed {seed}: {done}");
            ok_virtual += v_ok as u64;
            ok_rt += r_ok as u64;
            same += (r_ok == v_ok) as usize;
            if !r_ok {
                eprintln!("{name} cycle {k} seed {seed}: {} ({}, fault {})", done["result"]["verdict"], done["result"]["decided_by"], done["result"]["fault"]);
                // A fault that took the drives' power holds the station until it is reset.
                s.post("/api/reset", "{}");
            }
        }
        let n = cycles as u64;
        let p = fisher(ok_rt, n, ok_virtual, n);
        eprintln!("{name}: of {n} cycles ok {ok_rt} real-time at {SPEED} x, {ok_virtual} virtual, {same} with the same verdict; Fisher p = {p:.3}");
        assert!(p >= 0.05, "{name}: ok {ok_rt}/{n} real-time against {ok_virtual}/{n} virtual (p = {p:.3})");
    }
    let timing = &s.get("/api/status").1["timing"];
    eprintln!("last cycle's timing: {timing}");
}

#[test]
fn fisher_exact_test() {
    // R's fisher.test(matrix(c(3, 1, 1, 3), 2)): p = 0.4857; c(10, 0, 0, 10): p = 1.083e-05.
    assert!((fisher(3, 4, 1, 4) - 0.4857).abs() < 1e-4);
    assert!((fisher(10, 10, 0, 10) - 1.0825e-5).abs() < 1e-8);
    assert_eq!(fisher(30, 30, 30, 30), 1.0);
}

#[test]
fn verdict_rates_match_the_virtual_executor_without_a_missed_deadline_3_cycles() {
    compare(3);
}

#[test]
#[ignore = "120 cycles through the service: about two minutes"]
fn verdict_rates_match_the_virtual_executor_without_a_missed_deadline_30_cycles() {
    compare(30);
}
