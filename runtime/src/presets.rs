//! Measured materials (Jensen et al. 2001), selectable by name.
//!
//! The values are `data/jensen2001-materials.csv` (in this crate), in mm⁻¹; a test checks the
//! two agree. Build a [`Material`](crate::Material) from one with
//! [`Material::from_preset`](crate::Material::from_preset).

/// One measured material: reduced scattering and absorption per RGB channel, in mm⁻¹.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Preset {
    /// Name as in the CSV (`skin1`, `marble`, …).
    pub name: &'static str,
    /// Reduced scattering coefficient σ's = (1 − g) σs per channel, mm⁻¹.
    pub sigma_s_prime: [f32; 3],
    /// Absorption coefficient σa per channel, mm⁻¹.
    pub sigma_a: [f32; 3],
    /// Relative index of refraction η = n_inside / n_outside.
    pub eta: f32,
}

/// The length unit of every preset's coefficients (and so of radii computed from them).
pub const PRESET_UNIT: &str = "mm";

/// Every preset, in the CSV's order.
pub const PRESETS: [Preset; 11] = [
    Preset {
        name: "apple",
        sigma_s_prime: [2.29, 2.39, 1.97],
        sigma_a: [0.003, 0.0034, 0.046],
        eta: 1.3,
    },
    Preset {
        name: "chicken1",
        sigma_s_prime: [0.15, 0.21, 0.38],
        sigma_a: [0.015, 0.077, 0.19],
        eta: 1.3,
    },
    Preset {
        name: "chicken2",
        sigma_s_prime: [0.19, 0.25, 0.32],
        sigma_a: [0.018, 0.088, 0.2],
        eta: 1.3,
    },
    Preset {
        name: "cream",
        sigma_s_prime: [7.38, 5.47, 3.15],
        sigma_a: [0.0002, 0.0028, 0.0163],
        eta: 1.3,
    },
    Preset {
        name: "ketchup",
        sigma_s_prime: [0.18, 0.07, 0.03],
        sigma_a: [0.061, 0.97, 1.45],
        eta: 1.3,
    },
    Preset {
        name: "marble",
        sigma_s_prime: [2.19, 2.62, 3.0],
        sigma_a: [0.0021, 0.0041, 0.0071],
        eta: 1.5,
    },
    Preset {
        name: "potato",
        sigma_s_prime: [0.68, 0.7, 0.55],
        sigma_a: [0.0024, 0.009, 0.12],
        eta: 1.3,
    },
    Preset {
        name: "skimmilk",
        sigma_s_prime: [0.7, 1.22, 1.9],
        sigma_a: [0.0014, 0.0025, 0.0142],
        eta: 1.3,
    },
    Preset {
        name: "skin1",
        sigma_s_prime: [0.74, 0.88, 1.01],
        sigma_a: [0.032, 0.17, 0.48],
        eta: 1.3,
    },
    Preset {
        name: "skin2",
        sigma_s_prime: [1.09, 1.59, 1.79],
        sigma_a: [0.013, 0.07, 0.145],
        eta: 1.3,
    },
    Preset {
        name: "wholemilk",
        sigma_s_prime: [2.55, 3.21, 3.77],
        sigma_a: [0.0011, 0.0024, 0.014],
        eta: 1.3,
    },
];

impl Preset {
    /// The preset called `name` (ASCII case-insensitive), if any.
    ///
    /// ```
    /// let skin = bssrdf_runtime::Preset::by_name("skin1").unwrap();
    /// assert_eq!(skin.eta, 1.3);
    /// assert!(bssrdf_runtime::Preset::by_name("unobtainium").is_none());
    /// ```
    pub fn by_name(name: &str) -> Option<&'static Preset> {
        PRESETS.iter().find(|p| p.name.eq_ignore_ascii_case(name))
    }

    /// Reduced extinction σ't = σa + σ's per channel, mm⁻¹.
    pub fn sigma_t_prime(&self) -> [f32; 3] {
        core::array::from_fn(|c| self.sigma_a[c] + self.sigma_s_prime[c])
    }

    /// Reduced albedo α' = σ's / σ't per channel.
    pub fn albedo(&self) -> [f32; 3] {
        let t = self.sigma_t_prime();
        core::array::from_fn(|c| self.sigma_s_prime[c] / t[c])
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use std::string::String;
    use std::vec::Vec;

    /// The constants above are the CSV, value for value (parsed as f32 like any reader would).
    #[test]
    fn presets_match_the_csv() {
        let csv = include_str!("../data/jensen2001-materials.csv");
        let mut lines = csv
            .lines()
            .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        assert_eq!(
            header,
            [
                "material",
                "sigma_s_prime_r",
                "sigma_s_prime_g",
                "sigma_s_prime_b",
                "sigma_a_r",
                "sigma_a_g",
                "sigma_a_b",
                "eta"
            ]
        );
        let mut names: Vec<String> = Vec::new();
        for line in lines {
            let f: Vec<&str> = line.split(',').collect();
            let v: Vec<f32> = f[1..].iter().map(|s| s.parse().unwrap()).collect();
            let p = Preset::by_name(f[0]).unwrap_or_else(|| panic!("{} missing", f[0]));
            assert_eq!(p.sigma_s_prime, [v[0], v[1], v[2]], "{}", p.name);
            assert_eq!(p.sigma_a, [v[3], v[4], v[5]], "{}", p.name);
            assert_eq!(p.eta, v[6], "{}", p.name);
            names.push(f[0].into());
        }
        assert_eq!(names.len(), PRESETS.len());
    }

    #[test]
    fn lookup_is_case_insensitive() {
        assert_eq!(Preset::by_name("SKIN1").unwrap().name, "skin1");
        assert!(Preset::by_name("").is_none());
    }
}
