//! Diagnostic (docs/cycle.md, "Robustness to the true friction: 24-cycle figures and part 4's
//! estimate"): the planner's reaction model, on the slide's servo loop (the friction
//! estimate's) and rigid (the planner's), when the pusher approaches from rest a gap before the
//! part at the cycle's acceleration, against touching it at full speed (as the estimate
//! assumes); compare with `ringcenter sim push --gap-um`. `approach PART V_MM_MIN TRAVEL_MM`.
use ringcenter_core::planning::reaction::{simulate, FinitePush, PusherPath, ReactionParams};
use ringcenter_presets::*;
use ringcenter_station::CycleConfig;

struct Approach {
    gap: f64,
    v: f64,
    travel: f64,
    a: f64,
}
impl PusherPath for Approach {
    fn at(&self, t: f64) -> (f64, f64) {
        // Trapezoid from -gap over gap + travel.
        let d = self.gap + self.travel;
        let ta = self.v / self.a;
        let (vp, ta) = if self.a * ta * ta > d { ((self.a * d).sqrt(), (d / self.a).sqrt()) } else { (self.v, ta) };
        let tc = (d - vp * ta) / vp;
        let (s, v) = if t < ta {
            (0.5 * self.a * t * t, self.a * t)
        } else if t < ta + tc {
            (0.5 * vp * ta + vp * (t - ta), vp)
        } else if t < 2.0 * ta + tc {
            let u = t - ta - tc;
            (0.5 * vp * ta + vp * tc + vp * u - 0.5 * self.a * u * u, vp - self.a * u)
        } else {
            (d, 0.0)
        };
        (s - self.gap, v)
    }
}

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let part = load_part(a.get(1).map_or("thesis-part-4", |s| s.as_str())).unwrap();
    let v: f64 = a.get(2).map_or(4856.0, |s| s.parse().unwrap()) / 6e4;
    let travel: f64 = a.get(3).map_or(4.2, |s| s.parse().unwrap()) * 1e-3;
    let station = load_station("thesis-prototype").unwrap();
    let config = CycleConfig::new(&station, &part);
    let servo = config.estimation_model();
    let rigid: ReactionParams = config.reaction;
    let acc = config.moves.accel;
    for (name, p) in [("servo", servo), ("rigid", rigid)] {
        let fp = FinitePush { velocity: v, travel, decel: acc };
        let o = simulate(&p, &fp, fp.end_time() + 1.0, None, Some(fp.end_time())).unwrap();
        print!("{name}: touching at v: moved {:.0} um (peak {:.0} N); from rest at gap", o.final_position * 1e6, o.peak_force);
        for g in [0.2e-3, 0.5e-3, 1e-3, 2e-3, 4e-3] {
            let ap = Approach { gap: g, v, travel, a: acc };
            let end = 2.0 * v / acc + (g + travel) / v + 0.5;
            let o = simulate(&p, &ap, end + 1.0, None, Some(end)).unwrap();
            print!(" {:.1}: {:.0} um ({:.0} N)", g * 1e3, o.final_position * 1e6, o.peak_force);
        }
        println!();
    }
}
