//! Digital filters for command shaping (thesis ch. 5, "Stiction resonance and control";
//! SEED-NOTES sections 4 and 9): a Butterworth bandstop designed like `scipy.signal.butter`
//! (pre-warped bilinear transform), run as second-order sections, and the shaping of a push's
//! velocity profile through it.
//!
//! Design happens once per part (allocation-free but not per-sample); `Sos::process` is the
//! per-sample path and touches only fixed-size state.

mod butterworth;
mod shaping;
mod sos;

pub use butterworth::{band_around, bandstop, BandstopSpec, MAX_ORDER};
pub use shaping::{grid_push_profile, shape_push, GridPush, ShapedPush, ShapedPushSummary};
pub use sos::{Biquad, Sos};

/// Why a filter could not be designed or a profile not shaped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FilterError {
    #[error("filter order {0} is outside 1..={max}", max = MAX_ORDER)]
    Order(usize),
    #[error("{name} = {value} is not a finite number")]
    NotFinite { name: &'static str, value: f64 },
    #[error("band edges {low_hz} Hz .. {high_hz} Hz must satisfy 0 < low < high < fs/2 = {nyquist_hz} Hz")]
    Band { low_hz: f64, high_hz: f64, nyquist_hz: f64 },
    #[error("{name} = {value} must be positive")]
    NotPositive { name: &'static str, value: f64 },
    #[error("filter designed for a {filter_period_s} s sample period cannot shape a profile sampled every {period_s} s")]
    PeriodMismatch { filter_period_s: f64, period_s: f64 },
    #[error("output buffer holds {capacity} samples; the shaped profile needs {needed}")]
    BufferTooShort { capacity: usize, needed: usize },
}

pub(crate) fn finite(name: &'static str, value: f64) -> Result<f64, FilterError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FilterError::NotFinite { name, value })
    }
}

pub(crate) fn positive(name: &'static str, value: f64) -> Result<f64, FilterError> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(FilterError::NotPositive { name, value })
    }
}
