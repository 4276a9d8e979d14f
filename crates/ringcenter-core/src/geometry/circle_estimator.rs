//! The circle fits as streaming estimators: each point (theta, r) becomes its contact point
//! in the table frame through [`crate::geometry::ProbeLine::contact`], where the points lie
//! exactly on the part's circle whatever the offset (SEED-NOTES section 3, note after
//! Table 4.1). The algebraic fits update their moments in O(1) per point; the geometric fit
//! and the robust option also keep the points in a buffer allocated at build.

use super::circle::{self, recursive::CircleMoments, Algebraic, Circle, FitError, GeometricOptions, Moments};
use super::span::SpanTracker;
use super::{check_sample, polar_with_uncertainty, Estimate, Estimator, EstimatorConfig, Method, NotReady, SampleError};

#[derive(Debug, Clone)]
pub struct CircleEstimator {
    method: Method,
    moments: CircleMoments,
    points: Vec<[f64; 2]>,
    buffered: bool,
    n: usize,
    span: SpanTracker,
    config: EstimatorConfig,
}

fn not_ready(e: FitError) -> NotReady {
    match e {
        FitError::TooFewPoints { got, need } => NotReady::TooFewPoints { got, need },
        other => NotReady::Degenerate { reason: other.to_string() },
    }
}

fn algebraic(method: Method) -> Algebraic {
    match method {
        Method::Kasa => Algebraic::Kasa,
        Method::Pratt => Algebraic::Pratt,
        Method::Hyper => Algebraic::Hyper,
        _ => Algebraic::Taubin,
    }
}

impl CircleEstimator {
    /// `method` must be a circle fit ([`Method::is_circle_fit`]); others fall back to Taubin.
    pub fn new(method: Method, config: &EstimatorConfig) -> CircleEstimator {
        let buffered = method == Method::Geometric || config.robust.is_some();
        CircleEstimator {
            method,
            moments: CircleMoments::new(),
            points: Vec::with_capacity(if buffered { config.capacity } else { 0 }),
            buffered,
            n: 0,
            span: SpanTracker::default(),
            config: config.clone(),
        }
    }

    /// Adds a contact point already in the table frame (for `x_mm,y_mm` data).
    /// Its span is of the points' polar angle about the origin.
    pub fn push_point(&mut self, p: [f64; 2]) -> Result<(), SampleError> {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(SampleError::NonFinite { index: self.n, theta: p[1].atan2(p[0]), r: p[0].hypot(p[1]) });
        }
        self.push_contact(p, p[1].atan2(p[0]))
    }

    #[inline]
    fn push_contact(&mut self, p: [f64; 2], theta: f64) -> Result<(), SampleError> {
        if self.buffered {
            if self.points.len() == self.config.capacity {
                return Err(SampleError::BufferFull { index: self.n, capacity: self.config.capacity });
            }
            self.points.push(p);
        }
        self.moments.push(p);
        self.span.push(theta);
        self.n += 1;
        Ok(())
    }

    /// The fitted circle of all points so far, with the moments its uncertainty comes from.
    pub fn circle(&self) -> Result<(Circle, Moments, f64), FitError> {
        let robust = self.config.robust.as_ref();
        let alg = algebraic(self.method);
        match (self.method, robust) {
            (Method::Geometric, None) => {
                let start = self.moments.fit(Algebraic::Taubin)?;
                let c = circle::geometric_from(&self.points, &start)?;
                Ok((c, self.moments.moments()?, self.n as f64))
            }
            (Method::Geometric, Some(rb)) => {
                let start = self.moments.fit(Algebraic::Taubin)?;
                let (c, w) = rb.irls(
                    self.points.len(),
                    |w| circle::geometric_weighted(&self.points, w, &start, GeometricOptions::default()),
                    |c, i| (self.points[i][0] - c.cx).hypot(self.points[i][1] - c.cy) - c.r,
                )?;
                Ok((c, Moments::of_weighted(&self.points, Some(&w))?, w.iter().sum()))
            }
            (_, None) => Ok((self.moments.fit(alg)?, self.moments.moments()?, self.n as f64)),
            (_, Some(rb)) => {
                let pts = &self.points;
                let (c, w) = rb.irls(
                    pts.len(),
                    |w| {
                        let mut c = alg.fit_moments(&Moments::of_weighted(pts, w)?)?;
                        let (mut se, mut sw) = (0.0, 0.0);
                        for (i, p) in pts.iter().enumerate() {
                            let wi = w.map_or(1.0, |w| w[i]);
                            se += wi * ((p[0] - c.cx).hypot(p[1] - c.cy) - c.r).powi(2);
                            sw += wi;
                        }
                        c.rms = (se / sw).sqrt();
                        Ok::<Circle, FitError>(c)
                    },
                    |c, i| (pts[i][0] - c.cx).hypot(pts[i][1] - c.cy) - c.r,
                )?;
                Ok((c, Moments::of_weighted(pts, Some(&w))?, w.iter().sum()))
            }
        }
    }
}

impl Estimator for CircleEstimator {
    #[inline]
    fn push(&mut self, theta: f64, r: f64) -> Result<(), SampleError> {
        check_sample(self.n, theta, r)?;
        self.push_contact(self.config.probe_line.contact(theta, r), theta)
    }

    fn estimate(&self) -> Result<Estimate, NotReady> {
        if self.n < 3 {
            return Err(NotReady::TooFewPoints { got: self.n, need: 3 });
        }
        let (c, m, n_eff) = self.circle().map_err(not_ready)?;
        let cov = m.centre_covariance(&c, n_eff);
        let (d, phi, d_std, phi_std) = polar_with_uncertainty(c.cx, c.cy, cov);
        Ok(Estimate {
            offset: d,
            direction: phi,
            radius: c.r,
            offset_std: d_std,
            direction_std: phi_std,
            residual_rms: c.rms,
            points: self.n,
            span: self.span.span(),
        })
    }

    fn reset(&mut self) {
        self.moments.reset();
        self.points.clear();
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
        self.method
    }
}
