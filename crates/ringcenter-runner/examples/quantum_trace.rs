//! Diagnostic: a heavy part's quantum pushes as the twin made them. `quantum_trace sweep-SEED`
//! (or `PART SEED`) prints, per push from under 200 um, the travel the pusher made past its
//! first contact with the part (slide reference at rest minus the carriage at first contact),
//! the planned push, and the true move.
use ringcenter_presets::*;
use ringcenter_runner::run::random_offset;
use ringcenter_runner::sweep;
use ringcenter_sim::{SimOptions, SimStation};
use ringcenter_station::events::Event;
use ringcenter_station::executor::run_virtual;
use ringcenter_station::*;

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    let station = load_station("thesis-prototype").unwrap();
    let (part, seed) = match a[0].strip_prefix("sweep-") {
        Some(s) => (sweep::random_part(s.parse().unwrap()), s.parse().unwrap()),
        None => (load_part(&a[0]).unwrap(), a[1].parse().unwrap()),
    };
    let config = CycleConfig::new(&station, &part);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    let opt = SimOptions { seed, part_centre: [offset * direction.cos(), offset * direction.sin()], ..SimOptions::default() };
    let mut sim = SimStation::new(&station, &part, &opt);
    let info = ringcenter_hal::Station::info(&sim).clone();
    let mut cycle = Cycle::new(config, info).unwrap();
    let mut push: Option<(usize, [f64; 2], Option<f64>, f64, f64)> = None;
    let observer = |s: &SimStation, events: &[Timed]| {
        let o = s.oracle();
        for e in events {
            match &e.event {
                Event::PushPlanned(p) if p.offset < 200e-6 => push = Some((p.number, o.part_centre, None, p.final_target - p.jump_in_target, p.offset)),
                Event::PushJudged { number, .. } => {
                    if let Some((n, before, contact, planned, d)) = push.take() {
                        if n == *number {
                            let mv = (o.part_centre[0] - before[0]).hypot(o.part_centre[1] - before[1]);
                            let travel = contact.map_or(f64::NAN, |c| c - o.slide_reference);
                            println!(
                                "push {n}: from {:6.1} um, planned {:6.1} um beyond the jump-in, travel past contact {:6.1} um, moved {:6.1} um",
                                d * 1e6,
                                -planned * 1e6,
                                travel * 1e6,
                                mv * 1e6
                            );
                        }
                    }
                }
                _ => {}
            }
        }
        if let Some(p) = push.as_mut() {
            if p.2.is_none() && o.contact {
                p.2 = Some(o.slide_position);
            }
        }
    };
    let r = run_virtual(&mut sim, &mut cycle, Default::default(), observer, |_| {}).unwrap().result;
    println!("{} {}", r.verdict.name(), r.decided_by);
}
