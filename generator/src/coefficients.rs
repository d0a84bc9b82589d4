//! Conversions between physical scattering coefficients and the table's optical parameters.

/// Optical parameters that index a table: reduced extinction σ't (1/length) and reduced
/// single-scattering albedo α' = σ's/σ't.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Optical {
    /// Reduced extinction coefficient σ't = σa + (1 − g)σs, in 1/length.
    pub sigma_t_prime: f64,
    /// Reduced albedo α' ∈ [0, 1].
    pub albedo: f64,
}

/// Physical coefficients of a homogeneous medium, in 1/length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Coefficients {
    /// Absorption coefficient σa.
    pub sigma_a: f64,
    /// Scattering coefficient σs.
    pub sigma_s: f64,
    /// Henyey–Greenstein anisotropy g ∈ (−1, 1).
    pub g: f64,
}

impl Coefficients {
    /// σ't and α' from (σa, σs, g).
    ///
    /// ```
    /// # use bssrdf_generator::coefficients::Coefficients;
    /// let o = Coefficients { sigma_a: 0.1, sigma_s: 1.8, g: 0.5 }.optical();
    /// assert!((o.sigma_t_prime - 1.0).abs() < 1e-12 && (o.albedo - 0.9).abs() < 1e-12);
    /// ```
    pub fn optical(&self) -> Optical {
        let sigma_s_prime = (1.0 - self.g) * self.sigma_s;
        let sigma_t_prime = self.sigma_a + sigma_s_prime;
        let albedo = if sigma_t_prime > 0.0 {
            sigma_s_prime / sigma_t_prime
        } else {
            0.0
        };
        Optical {
            sigma_t_prime,
            albedo,
        }
    }
}

impl Optical {
    /// The physical coefficients for anisotropy `g` (σs = σ's/(1 − g)).
    pub fn coefficients(&self, g: f64) -> Coefficients {
        let sigma_s_prime = self.albedo * self.sigma_t_prime;
        Coefficients {
            sigma_a: self.sigma_t_prime - sigma_s_prime,
            sigma_s: sigma_s_prime / (1.0 - g),
            g,
        }
    }
}

/// In optical units (σ't = 1): the single-scattering coefficients (σs, σt) for albedo α'
/// and anisotropy g, i.e. σa = 1 − α', σs = α'/(1 − g), σt = σa + σs.
pub fn unreduced(albedo: f64, g: f64) -> (f64, f64) {
    let sigma_s = albedo / (1.0 - g);
    (sigma_s, (1.0 - albedo) + sigma_s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip() {
        let c = Coefficients {
            sigma_a: 0.032,
            sigma_s: 0.74 / 0.2,
            g: 0.8,
        };
        let o = c.optical();
        assert!((o.sigma_t_prime - 0.772).abs() < 1e-12);
        let back = o.coefficients(0.8);
        assert!((back.sigma_a - c.sigma_a).abs() < 1e-12);
        assert!((back.sigma_s - c.sigma_s).abs() < 1e-12);
    }
}
