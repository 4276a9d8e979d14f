//! One revolution of (angle, radius) samples, checked and sorted: the input of every roundness
//! method (SEED-NOTES section 6; thesis ch. 6 "Roundness Estimation").
//!
//! Angles are table angles (rad, counter-clockwise, the frame convention of DESIGN.md); the
//! profile point of sample i is r_i (cos theta_i, sin theta_i) in the table frame. Samples may
//! come in any order; the first one given is taken as the start of the acquisition, which the
//! roller-tip runout (a signal that does not repeat each revolution) needs.

use super::error::RoundnessError;
use super::spectrum::{analysis_upr, TrigLeastSquares};
use std::f64::consts::PI;
use std::sync::{Arc, OnceLock};

/// Fewest samples a roundness evaluation accepts (the bad-input rule; with fewer, the
/// minimum zone's four alternating contacts hardly constrain anything).
pub const MIN_POINTS: usize = 8;

/// Largest angular gap, rad, for the samples to count as one full revolution. A gap of an
/// eighth of a turn still leaves the reference circles and the low harmonics well posed (eight
/// even samples are exactly at the limit); larger gaps make the profile an arc, for which the
/// minimum circumscribed and maximum inscribed circles are not defined by the profile.
pub const MAX_GAP: f64 = PI / 4.0;

/// Relative spacing tolerance within which sorted angles count as uniform, so that the FFT
/// (which assumes exact spacing) stands for the least-squares harmonic fit: 1e-4 of the step
/// moves a harmonic's phase by at most 1e-4 pi at the Nyquist limit.
const UNIFORM_TOLERANCE: f64 = 1e-4;

/// How the samples are spread over the revolution.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Sampling {
    /// theta_i = start + 2 pi i / n after sorting (within 1e-4 of the step).
    Uniform { start: f64 },
    /// Anything else; `max_gap` is the largest angle between neighbours, rad.
    NonUniform { max_gap: f64 },
}

/// A checked revolution: angles in [0, 2 pi) sorted ascending, radii (m) beside them.
#[derive(Debug, Clone)]
pub struct Profile {
    angle: Vec<f64>,
    radius: Vec<f64>,
    input_index: Vec<usize>,
    start_angle: f64,
    sampling: Sampling,
    /// The least-squares harmonic fit at these angles (non-uniform sampling), factorised on first
    /// use and shared with every profile made from this one by [`Profile::with_radii`]: runout
    /// removal, filtering and the spectrum of one revolution factorise it once.
    basis: Arc<OnceLock<Result<TrigLeastSquares, RoundnessError>>>,
}

impl PartialEq for Profile {
    /// The samples; the cached factorisation follows from them.
    fn eq(&self, o: &Profile) -> bool {
        (&self.angle, &self.radius, &self.input_index, self.start_angle, self.sampling) == (&o.angle, &o.radius, &o.input_index, o.start_angle, o.sampling)
    }
}

impl Profile {
    /// Checks and sorts one revolution: at least [`MIN_POINTS`] samples, finite angles and
    /// positive finite radii, no angle repeated (modulo 2 pi), no gap over [`MAX_GAP`].
    pub fn new(angle: &[f64], radius: &[f64]) -> Result<Profile, RoundnessError> {
        let n = angle.len().min(radius.len());
        if angle.len() != radius.len() {
            return Err(RoundnessError::BadOption { what: "number of radii", value: radius.len() as f64, why: "must equal the number of angles" });
        }
        if n < MIN_POINTS {
            return Err(RoundnessError::TooFewPoints { got: n, need: MIN_POINTS });
        }
        for i in 0..n {
            if !angle[i].is_finite() {
                return Err(RoundnessError::NonFinite { index: i, what: "angle", value: angle[i] });
            }
            if !radius[i].is_finite() {
                return Err(RoundnessError::NonFinite { index: i, what: "radius", value: radius[i] });
            }
            if radius[i] <= 0.0 {
                return Err(RoundnessError::NonPositiveRadius { index: i, value: radius[i] });
            }
        }
        let wrapped: Vec<f64> = angle.iter().map(|&a| wrap(a)).collect();
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| wrapped[a].total_cmp(&wrapped[b]).then(a.cmp(&b)));
        // Equal within a few ulps of 2 pi counts as the same angle: 0 and 360 deg are one point.
        let same = 8.0 * f64::EPSILON * 2.0 * PI;
        for k in 0..n {
            let (i, j) = (order[k], order[(k + 1) % n]);
            let mut gap = wrapped[j] - wrapped[i];
            if k + 1 == n {
                gap += 2.0 * PI;
            }
            if gap <= same {
                let (first, index) = (i.min(j), i.max(j));
                return Err(RoundnessError::DuplicateAngle { index, first, angle_deg: angle[index].to_degrees() });
            }
            if gap > MAX_GAP {
                return Err(RoundnessError::NotARevolution {
                    index: i,
                    from_deg: wrapped[i].to_degrees(),
                    to_deg: wrapped[j].to_degrees(),
                    gap_deg: gap.to_degrees(),
                    max_gap_deg: MAX_GAP.to_degrees(),
                });
            }
        }
        let sorted_angle: Vec<f64> = order.iter().map(|&i| wrapped[i]).collect();
        let sorted_radius: Vec<f64> = order.iter().map(|&i| radius[i]).collect();
        let sampling = classify(&sorted_angle);
        Ok(Profile { angle: sorted_angle, radius: sorted_radius, input_index: order, start_angle: wrapped[0], sampling, basis: Arc::default() })
    }

    /// Same as [`Profile::new`] with angles in degrees and radii in millimetres (the CSV edge).
    pub fn from_deg_mm(angle_deg: &[f64], radius_mm: &[f64]) -> Result<Profile, RoundnessError> {
        let a: Vec<f64> = angle_deg.iter().map(|d| d.to_radians()).collect();
        let r: Vec<f64> = radius_mm.iter().map(|m| m * 1e-3).collect();
        Profile::new(&a, &r)
    }

    /// A copy with new radii in the same (sorted) order, for filtered or corrected profiles.
    pub fn with_radii(&self, radius: Vec<f64>) -> Profile {
        assert_eq!(radius.len(), self.radius.len(), "with_radii keeps the sample count");
        Profile { radius, ..self.clone() }
    }

    pub fn len(&self) -> usize {
        self.angle.len()
    }

    pub fn is_empty(&self) -> bool {
        self.angle.is_empty()
    }

    /// Sorted angles, rad, in [0, 2 pi).
    pub fn angles(&self) -> &[f64] {
        &self.angle
    }

    /// Radii, m, in the order of [`Profile::angles`].
    pub fn radii(&self) -> &[f64] {
        &self.radius
    }

    /// Input index of each sorted sample.
    pub fn input_indices(&self) -> &[usize] {
        &self.input_index
    }

    /// Angle of the first sample given (the start of the acquisition), rad in [0, 2 pi).
    pub fn start_angle(&self) -> f64 {
        self.start_angle
    }

    pub fn sampling(&self) -> Sampling {
        self.sampling
    }

    /// The least-squares fit of harmonics 0..=[`analysis_upr`] at these angles, built once.
    pub(crate) fn harmonic_basis(&self) -> Result<&TrigLeastSquares, RoundnessError> {
        let build = || TrigLeastSquares::new(&self.angle, &(0..=analysis_upr(self)).collect::<Vec<_>>());
        self.basis.get_or_init(build).as_ref().map_err(Clone::clone)
    }

    /// Highest harmonic, UPR, that the sampling resolves: n / 2 for uniform sampling (the
    /// Nyquist limit; at n / 2 only the cosine part is seen), and for non-uniform sampling the
    /// largest K with K < pi / max_gap and 2 K + 1 <= n (the maximal-gap condition under which a
    /// trigonometric polynomial of degree K is determined by its samples, Groechenig 1992).
    pub fn nyquist_upr(&self) -> usize {
        let n = self.len();
        match self.sampling {
            Sampling::Uniform { .. } => n / 2,
            Sampling::NonUniform { max_gap } => {
                let by_gap = (PI / max_gap).ceil() as usize - 1;
                by_gap.min((n - 1) / 2)
            }
        }
    }

    /// Profile points r_i (cos theta_i, sin theta_i) in the table frame, m.
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.angle.iter().zip(&self.radius).map(|(&a, &r)| [r * a.cos(), r * a.sin()]).collect()
    }
}

/// Angle wrapped into [0, 2 pi).
pub(crate) fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w >= 2.0 * PI {
        0.0
    } else {
        w
    }
}

fn classify(sorted: &[f64]) -> Sampling {
    let n = sorted.len();
    let step = 2.0 * PI / n as f64;
    let start = sorted[0];
    let uniform = sorted.iter().enumerate().all(|(i, &a)| (a - start - step * i as f64).abs() <= UNIFORM_TOLERANCE * step);
    if uniform {
        return Sampling::Uniform { start };
    }
    let mut max_gap = sorted[0] + 2.0 * PI - sorted[n - 1];
    for w in sorted.windows(2) {
        max_gap = max_gap.max(w[1] - w[0]);
    }
    Sampling::NonUniform { max_gap }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn even(n: usize) -> (Vec<f64>, Vec<f64>) {
        ((0..n).map(|i| 2.0 * PI * i as f64 / n as f64).collect(), vec![0.05; n])
    }

    #[test]
    fn sorts_any_order_and_keeps_the_first_as_start() {
        let (mut a, r) = even(12);
        a.reverse();
        let p = Profile::new(&a, &r).unwrap();
        assert!(p.angles().windows(2).all(|w| w[0] < w[1]));
        assert_eq!(p.input_indices()[0], 11);
        assert!((p.start_angle() - a[0]).abs() < 1e-15);
        assert!(matches!(p.sampling(), Sampling::Uniform { .. }));
        assert_eq!(p.nyquist_upr(), 6);
    }

    #[test]
    fn refuses_bad_input_naming_the_sample() {
        let (mut a, mut r) = even(12);
        assert_eq!(Profile::new(&a[..7], &r[..7]).unwrap_err(), RoundnessError::TooFewPoints { got: 7, need: 8 });
        r[3] = f64::NAN;
        assert_eq!(Profile::new(&a, &r).unwrap_err().sample_index(), Some(3));
        r[3] = 0.05;
        a[5] = a[2] + 2.0 * PI;
        let e = Profile::new(&a, &r).unwrap_err();
        assert!(matches!(e, RoundnessError::DuplicateAngle { index: 5, first: 2, .. }), "{e}");
        let (a, r) = even(12);
        let arc: Vec<f64> = a.iter().map(|x| x * 0.8).collect();
        let e = Profile::new(&arc, &r).unwrap_err();
        assert!(matches!(e, RoundnessError::NotARevolution { index: 11, .. }), "{e}");
    }

    #[test]
    fn jittered_sampling_is_non_uniform_with_a_gap_limited_nyquist() {
        let (mut a, r) = even(360);
        for (i, x) in a.iter_mut().enumerate() {
            *x += 0.3 * (2.0 * PI / 360.0) * ((i * 7919 % 13) as f64 / 13.0 - 0.5);
        }
        let p = Profile::new(&a, &r).unwrap();
        let Sampling::NonUniform { max_gap } = p.sampling() else { panic!("jitter is not uniform") };
        assert!(max_gap > 2.0 * PI / 360.0);
        assert!(p.nyquist_upr() < 180 && p.nyquist_upr() as f64 * max_gap < PI);
    }
}
