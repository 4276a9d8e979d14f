//! Part geometry estimation (SEED-NOTES section 3, thesis chapter 4): where the part's centre
//! is, how sure we are, and how soon.
//!
//! Every estimator takes points (table angle theta, radius r along the probe line) one at a
//! time through [`Estimator`] and answers with an [`Estimate`] in the table frame: offset d,
//! direction phi, radius R, their standard uncertainties, the residual RMS, the number of
//! points and the angular span covered. [`Method`] names them for the command line
//! (`--estimator rls`) and builds any of them from an [`EstimatorConfig`].
//!
//! - [`limacon`]: batch least squares on [1, cos, sin] (LSQ); [`prls`] refits it at every point.
//! - [`rls`]: recursive least squares (square-root update, optional forgetting).
//! - [`kalman`]: the thesis's scalar Kalman smoother with the (max - min)/2 offset.
//! - [`circle`]: algebraic and geometric circle fits of the contact points;
//!   [`circle_estimator`] streams them.
//! - [`correction`]: the limacon radius correction and its numerical error map.
//! - [`validity`]: confidence-based validity, the thesis's SEM band and the covariance band.
//! - [`robust`]: iteratively reweighted fits against dust spikes (off by default).

pub mod circle;
pub mod circle_estimator;
pub mod correction;
pub mod decidable;
pub mod kalman;
pub mod known_radius;
pub mod limacon;
mod linalg;
pub mod prls;
pub mod rls;
pub mod robust;
pub mod roller;
mod span;
pub mod stats;
pub mod validity;

pub use span::ProbeLine;

use std::f64::consts::PI;
use std::fmt;
use std::str::FromStr;
use thiserror::Error;

/// One model of the part in the table frame, SI units (m, rad).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Estimate {
    /// Offset d of the part's centre from the spindle axis, m.
    pub offset: f64,
    /// Direction phi = atan2(cy, cx) of the centre in the table frame, rad, in (-pi, pi].
    pub direction: f64,
    /// Part radius R, m (limacon fits: corrected for the limacon's bias when configured).
    pub radius: f64,
    /// Standard uncertainty of d, m (infinite while the residuals leave no degree of freedom).
    pub offset_std: f64,
    /// Standard uncertainty of phi, rad, at most pi.
    pub direction_std: f64,
    /// RMS of the residuals sqrt(SSE / m), m.
    pub residual_rms: f64,
    /// Number of points m behind the estimate.
    pub points: usize,
    /// Angular span of table angle covered, rad (at least 2 pi once a revolution is in).
    pub span: f64,
}

impl Estimate {
    pub fn cx(&self) -> f64 {
        self.offset * self.direction.cos()
    }
    pub fn cy(&self) -> f64 {
        self.offset * self.direction.sin()
    }

    /// Angle the points stand for, each counting its share of the spacing: span m / (m - 1).
    /// 360 points one degree apart cover a full revolution though they span 359 degrees.
    pub fn covered(&self) -> f64 {
        covered(self.span, self.points)
    }
}

pub(crate) fn covered(span: f64, points: usize) -> f64 {
    if points > 1 {
        span * points as f64 / (points - 1) as f64
    } else {
        0.0
    }
}

/// Why an estimator cannot answer yet.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum NotReady {
    #[error("{got} points in, at least {need} needed")]
    TooFewPoints { got: usize, need: usize },
    #[error("the data span {span_deg:.1} deg, at least {need_deg:.1} deg needed")]
    ShortSpan { span_deg: f64, need_deg: f64 },
    #[error("the points do not determine the model ({reason})")]
    Degenerate { reason: String },
}

/// A point an estimator refused.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SampleError {
    #[error("sample {index}: non-finite point (theta {theta}, r {r})")]
    NonFinite { index: usize, theta: f64, r: f64 },
    #[error("sample {index}: the point buffer is full ({capacity} points); reset the estimator or build it with a larger capacity")]
    BufferFull { index: usize, capacity: usize },
}

/// The streaming interface the centering cycle drives from its modelling task.
pub trait Estimator {
    /// Adds one point: table angle `theta` (rad) and radius `r` (m) along the probe line.
    fn push(&mut self, theta: f64, r: f64) -> Result<(), SampleError>;
    /// The model of all points so far.
    fn estimate(&self) -> Result<Estimate, NotReady>;
    /// Forgets every point.
    fn reset(&mut self);
    /// Points pushed since the last reset.
    fn len(&self) -> usize;
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Angular span covered so far, rad.
    fn span(&self) -> f64;
    fn method(&self) -> Method;
}

/// The estimators by name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Method {
    Lsq,
    Kalman,
    Rls,
    Prls,
    Kasa,
    Pratt,
    Taubin,
    Hyper,
    Geometric,
}

impl Method {
    pub const ALL: [Method; 9] =
        [Method::Lsq, Method::Kalman, Method::Rls, Method::Prls, Method::Kasa, Method::Pratt, Method::Taubin, Method::Hyper, Method::Geometric];

    pub fn name(self) -> &'static str {
        match self {
            Method::Lsq => "lsq",
            Method::Kalman => "kalman",
            Method::Rls => "rls",
            Method::Prls => "prls",
            Method::Kasa => "kasa",
            Method::Pratt => "pratt",
            Method::Taubin => "taubin",
            Method::Hyper => "hyper",
            Method::Geometric => "geometric",
        }
    }

    /// Circle fits work on contact points (x, y); the others on the limacon r(theta).
    pub fn is_circle_fit(self) -> bool {
        matches!(self, Method::Kasa | Method::Pratt | Method::Taubin | Method::Hyper | Method::Geometric)
    }

    /// Builds the estimator with its buffers allocated up front.
    pub fn build(self, config: &EstimatorConfig) -> Result<AnyEstimator, ConfigError> {
        config.check(self)?;
        Ok(match self {
            Method::Lsq => AnyEstimator::Lsq(limacon::LsqEstimator::new(config)),
            Method::Prls => AnyEstimator::Prls(prls::PrlsEstimator::new(config)),
            Method::Rls => AnyEstimator::Rls(rls::RlsEstimator::new(config)),
            Method::Kalman => AnyEstimator::Kalman(kalman::KalmanEstimator::new(config)),
            _ => AnyEstimator::Circle(circle_estimator::CircleEstimator::new(self, config)),
        })
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not an estimator.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("unknown estimator {0:?}; expected one of lsq, kalman, rls, prls, kasa, pratt, taubin, hyper, geometric")]
pub struct UnknownMethod(pub String);

impl FromStr for Method {
    type Err = UnknownMethod;
    fn from_str(s: &str) -> Result<Method, UnknownMethod> {
        Method::ALL.into_iter().find(|m| m.name() == s).ok_or_else(|| UnknownMethod(s.to_string()))
    }
}

/// Settings shared by the estimators; each reads the ones that concern it.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EstimatorConfig {
    /// Points a buffered estimator (lsq, prls, geometric, robust fits) holds, allocated at build.
    pub capacity: usize,
    /// The probe line's sideways offset e from the spindle axis (world y), m.
    pub probe_line: ProbeLine,
    /// Limacon fits (lsq, rls, prls): apply R / R_est = 0.2346 (d / R_est)^2 + 1 (eq. 4.22).
    pub correct_radius: bool,
    /// RLS forgetting factor lambda in (0, 1]; 1 keeps every point.
    pub forgetting: f64,
    /// RLS initial P = delta I. 1 / delta is the prior's weight against the data's, about 1/2
    /// per point in each of cos and sin; the default 1e10 is uninformative (the fit of a full
    /// revolution is exact to 1e-11), smaller values shrink early estimates towards the first
    /// reading's circle (see docs/estimation.md).
    pub rls_initial_p: f64,
    /// Kalman process variance Q, m^2 (thesis machine: (0.005 um)^2).
    pub kalman_q: f64,
    /// Kalman measurement variance R, m^2 (thesis machine: (0.03 um)^2).
    pub kalman_r: f64,
    /// Robust reweighting (off by default).
    pub robust: Option<robust::Robust>,
}

impl Default for EstimatorConfig {
    fn default() -> Self {
        EstimatorConfig {
            capacity: 8192,
            probe_line: ProbeLine::default(),
            correct_radius: true,
            forgetting: 1.0,
            rls_initial_p: 1e10,
            kalman_q: (0.005e-6f64).powi(2),
            kalman_r: (0.03e-6f64).powi(2),
            robust: None,
        }
    }
}

/// A setting out of range for the method asked for.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ConfigError {
    #[error("{key} = {value} is out of range ({expected})")]
    OutOfRange { key: &'static str, value: f64, expected: &'static str },
    #[error("robust reweighting is not available for {method}: it applies to lsq, prls, rls and the circle fits")]
    RobustUnsupported { method: Method },
}

impl EstimatorConfig {
    fn check(&self, method: Method) -> Result<(), ConfigError> {
        let range = |key, value: f64, ok: bool, expected| if ok { Ok(()) } else { Err(ConfigError::OutOfRange { key, value, expected }) };
        range("capacity", self.capacity as f64, self.capacity >= 3, ">= 3")?;
        range("probe_line.offset", self.probe_line.offset, self.probe_line.offset.is_finite(), "finite, m")?;
        range("forgetting", self.forgetting, self.forgetting > 0.0 && self.forgetting <= 1.0, "0 < lambda <= 1")?;
        range("rls_initial_p", self.rls_initial_p, self.rls_initial_p.is_finite() && self.rls_initial_p > 0.0, "> 0")?;
        range("kalman_q", self.kalman_q, self.kalman_q.is_finite() && self.kalman_q >= 0.0, ">= 0, m^2")?;
        range("kalman_r", self.kalman_r, self.kalman_r.is_finite() && self.kalman_r > 0.0, "> 0, m^2")?;
        if let Some(r) = &self.robust {
            r.check()?;
            if method == Method::Kalman {
                return Err(ConfigError::RobustUnsupported { method });
            }
        }
        Ok(())
    }
}

/// Any estimator, chosen at run time without a heap-allocated trait object.
#[derive(Debug, Clone)]
pub enum AnyEstimator {
    Lsq(limacon::LsqEstimator),
    Prls(prls::PrlsEstimator),
    Rls(rls::RlsEstimator),
    Kalman(kalman::KalmanEstimator),
    Circle(circle_estimator::CircleEstimator),
}

macro_rules! each {
    ($self:ident, $e:ident => $body:expr) => {
        match $self {
            AnyEstimator::Lsq($e) => $body,
            AnyEstimator::Prls($e) => $body,
            AnyEstimator::Rls($e) => $body,
            AnyEstimator::Kalman($e) => $body,
            AnyEstimator::Circle($e) => $body,
        }
    };
}

impl Estimator for AnyEstimator {
    fn push(&mut self, theta: f64, r: f64) -> Result<(), SampleError> {
        each!(self, e => e.push(theta, r))
    }
    fn estimate(&self) -> Result<Estimate, NotReady> {
        each!(self, e => e.estimate())
    }
    fn reset(&mut self) {
        each!(self, e => e.reset())
    }
    fn len(&self) -> usize {
        each!(self, e => e.len())
    }
    fn span(&self) -> f64 {
        each!(self, e => e.span())
    }
    fn method(&self) -> Method {
        each!(self, e => e.method())
    }
}

/// Offset and direction with their standard uncertainties from the centre (cx, cy) and its
/// 2x2 covariance, by first-order propagation; the direction's uncertainty is capped at pi,
/// where it means "unknown" (a centre on the axis has no direction).
pub(crate) fn polar_with_uncertainty(cx: f64, cy: f64, cov: [[f64; 2]; 2]) -> (f64, f64, f64, f64) {
    let d = cx.hypot(cy);
    let phi = cy.atan2(cx);
    if d == 0.0 {
        let s = (0.5 * (cov[0][0] + cov[1][1])).max(0.0).sqrt();
        return (0.0, 0.0, s, PI);
    }
    let (c, s) = (cx / d, cy / d);
    let var_d = c * c * cov[0][0] + 2.0 * c * s * cov[0][1] + s * s * cov[1][1];
    let var_t = s * s * cov[0][0] - 2.0 * c * s * cov[0][1] + c * c * cov[1][1];
    let d_std = if var_d.is_nan() { f64::INFINITY } else { var_d.max(0.0).sqrt() };
    let phi_std = if var_t.is_nan() { PI } else { (var_t.max(0.0).sqrt() / d).min(PI) };
    (d, phi, d_std, phi_std)
}

pub(crate) fn check_sample(index: usize, theta: f64, r: f64) -> Result<(), SampleError> {
    if theta.is_finite() && r.is_finite() {
        Ok(())
    } else {
        Err(SampleError::NonFinite { index, theta, r })
    }
}
