//! Elasto-plastic bristle friction (Dupont, Hayward, Armstrong and Altpeter 2002) with
//! direction-dependent levels: the presliding law of the PPR paper's ball-screw table
//! (PPR paper sec. 3.5.1, Table 1; SEED-NOTES sections 8 and 9).
//!
//! Why this law and not LuGre: below breakaway the bristle is a pure spring (no yielding
//! while |z| <= z_ba, and when the load turns back), so a table under a constant torque below
//! breakaway comes to rest and stays there; LuGre keeps yielding and creeps (see the test at
//! the end). Between z_ba and the steady deflection part of the travel is plastic, so loading
//! towards breakaway leaves a small permanent displacement, as real presliding does. Units
//! are generalised (N and m, or N m and rad); the stiffness and the levels depend on the side
//! (sign of the deflection or of the velocity), as the paper's Table 1 has them.

/// A value for each direction of motion: `forward` for positive velocity or deflection,
/// `backward` for negative, both as magnitudes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sided {
    pub forward: f64,
    pub backward: f64,
}

impl Sided {
    pub const fn new(forward: f64, backward: f64) -> Sided {
        Sided { forward, backward }
    }
    /// The magnitude for the direction of `s` (zero counts as forward).
    pub fn of(&self, s: f64) -> f64 {
        if s >= 0.0 {
            self.forward
        } else {
            self.backward
        }
    }
    pub fn scaled(&self, k: f64) -> Sided {
        Sided::new(self.forward * k, self.backward * k)
    }
}

/// Parameters that cannot give a physical friction law.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrictionError {
    #[error("friction parameter `{name}` must be a finite number above 0, got {value}")]
    NotPositive { name: &'static str, value: f64 },
    #[error("static level {static_level} ({side}) is below the Coulomb level {coulomb}")]
    StaticBelowCoulomb { side: &'static str, static_level: f64, coulomb: f64 },
    #[error("elastic fraction must lie in [0, 1), got {0}")]
    ElasticFraction(f64),
}

/// Elasto-plastic friction: F = sigma_0 z + sigma_1 dz/dt, dz/dt = v [1 - alpha(z, v) z / z_ss(v)].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ElastoPlastic {
    /// Tangential (bristle) stiffness sigma_0, by the sign of the deflection.
    pub stiffness: Sided,
    /// Static (breakaway) level F_s.
    pub static_level: Sided,
    /// Coulomb level F_c.
    pub coulomb: Sided,
    /// Stribeck velocity: the level falls from F_s to F_c over about this speed.
    pub stribeck_velocity: f64,
    /// Bristle damping sigma_1 (acts on dz/dt, so only in presliding).
    pub damping: f64,
    /// Purely elastic part of the travel: z_ba(v) = fraction * |z_ss(v)|. Dupont et al. take
    /// z_ba constant below F_c / sigma_0; with F_c under half of F_s (the paper's table) that
    /// leaves most of the presliding travel plastic and doubles the presliding range. Scaling
    /// z_ba with the steady deflection keeps their condition z_ba < z_ss(v) at every speed
    /// while the contact stays elastic up to near breakaway at the low speeds of presliding.
    pub elastic_fraction: f64,
}

impl ElastoPlastic {
    pub fn validate(&self) -> Result<(), FrictionError> {
        let pos = |name, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(())
            } else {
                Err(FrictionError::NotPositive { name, value })
            }
        };
        pos("stiffness.forward", self.stiffness.forward)?;
        pos("stiffness.backward", self.stiffness.backward)?;
        pos("coulomb.forward", self.coulomb.forward)?;
        pos("coulomb.backward", self.coulomb.backward)?;
        pos("stribeck_velocity", self.stribeck_velocity)?;
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return Err(FrictionError::NotPositive { name: "damping", value: self.damping });
        }
        for (side, s, c) in [("forward", self.static_level.forward, self.coulomb.forward), ("backward", self.static_level.backward, self.coulomb.backward)] {
            if !(s.is_finite() && s >= c) {
                return Err(FrictionError::StaticBelowCoulomb { side, static_level: s, coulomb: c });
            }
        }
        if !(self.elastic_fraction >= 0.0 && self.elastic_fraction < 1.0) {
            return Err(FrictionError::ElasticFraction(self.elastic_fraction));
        }
        Ok(())
    }

    /// Magnitude of the steady sliding level at velocity `v`, with both levels multiplied by
    /// `scale` (a spread along the travel, a load).
    pub fn stribeck(&self, v: f64, scale: f64) -> f64 {
        let x = v / self.stribeck_velocity;
        let (fs, fc) = (self.static_level.of(v) * scale, self.coulomb.of(v) * scale);
        fc + (fs - fc) * (-x * x).exp()
    }

    /// Signed steady-state deflection z_ss(v) = sign(v) g(v) / sigma_0.
    pub fn steady_deflection(&self, v: f64, scale: f64) -> f64 {
        v.signum() * self.stribeck(v, scale) / self.stiffness.of(v)
    }

    /// Largest deflection the contact holds at rest on the side of `s`: F_s / sigma_0.
    pub fn breakaway_deflection(&self, s: f64, scale: f64) -> f64 {
        self.static_level.of(s) * scale / self.stiffness.of(s)
    }

    /// The plastic share alpha(z, v) in [0, 1].
    ///
    /// It is decided by the force the contact transmits, not by the deflection alone: while
    /// the contact is elastic (alpha = 0, dz/dt = v) that force is sigma_0 z + sigma_1 v, and
    /// static friction means the contact slips once that force reaches the static level
    /// (the PPR paper's eq. 5 measures T_s as the torque that starts the table moving). Dupont
    /// et al. use |z| alone; with a bristle damping sigma_1 of the order of sqrt(sigma_0 m)
    /// a fast load (a 4 ms pulse) then passes up to twice the static level through the damper
    /// for several milliseconds without any slip, and the pulse springs back instead of
    /// breaking away. At rest (v = 0) both criteria are the same, so holding below breakaway
    /// is unchanged.
    pub fn alpha(&self, z: f64, v: f64, scale: f64) -> f64 {
        self.alpha_below(z, v, self.steady_deflection(v, scale).abs())
    }

    /// The plastic share with the contact's largest deflection `z_max` given: the steady
    /// deflection of the Stribeck curve for [`alpha`](Self::alpha), the static level's
    /// F_s / sigma_0 for [`presliding_rate`](Self::presliding_rate).
    fn alpha_below(&self, z: f64, v: f64, z_max: f64) -> f64 {
        if v == 0.0 || (z >= 0.0) != (v > 0.0) {
            // At rest, or unloading: the bristle springs back elastically.
            return 0.0;
        }
        let z_ba = self.elastic_fraction * z_max;
        // Deflection equivalent of the transmitted force sigma_0 z + sigma_1 v (same sign as z).
        let a = z.abs() + self.damping * v.abs() / self.stiffness.of(z);
        if a <= z_ba {
            0.0
        } else if a >= z_max {
            1.0
        } else {
            let mid = 0.5 * (z_max + z_ba);
            0.5 * (std::f64::consts::PI * (a - mid) / (z_max - z_ba)).sin() + 0.5
        }
    }

    /// Bristle rate dz/dt at deflection `z` and velocity `v`.
    pub fn bristle_rate(&self, z: f64, v: f64, scale: f64) -> f64 {
        let alpha = self.alpha(z, v, scale);
        if alpha == 0.0 {
            return v;
        }
        v * (1.0 - alpha * z / self.steady_deflection(v, scale))
    }

    /// Bristle rate of a contact that has not slipped since it last stuck (presliding):
    /// the same elasto-plastic rate, but against the static level F_s / sigma_0 whatever the
    /// presliding speed, so that breakaway does not depend on how fast the load rises. With a
    /// Stribeck velocity as small as the PPR paper's Fig 1 law (0.05 mm/s), the presliding
    /// speed itself (tens of um/s) would otherwise lower z_ss(v) toward F_c / sigma_0 and the
    /// contact would turn plastic, and run away, well below breakaway. Integrators that use
    /// this keep an explicit sliding mode for the Stribeck curve after breakaway.
    pub fn presliding_rate(&self, z: f64, v: f64, scale: f64) -> f64 {
        let z_max = self.breakaway_deflection(v, scale);
        let alpha = self.alpha_below(z, v, z_max);
        if alpha == 0.0 {
            return v;
        }
        v * (1.0 - alpha * z.abs() / z_max)
    }

    /// Whether a presliding contact at deflection `z` moving at `v` transmits its static
    /// level, sigma_0 |z| + sigma_1 |v| >= F_s while loading: where the plastic share reaches
    /// 1 and the contact breaks away (the PPR paper's eq. 5 defines T_s so).
    pub fn breaks_away(&self, z: f64, v: f64, scale: f64) -> bool {
        v != 0.0 && (z >= 0.0) == (v > 0.0) && self.alpha_below(z, v, self.breakaway_deflection(v, scale)) >= 1.0
    }

    /// Friction force (or torque) opposing the motion: sigma_0 z + sigma_1 dz/dt.
    pub fn force(&self, z: f64, z_rate: f64) -> f64 {
        self.stiffness.of(z) * z + self.damping * z_rate
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::friction::lugre::LuGre;

    fn reference() -> ElastoPlastic {
        // The LuGre reference set of SEED-NOTES section 9, symmetric.
        ElastoPlastic {
            stiffness: Sided::new(1e5, 1e5),
            static_level: Sided::new(1.5, 1.5),
            coulomb: Sided::new(1.0, 1.0),
            stribeck_velocity: 1e-3,
            damping: 316.227_766_016_837_9,
            elastic_fraction: 0.7,
        }
    }

    /// Unit mass pushed by the force `f(t)` through a dynamic friction law, RK4 at 1 us;
    /// returns the displacement after `t` seconds.
    fn push(f: impl Fn(f64) -> f64, t: f64, rate: impl Fn(f64, f64) -> f64, force: impl Fn(f64, f64) -> f64) -> f64 {
        let dt = 1e-6;
        let deriv = |time: f64, s: [f64; 3]| {
            let (v, z) = (s[1], s[2]);
            let zd = rate(z, v);
            [v, f(time) - force(z, zd) - 0.4 * v, zd]
        };
        let mut s = [0.0; 3];
        for k in 0..(t / dt).round() as usize {
            let t0 = k as f64 * dt;
            let k1 = deriv(t0, s);
            let k2 = deriv(t0 + 0.5 * dt, std::array::from_fn(|i| s[i] + 0.5 * dt * k1[i]));
            let k3 = deriv(t0 + 0.5 * dt, std::array::from_fn(|i| s[i] + 0.5 * dt * k2[i]));
            let k4 = deriv(t0 + dt, std::array::from_fn(|i| s[i] + dt * k3[i]));
            s = std::array::from_fn(|i| s[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
        }
        s[0]
    }

    #[test]
    fn holds_under_a_vibrating_load_where_lugre_ratchets() {
        // A bias with a 20 Hz vibration, peak 0.6 N: below F_c = 1 N, inside the elastic
        // travel of the elasto-plastic law. Dupont et al. 2002 show LuGre drifting under
        // exactly this kind of load; a contact that drifts would decide where a table stops.
        let load = |t: f64| 0.3 + 0.3 * (2.0 * std::f64::consts::PI * 20.0 * t).sin();
        let ep = reference();
        let x1 = push(load, 0.25, |z, v| ep.bristle_rate(z, v, 1.0), |z, zd| ep.force(z, zd));
        let x2 = push(load, 0.5, |z, v| ep.bristle_rate(z, v, 1.0), |z, zd| ep.force(z, zd));
        assert!((x2 - x1).abs() < 1e-10, "elasto-plastic drifted {} m in 5 cycles", x2 - x1);
        let l = LuGre::REFERENCE;
        let y1 = push(load, 0.25, |z, v| l.bristle_rate(z, v), |z, zd| l.stiffness * z + l.damping * zd);
        let y2 = push(load, 0.5, |z, v| l.bristle_rate(z, v), |z, zd| l.stiffness * z + l.damping * zd);
        assert!(y2 - y1 > 1e-8, "LuGre was expected to drift, moved {}", y2 - y1);
    }

    #[test]
    fn holds_a_constant_load_below_breakaway() {
        let ep = reference();
        let ramp = |t: f64| 1.2 * (t / 0.05).min(1.0);
        // The plastic share settles slowly (its stiffness is low near breakaway); once it has,
        // the contact holds: no creep from 0.2 s to 0.4 s.
        let x1 = push(ramp, 0.2, |z, v| ep.bristle_rate(z, v, 1.0), |z, zd| ep.force(z, zd));
        let x2 = push(ramp, 0.4, |z, v| ep.bristle_rate(z, v, 1.0), |z, zd| ep.force(z, zd));
        assert!((x2 - x1).abs() < 1e-12, "crept {} m", x2 - x1);
        assert!(x2 < 3.0 * ep.breakaway_deflection(1.0, 1.0), "held at {x2}");
    }

    #[test]
    fn slides_above_breakaway_and_reaches_the_coulomb_level() {
        let ep = reference();
        let x = push(|_| 1.6, 0.2, |z, v| ep.bristle_rate(z, v, 1.0), |z, zd| ep.force(z, zd));
        assert!(x > 1e-3, "moved only {x}");
        // Steady deflection at speed carries the Coulomb level.
        let z = ep.steady_deflection(0.1, 1.0);
        assert!((ep.force(z, 0.0) - 1.0).abs() < 1e-9);
    }

    #[test]
    fn the_contact_slips_once_its_transmitted_force_reaches_the_static_level() {
        // Elastic (alpha = 0) while sigma_0 z + sigma_1 v stays below the elastic share of F_s;
        // fully plastic once it reaches F_s, however small the deflection is.
        let ep = reference();
        let v = 1e-4; // well below the Stribeck velocity: the level is about F_s
        let z_s = ep.steady_deflection(v, 1.0);
        assert_eq!(ep.alpha(0.1 * z_s, v, 1.0), 0.0);
        // At v = v_s the damper carries sigma_1 v: a deflection that short of z_ss by exactly
        // that much transmits the full level and slips, although by deflection alone it would
        // still be nearly elastic (0.73 z_ss, just past z_ba = 0.7 z_ss).
        let v = ep.stribeck_velocity;
        let z = ep.steady_deflection(v, 1.0) - ep.damping * v / ep.stiffness.forward;
        assert!(z > 0.72 * ep.steady_deflection(v, 1.0));
        assert_eq!(ep.alpha(z * (1.0 + 1e-9), v, 1.0), 1.0);
        assert_eq!(ep.alpha(0.5 * z, v, 1.0), 0.0);
    }

    #[test]
    fn direction_dependent_levels_and_unloading_is_elastic() {
        let mut ep = reference();
        ep.static_level = Sided::new(0.44, 0.67);
        ep.coulomb = Sided::new(0.20, 0.41);
        ep.stiffness = Sided::new(72.0, 79.0);
        assert!((ep.breakaway_deflection(1.0, 1.0) - 0.44 / 72.0).abs() < 1e-15);
        assert!((ep.breakaway_deflection(-1.0, 1.0) - 0.67 / 79.0).abs() < 1e-15);
        assert!((ep.steady_deflection(-1.0, 1.0) + 0.41 / 79.0).abs() < 1e-12);
        // Deflected forward, moving back: pure spring.
        assert_eq!(ep.bristle_rate(0.005, -0.1, 1.0), -0.1);
        assert!(ep.validate().is_ok());
        ep.static_level.forward = 0.1;
        assert!(matches!(ep.validate(), Err(FrictionError::StaticBelowCoulomb { side: "forward", .. })));
    }
}
