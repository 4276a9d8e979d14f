//! A micro-slip after settling (PPR paper sec. 4, Fig 15's second ramp; SEED-NOTES section 8):
//! the table overruns the target by about 1 um; PPR's next ramp brings it back within 0.2 s,
//! and a PID takes about 5 times longer.

use ringcenter_core::control::{PidGains, PprParams};
use ringcenter_sim::ballscrew::{run_step, BallScrewParams, Controller, Slip, StepRun};

/// E_r of Table 2: the target region the correction must re-enter.
const TARGET_REGION: f64 = 0.5e-6;

/// Time from the slip until the table is back within E_r of the target and stays within 1 um
/// of it to the end of the run; None if it never is.
fn correction_time(run: &StepRun, slip_time: f64) -> Option<f64> {
    let after: Vec<_> = run.samples.iter().filter(|s| s.time > slip_time).collect();
    let last_out = after.iter().rposition(|s| (s.target - s.position).abs() > 1e-6);
    let start = last_out.map_or(0, |k| k + 1);
    after[start..].iter().find(|s| (s.target - s.position).abs() <= TARGET_REGION).map(|s| s.time - slip_time)
}

/// A 0.05 mm step, settled by 1.5 s, then the table slips 1 um past the target.
fn slipped(controller: Controller) -> (StepRun, f64) {
    let p = BallScrewParams::paper(0.0).unwrap();
    let slip = Slip { time: 1.5, size: 1e-6 };
    let run = run_step(&p, &controller, 0.05e-3, 3.5, 1, Some(slip)).unwrap();
    let before = run.samples.iter().filter(|s| s.time > 1.0 && s.time < slip.time);
    let settled = before.map(|s| (s.target - s.position).abs()).fold(0.0, f64::max);
    assert!(settled <= 1e-6, "{}: not settled before the slip ({} um)", controller.name(), settled * 1e6);
    (run, slip.time)
}

#[test]
fn ppr_corrects_a_1_um_micro_slip_in_under_0_3_s() {
    // Paper: the second ramp drove the table back within 0.2 s; band (issue 6): under 0.3 s.
    let (run, t) = slipped(Controller::Ppr(PprParams::PAPER));
    let c = correction_time(&run, t);
    println!("PPR corrects the slip in {c:?} s");
    assert!(c.is_some_and(|c| c < 0.3), "PPR correction {c:?} s");
}

#[test]
fn pid_takes_longer_than_ppr_to_correct_the_same_slip() {
    // Paper: about 5 times longer. Band: the paper's best PID is slower than PPR (its figure
    // is reported in docs/pointing.md).
    let (ppr, t) = slipped(Controller::Ppr(PprParams::PAPER));
    let (pid, _) = slipped(Controller::Pid(PidGains::PAPER_BEST));
    let a = correction_time(&ppr, t).expect("PPR corrects the slip");
    let b = correction_time(&pid, t).unwrap_or(f64::INFINITY);
    println!("PPR {a} s, PID {b} s: ratio {}", b / a);
    assert!(b > a, "PID {b} s against PPR {a} s");
}
