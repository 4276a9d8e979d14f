//! The thesis's scalar Kalman filter (eq. 4.35-4.39; SEED-NOTES section 3, "Scalar Kalman"):
//! A = 1, H = 1, B = 0, so it smooths r(theta) without a model of it. Its offset is
//! (max - min) / 2 of the smoothed signal over a full revolution (eq. 4.48), its direction the
//! angle of the maximum, its radius (max + min) / 2 (exact for an offset circle: the probe
//! reads R + d and R - d). No running estimate before a revolution is in, as the thesis says.

use super::span::SpanTracker;
use super::{check_sample, Estimate, Estimator, EstimatorConfig, Method, NotReady, SampleError};
use std::f64::consts::PI;

#[derive(Debug, Clone)]
pub struct KalmanEstimator {
    x: f64,
    p: f64,
    q: f64,
    r: f64,
    max: (f64, f64),
    min: f64,
    sum_sq: f64,
    n: usize,
    span: SpanTracker,
    config: EstimatorConfig,
}

impl KalmanEstimator {
    pub fn new(config: &EstimatorConfig) -> KalmanEstimator {
        let mut k = KalmanEstimator {
            x: 0.0,
            p: 0.0,
            q: config.kalman_q,
            r: config.kalman_r,
            max: (0.0, 0.0),
            min: 0.0,
            sum_sq: 0.0,
            n: 0,
            span: SpanTracker::default(),
            config: config.clone(),
        };
        k.reset();
        k
    }

    /// The smoothed radius after the last point.
    pub fn state(&self) -> f64 {
        self.x
    }

    /// One predict-correct step on a bare measurement z; returns the new state.
    #[inline]
    pub fn step(&mut self, z: f64) -> f64 {
        if self.n == 0 {
            self.x = z;
            self.p = self.r;
        } else {
            let p_minus = self.p + self.q;
            let k = p_minus / (p_minus + self.r);
            self.x += k * (z - self.x);
            self.p = (1.0 - k) * p_minus;
        }
        self.n += 1;
        self.x
    }
}

impl Estimator for KalmanEstimator {
    #[inline]
    fn push(&mut self, theta: f64, r: f64) -> Result<(), SampleError> {
        check_sample(self.n, theta, r)?;
        let (angle, rho) = self.config.probe_line.polar(theta, r);
        let first = self.n == 0;
        let x = self.step(rho);
        self.span.push(theta);
        let e = rho - x;
        self.sum_sq += e * e;
        if first || x > self.max.0 {
            self.max = (x, angle);
        }
        if first || x < self.min {
            self.min = x;
        }
        Ok(())
    }

    fn estimate(&self) -> Result<Estimate, NotReady> {
        if self.n < 3 {
            return Err(NotReady::TooFewPoints { got: self.n, need: 3 });
        }
        if super::covered(self.span.span(), self.n) < 2.0 * PI - 1e-9 {
            return Err(NotReady::ShortSpan { span_deg: self.span.span().to_degrees(), need_deg: 360.0 });
        }
        let offset = 0.5 * (self.max.0 - self.min);
        // Each extreme carries the filter's steady variance P; half their difference P / 2.
        let offset_std = (0.5 * self.p).sqrt();
        let direction = self.max.1.sin().atan2(self.max.1.cos());
        Ok(Estimate {
            offset,
            direction,
            radius: 0.5 * (self.max.0 + self.min),
            offset_std,
            direction_std: if offset > 0.0 { (offset_std / offset).min(PI) } else { PI },
            residual_rms: (self.sum_sq / self.n as f64).sqrt(),
            points: self.n,
            span: self.span.span(),
        })
    }

    fn reset(&mut self) {
        self.x = 0.0;
        self.p = self.r;
        self.max = (0.0, 0.0);
        self.min = 0.0;
        self.sum_sq = 0.0;
        self.n = 0;
        self.span = SpanTracker::default();
    }
    fn len(&self) -> usize {
        self.n
    }
    fn span(&self) -> f64 {
        self.span.span()
    }
    fn method(&self) -> Method {
        Method::Kalman
    }
}
