//! Robustness to the true friction: `robust PART CYCLES FACTOR` runs a seeded batch with the
//! part's true mu_s (and mu_k) scaled by FACTOR while the controller keeps its nominal belief.
//! EST=0 turns live friction estimation off, FORCE=1 adds the sampled peak force to it,
//! SERVO_HZ sets the servo rate, SEED the batch seed; VERBOSE=1 prints each push's estimate,
//! PUSHES=1 each push planned and judged; BANDSTOP=0|1 sets shaping, SECOND=0 turns off the
//! second revolution at the limit, BELIEF=F tells the controller the true friction
//! (the nominal times F; the bound a perfect estimate reaches), NORUNAWAY=1 lets cycles push on to the timeout (as the
//! robustness test does).
use ringcenter_presets::*;
use ringcenter_runner::run::*;
use ringcenter_station::events::Event;
use ringcenter_station::*;
fn env(name: &str) -> Option<f64> {
    std::env::var(name).ok().map(|s| s.parse().unwrap())
}
fn main() {
    let a: Vec<String> = std::env::args().collect();
    let name = a.get(1).cloned().unwrap_or("thesis-part-1".into());
    let n: u64 = a.get(2).map(|s| s.parse().unwrap()).unwrap_or(6);
    let factor: f64 = a.get(3).map(|s| s.parse().unwrap()).unwrap_or(1.0);
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(&name).unwrap();
    let mut truth = part.clone();
    truth.mu_static *= factor;
    truth.mu_kinetic = part.mu_kinetic.map(|m| m * factor);
    let mut config = CycleConfig::new(&station, &part);
    config.friction_estimation = env("EST").map_or(true, |v| v != 0.0);
    if let Some(g) = env("RESPONSE_GAIN") {
        config.adaptation_config.response_gain = g;
    }
    config.friction_from_force = env("FORCE").is_some_and(|v| v != 0.0);
    config.bandstop = env("BANDSTOP").map_or(config.bandstop, |v| v != 0.0);
    if env("NORUNAWAY").is_some() {
        config.runaway_growth = f64::INFINITY;
    }
    if let Some(b) = env("BELIEF") {
        // The controller told the true friction (BELIEF = its factor on the nominal): the bound
        // a perfect estimate would reach. Live estimation should be off with it (EST=0).
        config.reaction = config.reaction.with_mu_static(config.reaction.mu_static * b);
        config.mu_static *= b;
        config.mu_kinetic *= b;
    }
    if let Some(hz) = env("SERVO_HZ") {
        config.servo_rate = hz;
    }
    let seed = env("SEED").unwrap_or(5.0) as u64;
    let (mut ok, mut pushes, mut times, mut errs) = (0, 0, Vec::new(), Vec::new());
    for k in 0..n {
        let s = seed * 1000 + k;
        let (off, dir) = random_offset(s, 1e-3, 20e-3);
        let spec = RunSpec {
            station: station.clone(),
            part: part.clone(),
            true_part: Some(truth.clone()),
            config: config.clone(),
            seed: s,
            offset: off,
            direction: dir,
            pacing: Default::default(),
            injections: Vec::new(),
        };
        let out = run_cycle(&spec).unwrap();
        let centred = out.result.centered && out.final_offset_true() <= 2.5e-6;
        ok += centred as usize;
        pushes += out.result.pushes;
        times.push(out.result.cycle_time);
        let mut i = 0;
        for e in out.log.iter() {
            if std::env::var("PUSHES").is_ok() {
                match &e.event {
                    Event::PushPlanned(p) => {
                        let tr = out.pushes.get(i).map_or(f64::NAN, |t| t.before[0].hypot(t.before[1]) * 1e6);
                        i += 1;
                        println!(
                            "  {:6.2} cycle {k} push {} est {:.1} (true {tr:.1}) um v {:.0} mm/min aim {:.1} deg",
                            e.t,
                            p.number,
                            p.offset * 1e6,
                            p.velocity * 6e4,
                            p.aim_off_axis.to_degrees()
                        );
                    }
                    Event::PushJudged { number, offset_after, angular_error, .. } => {
                        println!("  {:6.2}    judged {number} after {:.1} um ang err {:.1} deg", e.t, offset_after * 1e6, angular_error.to_degrees())
                    }
                    _ => {}
                }
            }
            if let Event::FrictionEstimated(f) = &e.event {
                errs.push(f.mu_static / truth.mu_static - 1.0);
                if std::env::var("VERBOSE").is_ok() {
                    println!(
                        "  cycle {k} push {} v {:.0} mm/min slide {:.1} um force {:?} -> mu {:.4} (force {:?}, slide {:?}) planning {:.4}",
                        f.number,
                        f.velocity * 6e4,
                        f.free_slide * 1e6,
                        f.peak_force,
                        f.mu_static,
                        f.from_force,
                        f.from_slide,
                        f.planning_mu_static
                    );
                }
            }
        }
        if !centred {
            println!("  cycle {k}: not centred ({:?}, true {:.2} um)", out.result.fault, out.final_offset_true() * 1e6);
        }
    }
    times.sort_by(|a, b| a.partial_cmp(b).unwrap());
    errs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    let med = |v: &[f64]| if v.is_empty() { f64::NAN } else { v[v.len() / 2] };
    println!(
        "{name} mu x{factor}: centred {ok}/{n}, pushes {:.2}, time median {:.1} s; {} estimates, error median {:+.1}% (10-90%: {:+.1} / {:+.1})",
        pushes as f64 / n as f64,
        med(&times),
        errs.len(),
        100.0 * med(&errs),
        100.0 * errs.get(errs.len() / 10).copied().unwrap_or(f64::NAN),
        100.0 * errs.get(errs.len() * 9 / 10).copied().unwrap_or(f64::NAN)
    );
}
