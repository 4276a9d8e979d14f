//! Experiments on the cycle's settings: `exp CYCLES SEED PART...` runs the batch of `ringcenter
//! batch` with settings overridden from the environment (FINE_V mm/min, QTRAVEL um, Q0 um,
//! FINE_BELOW um, STILL_BELOW um, RESPONSE_GAIN, LEARN_BELOW um (the pushes that teach P), SHORTEN_BELOW um (the pushes that may make P negative), CMIN deg (corrected_min_arc), KNOWN=0|1 (known_radius_fit), COMP=0|1, EST=0|1, NORUNAWAY=1,
//! SETTLE s, FORM_FIRST=0|1, REPLAN=0|1, AIM=0|1 (aim by the turning-table model), MAXV mm/min (the push velocity cap),
//! PARKED=1: the slide starts at the park position) and prints its table rows, for
//! before/after figures, and the cycles that did not end truly centred; PHASES=1 adds the mean time per phase up to the verdict, and after it;
//! LANDINGS=1 where the pushes land, by the offset before them; SMALL=1 the cycles by how many
//! pushes they made from under 5 um (true), with their median and p95 times.
use rayon::prelude::*;
use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::batch::{cycle_spec, summarise};
use ringcenter_runner::run::run_cycle;
use ringcenter_station::CycleConfig;
use std::collections::BTreeMap;

fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let cycles: usize = a[0].parse().unwrap();
    let seed: u64 = a[1].parse().unwrap();
    let station = load_station("thesis-prototype").unwrap();
    let parts: Vec<(ringcenter_presets::PartPreset, CycleConfig)> = a[2..]
        .iter()
        .map(|p| {
            let part = load_part(p).unwrap();
            let mut c = CycleConfig::new(&station, &part);
            if let Some(v) = env("FINE_V") {
                c.fine_velocity = Some(v / 6e4);
            }
            if let Some(q) = c.quantum.as_mut() {
                if let Some(t) = env("QTRAVEL") {
                    q.travel = t * 1e-6;
                }
                if let Some(t) = env("Q0") {
                    q.initial = t * 1e-6;
                }
            }
            if let Some(b) = env("FINE_BELOW") {
                c.fine_below = b * 1e-6;
            }
            if let Some(b) = env("STILL_BELOW") {
                c.still_table_below = (b > 0.0).then_some(b * 1e-6);
            }
            if let Some(t) = env("MIN_CONTACT") {
                c.compensation_config.min_contact_travel = Some(t * 1e-6);
            }
            if let Some(f) = env("MIN_CONTACT_K") {
                // In breakaway compressions F_s / k, plus the nominal 3 um of presliding.
                c.compensation_config.min_contact_travel = Some(f * c.reaction.static_force() / c.reaction.stiffness + 3e-6);
            }
            if let Some(v) = env("COMP") {
                c.compensation = v != 0.0;
            }
            if let Some(v) = env("EST") {
                c.friction_estimation = v != 0.0;
            }
            if env("NORUNAWAY").is_some() {
                c.runaway_growth = f64::INFINITY;
            }
            if let Some(a) = env("CMIN") {
                c.corrected_min_arc = a.to_radians();
            }
            if let Some(v) = env("KNOWN") {
                c.known_radius_fit = v != 0.0;
            }
            if let Some(b) = env("LEARN_BELOW") {
                c.adaptation_config.learn_below = b * 1e-6;
            }
            if let Some(b) = env("SHORTEN_BELOW") {
                c.adaptation_config.shorten_below = b * 1e-6;
            }
            if let Some(g) = env("RESPONSE_GAIN") {
                c.adaptation_config.response_gain = g;
            }
            if let Some(v) = env("FORM_FIRST") {
                c.form_turn_before_first_push = v != 0.0;
            }
            if let Some(v) = env("REPLAN") {
                c.replan_while_waiting = v != 0.0;
            }
            if let Some(v) = env("MAXV") {
                c.max_push_velocity = v / 6e4;
            }
            if let Some(v) = env("AIM") {
                c.aim_by_turning_model = v != 0.0;
            }
            if let Some(s) = env("SETTLE") {
                c.settle = s;
            }
            eprintln!(
                "{}: quantum {:?}, fine velocity {:?} mm/min, fine below {:.0} um",
                part.name,
                c.quantum.map(|q| (q.initial * 1e6, q.travel * 1e6)),
                c.fine_velocity.map(|v| v * 6e4),
                c.fine_below * 1e6
            );
            (part, c)
        })
        .collect();
    for (part, config) in parts {
        let outs: Vec<_> = (0..cycles)
            .into_par_iter()
            .map(|k| {
                let parked = std::env::var("PARKED").is_ok();
                run_cycle(&cycle_spec(&station, &part, &config, seed, k, (1e-3, 20e-3), parked)).unwrap()
            })
            .collect();
        let r = summarise(&part.name, &config, &outs);
        let faults: Vec<String> = r.faults.iter().map(|(k, v)| format!("{k}: {v}")).collect();
        println!(
            "{:18} {:4} ok {:4} fa {} median {:5.1} p95 {:5.1} pushes {:5.2} overshoots {:4.2} {}",
            r.part,
            r.cycles,
            r.verdicts.ok,
            r.false_accepts,
            r.cycle_time_s.median,
            r.cycle_time_s.p95,
            r.pushes_mean,
            r.overshoots_per_cycle,
            faults.join(", ")
        );
        // The cycles that did not end truly centred, to replay with `try PART kN SEED`.
        for (k, o) in outs.iter().enumerate() {
            if !(o.result.centered && o.final_offset_true() <= config.tolerance) {
                let fault = o.result.fault.as_ref().map_or("none".to_string(), |f| f.name().to_string());
                println!(
                    "    cycle {k}: centred {}, fault {fault}, true final {:.2} um, {} pushes",
                    o.result.centered,
                    o.final_offset_true() * 1e6,
                    o.pushes.len()
                );
            }
        }
        if std::env::var("LANDINGS").is_ok() {
            // Where the pushes land, by the true offset before them: how many, the median share of
            // the offset left, the share that overshot, the median angular error; the estimate's
            // errors at the push; the move along the line to the axis; the mean signed angle of
            // the true move off the axis, the planar turning-table model's predicted one, and
            // the mean miss between them.
            let bins = [(1e-3, f64::INFINITY), (100e-6, 1e-3), (20e-6, 100e-6), (5e-6, 20e-6), (0.0, 5e-6)];
            for (lo, hi) in bins {
                let mut left = Vec::new();
                let (mut over, mut ang, mut est_dir, mut est_mag, mut along) = (0usize, Vec::new(), Vec::new(), Vec::new(), Vec::new());
                let mut bend = Vec::new();
                for o in &outs {
                    let plans: Vec<_> = o
                        .log
                        .iter()
                        .filter_map(|e| match &e.event {
                            ringcenter_station::Event::PushPlanned(p) => Some(*p),
                            _ => None,
                        })
                        .collect();
                    for p in &o.pushes {
                        let b = p.before[0].hypot(p.before[1]);
                        if b >= lo && b < hi {
                            left.push(p.after[0].hypot(p.after[1]) / b);
                            over += p.overshoot as usize;
                            ang.push(p.angular_error.abs().to_degrees());
                            // The move along the line to the axis, as a share of the offset.
                            let (ux, uy) = (-p.before[0] / b, -p.before[1] / b);
                            along.push(((p.after[0] - p.before[0]) * ux + (p.after[1] - p.before[1]) * uy) / b);
                            if let Some(plan) = plans.iter().find(|q| q.number == p.number) {
                                let d = (plan.direction - p.before[1].atan2(p.before[0]) + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                                    - std::f64::consts::PI;
                                est_dir.push(d.abs().to_degrees());
                                est_mag.push(plan.offset / b);
                                bend.push((p.angular_error.to_degrees(), plan.predicted_deflection.to_degrees()));
                            }
                        }
                    }
                }
                let med = |v: &mut Vec<f64>| {
                    v.sort_by(|a, b| a.total_cmp(b));
                    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
                };
                let n = left.len();
                let mean = |f: &dyn Fn(&(f64, f64)) -> f64| bend.iter().map(f).sum::<f64>() / bend.len().max(1) as f64;
                println!(
                    "    before {:>7.0}-{:<7.0} um: {n:5} pushes, left median {:.3}, overshot {:.2}, angle median {:.2} deg; estimate's direction error median {:.2} deg, estimate / true {:.3}; moved along / offset median {:.3}; bend true {:.2}, model {:.2}, |miss| {:.2} deg",
                    lo * 1e6,
                    hi * 1e6,
                    med(&mut left),
                    over as f64 / n.max(1) as f64,
                    med(&mut ang),
                    med(&mut est_dir),
                    med(&mut est_mag),
                    med(&mut along),
                    mean(&|b| b.0),
                    mean(&|b| b.1),
                    mean(&|b| (b.0 - b.1).abs())
                );
            }
        }
        if std::env::var("SMALL").is_ok() {
            // Cycles by their number of pushes from under 5 um (true), with their median time.
            let mut by: BTreeMap<usize, Vec<f64>> = BTreeMap::new();
            let mut many = Vec::new();
            for (k, o) in outs.iter().enumerate() {
                let n = o.pushes.iter().filter(|p| p.before[0].hypot(p.before[1]) < 5e-6).count();
                by.entry(n).or_default().push(o.result.cycle_time);
                if n >= 3 {
                    many.push(k);
                }
            }
            println!("    cycles with 3 or more: {:?}", &many[..many.len().min(12)]);
            for (n, mut t) in by {
                t.sort_by(|a, b| a.total_cmp(b));
                println!(
                    "    {n} pushes from under 5 um: {:4} cycles, median {:.1} s, p95 {:.1} s",
                    t.len(),
                    t[t.len() / 2],
                    t[(t.len() * 95 / 100).min(t.len() - 1)]
                );
            }
        }
        if std::env::var("PHASES").is_ok() {
            // Every phase through the end of the cycle (retract and spin-down after the verdict).
            let mut time: BTreeMap<String, f64> = BTreeMap::new();
            for o in &outs {
                for (phase, d) in ringcenter_runner::output::phase_durations(&o.log, o.result.total_time) {
                    *time.entry(format!("{phase:?}")).or_default() += d;
                }
            }
            let n = outs.len() as f64;
            let total = outs.iter().map(|o| o.result.total_time).sum::<f64>() / n;
            let line: Vec<String> = time.iter().map(|(p, t)| format!("{p} {:.2}", t / n)).collect();
            println!("    total (with retract and spin-down) {total:.2} s");
            println!("    phases (s per cycle): {}", line.join(", "));
        }
    }
}
