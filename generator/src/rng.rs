//! SplitMix64, the one random-number generator of the generator: the Monte Carlo walker, the
//! χ² goodness-of-fit sampling and the tests all draw from it, each stream with a fixed seed
//! so that every result reproduces bit for bit.

/// SplitMix64: a tiny, well-mixed, seedable stream.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// Next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform f32 in [0, 1) with 24 random bits (what a renderer feeds `sample`).
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }
}
