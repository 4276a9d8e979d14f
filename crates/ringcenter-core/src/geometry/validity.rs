//! Confidence-based validity of a model (thesis eq. 4.49-4.52, partly reconstructed in
//! SEED-NOTES section 3): a model may drive a push once the confidence band of its centre is
//! small against the distance to push and enough of a revolution is in.
//!
//! Two bands, both reported so the cycle can choose:
//! - [`Band::Sem`], the thesis as reconstructed: MSE = SSE / (m - 2), SEM = sqrt(MSE / m),
//!   band = z_J SEM. It is the uncertainty of a mean, not of the offset: it ignores how
//!   badly a short arc separates the offset from the radius, so it validates early arcs whose
//!   centre is far less certain than the band says.
//! - [`Band::Covariance`]: band = z_J sigma_d with sigma_d the estimator's own standard
//!   uncertainty of the offset (from its covariance of the centre): the honest band.
//!
//! Valid when the angle covered ([`Estimate::covered`]) >= min_span and band <= max(epsilon d, floor); once a full revolution is
//! in (counting each point's share of the spacing, [`Estimate::covered`]), the model is taken
//! whatever the band (the thesis's fall-back).

use super::stats::two_sided_z;
use super::{ConfigError, Estimate};
use std::f64::consts::PI;

/// Which uncertainty the band is built from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Band {
    Sem,
    Covariance,
}

/// The validity rule's settings (thesis defaults: J = 99.9%, epsilon = 0.03, 2 um, 30 deg).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Validity {
    /// Two-sided confidence J in (0, 1).
    pub confidence: f64,
    /// Relative threshold epsilon: the band may be this fraction of the offset.
    pub epsilon: f64,
    /// Floor of the threshold, m.
    pub floor: f64,
    /// Minimum span of data, rad.
    pub min_span: f64,
    /// Span at which the model is taken whatever its band, rad.
    pub full_revolution: f64,
    pub band: Band,
}

impl Default for Validity {
    fn default() -> Self {
        Validity { confidence: 0.999, epsilon: 0.03, floor: 2e-6, min_span: 30f64.to_radians(), full_revolution: 2.0 * PI, band: Band::Sem }
    }
}

/// Why a model is or is not valid.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Reason {
    /// The band is within the threshold and the span is long enough.
    BandWithinThreshold,
    /// A full revolution is in; the band never got there.
    FullRevolution,
    /// Not enough angle covered yet.
    ShortSpan,
    /// The band is wider than the threshold.
    BandTooWide,
}

/// The decision on one estimate, with what it rested on.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Decision {
    pub valid: bool,
    pub reason: Reason,
    pub band_kind: Band,
    /// Confidence J and its two-sided normal quantile z_J.
    pub confidence: f64,
    pub z: f64,
    /// Half-width of the confidence band, m (infinite while it cannot be estimated).
    pub band: f64,
    /// max(epsilon d, floor), m.
    pub threshold: f64,
    pub span: f64,
}

impl Validity {
    pub fn check(&self) -> Result<(), ConfigError> {
        let bad = |key, value: f64, expected| Err(ConfigError::OutOfRange { key, value, expected });
        if !(self.confidence > 0.0 && self.confidence < 1.0) {
            return bad("confidence", self.confidence, "0 < J < 1");
        }
        if !(self.epsilon.is_finite() && self.epsilon >= 0.0) {
            return bad("epsilon", self.epsilon, ">= 0");
        }
        if !(self.floor.is_finite() && self.floor >= 0.0) {
            return bad("floor", self.floor, ">= 0, m");
        }
        if !(self.min_span.is_finite() && self.min_span >= 0.0) {
            return bad("min_span", self.min_span, ">= 0, rad");
        }
        if !(self.full_revolution.is_finite() && self.full_revolution > 0.0) {
            return bad("full_revolution", self.full_revolution, "> 0, rad");
        }
        Ok(())
    }

    /// The band of `e` by this rule's kind.
    pub fn band_of(&self, e: &Estimate) -> f64 {
        let z = two_sided_z(self.confidence);
        match self.band {
            Band::Sem => {
                let m = e.points as f64;
                if m > 2.0 {
                    // SEM = sqrt(MSE / m) with MSE = SSE / (m - 2) and SSE = m rms^2.
                    z * e.residual_rms / (m - 2.0).sqrt()
                } else {
                    f64::INFINITY
                }
            }
            Band::Covariance => z * e.offset_std,
        }
    }

    pub fn decide(&self, e: &Estimate) -> Decision {
        let z = two_sided_z(self.confidence);
        let band = self.band_of(e);
        let threshold = (self.epsilon * e.offset).max(self.floor);
        let (valid, reason) = if e.covered() + 1e-9 < self.min_span {
            (false, Reason::ShortSpan)
        } else if band <= threshold {
            (true, Reason::BandWithinThreshold)
        } else if e.covered() + 1e-9 >= self.full_revolution {
            (true, Reason::FullRevolution)
        } else {
            (false, Reason::BandTooWide)
        };
        Decision { valid, reason, band_kind: self.band, confidence: self.confidence, z, band, threshold, span: e.span }
    }

    /// Both decisions, the thesis's SEM band first, then the covariance band.
    pub fn both(&self, e: &Estimate) -> (Decision, Decision) {
        (Validity { band: Band::Sem, ..*self }.decide(e), Validity { band: Band::Covariance, ..*self }.decide(e))
    }
}
