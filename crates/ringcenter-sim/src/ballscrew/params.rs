//! The ball-screw plant's parameters in SI, built from an axis preset (PPR paper Table 1;
//! SEED-NOTES section 8), with the paper's load rule of its robustness test (sec. 4: 20 kgw
//! raises T_s by 12 %, T_c by 5 %, J and D by about 2 %).

use ringcenter_core::friction::elastoplastic::{ElastoPlastic, FrictionError, Sided};
use ringcenter_presets::AxisPreset;

/// Plant parameters that cannot be simulated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AxisError {
    #[error("--load-kg {0}: the load must be a finite number between 0 and 200 kg")]
    Load(f64),
    #[error("axis preset '{preset}': {source}")]
    Friction { preset: String, source: FrictionError },
}

/// The plant in SI: torques in N m at the motor shaft, angles in rad, table travel in m.
#[derive(Debug, Clone, PartialEq)]
pub struct BallScrewParams {
    pub name: String,
    /// K_A, V/V.
    pub amplifier_gain: f64,
    /// Amplifier input saturation, V.
    pub amplifier_max_input: f64,
    /// K_B, V s/rad.
    pub back_emf: f64,
    /// K_T, N m/A.
    pub torque_constant: f64,
    /// R, ohm.
    pub resistance: f64,
    /// L, H (0: neglected, current follows the voltage at once).
    pub inductance: f64,
    /// J, kg m^2.
    pub inertia: f64,
    /// D by direction of rotation, N m s/rad.
    pub viscous: Sided,
    /// G_r = lead / 2 pi, m/rad.
    pub screw_ratio: f64,
    /// Mechanical travel, m.
    pub travel: f64,
    /// Start position of every move, m from the start of travel.
    pub home: f64,
    /// Friction at the motor shaft (torques in N m, deflection in rad).
    pub friction: ElastoPlastic,
    /// Largest relative change of the friction levels along the travel.
    pub breakaway_spread: f64,
    /// Length over which the levels change, m.
    pub breakaway_correlation: f64,
    /// Position sensor: range (centred on home), stated resolution, digitising step, noise, m.
    pub sensor_range: f64,
    pub sensor_resolution: f64,
    pub sensor_quantum: f64,
    pub sensor_noise: f64,
    /// Encoder counts per motor revolution.
    pub encoder_counts: u32,
    /// Controller sampling rate, Hz.
    pub sample_rate: f64,
    /// RK4 steps per controller sample.
    pub substeps: usize,
    /// Load on the table, kg.
    pub load_kg: f64,
}

impl BallScrewParams {
    /// The plant of `preset` carrying `load_kg` on its table.
    pub fn from_preset(preset: &AxisPreset, load_kg: f64) -> Result<BallScrewParams, AxisError> {
        if !(load_kg.is_finite() && (0.0..=200.0).contains(&load_kg)) {
            return Err(AxisError::Load(load_kg));
        }
        let m = &preset.motor;
        let f = &preset.friction;
        let l = &preset.load;
        let per = load_kg / 20.0;
        let k_static = 1.0 + l.static_per_20_kg * per;
        let k_coulomb = 1.0 + l.coulomb_per_20_kg * per;
        let k_inertia = 1.0 + l.inertia_per_20_kg * per;
        let k_viscous = 1.0 + l.viscous_per_20_kg * per;
        let screw_ratio = preset.screw.lead_mm * 1e-3 / (2.0 * std::f64::consts::PI);
        let inertia = m.inertia_kg_m2 * k_inertia;
        let stiffness = Sided::new(f.stiffness_forward_n_m_per_rad, f.stiffness_backward_n_m_per_rad);
        // sigma_1 from the damping ratio of the presliding oscillator sqrt(K_s / J), averaged
        // over the two sides' stiffness.
        let k_mean = 0.5 * (stiffness.forward + stiffness.backward);
        let friction = ElastoPlastic {
            stiffness,
            static_level: Sided::new(f.static_forward_n_m, f.static_backward_n_m).scaled(k_static),
            coulomb: Sided::new(f.coulomb_forward_n_m, f.coulomb_backward_n_m).scaled(k_coulomb),
            stribeck_velocity: f.stribeck_velocity_mm_per_s * 1e-3 / screw_ratio,
            damping: 2.0 * f.presliding_damping_ratio * (k_mean * inertia).sqrt(),
            elastic_fraction: f.elastic_fraction,
        };
        friction.validate().map_err(|source| AxisError::Friction { preset: preset.name.clone(), source })?;
        let substeps = (1e6 / preset.control.sample_rate_hz / preset.physics.step_us).round() as usize;
        Ok(BallScrewParams {
            name: preset.name.clone(),
            amplifier_gain: m.amplifier_gain,
            amplifier_max_input: m.amplifier_max_input_v,
            back_emf: m.back_emf_v_s_per_rad,
            torque_constant: m.torque_constant_n_m_per_a,
            resistance: m.resistance_ohm,
            inductance: m.inductance_mh * 1e-3,
            inertia,
            viscous: Sided::new(m.viscous_forward_n_m_s_per_rad, m.viscous_backward_n_m_s_per_rad).scaled(k_viscous),
            screw_ratio,
            travel: preset.screw.travel_mm * 1e-3,
            home: preset.screw.home_mm * 1e-3,
            friction,
            breakaway_spread: f.breakaway_spread,
            breakaway_correlation: f.breakaway_correlation_um * 1e-6,
            sensor_range: preset.position_sensor.range_mm * 1e-3,
            sensor_resolution: preset.position_sensor.resolution_um * 1e-6,
            sensor_quantum: preset.position_sensor.quantum_um * 1e-6,
            sensor_noise: preset.position_sensor.noise_um * 1e-6,
            encoder_counts: preset.encoder.counts_per_rev,
            sample_rate: preset.control.sample_rate_hz,
            substeps: substeps.max(1),
            load_kg,
        })
    }

    /// The built-in `ppr-ballscrew` preset with `load_kg` on the table.
    pub fn paper(load_kg: f64) -> Result<BallScrewParams, AxisError> {
        let preset = ringcenter_presets::load_axis("ppr-ballscrew").expect("the built-in ppr-ballscrew preset parses (checked by the presets' tests)");
        BallScrewParams::from_preset(&preset, load_kg)
    }

    /// Sample period, s.
    pub fn period(&self) -> f64 {
        1.0 / self.sample_rate
    }

    /// Amplifier input that holds the breakaway torque at rest on the side of `dir`,
    /// u_s = T_s R / (K_A K_T) (paper eq. 5), V.
    pub fn breakaway_command(&self, dir: f64) -> f64 {
        self.friction.static_level.of(dir) * self.resistance / (self.amplifier_gain * self.torque_constant)
    }

    /// Undamped natural frequency (rad/s) and damping ratio of the frictionless loop under a
    /// proportional gain `kp` (V/m), inductance neglected (paper eq. 8-9).
    pub fn p_loop(&self, kp: f64, dir: f64) -> (f64, f64) {
        let rj = self.resistance * self.inertia;
        let wn = (kp * self.amplifier_gain * self.torque_constant * self.screw_ratio / rj).sqrt();
        let zeta = (self.back_emf * self.torque_constant + self.resistance * self.viscous.of(dir)) / (2.0 * rj * wn);
        (wn, zeta)
    }

    /// Presliding travel per volt of steady command at rest, K_A K_T G_r / (R K_s) (eq. 24), m/V.
    pub fn presliding_gain(&self, dir: f64) -> f64 {
        self.amplifier_gain * self.torque_constant * self.screw_ratio / (self.resistance * self.friction.stiffness.of(dir))
    }

    /// Drop the spread of breakaway along the travel (for identification runs).
    pub fn uniform(mut self) -> BallScrewParams {
        self.breakaway_spread = 0.0;
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_notes_closed_forms() {
        // SEED-NOTES section 9: w_n = 57.33 rad/s, zeta 0.847 / 0.689, breakaway control
        // 42 / 64 mV, presliding gain about 92 / 84 um/V.
        let p = BallScrewParams::paper(0.0).unwrap();
        let (wn, zf) = p.p_loop(1000.0, 1.0);
        let (_, zb) = p.p_loop(1000.0, -1.0);
        assert!((wn - 57.33).abs() < 0.01 && (zf - 0.847).abs() < 0.001 && (zb - 0.689).abs() < 0.001, "{wn} {zf} {zb}");
        assert!((p.breakaway_command(1.0) - 0.0422).abs() < 0.0002, "{}", p.breakaway_command(1.0));
        assert!((p.breakaway_command(-1.0) - 0.0643).abs() < 0.0002);
        assert!((p.presliding_gain(1.0) - 92e-6).abs() < 1e-6 && (p.presliding_gain(-1.0) - 84e-6).abs() < 1e-6);
        assert_eq!(p.substeps, 80);
    }

    #[test]
    fn load_rule_of_the_robustness_test() {
        let a = BallScrewParams::paper(0.0).unwrap();
        let b = BallScrewParams::paper(20.0).unwrap();
        assert!((b.friction.static_level.forward / a.friction.static_level.forward - 1.12).abs() < 1e-12);
        assert!((b.friction.coulomb.backward / a.friction.coulomb.backward - 1.05).abs() < 1e-12);
        assert!((b.inertia / a.inertia - 1.02).abs() < 1e-12);
        assert!(matches!(BallScrewParams::paper(f64::NAN), Err(AxisError::Load(_))));
        assert!(matches!(BallScrewParams::paper(-1.0), Err(AxisError::Load(_))));
    }
}
