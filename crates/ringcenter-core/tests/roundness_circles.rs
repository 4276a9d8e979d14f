//! ISO 12181 reference circles: NIST cir2d1 (certified LSC; README in shared/reference/data),
//! analytic k-lobe profiles, and the optimality and contact conditions of MZC, MCC and MIC on
//! random profiles, each cross-checked by a second, brute-force or combinatorial method.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_core::roundness::{least_squares, maximum_inscribed, minimum_circumscribed, minimum_zone, radius_range, ReferenceCircle, RonParameters, Side};
use std::f64::consts::PI;

mod reference_data;
use reference_data::load;

fn dist(p: [f64; 2], c: [f64; 2]) -> f64 {
    (p[0] - c[0]).hypot(p[1] - c[1])
}

fn angle_about(p: [f64; 2], c: [f64; 2]) -> f64 {
    (p[1] - c[1]).atan2(p[0] - c[0]).rem_euclid(2.0 * PI)
}

/// Circumcentre of three points, None when they are collinear.
fn circumcentre(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> Option<[f64; 2]> {
    let d = 2.0 * (a[0] * (b[1] - c[1]) + b[0] * (c[1] - a[1]) + c[0] * (a[1] - b[1]));
    if d.abs() < 1e-300 {
        return None;
    }
    let (a2, b2, c2) = (a[0] * a[0] + a[1] * a[1], b[0] * b[0] + b[1] * b[1], c[0] * c[0] + c[1] * c[1]);
    Some([(a2 * (b[1] - c[1]) + b2 * (c[1] - a[1]) + c2 * (a[1] - b[1])) / d, (a2 * (c[0] - b[0]) + b2 * (a[0] - c[0]) + c2 * (b[0] - a[0])) / d])
}

/// Second method for the MCC: Welzl's incremental smallest enclosing circle (exact
/// computational geometry, no linearisation).
fn welzl(p: &[[f64; 2]]) -> ([f64; 2], f64) {
    let inside = |c: [f64; 2], r: f64, q: [f64; 2]| dist(q, c) <= r * (1.0 + 1e-14);
    let mut c = [(p[0][0] + p[1][0]) / 2.0, (p[0][1] + p[1][1]) / 2.0];
    let mut r = dist(p[0], c);
    for i in 2..p.len() {
        if inside(c, r, p[i]) {
            continue;
        }
        c = p[i];
        r = 0.0;
        for j in 0..i {
            if inside(c, r, p[j]) {
                continue;
            }
            c = [(p[i][0] + p[j][0]) / 2.0, (p[i][1] + p[j][1]) / 2.0];
            r = dist(p[i], c);
            for k in 0..j {
                if inside(c, r, p[k]) {
                    continue;
                }
                c = circumcentre(p[i], p[j], p[k]).unwrap();
                r = dist(p[i], c);
            }
        }
    }
    (c, r)
}

/// Second method for the MIC: the largest empty circle centred near `near` is centred on a
/// Voronoi vertex, the circumcentre of three points; try every triple.
fn brute_mic(p: &[[f64; 2]], near: [f64; 2], within: f64) -> ([f64; 2], f64) {
    let mut best = ([0.0, 0.0], f64::NEG_INFINITY);
    for i in 0..p.len() {
        for j in i + 1..p.len() {
            for k in j + 1..p.len() {
                let Some(c) = circumcentre(p[i], p[j], p[k]) else { continue };
                if dist(c, near) > within {
                    continue;
                }
                let (lo, _) = radius_range(p, c);
                if lo > best.1 {
                    best = (c, lo);
                }
            }
        }
    }
    best
}

/// Second method for the MZC: the minimum zone is held by two outer and two inner points, so
/// its centre is where the bisector of an outer pair crosses that of an inner pair; try every
/// pair of pairs and keep the narrowest actual zone.
fn brute_mzc(p: &[[f64; 2]]) -> ([f64; 2], f64) {
    let n = p.len();
    let pairs: Vec<(usize, usize)> = (0..n).flat_map(|i| (i + 1..n).map(move |j| (i, j))).collect();
    let mut best = ([0.0, 0.0], f64::INFINITY);
    for &(a, b) in &pairs {
        // Bisector of a, b: points x with (b - a) . x = (|b|^2 - |a|^2) / 2.
        let (n1, c1) = bisector(p[a], p[b]);
        for &(c, d) in &pairs {
            if (a, b) == (c, d) {
                continue;
            }
            let (n2, c2) = bisector(p[c], p[d]);
            let det = n1[0] * n2[1] - n1[1] * n2[0];
            if det.abs() < 1e-300 {
                continue;
            }
            let x = [(c1 * n2[1] - c2 * n1[1]) / det, (n1[0] * c2 - n2[0] * c1) / det];
            let (lo, hi) = radius_range(p, x);
            if hi - lo < best.1 {
                best = (x, hi - lo);
            }
        }
    }
    best
}

fn bisector(a: [f64; 2], b: [f64; 2]) -> ([f64; 2], f64) {
    ([b[0] - a[0], b[1] - a[1]], 0.5 * (b[0] * b[0] + b[1] * b[1] - a[0] * a[0] - a[1] * a[1]))
}

/// True when `c` lies in the convex hull of the contact points (the MCC / MIC optimality
/// condition: no direction moves the centre away from, or towards, all contacts at once).
fn centre_in_hull(points: &[[f64; 2]], circle: &ReferenceCircle) -> bool {
    let mut angles: Vec<f64> = circle.contacts.iter().map(|k| angle_about(points[k.index], circle.centre)).collect();
    angles.sort_by(f64::total_cmp);
    let n = angles.len();
    (0..n).all(|i| {
        let next = if i + 1 == n { angles[0] + 2.0 * PI } else { angles[i + 1] };
        next - angles[i] <= PI + 1e-9
    })
}

/// The MZC optimality condition: at least four contacts, alternating outer, inner around the
/// centre.
fn alternating_contacts(points: &[[f64; 2]], circle: &ReferenceCircle) -> bool {
    let mut cs: Vec<(f64, Side)> = circle.contacts.iter().map(|k| (angle_about(points[k.index], circle.centre), k.side)).collect();
    cs.sort_by(|a, b| a.0.total_cmp(&b.0));
    // Merge neighbours of the same side; alternation needs at least four runs.
    let mut runs = Vec::new();
    for &(_, s) in &cs {
        if runs.last() != Some(&s) {
            runs.push(s);
        }
    }
    if runs.len() > 1 && runs.first() == runs.last() {
        runs.pop();
    }
    runs.len() >= 4
}

fn lobed(rng: &mut ChaCha8Rng, n: usize, radius: f64) -> Vec<[f64; 2]> {
    let harmonics: Vec<(f64, f64, f64)> = (2..12).map(|k| (k as f64, rng.gen_range(0.0..2e-6) / k as f64, rng.gen_range(0.0..2.0 * PI))).collect();
    let (ex, ey) = (rng.gen_range(-50e-6..50e-6), rng.gen_range(-50e-6..50e-6));
    (0..n)
        .map(|i| {
            let t = 2.0 * PI * (i as f64 + rng.gen_range(-0.3..0.3)) / n as f64;
            let mut r = radius + rng.gen_range(-0.2e-6..0.2e-6);
            for &(k, a, ph) in &harmonics {
                r += a * (k * t + ph).cos();
            }
            [ex + r * t.cos(), ey + r * t.sin()]
        })
        .collect()
}

#[test]
fn nist_cir2d1_lsc_to_the_certified_digits() {
    // README table: certified centre (y, z) and diameter; 1e-8 relative (the band),
    // the centre relative to the radius since it sits 40 radii from the origin.
    let (cy, cz, d) = (-560.3177272525367179, 34.239023330227058701, 26.581551287745211349);
    let p = load("nist-cir2d1.csv");
    let lsc = least_squares(&p).unwrap();
    let r = d / 2.0;
    assert!((lsc.centre[0] - cy).abs() / r < 1e-8, "{lsc:?}");
    assert!((lsc.centre[1] - cz).abs() / r < 1e-8, "{lsc:?}");
    assert!((2.0 * lsc.radius - d).abs() / d < 1e-8, "{lsc:?}");
}

#[test]
fn nist_cir2d1_zone_circumscribed_inscribed() {
    let p = load("nist-cir2d1.csv");
    let lsc = least_squares(&p).unwrap();
    let mzc = minimum_zone(&p, lsc.centre).unwrap();
    let mcc = minimum_circumscribed(&p, lsc.centre).unwrap();
    let mic = maximum_inscribed(&p, lsc.centre).unwrap();
    let ron = |c: &ReferenceCircle| RonParameters::of(&p, c);
    assert!(ron(&mzc).ront <= ron(&lsc).ront, "MZC {:?} LSC {:?}", ron(&mzc), ron(&lsc));
    let tol = 1e-12 * lsc.radius;
    assert!(p.iter().all(|&q| dist(q, mcc.centre) <= mcc.radius + tol), "a point outside the MCC");
    assert!(p.iter().all(|&q| dist(q, mic.centre) >= mic.radius - tol), "a point inside the MIC");
    // Smallest (largest) such circle: the second methods agree to rounding.
    let (wc, wr) = welzl(&p);
    assert!((wr - mcc.radius).abs() < tol && dist(wc, mcc.centre) < 1e-9 * wr, "Welzl {wc:?} {wr} vs {mcc:?}");
    let (bc, br) = brute_mic(&p, lsc.centre, 0.5 * lsc.radius);
    assert!((br - mic.radius).abs() < tol && dist(bc, mic.centre) < 1e-9 * br, "triples {bc:?} {br} vs {mic:?}");
    let (zc, zw) = brute_mzc(&p);
    assert!((zw - ron(&mzc).ront).abs() < tol && dist(zc, mzc.centre) < 1e-8 * lsc.radius, "pairs {zc:?} {zw} vs {mzc:?}");
    assert!(alternating_contacts(&p, &mzc), "{mzc:?}");
    assert!(centre_in_hull(&p, &mcc) && centre_in_hull(&p, &mic));
    // The RON parameters of the one-sided references are one-sided.
    assert!(ron(&mcc).ronp < tol && (ron(&mcc).ronv - ron(&mcc).ront).abs() < tol);
    assert!(ron(&mic).ronv < tol && (ron(&mic).ronp - ron(&mic).ront).abs() < tol);
}

#[test]
fn k_lobe_profiles_give_ront_2a_for_every_reference() {
    // README "Analytic cases": r = R + e cos(theta - phi) + A cos(k theta); every reference gives
    // RONt = 2A and a centre at e (cos phi, sin phi), up to the limacon's second-order error
    // e^2 / R (about the true centre the radius is R + A cos k theta + e^2 sin^2 / (2 R) + ...).
    // Sampling adds one more term: between the samples nearest a contact the optimum is flat
    // to first order, over a centre range of A k^2 h / 2 (h the sampling step), which for
    // the oval's MCC and MIC moves the opposite lobes by as much; n >= 3600 keeps it to nm.
    let (big_r, e, a, phi) = (0.05, 40e-6, 1e-6, 0.7f64);
    let second_order = e * e / big_r;
    for k in 2..=50usize {
        // A multiple of 2 k, so that every peak and valley is sampled.
        let n = 40 * k * 3600usize.div_ceil(40 * k);
        let flat = a * (k * k) as f64 * (2.0 * PI / n as f64) / 2.0;
        let band = 2.0 * second_order + flat;
        let p: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let t = 2.0 * PI * i as f64 / n as f64;
                let r = big_r + e * (t - phi).cos() + a * (k as f64 * t).cos();
                [r * t.cos(), r * t.sin()]
            })
            .collect();
        let lsc = least_squares(&p).unwrap();
        let circles = [
            ("LSC", lsc.clone()),
            ("MZC", minimum_zone(&p, lsc.centre).unwrap()),
            ("MCC", minimum_circumscribed(&p, lsc.centre).unwrap()),
            ("MIC", maximum_inscribed(&p, lsc.centre).unwrap()),
        ];
        for (name, c) in &circles {
            let ront = RonParameters::of(&p, c).ront;
            assert!((ront - 2.0 * a).abs() <= band, "k {k} {name}: RONt {ront:e}");
            let off = dist(c.centre, [e * phi.cos(), e * phi.sin()]);
            assert!(off <= band, "k {k} {name}: centre {:?} off by {off:e}", c.centre);
        }
    }
}

#[test]
fn random_profiles_meet_the_optimality_conditions() {
    let mut rng = ChaCha8Rng::seed_from_u64(12181);
    for trial in 0..20 {
        let n = if trial % 2 == 0 { 360 } else { 97 };
        let p = lobed(&mut rng, n, 0.04);
        let lsc = least_squares(&p).unwrap();
        let mzc = minimum_zone(&p, lsc.centre).unwrap();
        let mcc = minimum_circumscribed(&p, lsc.centre).unwrap();
        let mic = maximum_inscribed(&p, lsc.centre).unwrap();
        let width = |c: [f64; 2]| {
            let (lo, hi) = radius_range(&p, c);
            hi - lo
        };
        let w0 = width(mzc.centre);
        assert!(w0 <= RonParameters::of(&p, &lsc).ront, "trial {trial}");
        assert!(alternating_contacts(&p, &mzc), "trial {trial}: {mzc:?}");
        assert!(mzc.contacts.len() >= 4);
        assert!(centre_in_hull(&p, &mcc), "trial {trial}: {mcc:?}");
        assert!(centre_in_hull(&p, &mic), "trial {trial}: {mic:?}");
        assert!((2..=3).contains(&mcc.contacts.len()) && (2..=3).contains(&mic.contacts.len()));
        // No perturbation of the centre lowers the zone, raises the MIC or lowers the MCC.
        for step in [1e-9, 1e-8, 1e-7, 1e-6] {
            for j in 0..16 {
                let t = 2.0 * PI * j as f64 / 16.0;
                let moved = |c: [f64; 2]| [c[0] + step * t.cos(), c[1] + step * t.sin()];
                assert!(width(moved(mzc.centre)) >= w0 - 1e-15, "trial {trial}: MZC step {step} dir {j}");
                assert!(radius_range(&p, moved(mcc.centre)).1 >= mcc.radius - 1e-15, "trial {trial}: MCC");
                assert!(radius_range(&p, moved(mic.centre)).0 <= mic.radius + 1e-15, "trial {trial}: MIC");
            }
        }
        // Second method on every fourth (small) profile.
        if n < 100 && trial % 4 == 1 {
            let (wc, wr) = welzl(&p);
            assert!((wr - mcc.radius).abs() < 1e-15 && dist(wc, mcc.centre) < 1e-12, "trial {trial}: Welzl");
        }
    }
}

#[test]
fn brute_force_agrees_on_small_random_profiles() {
    let mut rng = ChaCha8Rng::seed_from_u64(4291);
    for trial in 0..4 {
        let p = lobed(&mut rng, 24, 0.03);
        let lsc = least_squares(&p).unwrap();
        let mzc = minimum_zone(&p, lsc.centre).unwrap();
        let mic = maximum_inscribed(&p, lsc.centre).unwrap();
        let (zc, zw) = brute_mzc(&p);
        let (lo, hi) = radius_range(&p, mzc.centre);
        assert!((hi - lo - zw).abs() < 1e-15 && dist(zc, mzc.centre) < 1e-11, "trial {trial}: {zc:?} {zw:e} vs {mzc:?}");
        let (bc, br) = brute_mic(&p, lsc.centre, 0.5 * lsc.radius);
        assert!((br - mic.radius).abs() < 1e-15 && dist(bc, mic.centre) < 1e-11, "trial {trial}: MIC");
    }
}
