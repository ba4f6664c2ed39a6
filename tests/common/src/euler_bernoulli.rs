//! Closed-form reference: Euler-Bernoulli cantilever (clamped at x = 0, free at x = L) under a
//! point load P(t) = P0 min(t / t0, 1) at x = a, by modal superposition.
//!
//! Modes phi_n(x) = cosh(b x) - cos(b x) - s_n (sinh(b x) - sin(b x)), with b_n L the roots of
//! cos(bL) cosh(bL) = -1 and s_n = (cosh b L + cos b L)/(sinh b L + sin b L); int phi^2 = L.
//! Each modal coordinate obeys q'' + w^2 q = P(t) phi(a) / (rho A L), w^2 = EI b^4 / (rho A),
//! whose response to the ramp-and-hold load is, with c = P0 phi(a) / (rho A L w^2 t0),
//!   q = c (t - sin(w t)/w)                              for t <= t0,
//!   q = c (t0 - (sin(w t) - sin(w (t - t0)))/w)         for t > t0.

#![allow(dead_code)]

/// An Euler-Bernoulli cantilever with a ramped point load.
pub struct Cantilever {
    pub length: f64,
    pub height: f64,
    pub width: f64,
    pub youngs_modulus: f64,
    pub density: f64,
    pub load_position: f64,
    pub peak_load: f64,
    pub rise_time: f64,
    pub modes: usize,
}

impl Cantilever {
    /// The beam of a cantilever scene (its first ply's glass, its force patch's ramp), `modes`
    /// modes.
    pub fn of_scene(s: &laminated_glass::scene::Scene, modes: usize) -> Cantilever {
        let g = s.plies[0].material;
        let p = s.force_patch.clone().expect("the cantilever's load");
        Cantilever {
            length: s.length,
            height: s.thickness(),
            width: s.width,
            youngs_modulus: g.youngs_modulus,
            density: g.density,
            load_position: p.x,
            peak_load: p.peak,
            rise_time: p.rise_time,
            modes,
        }
    }

    fn root(n: usize) -> f64 {
        let mut x = (2.0 * n as f64 - 1.0) * std::f64::consts::FRAC_PI_2;
        for _ in 0..100 {
            let f = x.cos() * x.cosh() + 1.0;
            let df = -x.sin() * x.cosh() + x.cos() * x.sinh();
            let dx = f / df;
            x -= dx;
            if dx.abs() < 1e-15 * x {
                break;
            }
        }
        x
    }

    fn shape(beta_l: f64, xi: f64) -> f64 {
        let s = (beta_l.cosh() + beta_l.cos()) / (beta_l.sinh() + beta_l.sin());
        let b = beta_l * xi;
        b.cosh() - b.cos() - s * (b.sinh() - b.sin())
    }

    /// Natural circular frequency of mode n (1-based), rad/s.
    pub fn omega(&self, n: usize) -> f64 {
        let bl = Self::root(n);
        let ei = self.youngs_modulus * self.width * self.height.powi(3) / 12.0;
        let rho_a = self.density * self.width * self.height;
        (bl / self.length).powi(2) * (ei / rho_a).sqrt()
    }

    /// y-deflection at x at time t, m.
    pub fn deflection(&self, x: f64, t: f64) -> f64 {
        let rho_a = self.density * self.width * self.height;
        let mut w = 0.0;
        for n in 1..=self.modes {
            let bl = Self::root(n);
            let om = self.omega(n);
            let phi_a = Self::shape(bl, self.load_position / self.length);
            let phi_x = Self::shape(bl, x / self.length);
            let c = self.peak_load * phi_a / (rho_a * self.length * om * om * self.rise_time);
            let q = if t <= self.rise_time {
                c * (t - (om * t).sin() / om)
            } else {
                c * (self.rise_time - ((om * t).sin() - (om * (t - self.rise_time)).sin()) / om)
            };
            w += phi_x * q;
        }
        w
    }

    /// Static tip deflection under P0 (for checking the series), m.
    pub fn static_deflection(&self, x: f64) -> f64 {
        let ei = self.youngs_modulus * self.width * self.height.powi(3) / 12.0;
        let a = self.load_position;
        let p = self.peak_load;
        if x <= a {
            p * x * x * (3.0 * a - x) / (6.0 * ei)
        } else {
            p * a * a * (3.0 * x - a) / (6.0 * ei)
        }
    }
}
