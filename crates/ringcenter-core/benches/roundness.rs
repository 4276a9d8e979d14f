//! Reference circles and the Gaussian filter on 360 (the station's revolution) and 4096 (a
//! roundness instrument's) points of a lobed, eccentric ring profile; the harmonic analysis and
//! the whole evaluation of a jittered (non-uniform) 4096-point profile, whose harmonics up to
//! 500 UPR are a 1001-unknown least-squares fit.

use criterion::{black_box, criterion_group, criterion_main, BatchSize, Criterion};
use ringcenter_core::roundness::{
    analyse_profile, least_squares, maximum_inscribed, minimum_circumscribed, minimum_zone, spectrum, Filter, FilterKind, Options, Profile,
};
use std::f64::consts::PI;

fn ring(n: usize) -> Profile {
    ring_at(&(0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect::<Vec<_>>())
}

/// Angles off the even grid by up to +-0.15 of a step (a table turning at an uneven speed).
fn jittered(n: usize) -> Profile {
    ring_at(&(0..n).map(|i| 2.0 * PI * (i as f64 + 0.3 * ((i * 37 % 11) as f64 / 11.0 - 0.5)) / n as f64).collect::<Vec<_>>())
}

fn ring_at(a: &[f64]) -> Profile {
    let r: Vec<f64> = a
        .iter()
        .map(|&t| {
            let mut r = 0.06194 + 2e-6 * (t - 0.3).cos() + 0.235e-6 * (43.0 * t).cos() + 0.206e-6 * (3.0 * t + 1.0).cos();
            r += 0.155e-6 * (2.0 * t - 2.0).cos() + 0.048e-6 * (6.0 * t + 0.5).cos();
            // Deterministic fine texture.
            r + 0.02e-6 * ((t * 977.0).sin() * 43758.5453).fract()
        })
        .collect();
    Profile::new(a, &r).unwrap()
}

fn bench(c: &mut Criterion) {
    for n in [360, 4096] {
        let p = ring(n);
        let pts = p.points();
        let start = least_squares(&pts).unwrap().centre;
        c.bench_function(&format!("lsc_{n}"), |b| b.iter(|| least_squares(black_box(&pts)).unwrap()));
        c.bench_function(&format!("mzc_{n}"), |b| b.iter(|| minimum_zone(black_box(&pts), start).unwrap()));
        c.bench_function(&format!("mcc_{n}"), |b| b.iter(|| minimum_circumscribed(black_box(&pts), start).unwrap()));
        c.bench_function(&format!("mic_{n}"), |b| b.iter(|| maximum_inscribed(black_box(&pts), start).unwrap()));
        let f = Filter::low_pass(FilterKind::Gaussian, 50.0).unwrap();
        c.bench_function(&format!("gaussian_{n}"), |b| b.iter(|| f.apply(black_box(&p)).unwrap()));
    }
}

fn non_uniform(c: &mut Criterion) {
    // A fresh profile every iteration: a profile keeps its factorisation once made.
    let mut g = c.benchmark_group("non_uniform_4096");
    g.sample_size(10);
    g.bench_function("spectrum", |b| b.iter_batched(|| jittered(4096), |p| spectrum(&p).unwrap(), BatchSize::LargeInput));
    g.bench_function("analyse", |b| b.iter_batched(|| jittered(4096), |p| analyse_profile(&p, &Options::default()).unwrap(), BatchSize::LargeInput));
    g.finish();
}

criterion_group!(benches, bench, non_uniform);
criterion_main!(benches);
