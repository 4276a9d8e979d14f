//! Angular span of streaming table angles, and the probe line's geometry (the frame
//! convention: a line offset sideways by e touches the part at table-frame
//! (r cos theta - e sin theta, r sin theta + e cos theta)).

use std::f64::consts::PI;

/// The probe's line of action: world +x, offset sideways by `offset` (world y), m.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct ProbeLine {
    pub offset: f64,
}

impl ProbeLine {
    /// The contact point in the table frame for table angle `theta` and reading `r`.
    #[inline]
    pub fn contact(&self, theta: f64, r: f64) -> [f64; 2] {
        let (s, c) = theta.sin_cos();
        [r * c - self.offset * s, r * s + self.offset * c]
    }

    /// The contact point in polar form about the spindle axis: (angle, distance). With e = 0
    /// this is (theta, r); otherwise the limacon fits use it so they see the same part.
    #[inline]
    pub fn polar(&self, theta: f64, r: f64) -> (f64, f64) {
        if self.offset == 0.0 {
            (theta, r)
        } else {
            (theta + self.offset.atan2(r), r.hypot(self.offset))
        }
    }
}

/// Span of angles pushed in order: consecutive steps are unwrapped into (-pi, pi], so the
/// span grows past 2 pi as revolutions accumulate (either turning direction).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct SpanTracker {
    last: f64,
    unwrapped: f64,
    lo: f64,
    hi: f64,
    started: bool,
}

impl SpanTracker {
    #[inline]
    pub fn push(&mut self, theta: f64) {
        if !self.started {
            *self = SpanTracker { last: theta, unwrapped: 0.0, lo: 0.0, hi: 0.0, started: true };
            return;
        }
        let mut step = (theta - self.last) % (2.0 * PI);
        if step > PI {
            step -= 2.0 * PI;
        } else if step <= -PI {
            step += 2.0 * PI;
        }
        self.last = theta;
        self.unwrapped += step;
        self.lo = self.lo.min(self.unwrapped);
        self.hi = self.hi.max(self.unwrapped);
    }

    pub fn span(&self) -> f64 {
        self.hi - self.lo
    }
}
