//! Diagnostic (docs/cycle.md, "Robustness to the true friction: 24-cycle figures and part 4's
//! estimate"): each push of one cycle as the twin made it, sampled at the cycle's servo rate,
//! beside what the friction estimate assumed: the free slide the cycle measured against the one
//! the estimate's model (servo slide, turning table) and the planner's rigid model predict at
//! the nominal friction. `push_trace PART SEED [FACTOR]`; BANDSTOP=0|1; TRACE=1 prints the
//! samples around each contact (slide, part centre in the world, force, the part's speed in the
//! table frame, spindle rate). The "pusher travel" column stops at the first sample the
//! carriage's velocity is near zero, which the impact can cause: the estimate's travel (the
//! planned one) is the one to compare.
use ringcenter_core::planning::push_friction::{turning_table_slide, PushObservation};
use ringcenter_core::planning::reaction::{push_then_slide, FinitePush};
use ringcenter_presets::*;
use ringcenter_runner::run::random_offset;
use ringcenter_sim::{SimOptions, SimStation};
use ringcenter_station::events::Event;
use ringcenter_station::executor::run_virtual;
use ringcenter_station::*;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let part = load_part(&a[1]).unwrap();
    let seed: u64 = a[2].parse().unwrap();
    let factor: f64 = a.get(3).map_or(1.0, |s| s.parse().unwrap());
    let station = load_station("thesis-prototype").unwrap();
    let mut truth = part.clone();
    truth.mu_static *= factor;
    truth.mu_kinetic = part.mu_kinetic.map(|m| m * factor);
    let mut config = CycleConfig::new(&station, &part);
    if let Ok(v) = std::env::var("BANDSTOP") {
        config.bandstop = v != "0";
    }
    config.runaway_growth = f64::INFINITY;
    if let Ok(hz) = std::env::var("SERVO_HZ") {
        config.servo_rate = hz.parse().unwrap();
    }
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    let opt = SimOptions { seed, part_centre: [offset * direction.cos(), offset * direction.sin()], ..SimOptions::default() };
    let mut sim = SimStation::new(&station, &truth, &opt);
    let info = ringcenter_hal::Station::info(&sim).clone();
    let mut cycle = Cycle::new(config.clone(), info).unwrap();
    // Per push: ticks of (t, slide x, slide v, part world centre, contact, force, part speed).
    let mut active: Option<usize> = None;
    let mut traces: Vec<(usize, Vec<[f64; 8]>)> = Vec::new();
    let observer = |s: &SimStation, events: &[Timed]| {
        for e in events {
            match &e.event {
                Event::PushStarted { number } => {
                    active = Some(*number);
                    traces.push((*number, Vec::new()));
                }
                Event::PushJudged { .. } => active = None,
                _ => {}
            }
        }
        if active.is_some() {
            let o = s.oracle();
            let (sn, cs) = o.table_angle.sin_cos();
            let c = o.part_centre;
            // Table -> world is a rotation by -theta (the table turns clockwise as theta grows).
            let w = [c[0] * cs + c[1] * sn, -c[0] * sn + c[1] * cs];
            let sp = o.part_velocity[0].hypot(o.part_velocity[1]);
            traces.last_mut().unwrap().1.push([o.time, o.slide_position, o.slide_velocity, w[0], w[1], o.contact_force, sp, o.spindle_speed]);
        }
    };
    run_virtual(&mut sim, &mut cycle, Default::default(), observer, |_| {}).unwrap();
    let model = config.estimation_model();
    let log = cycle.log().clone();
    for (n, tr) in &traces {
        let Some(c0) = tr.iter().position(|r| r[5] > 0.0) else { continue };
        let plan = log.events.iter().find_map(|e| match &e.event {
            Event::PushPlanned(p) if p.number == *n => Some(*p),
            _ => None,
        });
        let fr = log.events.iter().find_map(|e| match &e.event {
            Event::FrictionEstimated(f) if f.number == *n => Some(*f),
            _ => None,
        });
        let last_contact = tr.iter().rposition(|r| r[5] > 0.0).unwrap();
        // Pusher at rest: first tick after contact with |v| < 0.1 mm/s.
        let stop = (c0..tr.len()).find(|&i| tr[i][2].abs() < 1e-4 && i > c0 + 2).unwrap_or(tr.len() - 1);
        let rest = (last_contact..tr.len()).find(|&i| tr[i][6] < 1e-6).unwrap_or(tr.len() - 1);
        let v_contact = tr[c0][2].abs();
        let push_travel = (tr[c0][1] - tr[stop][1]).abs();
        let part_move = (tr[rest][3] - tr[c0][3]).hypot(tr[rest][4] - tr[c0][4]);
        let Some(p) = plan else { continue };
        // The centre's world angle at contact, and the speed its surface on the probe line comes
        // toward the pusher with (d w sin psi: the runout's rate).
        let psi = tr[c0 - 1][4].atan2(tr[c0 - 1][3]);
        let dc = tr[c0 - 1][3].hypot(tr[c0 - 1][4]);
        println!(
            "push {n}: centre at {:.1} deg at contact, surface coming at {:.1} mm/s (pusher {:.1} mm/s)",
            psi.to_degrees(),
            dc * tr[c0][7] * psi.sin() * 1e3,
            tr[c0 - 1][2].abs() * 1e3
        );
        if std::env::var("TRACE").is_ok() {
            for r in &tr[c0.saturating_sub(3)..(rest + 3).min(tr.len())] {
                println!(
                    "   t {:.3} slide {:9.1} um v {:7.1} mm/s part world ({:9.1}, {:9.1}) um F {:7.1} N part speed {:6.1} mm/s spindle {:.2} rad/s",
                    r[0],
                    r[1] * 1e6,
                    r[2] * 1e3,
                    r[3] * 1e6,
                    r[4] * 1e6,
                    r[5],
                    r[6] * 1e3,
                    r[7]
                );
            }
        }
        print!(
            "push {n}: d {:7.1} um plan v {:5.0} contact v {:5.0} mm/min; pusher travel past contact {:7.1} um, part moved {:7.1} um (world slide {:6.1} um, contact {:.3}-{:.3} s, stop {:.3} s, rest {:.3} s)",
            p.offset * 1e6,
            p.velocity * 6e4,
            v_contact * 6e4,
            push_travel * 1e6,
            part_move * 1e6,
            (part_move - push_travel) * 1e6,
            tr[c0][0] - tr[0][0],
            tr[last_contact][0] - tr[0][0],
            tr[stop][0] - tr[0][0],
            tr[rest][0] - tr[0][0]
        );
        if let Some(f) = fr {
            // The travel the estimate assumed: it measured free_slide = moved - travel.
            let moved_true = part_move;
            let travel = moved_true - f.free_slide;
            let obs = PushObservation {
                velocity: f.velocity,
                travel,
                decel: config.moves.accel,
                peak_force: None,
                free_slide: None,
                table_rate: tr[c0][7],
                offset: p.offset,
                profile: None,
            };
            let path = FinitePush { velocity: f.velocity, travel, decel: config.moves.accel };
            let out = push_then_slide(&model, &path, path.end_time(), path.velocity).unwrap();
            let still = (out.final_position - travel).max(0.0);
            let rigid = push_then_slide(&config.reaction, &path, path.end_time(), path.velocity).unwrap();
            let rigid_slide = (rigid.final_position - travel).max(0.0);
            println!("\n    rigid planner model: slide {:.1} um (measured / model {:.2})", rigid_slide * 1e6, f.free_slide / rigid_slide);
            println!(
                "    estimate: travel {:.1} um, measured slide {:.1} um -> mu {:.4}; model at nominal: 1-D slide {:.1} um, on the table {:.1} um",
                travel * 1e6,
                f.free_slide * 1e6,
                f.mu_static,
                still * 1e6,
                turning_table_slide(&model, still, &obs) * 1e6
            );
        } else {
            println!();
        }
    }
}
