//! Station presets: the hardware of a centering station (spindle, slide and motion board,
//! probe, pusher, force sensor, table surface) and the simulator's numerical settings.

use crate::error::{Checker, PresetError};
use serde::{Deserialize, Serialize};

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpindlePreset {
    /// Encoder counts per revolution (thesis: 4000).
    pub counts_per_rev: u32,
    /// Largest commandable speed, rpm.
    pub max_speed_rpm: f64,
    /// Largest commandable acceleration, rpm per second.
    pub max_accel_rpm_per_s: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SlidePreset {
    /// Encoder resolution, nm (thesis: 20).
    pub encoder_nm: f64,
    /// Travel of the pusher face, mm from the spindle axis along world +x.
    pub min_position_mm: f64,
    pub max_position_mm: f64,
    /// Where the slide rests at start-up, mm.
    pub home_position_mm: f64,
    /// Velocity limit, mm/s (thesis: 120).
    pub max_velocity_mm_per_s: f64,
    /// Acceleration limit, mm/s^2 (thesis: 2560).
    pub max_accel_mm_per_s2: f64,
    /// Emergency-stop deceleration, mm/s^2.
    pub estop_decel_mm_per_s2: f64,
    /// Moving mass of the carriage, kg.
    pub moving_mass_kg: f64,
    /// Rate of the motion board's position and velocity loops, Hz (at least 2000).
    pub servo_rate_hz: f64,
    /// -3 dB bandwidth of reference tracking, Hz (thesis: 825).
    pub bandwidth_hz: f64,
    /// Bandwidth of the position loop against load forces, Hz; sets the following error
    /// under contact force (thesis Table 3.2).
    pub stiffness_bandwidth_hz: f64,
    /// Sample period of streamed velocity profiles, ms.
    pub stream_period_ms: f64,
    /// Gap between the pusher face and the largest surface a loaded part can present (its
    /// radius plus the largest loading offset) at the ready position the approach ends at, mm;
    /// the search goes on from there. Above 0 and below the probe's reach past the face
    /// (stroke less face extension), so the probe can meet that surface.
    #[serde(default = "default_ready_clearance")]
    pub ready_clearance_mm: f64,
    /// Gap between the fully extended probe tip and that largest surface at the park position
    /// the slide retracts to between parts, mm: what loading needs, instead of the far home.
    #[serde(default = "default_loading_clearance")]
    pub loading_clearance_mm: f64,
}

fn default_ready_clearance() -> f64 {
    2.0
}

fn default_loading_clearance() -> f64 {
    10.0
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbePreset {
    /// Plunger stroke, mm (thesis: 25).
    pub stroke_mm: f64,
    /// Resolution, nm (thesis: 50).
    pub resolution_nm: f64,
    /// Gauging force at full stroke, N (thesis: 0.7); it rises linearly from 0 at full extension.
    pub max_force_n: f64,
    /// Gaussian measurement noise, um (thesis: 0.03).
    pub noise_um: f64,
    /// Roller tip radius, mm (thesis: 3.75).
    pub roller_radius_mm: f64,
    /// Roller runout amplitude, um (thesis: up to 3).
    pub roller_runout_um: f64,
    /// Sideways offset of the probe line from the spindle axis, mm.
    pub line_offset_mm: f64,
    /// Plunger extension when its tip is flush with the pusher face, mm (the "collapsed"
    /// reading of thesis eq. 5.1-5.8; the plunger can retract this much further).
    pub face_extension_mm: f64,
    /// The roller tip rests on the outline's upper envelope, bridging what is narrower than
    /// itself (true, the default); false reads the sharp-stylus intersection of the probe
    /// line with the outline.
    #[serde(default = "default_bridging")]
    pub bridging: bool,
    /// Time the probe's lift-off takes to pull the plunger clear of the part or let it back
    /// down, ms; 0 (the default) for a gauge without one. A pneumatic lift-off (an option of
    /// length gauges like the thesis's: the plunger is retracted against its spring by air
    /// pressure) lets the cycle take the gauging force off a light part while it is pushed and
    /// slides: collapsed at the pusher face the plunger presses with nearly its full force,
    /// which keeps a part sliding whose kinetic friction is below it.
    #[serde(default)]
    pub lift_off_ms: f64,
}

fn default_bridging() -> bool {
    true
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PusherPreset {
    /// Contact stiffness along the normal, N/mm (thesis: 1200).
    pub stiffness_n_per_mm: f64,
    /// Contact damping, N s/mm (thesis: 1).
    pub damping_n_s_per_mm: f64,
    /// Radius of the rounded pusher button, mm.
    pub tip_radius_mm: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ForceSensorPreset {
    /// Sensitivity, mV/N (thesis: 11.2).
    pub sensitivity_mv_per_n: f64,
    /// Range, N (thesis: 7446).
    pub range_n: f64,
    /// ADC resolution over the full range, bits.
    pub adc_bits: u32,
    /// Gaussian noise, N.
    pub noise_n: f64,
}

/// How friction between part and table is modelled.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionModel {
    /// Explicit stick/slip modes with an elastic-plastic presliding compliance while stuck.
    Presliding,
    /// Explicit stick/slip modes, rigid while stuck (the thesis's reaction model).
    StickSlip,
}

/// How sliding friction falls from static to kinetic.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrictionDrop {
    /// Stribeck curve, thesis eq. 2.4-2.5.
    Stribeck,
    /// Abrupt drop from static to kinetic at breakaway (the thesis's reaction model).
    Abrupt,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TablePreset {
    pub friction_model: FrictionModel,
    pub friction_drop: FrictionDrop,
    /// Relative spread of the friction coefficient across the table surface (0 = uniform).
    pub friction_variation: f64,
    /// Damping ratio of the presliding oscillation.
    pub presliding_damping_ratio: f64,
    /// Fraction of the presliding range that is purely elastic; beyond it part of the travel
    /// stays as permanent displacement.
    pub presliding_elastic_fraction: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PhysicsPreset {
    /// Largest physics step, us; events (contact, stick/slip) are located inside it.
    pub max_step_us: f64,
}

/// The station's safety settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SafetyPreset {
    /// Watchdog time of the drives, ms: a drive that gets no heartbeat from the controller for
    /// longer than this stops itself (E-stop deceleration, then disabled). The controller beats
    /// every servo period (10 ms at 100 Hz), so this must exceed two of its periods.
    pub watchdog_ms: f64,
}

impl SafetyPreset {
    /// Bounds of `watchdog_ms`: above two 100 Hz servo periods (the slowest servo rate the cycle
    /// runs at) and at most a second (at the slide's 120 mm/s top speed a second unwatched is
    /// 120 mm of travel).
    pub const WATCHDOG_MS: (f64, f64) = (25.0, 1000.0);
}

/// A station preset. See `presets/README.md` for every key.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StationPreset {
    #[serde(default)]
    pub name: String,
    #[serde(default)]
    pub description: String,
    pub spindle: SpindlePreset,
    pub slide: SlidePreset,
    pub probe: ProbePreset,
    pub pusher: PusherPreset,
    pub force_sensor: ForceSensorPreset,
    pub table: TablePreset,
    pub physics: PhysicsPreset,
    pub safety: SafetyPreset,
}

impl ProbePreset {
    /// Gauging force with the plunger out by `extension_mm`, N: the spring's linear rise from 0
    /// at full extension to `max_force_n` fully pushed in.
    pub fn gauging_force_n(&self, extension_mm: f64) -> f64 {
        self.max_force_n * (1.0 - extension_mm / self.stroke_mm)
    }
    /// Gauging force with the tip flush with the pusher face, N: what presses on a part the
    /// pusher has just left.
    pub fn force_at_face_n(&self) -> f64 {
        self.gauging_force_n(self.face_extension_mm)
    }
}

impl StationPreset {
    pub fn parse(text: &str, source: &str) -> Result<Self, PresetError> {
        let s: StationPreset = toml::from_str(text).map_err(|e| PresetError::toml(text, source, &e))?;
        s.validate(&Checker { text, source })?;
        Ok(s)
    }

    /// Every value finite and within a physical bound (docs: presets/README.md): a station is a
    /// bench-sized machine, so nothing beyond these is a real station, and values past them
    /// (a stiffness of 4294967295 N/mm, a stream period of 1e-12 ms, 1e308 anywhere) would make
    /// the twin allocate terabytes, integrate without end or go NaN.
    fn validate(&self, c: &Checker) -> Result<(), PresetError> {
        let sp = &self.spindle;
        c.count("spindle.counts_per_rev", sp.counts_per_rev.into(), 4, 100_000_000)?;
        c.positive_at_most("spindle.max_speed_rpm", sp.max_speed_rpm, 10_000.0)?;
        c.positive_at_most("spindle.max_accel_rpm_per_s", sp.max_accel_rpm_per_s, 100_000.0)?;
        let sl = &self.slide;
        c.range("slide.encoder_nm", sl.encoder_nm, 0.01, 1e6)?;
        c.range("slide.min_position_mm", sl.min_position_mm, -10_000.0, 10_000.0)?;
        c.range("slide.max_position_mm", sl.max_position_mm, -10_000.0, 10_000.0)?;
        if sl.max_position_mm <= sl.min_position_mm {
            return Err(c.fail("slide.max_position_mm", format!("{} is not above slide.min_position_mm = {}", sl.max_position_mm, sl.min_position_mm)));
        }
        c.range("slide.home_position_mm", sl.home_position_mm, sl.min_position_mm, sl.max_position_mm)?;
        c.positive_at_most("slide.max_velocity_mm_per_s", sl.max_velocity_mm_per_s, 10_000.0)?;
        c.positive_at_most("slide.max_accel_mm_per_s2", sl.max_accel_mm_per_s2, 1e6)?;
        c.positive_at_most("slide.estop_decel_mm_per_s2", sl.estop_decel_mm_per_s2, 1e6)?;
        c.range("slide.moving_mass_kg", sl.moving_mass_kg, 0.01, 10_000.0)?;
        c.range("slide.servo_rate_hz", sl.servo_rate_hz, 2000.0, 100_000.0)?;
        c.positive("slide.bandwidth_hz", sl.bandwidth_hz)?;
        if sl.bandwidth_hz >= sl.servo_rate_hz / 2.0 {
            return Err(c.fail("slide.bandwidth_hz", format!("{} Hz is not below half the servo rate ({} Hz)", sl.bandwidth_hz, sl.servo_rate_hz / 2.0)));
        }
        c.positive("slide.stiffness_bandwidth_hz", sl.stiffness_bandwidth_hz)?;
        if sl.stiffness_bandwidth_hz >= sl.servo_rate_hz / 10.0 {
            return Err(c.fail("slide.stiffness_bandwidth_hz", format!("{} Hz is not below a tenth of the servo rate", sl.stiffness_bandwidth_hz)));
        }
        // A streamed push of a few seconds must fit its sample buffer.
        c.range("slide.stream_period_ms", sl.stream_period_ms, 0.1, 100.0)?;
        let p = &self.probe;
        c.positive_at_most("probe.stroke_mm", p.stroke_mm, 1000.0)?;
        c.range("probe.resolution_nm", p.resolution_nm, 0.01, 1e6)?;
        c.range("probe.max_force_n", p.max_force_n, 0.0, 1000.0)?;
        c.range("probe.noise_um", p.noise_um, 0.0, 1000.0)?;
        c.positive_at_most("probe.roller_radius_mm", p.roller_radius_mm, 100.0)?;
        c.range("probe.roller_runout_um", p.roller_runout_um, 0.0, 1000.0)?;
        c.range("probe.line_offset_mm", p.line_offset_mm, -1000.0, 1000.0)?;
        c.range("probe.face_extension_mm", p.face_extension_mm, 0.0, p.stroke_mm)?;
        c.range("probe.lift_off_ms", p.lift_off_ms, 0.0, 1000.0)?;
        let reach = p.stroke_mm - p.face_extension_mm;
        if !(sl.ready_clearance_mm.is_finite() && sl.ready_clearance_mm > 0.0 && sl.ready_clearance_mm < reach) {
            return Err(c.fail(
                "slide.ready_clearance_mm",
                format!(
                    "{} mm must lie above 0 (the pusher must stop short of the part) and below the probe's reach past the pusher face, {reach} mm (probe.stroke_mm less probe.face_extension_mm), so the probe can meet the part",
                    sl.ready_clearance_mm
                ),
            ));
        }
        c.range("slide.loading_clearance_mm", sl.loading_clearance_mm, 0.0, 1000.0)?;
        let pu = &self.pusher;
        // Contact stiffness from a soft polymer button (1 N/mm) to steel on steel (1e6 N/mm);
        // the physics step resolves the contact's period only inside that range.
        c.range("pusher.stiffness_n_per_mm", pu.stiffness_n_per_mm, 1.0, 1e6)?;
        c.range("pusher.damping_n_s_per_mm", pu.damping_n_s_per_mm, 0.0, 1000.0)?;
        c.positive_at_most("pusher.tip_radius_mm", pu.tip_radius_mm, 100.0)?;
        let f = &self.force_sensor;
        c.range("force_sensor.sensitivity_mv_per_n", f.sensitivity_mv_per_n, 1e-3, 1e4)?;
        c.positive_at_most("force_sensor.range_n", f.range_n, 1e6)?;
        if !(4..=32).contains(&f.adc_bits) {
            return Err(c.fail("force_sensor.adc_bits", format!("must be between 4 and 32, got {}", f.adc_bits)));
        }
        c.range("force_sensor.noise_n", f.noise_n, 0.0, f.range_n)?;
        let t = &self.table;
        c.range("table.friction_variation", t.friction_variation, 0.0, 0.9)?;
        c.positive_at_most("table.presliding_damping_ratio", t.presliding_damping_ratio, 100.0)?;
        c.range("table.presliding_elastic_fraction", t.presliding_elastic_fraction, 0.0, 1.0)?;
        c.range("physics.max_step_us", self.physics.max_step_us, 0.1, 1000.0)?;
        let (lo, hi) = SafetyPreset::WATCHDOG_MS;
        c.range("safety.watchdog_ms", self.safety.watchdog_ms, lo, hi)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn out_of_range_value_names_its_section_key_and_line() {
        let text = crate::BUILTIN_STATIONS[0].1.replace("max_velocity_mm_per_s = 120", "max_velocity_mm_per_s = -1");
        let e = StationPreset::parse(&text, "s.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("slide.max_velocity_mm_per_s"));
        let line = text.lines().position(|l| l.starts_with("max_velocity_mm_per_s")).unwrap() + 1;
        assert_eq!(e.line, Some(line), "{e}");
    }

    /// Issue 12's fuzzed presets: absurd values are refused at load with the key, the value and
    /// the bound, never passed on to go NaN or allocate terabytes in the twin.
    #[test]
    fn absurd_values_are_refused_with_key_value_and_bound() {
        let base = crate::BUILTIN_STATIONS[0].1;
        for (from, to, key, bound) in [
            ("stiffness_n_per_mm = 1200", "stiffness_n_per_mm = 4294967295", "pusher.stiffness_n_per_mm", "and 1000000"),
            ("stiffness_n_per_mm = 1200", "stiffness_n_per_mm = 1e-308", "pusher.stiffness_n_per_mm", "1 and"),
            ("stream_period_ms = 1", "stream_period_ms = 1e-12", "slide.stream_period_ms", "0.1"),
            ("max_velocity_mm_per_s = 120", "max_velocity_mm_per_s = 1e308", "slide.max_velocity_mm_per_s", "10000"),
            ("stroke_mm = 25", "stroke_mm = 1.7e308", "probe.stroke_mm", "1000"),
            ("watchdog_ms = 30", "watchdog_ms = 5", "safety.watchdog_ms", "25"),
        ] {
            assert!(base.contains(from), "{from}");
            let e = StationPreset::parse(&base.replace(from, to), "s.toml").unwrap_err();
            let msg = e.to_string();
            assert_eq!(e.key.as_deref(), Some(key), "{msg}");
            let value = to.split(" = ").nth(1).unwrap();
            assert!(msg.contains("s.toml") && msg.contains(bound), "{msg}");
            assert!(msg.contains(&format!("got {value}")), "names the value {value}: {msg}");
        }
    }

    #[test]
    fn a_ready_clearance_the_probe_cannot_reach_across_is_refused() {
        let base = crate::BUILTIN_STATIONS[0].1;
        for bad in ["ready_clearance_mm = 0", "ready_clearance_mm = 24.5", "ready_clearance_mm = nan"] {
            let e = StationPreset::parse(&base.replace("ready_clearance_mm = 2", bad), "s.toml").unwrap_err();
            let msg = e.to_string();
            assert_eq!(e.key.as_deref(), Some("slide.ready_clearance_mm"), "{msg}");
            assert!(msg.contains("24.5 mm") && msg.contains("s.toml"), "{msg}");
        }
        let e = StationPreset::parse(&base.replace("loading_clearance_mm = 10", "loading_clearance_mm = -1"), "s.toml").unwrap_err();
        assert_eq!(e.key.as_deref(), Some("slide.loading_clearance_mm"), "{e}");
    }

    #[test]
    fn unknown_section_key_is_refused() {
        let text = crate::BUILTIN_STATIONS[0].1.replace("[probe]", "[probe]\nstylus = 3");
        let e = StationPreset::parse(&text, "s.toml").unwrap_err();
        assert!(e.message.contains("stylus") && e.line.is_some(), "{e}");
    }
}
