//! The simulator's parameters in SI units, built from a station and a part preset. The
//! presets speak mm, um and rpm; everything below speaks m, s, rad, N, kg.

use ringcenter_core::friction::Drop;
use ringcenter_presets::{FrictionDrop, FrictionModel, PartPreset, StationPreset};
use std::f64::consts::TAU;

/// Standard gravity, m/s^2.
pub const G: f64 = 9.80665;

#[derive(Debug, Clone, PartialEq)]
pub struct SpindleParams {
    pub counts_per_rev: u32,
    pub max_speed: f64,
    pub max_accel: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct SlideParams {
    pub m_per_count: f64,
    pub min_position: f64,
    pub max_position: f64,
    pub home: f64,
    pub max_velocity: f64,
    pub max_accel: f64,
    pub estop_decel: f64,
    pub mass: f64,
    pub servo_period: f64,
    /// Reference prefilter natural frequency, rad/s (gives the 825 Hz -3 dB bandwidth).
    pub prefilter_omega: f64,
    /// Position-loop pole, rad/s (triple pole of the PID loop against load forces).
    pub loop_omega: f64,
    pub stream_period: f64,
    /// Carriage follows the board's reference exactly (the thesis's reaction model has no
    /// slide dynamics); off for the faithful twin.
    pub ideal: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ProbeParams {
    pub stroke: f64,
    pub m_per_count: f64,
    pub max_force: f64,
    pub noise: f64,
    pub roller_radius: f64,
    pub runout: f64,
    pub line_offset: f64,
    pub face_extension: f64,
    /// Read the roller's envelope of the outline (true) or the sharp-stylus intersection.
    pub bridging: bool,
    /// Lift-off time, s (0: no lift-off).
    pub lift_time: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PusherParams {
    pub stiffness: f64,
    pub damping: f64,
    pub tip_radius: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ForceSensorParams {
    pub v_per_n: f64,
    pub range: f64,
    pub adc_bits: u32,
    pub noise: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct FrictionParams {
    pub mu_static: f64,
    pub mu_kinetic: f64,
    pub drop: Drop,
    /// Viscous coefficient, N s/m.
    pub viscous: f64,
    /// Presliding range at breakaway, m; None for the rigid stick/slip model.
    pub presliding: Option<f64>,
    pub presliding_damping_ratio: f64,
    pub elastic_fraction: f64,
    /// Relative spread of mu across the table.
    pub variation: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct PartParams {
    pub name: String,
    pub mass: f64,
    pub radius: f64,
    /// (order, amplitude m, phase rad)
    pub form: Vec<(u32, f64, f64)>,
    pub roughness: f64,
}

/// Everything the plant needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SimParams {
    pub spindle: SpindleParams,
    pub slide: SlideParams,
    pub probe: ProbeParams,
    pub pusher: PusherParams,
    pub force: ForceSensorParams,
    pub friction: FrictionParams,
    pub part: PartParams,
    pub max_step: f64,
    /// The drives' watchdog time, s.
    pub watchdog_timeout: f64,
}

impl SimParams {
    pub fn new(station: &StationPreset, part: &PartPreset) -> SimParams {
        let rpm = TAU / 60.0;
        let s = &station.slide;
        let p = &station.probe;
        let t = &station.table;
        SimParams {
            spindle: SpindleParams {
                counts_per_rev: station.spindle.counts_per_rev,
                max_speed: station.spindle.max_speed_rpm * rpm,
                max_accel: station.spindle.max_accel_rpm_per_s * rpm,
            },
            slide: SlideParams {
                m_per_count: s.encoder_nm * 1e-9,
                min_position: s.min_position_mm * 1e-3,
                max_position: s.max_position_mm * 1e-3,
                home: s.home_position_mm * 1e-3,
                max_velocity: s.max_velocity_mm_per_s * 1e-3,
                max_accel: s.max_accel_mm_per_s2 * 1e-3,
                estop_decel: s.estop_decel_mm_per_s2 * 1e-3,
                mass: s.moving_mass_kg,
                servo_period: 1.0 / s.servo_rate_hz,
                // A critically damped 2nd order has its -3 dB point at 0.6436 w_n.
                prefilter_omega: TAU * s.bandwidth_hz / 0.643_594_252_9,
                loop_omega: TAU * s.stiffness_bandwidth_hz,
                stream_period: s.stream_period_ms * 1e-3,
                ideal: false,
            },
            probe: ProbeParams {
                stroke: p.stroke_mm * 1e-3,
                m_per_count: p.resolution_nm * 1e-9,
                max_force: p.max_force_n,
                noise: p.noise_um * 1e-6,
                roller_radius: p.roller_radius_mm * 1e-3,
                runout: p.roller_runout_um * 1e-6,
                line_offset: p.line_offset_mm * 1e-3,
                face_extension: p.face_extension_mm * 1e-3,
                bridging: p.bridging,
                lift_time: p.lift_off_ms * 1e-3,
            },
            pusher: PusherParams {
                stiffness: station.pusher.stiffness_n_per_mm * 1e3,
                damping: station.pusher.damping_n_s_per_mm * 1e3,
                tip_radius: station.pusher.tip_radius_mm * 1e-3,
            },
            force: ForceSensorParams {
                v_per_n: station.force_sensor.sensitivity_mv_per_n * 1e-3,
                range: station.force_sensor.range_n,
                adc_bits: station.force_sensor.adc_bits,
                noise: station.force_sensor.noise_n,
            },
            friction: FrictionParams {
                mu_static: part.mu_static,
                mu_kinetic: part.mu_kinetic(),
                drop: match t.friction_drop {
                    FrictionDrop::Stribeck => Drop::Stribeck { velocity: part.stribeck_velocity() },
                    FrictionDrop::Abrupt => Drop::Abrupt,
                },
                viscous: part.viscous_n_s_per_m(),
                presliding: match t.friction_model {
                    FrictionModel::Presliding => Some(part.presliding_range()),
                    FrictionModel::StickSlip => None,
                },
                presliding_damping_ratio: t.presliding_damping_ratio,
                elastic_fraction: t.presliding_elastic_fraction,
                variation: t.friction_variation,
            },
            part: PartParams {
                name: part.name.clone(),
                mass: part.mass_kg,
                radius: part.radius_m(),
                form: part.form.iter().map(|h| (h.order, h.amplitude_um * 1e-6, h.phase_deg.to_radians())).collect(),
                roughness: part.surface_noise_m(),
            },
            max_step: station.physics.max_step_us * 1e-6,
            watchdog_timeout: station.safety.watchdog_ms * 1e-3,
        }
    }

    /// The hardware facts the controller may know.
    pub fn info(&self) -> ringcenter_hal::StationInfo {
        ringcenter_hal::StationInfo {
            spindle_counts_per_rev: self.spindle.counts_per_rev,
            spindle_max_speed: self.spindle.max_speed,
            spindle_max_accel: self.spindle.max_accel,
            slide_m_per_count: self.slide.m_per_count,
            slide_min_position: self.slide.min_position,
            slide_max_position: self.slide.max_position,
            slide_max_velocity: self.slide.max_velocity,
            slide_max_accel: self.slide.max_accel,
            stream_period: self.slide.stream_period,
            probe_m_per_count: self.probe.m_per_count,
            probe_stroke: self.probe.stroke,
            probe_lift_time: (self.probe.lift_time > 0.0).then_some(self.probe.lift_time),
            force_v_per_n: self.force.v_per_n,
            force_range_n: self.force.range,
            watchdog_timeout: self.watchdog_timeout,
        }
    }
}
