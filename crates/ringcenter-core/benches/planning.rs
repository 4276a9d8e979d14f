//! Cost of push planning against the 10 ms servo period (docs/planning.md has the figures):
//! a full plan from a model, its pieces, the per-sample filter, and the once-per-part builds.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use ringcenter_core::filter::{bandstop, grid_push_profile, shape_push};
use ringcenter_core::planning::compensation::CompensationConfig;
use ringcenter_core::planning::friction_estimate::FrictionEstimator;
use ringcenter_core::planning::planner::{PlanInput, Planner};
use ringcenter_core::planning::push::MoveParams;
use ringcenter_core::planning::push_friction::{estimate_push, PushObservation};
use ringcenter_core::planning::reaction::{mm_per_min, simulate, ConstantVelocity, ReactionParams, ReactionTable, TableConfig};
use ringcenter_core::planning::servo_slide::ServoSlide;
use ringcenter_core::planning::table_slide::{table_move, PartOnTable};
use ringcenter_core::planning::velocity::EnergyBalance;

fn benches(c: &mut Criterion) {
    let p = ReactionParams::thesis(18.9);
    let filter = bandstop(3, 5.0, 40.0, 1000.0).unwrap();
    let planner = Planner {
        energy: EnergyBalance { restitution: 0.85, mu_kinetic: p.mu_kinetic, part_mass: p.mass, slide_mass: None, max_velocity: 5.0 / 60.0 },
        moves: MoveParams::THESIS,
        aim_by_model: false,
        compensation: CompensationConfig::ON,
        reaction: Some(p),
        shaping: Some(filter.clone()),
    };
    let input = PlanInput {
        offset: 1.2e-3,
        direction: 0.7,
        radius: 0.0895,
        gap: 3e-3,
        theta_rate: 3.0,
        start_velocity: 0.004,
        adaptation: 5e-6,
        fixed_velocity: None,
        response: 1.0,
    };

    c.bench_function("full_push_plan", |b| b.iter(|| planner.plan(black_box(&input)).unwrap()));
    // Its planar turning-table model alone (a light part: the stiffest contact, the finest step).
    let light_part = PartOnTable::of(&ReactionParams { viscous: 100.0 * 0.77 / 18.9, ..ReactionParams::thesis(0.77) });
    let light_input = PlanInput { offset: 8e-3, radius: 0.062, theta_rate: 6.28, ..input };
    let light_plan = planner.plan(&light_input).unwrap().push;
    c.bench_function("turning_table_move_0_77kg_8mm", |b| b.iter(|| table_move(black_box(&light_plan), 8e-3, 0.062, 6.28, 0.0, &light_part)));

    let push = grid_push_profile(-1.2e-3, mm_per_min(800.0), 2.56, 1e-3).unwrap();
    let mut out = vec![0.0; 4096];
    c.bench_function("shape_push_1_2_mm", |b| b.iter(|| shape_push(&filter, black_box(&push), &mut out).unwrap()));

    let mut f = filter.clone();
    c.bench_function("bandstop_sample", |b| b.iter(|| f.process(black_box(0.01))));

    c.bench_function("reaction_push_18_9kg_1000mm_min_0_3s", |b| b.iter(|| simulate(&p, &ConstantVelocity(mm_per_min(1000.0)), 0.3, None, None).unwrap()));

    // The same part on the prototype's servo slide (4 kg carriage, 50 Hz loop, 5 kHz servo).
    let servo = ReactionParams { slide: Some(ServoSlide::triple_pole(4.0, 50.0, 5000.0).unwrap()), ..p };
    c.bench_function("reaction_push_servo_18_9kg_1000mm_min_0_3s", |b| {
        b.iter(|| simulate(&servo, &ConstantVelocity(mm_per_min(1000.0)), 0.3, None, None).unwrap())
    });

    let mut g = c.benchmark_group("builds");
    g.sample_size(10);
    g.bench_function("reaction_table_18_9kg", |b| b.iter(|| ReactionTable::build(&p, &TableConfig::DEFAULT).unwrap()));
    let light = ReactionParams::thesis(0.8);
    g.bench_function("reaction_table_0_8kg", |b| b.iter(|| ReactionTable::build(&light, &TableConfig::DEFAULT).unwrap()));
    let mus: Vec<f64> = (0..12).map(|i| 0.15 * (0.5 + 0.1 * i as f64)).collect();
    let vs: Vec<f64> = [500.0, 750.0, 1000.0, 1500.0, 2000.0, 3000.0, 4000.0, 5000.0].iter().map(|&v| mm_per_min(v)).collect();
    g.bench_function("friction_estimator_18_9kg", |b| b.iter(|| FrictionEstimator::build(&p, &mus, &vs, &TableConfig::DEFAULT).unwrap()));
    g.bench_function("reaction_table_servo_18_9kg", |b| b.iter(|| ReactionTable::build(&servo, &TableConfig::DEFAULT).unwrap()));
    let light_servo = ReactionParams { slide: servo.slide, ..light };
    g.bench_function("reaction_table_servo_0_8kg", |b| b.iter(|| ReactionTable::build(&light_servo, &TableConfig::DEFAULT).unwrap()));
    g.bench_function("friction_estimator_servo_18_9kg", |b| b.iter(|| FrictionEstimator::build(&servo, &mus, &vs, &TableConfig::DEFAULT).unwrap()));
    // One cycle push's estimate (the modelling task's work after a judged push).
    let obs = PushObservation {
        velocity: mm_per_min(1500.0),
        travel: 1e-3,
        decel: 2.56,
        peak_force: None,
        free_slide: Some(300e-6),
        table_rate: 3.0,
        offset: 1.2e-3,
        profile: None,
    };
    let servo_bias = ReactionParams { bias_force: 0.686, ..servo };
    g.bench_function("push_estimate_servo_18_9kg", |b| b.iter(|| estimate_push(&servo_bias, black_box(&obs)).unwrap()));
    g.finish();
}

criterion_group!(planning, benches);
criterion_main!(planning);
