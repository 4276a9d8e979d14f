//! Roller-tip runout removal and the analyse() entry point on the thesis's validation part
//! (Table 6.4: 123.88 mm, 52100 steel; Table 6.5: the Rondcom 30C's harmonics), sampled as the
//! centering station samples (360 points a revolution), with the prototype's 3.75 mm roller
//! (eq. 6.19) carrying the thesis's "up to 3 um" runout.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_core::roundness::{analyse, remove_runout, spectrum, Filter, FilterKind, Options, Profile, RollerTip, RoundnessError};
use std::f64::consts::PI;

/// Table 6.5, UPR and amplitude in um.
const RONDCOM: [(usize, f64); 10] =
    [(43, 0.235), (3, 0.206), (2, 0.155), (6, 0.048), (44, 0.040), (21, 0.038), (22, 0.036), (42, 0.029), (4, 0.018), (18, 0.018)];

struct Revolution {
    angle: Vec<f64>,
    radius: Vec<f64>,
    phases: Vec<f64>,
}

fn revolution(seed: u64, n: usize, runout_um: f64, tip: &RollerTip, start: f64) -> Revolution {
    revolution_jittered(seed, n, runout_um, tip, start, 0.0)
}

/// `jitter`: each sample's angle moved by up to +-jitter/2 of the step (deterministically).
fn revolution_jittered(seed: u64, n: usize, runout_um: f64, tip: &RollerTip, start: f64, jitter: f64) -> Revolution {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let phases: Vec<f64> = RONDCOM.iter().map(|_| rng.gen_range(-PI..PI)).collect();
    let runout_phase = rng.gen_range(-PI..PI);
    let rho = tip.frequency_upr();
    let (mut angle, mut radius) = (Vec::new(), Vec::new());
    for i in 0..n {
        // Time order: the table turns from `start`; psi is the angle turned so far.
        let psi = 2.0 * PI * (i as f64 + jitter * ((i * 53 % 17) as f64 / 17.0 - 0.5)) / n as f64;
        let t = start + psi;
        let mut r = tip.part_radius + 2e-6 * (t - 0.3).cos() + runout_um * 1e-6 * (rho * psi - runout_phase).cos();
        for (&(k, a), &ph) in RONDCOM.iter().zip(&phases) {
            r += a * 1e-6 * (k as f64 * t - ph).cos();
        }
        r += rng.gen_range(-0.01e-6..0.01e-6);
        angle.push(t);
        radius.push(r);
    }
    Revolution { angle, radius, phases }
}

const TIP: RollerTip = RollerTip { tip_radius: 3.75e-3, part_radius: 123.88e-3 / 2.0 };

#[test]
fn runout_at_r_over_r_tip_is_found_and_removed_keeping_its_neighbours() {
    for (seed, start) in [(1u64, 0.0), (2, 2.0), (3, 4.5)] {
        let rev = revolution(seed, 360, 3.0, &TIP, start);
        let p = Profile::new(&rev.angle, &rev.radius).unwrap();
        let (runout, corrected) = remove_runout(&p, &TIP).unwrap();
        // f_tip / f_part = 61.94 / 3.75 = 16.52 UPR (eq. 6.19).
        assert!((runout.expected_upr - 16.517).abs() < 1e-3);
        assert!(runout.peak_agrees && (runout.peak_upr - runout.expected_upr).abs() <= 0.1, "{runout:?}");
        assert_eq!(runout.excluded_upr, vec![16, 17]);
        assert!((runout.amplitude - 3e-6).abs() < 0.01e-6, "{runout:?}");
        // Every part harmonic, the 18 UPR beside the runout included, comes back to within
        // 5 nm (the noise is +-10 nm on 360 points).
        let s = spectrum(&p.with_radii(corrected)).unwrap();
        for (&(k, a), &ph) in RONDCOM.iter().zip(&rev.phases) {
            let h = s.harmonic(k);
            assert!((h.amplitude - a * 1e-6).abs() < 5e-9, "seed {seed}: {k} UPR {:.4} um vs {a}", h.amplitude * 1e6);
            if a > 0.1 {
                let dphi = (h.phase - ph + PI).rem_euclid(2.0 * PI) - PI;
                assert!(dphi.abs() < 0.05, "seed {seed}: {k} UPR phase off by {dphi}");
            }
        }
        // Without the removal the runout swamps 16 and 17 UPR, and leaks into 18.
        let raw = spectrum(&p).unwrap();
        assert!(raw.harmonic(16).amplitude > 1e-6 && raw.harmonic(17).amplitude > 1e-6);
    }
}

#[test]
fn jittered_sampling_removes_the_runout_too() {
    // Non-uniform sampling takes the least-squares path (kept part harmonics fitted jointly).
    let rev = revolution_jittered(7, 360, 2.0, &TIP, 1.0, 0.3);
    let p = Profile::new(&rev.angle, &rev.radius).unwrap();
    assert!(matches!(p.sampling(), ringcenter_core::roundness::Sampling::NonUniform { .. }));
    let (runout, corrected) = remove_runout(&p, &TIP).unwrap();
    assert!(runout.peak_agrees && (runout.amplitude - 2e-6).abs() < 0.01e-6, "{runout:?}");
    let s = spectrum(&p.with_radii(corrected)).unwrap();
    for (&(k, a), _) in RONDCOM.iter().zip(&rev.phases) {
        assert!((s.harmonic(k).amplitude - a * 1e-6).abs() < 5e-9, "{k} UPR {:e}", s.harmonic(k).amplitude);
    }
}

#[test]
fn analyse_returns_every_reference_and_the_strongest_harmonics() {
    let rev = revolution(11, 360, 3.0, &TIP, 0.5);
    let options = Options { filter: Some(Filter::low_pass(FilterKind::Gaussian, 150.0).unwrap()), roller: Some(TIP), harmonics: 5 };
    let a = analyse(&rev.angle, &rev.radius, &options).unwrap();
    assert_eq!((a.points, a.nyquist_upr, a.analysis_upr), (360, 180, 180));
    let uprs: Vec<usize> = a.harmonics.iter().map(|h| h.upr).collect();
    // 43 UPR through a 150 UPR Gaussian keeps 2^-(43/150)^2 = 94.5%: 0.222 um, still first.
    assert_eq!(&uprs[..3], &[43, 3, 2], "{:?}", a.harmonics);
    assert!(a.mzc.parameters.ront <= a.lsc.parameters.ront);
    for e in [&a.lsc, &a.mzc, &a.mcc, &a.mic] {
        assert!(e.parameters.ront > 0.5e-6 && e.parameters.ront < 2.5e-6, "{e:?}");
        assert!((e.circle.centre[0] - 2e-6 * 0.3f64.cos()).abs() < 0.2e-6, "{e:?}");
    }
    // MMC: the largest radius about the axis after the runout is taken out, before the filter.
    assert!(a.mmc_radius > TIP.part_radius + 2e-6 && a.mmc_radius < TIP.part_radius + 3.5e-6, "{}", a.mmc_radius);
    let r = a.runout.as_ref().unwrap();
    assert!(r.peak_agrees && (r.amplitude - 3e-6).abs() < 0.01e-6);
}

#[test]
fn bad_input_is_refused_naming_the_sample() {
    let o = Options::default();
    let a: Vec<f64> = (0..7).map(|i| i as f64).collect();
    assert!(matches!(analyse(&a, &[0.05; 7], &o), Err(RoundnessError::TooFewPoints { got: 7, .. })));
    let mut a: Vec<f64> = (0..36).map(|i| 2.0 * PI * i as f64 / 36.0).collect();
    let mut r = vec![0.05; 36];
    r[9] = f64::INFINITY;
    assert!(matches!(analyse(&a, &r, &o), Err(RoundnessError::NonFinite { index: 9, .. })));
    r[9] = 0.05;
    a[20] = a[3];
    assert!(matches!(analyse(&a, &r, &o), Err(RoundnessError::DuplicateAngle { index: 20, first: 3, .. })));
    let half: Vec<f64> = (0..36).map(|i| PI * i as f64 / 36.0).collect();
    assert!(matches!(analyse(&half, &r, &o), Err(RoundnessError::NotARevolution { .. })));
    let bad_tip = Options { roller: Some(RollerTip { tip_radius: 0.0, part_radius: 0.05 }), ..o };
    let even: Vec<f64> = (0..36).map(|i| 2.0 * PI * i as f64 / 36.0).collect();
    assert!(matches!(analyse(&even, &r, &bad_tip), Err(RoundnessError::BadOption { .. })));
}
