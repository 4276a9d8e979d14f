//! The LuGre bristle friction law (Canudas de Wit et al. 1995; SEED-NOTES section 9, "LuGre
//! reference"). Kept as the reference dynamic law: its steady state is checked against the
//! published values, and its drift under a constant load below breakaway (the bristle keeps
//! yielding, so the body creeps) is why the ball-screw twin uses [`super::elastoplastic`].

/// LuGre parameters for one contact (generalised units: N and m, or N m and rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LuGre {
    /// Bristle stiffness sigma_0.
    pub stiffness: f64,
    /// Bristle damping sigma_1.
    pub damping: f64,
    /// Viscous coefficient sigma_2.
    pub viscous: f64,
    /// Coulomb level F_c.
    pub coulomb: f64,
    /// Static level F_s.
    pub static_level: f64,
    /// Stribeck velocity v_s.
    pub stribeck_velocity: f64,
}

impl LuGre {
    /// The published parameter set (Canudas de Wit et al. 1995, Table I), unit mass.
    pub const REFERENCE: LuGre =
        LuGre { stiffness: 1e5, damping: 316.227_766_016_837_9, viscous: 0.4, coulomb: 1.0, static_level: 1.5, stribeck_velocity: 1e-3 };

    /// Stribeck curve g(v) = F_c + (F_s - F_c) exp(-(v / v_s)^2).
    pub fn stribeck(&self, v: f64) -> f64 {
        let x = v / self.stribeck_velocity;
        self.coulomb + (self.static_level - self.coulomb) * (-x * x).exp()
    }

    /// Bristle rate dz/dt = v - sigma_0 |v| z / g(v).
    pub fn bristle_rate(&self, z: f64, v: f64) -> f64 {
        v - self.stiffness * v.abs() * z / self.stribeck(v)
    }

    /// Friction force F = sigma_0 z + sigma_1 dz/dt + sigma_2 v.
    pub fn force(&self, z: f64, v: f64) -> f64 {
        self.stiffness * z + self.damping * self.bristle_rate(z, v) + self.viscous * v
    }

    /// Steady-state friction at constant velocity, F_ss(v) = g(v) sign(v) + sigma_2 v.
    pub fn steady_force(&self, v: f64) -> f64 {
        self.stribeck(v) * v.signum() + self.viscous * v
    }

    /// Exact bristle update over `dt` at frozen velocity `v`: the bristle ODE is linear then,
    /// so z relaxes exponentially to z_ss = g(v) sign(v) / sigma_0 without a stiff step limit.
    pub fn bristle_step(&self, z: f64, v: f64, dt: f64) -> f64 {
        if v == 0.0 {
            return z;
        }
        let g = self.stribeck(v);
        let z_ss = g * v.signum() / self.stiffness;
        z_ss + (z - z_ss) * (-self.stiffness * v.abs() * dt / g).exp()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steady_state_matches_the_published_values() {
        // SEED-NOTES section 9: F_ss = 1.389600 N at 0.0005 m/s, 1.184340 at 0.001,
        // 1.009958 at 0.002, 1.002000 at 0.005, 1.040000 at 0.1.
        let l = LuGre::REFERENCE;
        for (v, f) in [(0.0005, 1.389600), (0.001, 1.184340), (0.002, 1.009958), (0.005, 1.002000), (0.1, 1.040000)] {
            assert!((l.steady_force(v) - f).abs() < 5e-7, "v {v}: {} against {f}", l.steady_force(v));
        }
    }

    #[test]
    fn exact_bristle_step_reaches_the_steady_deflection() {
        let l = LuGre::REFERENCE;
        let z = l.bristle_step(0.0, 0.1, 1.0);
        assert!((l.stiffness * z - l.stribeck(0.1)).abs() < 1e-12);
        // Small steps compose to one large step (exactness at frozen velocity).
        let mut zs = 0.0;
        for _ in 0..100 {
            zs = l.bristle_step(zs, 0.01, 1e-6);
        }
        assert!((zs - l.bristle_step(0.0, 0.01, 1e-4)).abs() < 1e-15);
    }
}
