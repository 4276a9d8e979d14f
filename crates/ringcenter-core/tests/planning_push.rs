//! Push planning (thesis eq. 5.1-5.17): the fixed point of lead angle and push distance, the
//! timing of Fig 5.3, and the geometry of the target.

use proptest::prelude::*;
use ringcenter_core::planning::push::*;
use ringcenter_core::planning::PlanningError;
use std::f64::consts::PI;

mod proptest_seed;

const RPM: f64 = 2.0 * PI / 60.0;

fn request(d: f64, r: f64, w: f64, v: f64) -> PushRequest {
    PushRequest {
        offset: d,
        direction: 1.0,
        radius: r,
        gap: 2e-3,
        theta_rate: w,
        push_velocity: v,
        start_velocity: 0.0,
        shortening: 0.0,
        extra_lag: 0.0,
        free_slide: 0.0,
        aim_offset: 0.0,
    }
}

#[test]
fn timing_is_eq_5_16_when_both_trapezoids_reach_their_plateau() {
    // eq. 5.16: t7 = d_rough / v_r + d_fine / v + v_r / a + v / a + t_p.
    let mv = MoveParams::THESIS;
    let mut req = request(1e-3, 0.062, 20.0 * RPM, 1000.0 / 60e3);
    req.gap = 8e-3;
    let p = plan_push(&req, &mv).unwrap();
    assert!(p.rough_distance > 0.0 && p.iterations < 10);
    let t7 =
        p.rough_distance / mv.rapid_velocity + p.fine_distance / req.push_velocity + mv.rapid_velocity / mv.accel + req.push_velocity / mv.accel + mv.pause;
    assert!((p.total_time - t7).abs() < 1e-12, "{} vs {t7}", p.total_time);
    // Fine move: the offset plus the safety gap (surface max d + R, target R).
    assert!((p.fine_distance - (1e-3 + 500e-6)).abs() < 1e-12);
    assert!((p.lead_angle - 20.0 * RPM * t7).abs() < 1e-12);
}

#[test]
fn without_rotation_the_push_is_gap_plus_offset() {
    let p = plan_push(&request(3e-3, 0.05, 0.0, 0.01), &MoveParams::THESIS).unwrap();
    assert_eq!(p.lead_angle, 0.0);
    assert!((p.push_distance - 5e-3).abs() < 1e-15);
    assert!((p.theta_start - 1.0).abs() < 1e-15);
}

#[test]
fn no_part_when_the_axis_is_outside_it() {
    let e = plan_push(&request(0.05, 0.05, 1.0, 0.01), &MoveParams::THESIS).unwrap_err();
    assert!(matches!(e, PlanningError::NoPart { .. }));
    assert!(plan_push(&request(1e-3, 0.05, f64::NAN, 0.01), &MoveParams::THESIS).is_err());
    assert!(plan_push(&request(1e-3, 0.05, 1.0, 0.0), &MoveParams::THESIS).is_err());
}

#[test]
fn shaping_lag_adds_to_the_lead() {
    let mut req = request(2e-3, 0.0895, 30.0 * RPM, 600.0 / 60e3);
    let a = plan_push(&req, &MoveParams::THESIS).unwrap();
    req.extra_lag = 0.05574;
    let b = plan_push(&req, &MoveParams::THESIS).unwrap();
    assert!(b.lead_angle > a.lead_angle);
    assert!((b.lead_angle - req.theta_rate * (b.total_time + 0.05574)).abs() < 1e-12);
}

/// A case the property test found (CI, 2026-12): a slow push on a fast table whose
/// commanded distance changes sign within a turn. t7 then has a V-shaped minimum between the
/// bracket's samples, and the bracket used to miss it.
#[test]
fn lead_converges_where_the_move_time_has_a_corner() {
    let req = PushRequest {
        offset: 0.016596,
        direction: 0.3,
        radius: 0.086224,
        gap: 0.139e-3,
        theta_rate: 52.856 * RPM,
        push_velocity: 1007.68 / 60e3,
        start_velocity: -0.002726,
        shortening: 0.7341 * 0.016596,
        extra_lag: 0.05701,
        free_slide: 0.0,
        aim_offset: 0.0,
    };
    let p = plan_push(&req, &MoveParams::THESIS).unwrap();
    assert!((p.lead_angle - req.theta_rate * (p.total_time + req.extra_lag)).abs() < 1e-9 * p.lead_angle.abs().max(1.0));
}

/// The property's inputs: offset d, radius r, table speed (rpm), push velocity (mm/min), gap,
/// start velocity, shortening as a fraction of d, extra lag. One strategy for the property
/// test and for the replay of its regressions file, so a persisted seed gives the same case.
type Inputs = (f64, f64, f64, f64, f64, f64, f64, f64);

fn inputs() -> impl Strategy<Value = Inputs> {
    (0.0f64..20e-3, 25e-3f64..0.1, -60.0f64..60.0, 50.0f64..5000.0, 0.1e-3f64..10e-3, -0.02f64..0.02, -0.5f64..0.9, 0.0f64..0.06)
}

/// The plan is the fixed point of eq. 5.17 with the distances of eq. 5.6 and the timing of Fig
/// 5.3. Cases with the axis outside the part are not plans and pass.
fn check_fixed_point((d, r, rpm, v_mm_min, gap, v0, short_frac, lag): Inputs) -> Result<(), TestCaseError> {
    if d >= r {
        return Ok(());
    }
    let req = PushRequest {
        offset: d,
        direction: 0.3,
        radius: r,
        gap,
        theta_rate: rpm * RPM,
        push_velocity: v_mm_min / 60e3,
        start_velocity: v0,
        shortening: short_frac * d,
        extra_lag: lag,
        free_slide: 0.0,
        aim_offset: 0.0,
    };
    let p = plan_push(&req, &MoveParams::THESIS).map_err(|e| TestCaseError::fail(format!("{req:?}: {e}")))?;
    // Fixed point of eq. 5.17 and the distances of eq. 5.6.
    prop_assert!((p.lead_angle - req.theta_rate * (p.total_time + lag)).abs() < 1e-9 * p.lead_angle.abs().max(1.0));
    prop_assert!((p.push_distance - push_distance(gap, d, r, p.lead_angle)).abs() < 1e-15);
    prop_assert!((p.commanded_distance - (p.push_distance - req.shortening)).abs() < 1e-15);
    prop_assert!((p.rough_distance + p.fine_distance - p.commanded_distance).abs() < 1e-15);
    prop_assert!(p.rough_distance >= 0.0);
    // The pusher ends at R + shortening: with no shortening the centre lands on the axis.
    prop_assert!((p.final_target - (r + req.shortening)).abs() < 1e-12);
    // The jump-in never reaches the part: it stops the safety gap short of d + R at least.
    if p.rough_distance > 0.0 {
        prop_assert!(p.jump_in_target >= d + r + 500e-6 - 1e-12);
    }
    let t7 = p.rough_time + p.pause_time + p.fine_time;
    prop_assert!((p.total_time - t7).abs() < 1e-15);
    prop_assert!((0.0..2.0 * PI).contains(&p.theta_start));
    // Contact happens during the controlled move when the push ends past the touch point.
    if req.shortening < d - 1e-6 && p.commanded_distance > 0.0 {
        let t = p.contact_time.expect("contact");
        prop_assert!(t >= p.rough_time + p.pause_time - 1e-12 && t <= p.total_time + 1e-12);
    }
    Ok(())
}

proptest! {
    #![proptest_config(proptest_seed::seeded(None))]
    #[test]
    fn plan_is_a_consistent_fixed_point(case in inputs()) {
        prop_assume!(case.0 < case.1);
        check_fixed_point(case)?;
    }
}

/// The case recorded in `planning_push.proptest-regressions` (commit 5a73449, while the plain
/// lead iteration was lengthened), as proptest shrank it: 31.9 rpm, 50 mm/min, the smallest gap,
/// a lead of 17 rad reached after 58 iterations. No committed revision fails it (checked at
/// 5a73449's parent, and with c884251's bracket fix reverted): it failed on code that was never
/// committed. It stays as a named case so that it cannot regress unseen. (CI's case of c884251
/// is `lead_converges_where_the_move_time_has_a_corner` above.)
#[test]
fn regression_slow_push_on_a_fast_table_shrunk() {
    check_fixed_point((0.009663103677412771, 0.025, 31.940259646684257, 50.0, 0.0001, 0.0, 0.0, 0.0)).unwrap();
}

/// The regressions file is found where the property test's configuration looks for it and
/// holds the recorded seed; each seed, generated through the property's own strategy, gives
/// the case proptest first failed on (d and the table speed survive shrinking unchanged:
/// 9.663 mm at 31.94 rpm), and that case passes. Fails if the file is lost, moved or unread,
/// or if the case regresses.
#[test]
fn regressions_file_is_found_and_its_cases_pass() {
    use proptest::strategy::ValueTree;
    use proptest::test_runner::{RngAlgorithm, TestRng, TestRunner};
    let config = proptest_seed::seeded(None);
    let persistence = config.failure_persistence.as_ref().expect("failure persistence on");
    let seeds = persistence.load_persisted_failures2(Some(file!()));
    assert!(!seeds.is_empty(), "no seeds read from {}", proptest_seed::REGRESSIONS);
    for seed in seeds {
        // A persisted seed prints as "cc <64 hex digits>" (ChaCha, 32 bytes).
        let text = seed.to_string();
        let hex = text.strip_prefix("cc ").unwrap_or_else(|| panic!("not a ChaCha seed: {text}"));
        let bytes: Vec<u8> = (0..hex.len() / 2).map(|i| u8::from_str_radix(&hex[2 * i..2 * i + 2], 16).unwrap()).collect();
        let mut runner = TestRunner::new_with_rng(config.clone(), TestRng::from_seed(RngAlgorithm::ChaCha, &bytes));
        let case = inputs().new_tree(&mut runner).unwrap().current();
        if text.starts_with("cc 5c5326a5") {
            assert_eq!((case.0, case.2), (0.009663103677412771, 31.940259646684257), "{text} gives another case: {case:?}");
        }
        check_fixed_point(case).unwrap_or_else(|e| panic!("{text}: {case:?}: {e}"));
    }
}

#[test]
fn the_part_comes_toward_the_pusher_at_contact_on_a_turning_table() {
    // Still table: the faces close at the slide's speed.
    let still = plan_push(&request(10e-3, 0.0895, 0.0, 4856.0 / 60e3), &MoveParams::THESIS).unwrap();
    assert_eq!(still.contact_closing_velocity, still.contact_velocity);
    // 60 rpm, 10 mm off: the lead starts the push before the centre reaches the line, so the
    // surface is still coming out toward the pusher; the extra closing speed is the rate of the
    // surface on the probe line at contact (to the (d / R)^2 that separates the material's
    // motion along the normal from the geometric point's), either way the table turns.
    for w in [60.0 * RPM, -60.0 * RPM] {
        let req = request(10e-3, 0.0895, w, 4856.0 / 60e3);
        let p = plan_push(&req, &MoveParams::THESIS).unwrap();
        let (t, vc, vcl) = (p.contact_time.unwrap(), p.contact_velocity.unwrap(), p.contact_closing_velocity.unwrap());
        let x = |t: f64| surface_on_line(req.offset, req.radius, p.lead_angle - w * t);
        let rate = (x(t + 1e-6) - x(t - 1e-6)) / 2e-6;
        assert!(rate > 0.01, "the surface comes toward the pusher at {rate} m/s");
        assert!(((vcl - vc) / rate - 1.0).abs() < 5e-3, "{} against {rate}", vcl - vc);
    }
}

#[test]
fn the_closing_profile_is_the_slide_move_from_contact_plus_the_tables_approach() {
    let period = 1e-3;
    // Still table: the plan's own trapezoid from contact to rest, then 0.
    let req = request(5e-3, 0.0895, 0.0, 2000.0 / 60e3);
    let p = plan_push(&req, &MoveParams::THESIS).unwrap();
    let c = closing_profile(&p, req.offset, req.radius, 0.0, None, period);
    assert_eq!(*c.last().unwrap(), 0.0);
    assert!((c[0] - p.contact_velocity.unwrap()).abs() < p.accel * period, "{} vs {:?}", c[0], p.contact_velocity);
    // Its integral is the travel past contact: to the final target, from where the face met
    // the surface.
    let travelled: f64 = c.windows(2).map(|w| 0.5 * period * (w[0] + w[1])).sum();
    let contact_face = p.jump_in_target - {
        let fine = ringcenter_core::motion::Trapezoid::new(0.0, 0.0, p.fine_distance, p.push_velocity, p.accel);
        fine.sample(p.contact_time.unwrap() - p.rough_time - p.pause_time).0
    };
    assert!((travelled - (contact_face - p.final_target)).abs() < 2.0 * p.push_velocity * period, "{travelled} vs {}", contact_face - p.final_target);
    // 60 rpm, 10 mm off: it starts at the closing speed and runs above the slide's own speed
    // while the centre is still coming to the line.
    let w = 60.0 * RPM;
    let req = request(10e-3, 0.0895, w, 4856.0 / 60e3);
    let p = plan_push(&req, &MoveParams::THESIS).unwrap();
    let c = closing_profile(&p, req.offset, req.radius, w, None, period);
    let own = closing_profile(&p, req.offset, req.radius, 0.0, None, period);
    assert!((c[0] - p.contact_closing_velocity.unwrap()).abs() < 0.02 * c[0], "{} vs {:?}", c[0], p.contact_closing_velocity);
    assert_eq!(c.len(), own.len());
    assert!(c[0] > own[0] + 0.02 && c[..c.len() - 1].iter().zip(&own).all(|(a, b)| a > b));
    // The same move given as a stream of the slide's speeds from the controlled move's start
    // gives the same profile.
    let fine = ringcenter_core::motion::Trapezoid::new(0.0, 0.0, p.fine_distance, p.push_velocity, p.accel);
    let stream: Vec<f64> = (0..=(fine.duration() / period).ceil() as usize + 1).map(|k| fine.sample(k as f64 * period).1).collect();
    let from_stream = closing_profile(&p, req.offset, req.radius, w, Some(&stream), period);
    assert!(from_stream.len().abs_diff(c.len()) <= 1);
    assert!(from_stream.iter().zip(&c).all(|(a, b)| (a - b).abs() < 1e-12));
}
