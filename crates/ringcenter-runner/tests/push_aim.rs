//! Where a push on the turning table sends the part (docs/cycle.md, "The push's timing on the
//! turning table"): the controlled move starts at the table angle its plan assumed, so the
//! part's move points where the plan and the planar turning-table model say, within half a
//! servo tick's turn; and the model's bend of the move is real (the twin shows it).

mod common;

use ringcenter_station::events::Event;

/// (true angle of the move off the axis, the model's predicted one, the true offset before),
/// rad, rad, m, for every push of a light part from more than 1 mm.
fn long_pushes() -> (Vec<(f64, f64, f64)>, String) {
    let part = common::part("thesis-part-1");
    let config = common::config(&part);
    let (seeds, fresh) = common::fresh("push_aim", 24);
    let mut out = Vec::new();
    for seed in seeds {
        let o = common::run_seed(&common::station(), &part, &part, &config, seed);
        for p in &o.pushes {
            let before = p.before[0].hypot(p.before[1]);
            let plan = o.log.iter().find_map(|e| match &e.event {
                Event::PushPlanned(r) if r.number == p.number => Some(*r),
                _ => None,
            });
            if let (true, Some(plan)) = (before > 1e-3, plan) {
                out.push((p.angular_error, plan.predicted_deflection, before));
            }
        }
    }
    (out, fresh.to_string())
}

#[test]
fn long_pushes_go_where_the_turning_table_model_says() {
    let (pushes, fresh) = long_pushes();
    assert!(pushes.len() >= 24, "{} pushes from over 1 mm; {fresh}", pushes.len());
    let n = pushes.len() as f64;
    let miss: Vec<f64> = pushes.iter().map(|(truth, model, _)| (truth - model).to_degrees()).collect();
    let bias = miss.iter().sum::<f64>() / n;
    let spread = miss.iter().map(|m| m.abs()).sum::<f64>() / n;
    // At 60 rpm and the 100 Hz servo a tick is 3.4 deg of turn: a move started on the tick
    // nearest its angle is off by at most half that (uniform: a mean of 0.86 deg), plus the
    // model's own error. With the fixed 50 ms pause the move started up to two ticks late and
    // the mean miss was 2.3 deg with a bias of -1.25 deg (300 cycles, `LANDINGS=1 cargo run --release
    // -p ringcenter-runner --example exp -- 300 5000 thesis-part-1` on the code before; 0.94 and
    // +0.53 deg after; docs/cycle.md).
    assert!(spread <= 1.3, "mean |true - model| {spread:.2} deg over {n} pushes; {fresh}");
    assert!(bias.abs() <= 0.8, "mean true - model {bias:.2} deg over {n} pushes; {fresh}");
    // The bend itself: pushes from over 5 mm are bent by degrees, the model and the twin alike.
    let long: Vec<_> = pushes.iter().filter(|p| p.2 > 5e-3).collect();
    assert!(long.len() >= 10, "{} pushes from over 5 mm; {fresh}", long.len());
    let mean = |f: &dyn Fn(&(f64, f64, f64)) -> f64| long.iter().map(|p| f(p)).sum::<f64>() / long.len() as f64;
    let (truth, model) = (mean(&|p| p.0.to_degrees()), mean(&|p| p.1.to_degrees()));
    assert!(truth.abs() >= 1.5 && model.abs() >= 1.5 && truth * model > 0.0, "mean bend from over 5 mm: twin {truth:.2}, model {model:.2} deg; {fresh}");
}
