//! One cycle push by push with the truth: `try PART OFFSET_MM SEED [DIR]`, or `try PART kN
//! [BATCH_SEED]` for cycle N of `ringcenter batch --seed BATCH_SEED` (default 1000; VERBOSE=1
//! adds the plan, the push outcome and the adaptation events; PARKED=1 starts the slide parked); `try sweep-SEED` runs the
//! design-range sweep's cycle SEED (MASS_KG=LO,HI and SHORTEN_BELOW=UM as `range_sweep`). TRACE=N prints the twin's truth through push N.
use ringcenter_presets::*;
use ringcenter_runner::run::*;
use ringcenter_station::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let part_name = args.get(1).cloned().unwrap_or("thesis-part-1".into());
    let sweep_seed = part_name.strip_prefix("sweep-").map(|s| s.parse::<u64>().unwrap());
    let part = match sweep_seed {
        Some(s) => ringcenter_runner::sweep::random_part(s),
        None => load_part(&part_name).unwrap(),
    };
    let (off, seed, dir) = match args.get(2).and_then(|a| a.strip_prefix('k')) {
        Some(k) => {
            let batch_seed = args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1000);
            let s = ringcenter_runner::batch::cycle_seed(batch_seed, &part.name, k.parse().unwrap());
            let (o, d) = random_offset(s, 1e-3, 20e-3);
            // Metres as the batch draws them (a round trip through mm changes the last bit, and
            // a long cycle diverges from it).
            (o, s, d)
        }
        None => (
            args.get(2).map(|s| s.parse::<f64>().unwrap()).unwrap_or(5.0) * 1e-3,
            args.get(3).map(|s| s.parse().unwrap()).unwrap_or(1),
            args.get(4).map(|s| s.parse().unwrap()).unwrap_or(0.7),
        ),
    };
    let verbose = std::env::var("VERBOSE").is_ok();
    let station = load_station("thesis-prototype").unwrap();
    let config = CycleConfig::new(&station, &part);
    let spec = match sweep_seed {
        Some(s) => {
            let mut spec = ringcenter_runner::sweep::spec(&station, s);
            // MASS_KG=LO,HI: the draw's mass moved into LO-HI kg, as `range_sweep` does.
            if let Ok(v) = std::env::var("MASS_KG") {
                let range = ringcenter_runner::sweep::parse_mass_range(&v).unwrap_or_else(|e| {
                    eprintln!("{e}");
                    std::process::exit(2)
                });
                ringcenter_runner::sweep::with_mass_range(&station, &mut spec, range);
            }
            if let Some(b) = std::env::var("SHORTEN_BELOW").ok().and_then(|s| s.parse::<f64>().ok()) {
                spec.config.adaptation_config.shorten_below = b * 1e-6;
            }
            spec
        }
        None => {
            // PARKED=1: the slide starts at the part's park position, as `batch --start-parked`.
            let station = if std::env::var("PARKED").is_ok() { parked(&station, &part, &config) } else { station };
            RunSpec { station, part, true_part: None, config, seed, offset: off, direction: dir, pacing: Default::default(), injections: Vec::new() }
        }
    };
    println!("{}", spec.part.description);
    // TRACE=N: the twin's truth through push N at every servo tick (the table-frame centre's
    // move since the push started, in that moment's world axes; the world centre; the part's
    // velocity on the table; the slide; the part's mode and the contact).
    let trace_push: Option<usize> = std::env::var("TRACE").ok().and_then(|s| s.parse().ok());
    let mut samples = Vec::new();
    let out = run_cycle_tapped(&spec, |s| {
        if trace_push.is_some() {
            let o = s.inner().oracle();
            samples.push((o.time, o.table_angle, o.part_centre, o.part_velocity, o.contact, o.part_mode, o.slide_position));
        }
    })
    .unwrap();
    if let Some(n) = trace_push {
        let start = out.log.iter().find_map(|e| matches!(e.event, Event::PushStarted { number } if number == n).then_some(e.t)).unwrap();
        // The twin's clock runs from its own start; the first sample is one servo tick in.
        let zero = samples[0].0 - spec.config.servo_period();
        for s in samples.iter_mut() {
            s.0 -= zero;
        }
        let t0 = samples.iter().position(|s| s.0 >= start - 1e-9).unwrap();
        let (c0, th0) = (samples[t0].2, samples[t0].1);
        if let Some(Event::PushPlanned(p)) = out.log.iter().map(|e| &e.event).find(|e| matches!(e, Event::PushPlanned(p) if p.number == n)) {
            println!(
                "  at the start: table angle {:.4} (planned theta_start {:.4}), centre direction {:.4} (estimate {:.4}), world angle {:.2} deg (lead {:.2} deg)",
                th0,
                p.theta_start,
                c0[1].atan2(c0[0]),
                p.direction,
                (c0[1].atan2(c0[0]) - th0).to_degrees().rem_euclid(360.0),
                p.lead_angle.to_degrees()
            );
        }
        for s in samples[t0..].iter().take_while(|s| s.0 <= start + 0.8) {
            {
                let (sn, cs) = (-s.1).sin_cos();
                let world = [s.2[0] * cs - s.2[1] * sn, s.2[0] * sn + s.2[1] * cs];
                let d = [s.2[0] - c0[0], s.2[1] - c0[1]];
                let (sa, ca) = (-th0).sin_cos();
                let dw = [d[0] * ca - d[1] * sa, d[0] * sa + d[1] * ca];
                println!(
                    "  t {:6.3} table move {:8.1} {:8.1} um  world c {:8.1} {:8.1} um  v_rel {:7.1} {:7.1} mm/s  slide {:9.1} um {:?} contact {}",
                    s.0 - start,
                    dw[0] * 1e6,
                    dw[1] * 1e6,
                    world[0] * 1e6,
                    world[1] * 1e6,
                    s.3[0] * 1e3,
                    s.3[1] * 1e3,
                    s.6 * 1e6,
                    s.5,
                    s.4
                );
            }
        }
    }
    let mut k = 0;
    for e in out.log.iter() {
        match &e.event {
            Event::PushPlanned(p) if out.pushes.get(k).is_none() => println!(
                "{:6.2} push {} planned, never started: d {:.2} um theta_start {:.4} v {:.0} mm/min",
                e.t,
                p.number,
                p.offset * 1e6,
                p.theta_start,
                p.velocity * 6e4
            ),
            Event::PushPlanned(p) => {
                let t = out.pushes.get(k);
                k += 1;
                if let Some(t) = t {
                    let tb = (t.before[0].hypot(t.before[1])) * 1e6;
                    let ta = (t.after[0].hypot(t.after[1])) * 1e6;
                    let mv = ((t.after[0] - t.before[0]).hypot(t.after[1] - t.before[1])) * 1e6;
                    println!("{:6.2} push {:2} est d {:8.1} um (true {:8.1}) v {:6.0} mm/min lead {:5.1} deg -> true after {:8.1} moved {:8.1} ang {:6.1} deg over {}", e.t, p.number, p.offset * 1e6, tb, p.velocity * 6e4, p.lead_angle.to_degrees(), ta, mv, t.angular_error.to_degrees(), t.overshoot);
                    if verbose {
                        println!("         theta_start {:.4} aim_off {:.3}", p.theta_start, p.aim_off_axis);
                        println!(
                            "         plan dist {:.1} um jump-in {:.4} final {:.4} P {:.1} um",
                            p.distance * 1e6,
                            p.jump_in_target * 1e3,
                            p.final_target * 1e3,
                            p.adaptation * 1e6
                        );
                    }
                }
            }
            Event::PushDone(o) if verbose => {
                println!("{:6.2}   done peak {:.1} N gap {:.1} um stroke err {:.2} um", e.t, o.peak_force, o.remaining_gap * 1e6, o.stroke_error * 1e6)
            }
            Event::Adaptation(a) if verbose => println!("{:6.2}   adapt {:?}", e.t, a),
            Event::Phase { phase } if verbose => println!("{:6.2}   phase {:?}", e.t, phase),
            Event::SpindleSpeed { speed } if verbose => println!("{:6.2}   spindle {:.1} rpm", e.t, speed * 60.0 / std::f64::consts::TAU),
            Event::Model { estimate: m, valid, .. } if std::env::var("MODELS").is_ok() => {
                println!(
                    "{:6.2}   model d {:.2} um dir {:.2} deg (std {:.2}) span {:.0} deg valid {}",
                    e.t,
                    m.offset * 1e6,
                    m.direction.to_degrees(),
                    m.direction_std.to_degrees(),
                    m.span.to_degrees(),
                    valid
                )
            }
            Event::Decided { rule } if verbose => println!("{:6.2}   decided {}", e.t, rule.name()),
            Event::Fault(f) => println!("{:6.2} fault {:?}", e.t, f),
            Event::Centred { offset, .. } => println!("{:6.2} centred est {:.2} um", e.t, offset * 1e6),
            _ => {}
        }
    }
    println!("last oracle: spindle {:.3} rad/s, table angle {:.3}", out.last.spindle_speed, out.last.table_angle);
    println!("{:?} true final {:.2} um cycle {:.2} s wall {:.3}s", out.result.fault, out.final_offset_true() * 1e6, out.result.cycle_time, out.wall_time);
    if let Some(u) = out.result.final_uncertainty_budget {
        println!(
            "final budget (standard, um): fit {:.3} probe {:.3} form {:.3} surface {:.3} drift {:.3} -> U {:.3}",
            u.fit * 1e6,
            u.probe * 1e6,
            u.form * 1e6,
            u.surface * 1e6,
            u.drift * 1e6,
            u.expanded * 1e6
        );
    }
    // The last valid models with what they rest on.
    let models: Vec<_> =
        out.log.iter().filter_map(|e| if let Event::Model { estimate, valid: true, .. } = &e.event { Some((e.t, *estimate)) } else { None }).collect();
    for (t, m) in models.iter().rev().take(if verbose { 12 } else { 3 }).rev() {
        println!(
            "model {t:6.2} s: offset {:.2} um dir {:.1} deg, {} points over {:.2} turns, residual rms {:.3} um, offset_std {:.3} um",
            m.offset * 1e6,
            m.direction.to_degrees(),
            m.points,
            m.covered() / std::f64::consts::TAU,
            m.residual_rms * 1e6,
            m.offset_std * 1e6
        );
    }
}
