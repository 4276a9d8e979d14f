//! Discrete adaptation of the push (thesis eq. 6.16-6.18, SEED-NOTES section 5): a running
//! offset P, added to the planned push distance, integrates what the last push failed to do.
//!
//!   P_{k+1} = P_k + d_remain + d_stroke,  P_0 = 0 at cycle start.
//!
//! - A miss (successive models differ by less than `miss_fraction` of the last wanted push):
//!   d_remain = probe reading at full closure minus the reading at the end of the stroke, the
//!   gap the pusher still had to close (eq. 6.17). The stroke error is not added then: the
//!   part did not move, and the next plan asks for the whole move again anyway.
//! - Otherwise d_stroke = commanded move minus actual move, the actual move being the distance
//!   between the two model centres, sqrt(r1^2 + r2^2 - 2 r1 r2 cos(theta2 - theta1)) (eq. 6.18).
//! - A large model change with no push (the part moved by something else) re-references the
//!   centre without touching P: the next stroke error is measured from the new centre.
//!
//! `gain` (1 in the thesis) scales each update; `max_abs` bounds |P| so a bad measurement
//! cannot drive the pusher into the part; a clipped update is reported, not hidden.

use super::{finite, non_negative, positive, PlanningError};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AdaptationConfig {
    /// Models closer than this fraction of the last wanted push count as a miss (thesis: 5%).
    pub miss_fraction: f64,
    /// Scale of each update (thesis: 1).
    pub gain: f64,
    /// Bound of |P|, m.
    pub max_abs: f64,
    /// A change of model centre larger than this with no push is an external move, m.
    pub external_move: f64,
    /// Only pushes that commanded at most this move teach P, m (thesis: every push). P is a
    /// constant offset (a mis-calibrated gap, eq. 6.17); the error of a long, fast push grows
    /// with its length and its free slide, and adding it to P would spoil the short pushes
    /// that follow, where a constant error matters.
    pub learn_below: f64,
    /// One update changes P by at most this fraction of the push's commanded move (thesis:
    /// unbounded).
    pub max_step_fraction: f64,
    /// A push that commanded more than this move may take P down only as far as zero, m
    /// (thesis: every push may): its overshoot is its own free slide, which grows with its
    /// speed and says nothing of the short, slow pushes after it, so it can undo a lengthening
    /// (a miss's gap) but not shorten the pushes that follow.
    pub shorten_below: f64,
    /// Weight of the newest long push in the response estimate (0: never learn it).
    pub response_gain: f64,
    /// Bounds of the response, actual over asked move.
    pub response_min: f64,
    pub response_max: f64,
}

impl AdaptationConfig {
    pub const THESIS: AdaptationConfig = AdaptationConfig {
        miss_fraction: 0.05,
        gain: 1.0,
        max_abs: 2e-3,
        external_move: 50e-6,
        learn_below: f64::INFINITY,
        max_step_fraction: f64::INFINITY,
        shorten_below: f64::INFINITY,
        response_gain: 0.0,
        response_min: 0.5,
        response_max: 2.0,
    };
}

/// A model centre in the table frame, polar as the thesis writes it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Centre {
    /// Offset d, m.
    pub offset: f64,
    /// Direction phi, rad.
    pub direction: f64,
}

impl Centre {
    /// Distance between two centres (law of cosines, eq. 6.18).
    pub fn distance_to(&self, other: &Centre) -> f64 {
        let (r1, r2) = (self.offset, other.offset);
        (r1 * r1 + r2 * r2 - 2.0 * r1 * r2 * (other.direction - self.direction).cos()).max(0.0).sqrt()
    }
}

/// What an update did. Tagged `update`, not `event`: the cycle's event stream carries it as its
/// `adaptation` event, whose own tag is `event`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "update", rename_all = "snake_case")]
pub enum AdaptationEvent {
    /// The pusher missed the part; P grew by the remaining gap.
    Missed { remaining_gap: f64, p: f64, clipped: bool },
    /// The part moved; P changed by commanded minus actual move.
    Stroke { commanded: f64, actual: f64, stroke_error: f64, p: f64, clipped: bool, learned: bool },
    /// A long push: the part's response (actual over asked move) was updated, P kept.
    Response { commanded: f64, actual: f64, response: f64, p: f64 },
    /// The model changed with no push: re-referenced, P kept.
    ExternalMove { moved: f64, p: f64 },
    /// Nothing to learn (no push outstanding, or adaptation off).
    None { p: f64 },
}

/// The running offset P and the last push it waits to judge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Adaptation {
    pub config: AdaptationConfig,
    enabled: bool,
    p: f64,
    /// Actual over asked move of long pushes, smoothed.
    response: f64,
    /// Centre before the outstanding push and the move it commanded.
    pending: Option<(Centre, f64)>,
    reference: Option<Centre>,
}

impl Adaptation {
    pub fn new(config: AdaptationConfig, enabled: bool) -> Result<Adaptation, PlanningError> {
        let f = non_negative("miss_fraction", config.miss_fraction)?;
        if f >= 1.0 {
            return Err(PlanningError::OutOfRange { name: "miss_fraction", value: f, min: 0.0, max: 1.0 });
        }
        non_negative("gain", config.gain)?;
        positive("max_abs", config.max_abs)?;
        positive("external_move", config.external_move)?;
        if config.max_step_fraction.is_nan() || config.max_step_fraction <= 0.0 {
            return Err(PlanningError::OutOfRange { name: "max_step_fraction", value: config.max_step_fraction, min: 0.0, max: f64::INFINITY });
        }
        let g = non_negative("response_gain", config.response_gain)?;
        if g > 1.0 {
            return Err(PlanningError::OutOfRange { name: "response_gain", value: g, min: 0.0, max: 1.0 });
        }
        let lo = positive("response_min", config.response_min)?;
        let hi = positive("response_max", config.response_max)?;
        if lo > 1.0 || hi < 1.0 {
            return Err(PlanningError::OutOfRange { name: "response_min", value: lo, min: 0.0, max: 1.0 });
        }
        if config.learn_below.is_nan() || config.learn_below <= 0.0 {
            return Err(PlanningError::OutOfRange { name: "learn_below", value: config.learn_below, min: 0.0, max: f64::INFINITY });
        }
        if config.shorten_below.is_nan() || config.shorten_below <= 0.0 {
            return Err(PlanningError::OutOfRange { name: "shorten_below", value: config.shorten_below, min: 0.0, max: f64::INFINITY });
        }
        Ok(Adaptation { config, enabled, p: 0.0, response: 1.0, pending: None, reference: None })
    }

    /// The offset to add to the next push distance, m.
    pub fn p(&self) -> f64 {
        if self.enabled {
            self.p
        } else {
            0.0
        }
    }

    /// How much further than asked long pushes move the part (1 while unknown or off).
    pub fn response(&self) -> f64 {
        if self.enabled {
            self.response
        } else {
            1.0
        }
    }

    /// A new cycle: P_0 = 0, response 1.
    pub fn begin_cycle(&mut self, centre: Centre) {
        self.p = 0.0;
        self.response = 1.0;
        self.pending = None;
        self.reference = Some(centre);
    }

    /// A push was made from `centre_before`, commanded to move the part by `commanded_move`.
    pub fn push_made(&mut self, centre_before: Centre, commanded_move: f64) -> Result<(), PlanningError> {
        finite("centre_before.offset", centre_before.offset)?;
        finite("centre_before.direction", centre_before.direction)?;
        non_negative("commanded_move", commanded_move)?;
        self.pending = Some((centre_before, commanded_move));
        Ok(())
    }

    fn add(&mut self, delta: f64) -> bool {
        let want = self.p + self.config.gain * delta;
        let m = self.config.max_abs;
        self.p = want.clamp(-m, m);
        self.p != want
    }

    /// The first valid model after the push: judge it. `remaining_gap` is the probe reading at
    /// full closure minus the reading at the end of the stroke (eq. 6.17), m, used on a miss.
    pub fn model_after_push(&mut self, centre_after: Centre, remaining_gap: f64) -> Result<AdaptationEvent, PlanningError> {
        finite("centre_after.offset", centre_after.offset)?;
        finite("centre_after.direction", centre_after.direction)?;
        finite("remaining_gap", remaining_gap)?;
        let Some((before, commanded)) = self.pending.take() else {
            return Ok(AdaptationEvent::None { p: self.p() });
        };
        self.reference = Some(centre_after);
        if !self.enabled {
            return Ok(AdaptationEvent::None { p: 0.0 });
        }
        let actual = before.distance_to(&centre_after);
        if actual < self.config.miss_fraction * commanded {
            // The pusher stopped short (a positive gap), or touched the part without breaking
            // it loose (no gap left): then push further by half the move, so repeated misses
            // escalate instead of repeating.
            let gap = if remaining_gap > 0.0 { remaining_gap } else { 0.5 * commanded };
            // A negative P that made the pusher stop short is wrong now: drop it first.
            self.p = self.p.max(0.0);
            let clipped = self.add(gap);
            Ok(AdaptationEvent::Missed { remaining_gap: gap, p: self.p, clipped })
        } else {
            let err = commanded - actual;
            if commanded > self.config.learn_below && self.config.response_gain > 0.0 && commanded > 0.0 {
                // Long pushes teach the response multiplicatively (log-average), bounded.
                let ratio = (actual / commanded).clamp(self.config.response_min, self.config.response_max);
                let g = self.config.response_gain.min(1.0);
                self.response = (self.response.ln() * (1.0 - g) + ratio.ln() * g).exp();
                return Ok(AdaptationEvent::Response { commanded, actual, response: self.response, p: self.p });
            }
            let learned = commanded <= self.config.learn_below;
            // One push teaches at most half its own move: a single throw cannot swamp P.
            let mut step = err.clamp(-self.config.max_step_fraction * commanded, self.config.max_step_fraction * commanded);
            if commanded > self.config.shorten_below {
                step = step.max(-self.p.max(0.0));
            }
            let clipped = learned && (self.add(step) || step != err);
            Ok(AdaptationEvent::Stroke { commanded, actual, stroke_error: err, p: self.p, clipped, learned })
        }
    }

    /// A new model with no push outstanding: detect a part moved by something else.
    pub fn model_update(&mut self, centre: Centre) -> AdaptationEvent {
        if self.pending.is_some() {
            return AdaptationEvent::None { p: self.p() };
        }
        match self.reference {
            Some(r) if r.distance_to(&centre) > self.config.external_move => {
                self.reference = Some(centre);
                AdaptationEvent::ExternalMove { moved: r.distance_to(&centre), p: self.p() }
            }
            Some(_) => AdaptationEvent::None { p: self.p() },
            None => {
                self.reference = Some(centre);
                AdaptationEvent::None { p: self.p() }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(d: f64, phi: f64) -> Centre {
        Centre { offset: d, direction: phi }
    }

    #[test]
    fn law_of_cosines() {
        assert!((c(3.0, 0.0).distance_to(&c(4.0, std::f64::consts::FRAC_PI_2)) - 5.0).abs() < 1e-12);
        assert!(c(2.0, 1.0).distance_to(&c(2.0, 1.0)) < 1e-12);
    }

    #[test]
    fn short_pushes_grow_p_until_they_land() {
        // A mis-calibrated gap makes every push fall 20 um short (the Fig 6.9/6.10 experiment):
        // P converges to it after one push.
        let mut a = Adaptation::new(AdaptationConfig::THESIS, true).unwrap();
        a.begin_cycle(c(1e-3, 0.3));
        let mut d = 1e-3;
        for _ in 0..4 {
            let wanted = d;
            a.push_made(c(d, 0.3), wanted).unwrap();
            let moved = (wanted + a.p() - 20e-6).max(0.0);
            d = (d - moved).abs();
            a.model_after_push(c(d, 0.3), 0.0).unwrap();
        }
        assert!((a.p() - 20e-6).abs() < 1e-12, "{}", a.p());
    }

    #[test]
    fn miss_adds_the_remaining_gap_only() {
        let mut a = Adaptation::new(AdaptationConfig::THESIS, true).unwrap();
        a.begin_cycle(c(100e-6, 1.0));
        a.push_made(c(100e-6, 1.0), 100e-6).unwrap();
        let e = a.model_after_push(c(99e-6, 1.0), 30e-6).unwrap();
        assert!(matches!(e, AdaptationEvent::Missed { .. }), "{e:?}");
        assert!((a.p() - 30e-6).abs() < 1e-15);
    }

    #[test]
    fn external_move_keeps_p_and_bounds_hold() {
        let mut a = Adaptation::new(AdaptationConfig::THESIS, true).unwrap();
        a.begin_cycle(c(1e-3, 0.0));
        assert!(matches!(a.model_update(c(1.01e-3, 0.0)), AdaptationEvent::None { .. }));
        assert!(matches!(a.model_update(c(2e-3, 0.0)), AdaptationEvent::ExternalMove { .. }));
        a.push_made(c(2e-3, 0.0), 2e-3).unwrap();
        let e = a.model_after_push(c(10e-3, std::f64::consts::PI), 0.0).unwrap();
        // Commanded 2 mm, moved 12 mm: the update would be -10 mm, clipped to -2 mm.
        assert!(matches!(e, AdaptationEvent::Stroke { clipped: true, .. }), "{e:?}");
        assert_eq!(a.p(), -2e-3);
        // Long pushes do not teach P when told so.
        let mut b = Adaptation::new(AdaptationConfig { learn_below: 300e-6, ..AdaptationConfig::THESIS }, true).unwrap();
        b.begin_cycle(c(2e-3, 0.0));
        b.push_made(c(2e-3, 0.0), 2e-3).unwrap();
        let e = b.model_after_push(c(0.5e-3, std::f64::consts::PI), 0.0).unwrap();
        assert!(matches!(e, AdaptationEvent::Stroke { learned: false, .. }), "{e:?}");
        assert_eq!(b.p(), 0.0);
        // With a response gain the long push teaches how far the part really goes.
        let mut r = Adaptation::new(AdaptationConfig { learn_below: 300e-6, response_gain: 1.0, ..AdaptationConfig::THESIS }, true).unwrap();
        r.begin_cycle(c(2e-3, 0.0));
        r.push_made(c(2e-3, 0.0), 2e-3).unwrap();
        let e = r.model_after_push(c(0.5e-3, std::f64::consts::PI), 0.0).unwrap();
        assert!(matches!(e, AdaptationEvent::Response { .. }), "{e:?}");
        assert!((r.response() - 1.25).abs() < 1e-9 && r.p() == 0.0, "{}", r.response());
        let off = Adaptation::new(AdaptationConfig::THESIS, false).unwrap();
        assert_eq!(off.p(), 0.0);
        assert!(Adaptation::new(AdaptationConfig { miss_fraction: 1.5, ..AdaptationConfig::THESIS }, true).is_err());
        assert!(Adaptation::new(AdaptationConfig { shorten_below: f64::NAN, ..AdaptationConfig::THESIS }, true).is_err());
    }

    #[test]
    fn a_long_push_overshooting_undoes_a_lengthening_but_does_not_shorten() {
        let cfg = AdaptationConfig { shorten_below: 30e-6, ..AdaptationConfig::THESIS };
        // A 50 um push slides 7.5 um past its aim: with P at zero it teaches nothing.
        let mut a = Adaptation::new(cfg, true).unwrap();
        a.begin_cycle(c(50e-6, 0.0));
        a.push_made(c(50e-6, 0.0), 50e-6).unwrap();
        let e = a.model_after_push(c(7.5e-6, std::f64::consts::PI), 0.0).unwrap();
        assert!(matches!(e, AdaptationEvent::Stroke { clipped: true, .. }), "{e:?}");
        assert_eq!(a.p(), 0.0);
        // A short one still may: the 7.5 um push after it, which went 1 um too far, takes P to -1 um.
        a.push_made(c(7.5e-6, std::f64::consts::PI), 7.5e-6).unwrap();
        a.model_after_push(c(1e-6, 0.0), 0.0).unwrap();
        assert!((a.p() + 1e-6).abs() < 1e-12, "{}", a.p());
        // Part 4's cycle 466 of `batch --seed 1000`: a 152 um push missed, P took its 131 um
        // gap, and the next push moved 290 um for 150 asked; its overshoot takes P back down,
        // but only to zero.
        let mut h = Adaptation::new(cfg, true).unwrap();
        h.begin_cycle(c(152e-6, 0.0));
        h.push_made(c(152e-6, 0.0), 150e-6).unwrap();
        h.model_after_push(c(152e-6, 0.0), 131e-6).unwrap();
        assert!((h.p() - 131e-6).abs() < 1e-12);
        h.push_made(c(152e-6, 0.0), 150e-6).unwrap();
        h.model_after_push(c(138e-6, std::f64::consts::PI), 0.0).unwrap();
        assert_eq!(h.p(), 0.0);
    }
}
