//! Flags that change the centering controller, shared by `run` and `batch`, and their
//! checks: every value is validated, with the flag named, before anything runs.

use crate::exit::bad_input;
use clap::Args;
use ringcenter_core::geometry::Method;
use ringcenter_presets::{PartPreset, StationPreset};
use ringcenter_station::CycleConfig;

#[derive(Args, Clone, Debug)]
pub struct CycleFlags {
    /// Station preset name or path to a station TOML file.
    #[arg(long, default_value = "thesis-prototype")]
    pub station: String,
    /// Centred when the validated offset is within this, um (above 0, at most 10000).
    #[arg(long, allow_negative_numbers = true, default_value_t = 2.5)]
    pub tolerance_um: f64,
    /// Estimator the modelling task uses: lsq, kalman, rls, prls, kasa, pratt, taubin, hyper,
    /// geometric.
    #[arg(long)]
    pub estimator: Option<Method>,
    /// Turn off the discrete adaptation of the push (thesis eq. 6.16-6.18).
    #[arg(long)]
    pub no_adaptation: bool,
    /// Turn off stiction-resonance shaping. By default heavy parts' (15 kg and up) controlled
    /// moves are streamed through a 3rd-order Butterworth bandstop around the stiction
    /// resonance the planner predicts, starting at the part, the filter's lag added to the lead
    /// angle (thesis ch. 5); one-quantum pushes and pushes too slow for the part to leave the
    /// pusher stay plain. On part 4 shaping cuts overshoots by a third and the median cycle by
    /// 1.5-4 s (docs/cycle.md).
    #[arg(long)]
    pub no_bandstop: bool,
    /// Turn off free-sliding compensation (thesis ch. 5).
    #[arg(long)]
    pub no_free_slide_compensation: bool,
    /// Turn off live friction estimation. By default each push is planned with the running
    /// estimate of mu_s from the pushes before it (their free slide against the planner's
    /// model of the part on the servo slide) instead of the nominal 0.15 (thesis ch. 6).
    #[arg(long)]
    pub no_friction_estimation: bool,
    /// Use the sampled peak force in the friction estimate besides the free slide. A fast
    /// push's peak is an impact a few ms long that a 100 Hz servo samples at random; consider
    /// --servo-rate-hz 1000 with it.
    #[arg(long)]
    pub friction_from_force: bool,
    /// Push at this constant velocity instead of the energy balance (thesis Fig 5.6-5.11), mm/min,
    /// from 10 to the slide's limit (7200 on the thesis prototype).
    #[arg(long, allow_negative_numbers = true, value_name = "V")]
    pub fixed_velocity_mm_per_min: Option<f64>,
    /// Mis-calibrate the probe's reading at the pusher face by this much (the adaptation
    /// experiment, thesis Fig 6.9-6.10), um, within +-1000.
    #[arg(long, allow_negative_numbers = true, value_name = "E", default_value_t = 0.0)]
    pub following_gap_error_um: f64,
    /// Start with the twin's slide parked where the previous part's retract leaves it (the
    /// part's park position, `slide.loading_clearance_mm`), as every part but the first of a
    /// production run does; without it the slide starts at the station's home.
    #[arg(long)]
    pub start_parked: bool,
    /// Give up after this much simulated time, s (above 0, at most 3600).
    #[arg(long, allow_negative_numbers = true, default_value_t = 60.0)]
    pub timeout_s: f64,
    /// Servo and acquisition rate, Hz (100 to 1000).
    #[arg(long, allow_negative_numbers = true, default_value_t = 100.0)]
    pub servo_rate_hz: f64,
}

impl CycleFlags {
    /// The cycle's configuration for a part, or a clear error naming the flag.
    pub fn config(&self, station: &StationPreset, part: &PartPreset) -> anyhow::Result<CycleConfig> {
        let mut c = CycleConfig::new(station, part);
        if !(self.tolerance_um > 0.0 && self.tolerance_um <= 10_000.0) {
            return Err(bad_input(format!("--tolerance-um {} must lie in (0, 10000] micrometres", self.tolerance_um)));
        }
        c.tolerance = self.tolerance_um * 1e-6;
        if let Some(m) = self.estimator {
            c.method = m;
        }
        c.adaptation = !self.no_adaptation;
        c.compensation = !self.no_free_slide_compensation;
        c.bandstop = !self.no_bandstop;
        c.friction_estimation = !self.no_friction_estimation;
        c.friction_from_force = self.friction_from_force;
        if let Some(v) = self.fixed_velocity_mm_per_min {
            let vmax = station.slide.max_velocity_mm_per_s * 60.0;
            // Slower than 10 mm/min a push of a few mm lasts longer than the planner models
            // (its step cap) and than any cycle timeout.
            if !(v >= 10.0 && v <= vmax) {
                return Err(bad_input(format!("--fixed-velocity-mm-per-min {v} must lie in [10, {vmax}] (10 mm/min to the slide's limit)")));
            }
            c.fixed_velocity = Some(v / 6e4);
        }
        let e = self.following_gap_error_um;
        if !(e.is_finite() && e.abs() <= 1000.0) {
            return Err(bad_input(format!("--following-gap-error-um {e} must be a number within +-1000")));
        }
        c.face_extension += e * 1e-6;
        if !(self.timeout_s.is_finite() && self.timeout_s > 0.0 && self.timeout_s <= 3600.0) {
            return Err(bad_input(format!("--timeout-s {} must lie in (0, 3600]", self.timeout_s)));
        }
        c.timeout = self.timeout_s;
        if !(self.servo_rate_hz.is_finite() && (100.0..=1000.0).contains(&self.servo_rate_hz)) {
            return Err(bad_input(format!("--servo-rate-hz {} must lie between 100 and 1000", self.servo_rate_hz)));
        }
        c.servo_rate = self.servo_rate_hz;
        // A part the station cannot hold is bad input: refused before any motion.
        let info = ringcenter_sim::SimParams::new(station, part).info();
        c.feasibility(&info).map_err(|e| bad_input(format!("part {}: {e}", part.name)))?;
        Ok(c)
    }
}
