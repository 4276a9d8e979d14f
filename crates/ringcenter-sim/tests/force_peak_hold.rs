//! The force sensor's peak hold: a light part's impact lasts a few ms, between two 100 Hz
//! samples; the peak since the last read must show it (issue 12: collision detection saw only
//! the sample). The peak is never below the sample.

mod common;
use common::*;
use ringcenter_hal::{Command, Station};

#[test]
fn an_impact_between_samples_shows_in_the_peak_hold() {
    let s = station();
    let p = smooth(part("thesis-part-1"));
    let radius = p.outer_diameter_mm * 0.5e-3;
    let mut sim = active(&s, &p, &quiet_options([0.0, 0.0]));
    // Drive the pusher into the resting part at the slide's top speed.
    sim.command(Command::SlideMove { target: radius - 5e-3, velocity: 0.12, accel: 2.56 }).unwrap();
    let info = sim.info().clone();
    let (mut sample_max, mut peak_max) = (0.0f64, 0.0f64);
    run_until(&mut sim, 5.0, 0.01, |sim| {
        let fb = sim.read().unwrap();
        let (f, peak) = (info.force(fb.force_volts), info.force(fb.force_peak_volts));
        assert!(peak >= f, "peak {peak} N under the sample {f} N");
        sample_max = sample_max.max(f);
        peak_max = peak_max.max(peak);
    });
    eprintln!("largest sample {sample_max:.1} N, largest peak {peak_max:.1} N");
    // The impact at 120 mm/s on the 1200 N/mm button: hundreds of newtons for a few ms; a
    // 100 Hz sample lands on it only by chance, the peak hold never misses it.
    assert!(peak_max > 100.0, "peak {peak_max:.1} N");
    assert!(peak_max > 2.0 * sample_max, "peak {peak_max:.1} N, largest sample {sample_max:.1} N");
}
