//! The design-range sweep (issue 11, item 4; docs/cycle.md "The whole design range"): `range_sweep
//! CYCLES FIRST_SEED` runs one cycle of each of CYCLES unseen parts (`ringcenter_runner::sweep`:
//! mass 0.5-70 kg, OD 60-400 mm, true mu_s 0.10-0.25 with the controller told 0.15, form up to 10
//! um at 2-10 UPR) and prints the verdicts, false accepts, times by mass decade and every cycle
//! that did not end ok. `MASS_KG=LO,HI` draws the masses log-uniform in LO-HI kg instead (the
//! rest of each draw unchanged), to study one class of parts; SHORTEN_BELOW=UM overrides the
//! adaptation's `shorten_below` (before/after figures of its setting).
use rayon::prelude::*;
use ringcenter_presets::load_station;
use ringcenter_runner::run::run_cycle;
use ringcenter_runner::sweep;
use ringcenter_station::policy::verdict::Evaluation;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let n: u64 = a.first().and_then(|s| s.parse().ok()).unwrap_or(100);
    let first: u64 = a.get(1).and_then(|s| s.parse().ok()).unwrap_or(1000);
    let station = load_station("thesis-prototype").unwrap();
    let masses = std::env::var("MASS_KG").ok().map(|v| {
        sweep::parse_mass_range(&v).unwrap_or_else(|e| {
            eprintln!("{e}");
            std::process::exit(2)
        })
    });
    let rows: Vec<_> = (first..first + n)
        .into_par_iter()
        .map(|seed| {
            let mut spec = sweep::spec(&station, seed);
            if let Some(range) = masses {
                sweep::with_mass_range(&station, &mut spec, range);
            }
            if let Some(b) = std::env::var("SHORTEN_BELOW").ok().and_then(|s| s.parse::<f64>().ok()) {
                spec.config.adaptation_config.shorten_below = b * 1e-6;
            }
            let out = run_cycle(&spec);
            (seed, spec, out)
        })
        .collect();
    let (mut ok, mut not_ok, mut nd, mut fa) = (0, 0, 0, 0);
    let mut bands: Vec<(f64, Vec<f64>, usize)> = vec![(2.0, vec![], 0), (10.0, vec![], 0), (70.0, vec![], 0)];
    for (seed, spec, out) in &rows {
        let p = &spec.part;
        match out {
            Err(e) => {
                not_ok += 1;
                println!("{seed}: {} did not start: {e}", p.description);
            }
            Ok(o) => {
                let truth_in = o.final_offset_true() <= spec.config.tolerance;
                match o.result.verdict {
                    Evaluation::Ok => ok += 1,
                    Evaluation::NotOk => not_ok += 1,
                    Evaluation::NotDecidable => nd += 1,
                }
                let false_accept = o.result.centered && !truth_in;
                fa += false_accept as usize;
                let band = bands.iter_mut().find(|b| p.mass_kg <= b.0).unwrap();
                band.1.push(o.result.cycle_time);
                band.2 += o.result.pushes;
                if o.result.verdict != Evaluation::Ok || false_accept {
                    println!(
                        "{seed}: {} -> {} ({}) {:.1} s, {} pushes, true final {:.2} um{}",
                        p.description,
                        o.result.verdict.name(),
                        o.result.decided_by,
                        o.result.cycle_time,
                        o.result.pushes,
                        o.final_offset_true() * 1e6,
                        if false_accept { " FALSE ACCEPT" } else { "" }
                    );
                }
            }
        }
    }
    println!("{n} parts from seed {first}: ok {ok}, not_ok {not_ok}, not_decidable {nd}, false accepts {fa}");
    let mut lo = 0.5;
    for (hi, mut t, pushes) in bands {
        if t.is_empty() {
            continue;
        }
        t.sort_by(f64::total_cmp);
        let q = |f: f64| t[((t.len() - 1) as f64 * f).round() as usize];
        println!("  {lo:4.1}-{hi:4.1} kg: {} cycles, median {:.1} s, p95 {:.1} s, {:.2} pushes", t.len(), q(0.5), q(0.95), pushes as f64 / t.len() as f64);
        lo = hi;
    }
}
