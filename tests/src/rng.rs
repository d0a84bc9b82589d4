//! xorshift64*: a fixed-seed generator for the robustness tests, so failures reproduce.

/// The generator's state (any nonzero seed).
#[derive(Clone, Debug)]
pub struct Rng(pub u64);

impl Rng {
    /// The next 64 random bits (an endless generator, not an `Iterator`).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    /// Uniform in [0, n) (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    /// Log-uniform in [lo, hi) (0 < lo).
    pub fn log(&mut self, lo: f64, hi: f64) -> f64 {
        lo * (hi / lo).powf(self.unit())
    }
    /// One element of `v` (non-empty).
    pub fn pick<T: Copy>(&mut self, v: &[T]) -> T {
        v[self.below(v.len())]
    }
    /// A value in [lo, hi], a quarter of the time each end (log-uniform inside when `log`
    /// and lo > 0).
    pub fn edgy(&mut self, lo: f64, hi: f64, log: bool) -> f64 {
        match self.next() % 4 {
            0 => lo,
            1 => hi,
            _ if log && lo > 0.0 => self.log(lo, hi),
            _ => self.range(lo, hi),
        }
    }
}
