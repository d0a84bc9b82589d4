//! Catmull-Rom interpolation on uniform grids, and typed views of the payload bytes.

use crate::format::{Precision, f32_at};

/// Catmull-Rom taps for position `s` (in node units) on a grid of `n ≥ 4` nodes: four node
/// indices and weights, with the missing neighbour at either end replaced by quadratic
/// extrapolation (p₋₁ = 3p₀ − 3p₁ + p₂) and folded into the weights, so the end intervals
/// keep second-order slopes (a linear ghost makes the slope at the end first-order, which is
/// what limits relative accuracy of a profile that starts like r). `s` is clamped into
/// [0, n − 1].
#[inline(always)]
#[cfg(test)]
pub(crate) fn taps(s: f32, n: usize) -> ([usize; 4], [f32; 4]) {
    taps_on(s, n.saturating_sub(1) as f32, n)
}

/// [`taps`] with `last` = (n − 1) as f32 given (the hot paths keep it precomputed): no float
/// ↔ integer conversion of n, no NaN branch (max/min send NaN to 0), no saturating cast.
#[inline(always)]
pub(crate) fn taps_on(s: f32, last_f: f32, n: usize) -> ([usize; 4], [f32; 4]) {
    let last = n.saturating_sub(1);
    let s = s.max(0.0).min(last_f);
    let i = crate::math::floor_index(s).min(last.saturating_sub(1));
    let t = s - i as f32;
    let mut w = catmull_rom_weights(t);
    let mut idx = [i.saturating_sub(1), i, i + 1, i + 2];
    if i == 0 {
        w[1] += 3.0 * w[0];
        w[2] -= 3.0 * w[0];
        w[3] += w[0];
        w[0] = 0.0;
        idx[0] = 0;
    }
    if i + 2 > last {
        w[2] += 3.0 * w[3];
        w[1] -= 3.0 * w[3];
        w[0] += w[3];
        w[3] = 0.0;
        idx[3] = last;
    }
    (idx, w)
}

/// Catmull-Rom weights of the four nodes around fraction `t` ∈ [0, 1] of an interval.
#[inline(always)]
pub(crate) fn catmull_rom_weights(t: f32) -> [f32; 4] {
    let (t2, t3) = (t * t, t * t * t);
    [
        0.5 * (-t + 2.0 * t2 - t3),
        0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
        0.5 * (t + 4.0 * t2 - 3.0 * t3),
        0.5 * (-t2 + t3),
    ]
}

/// The quadratic ghost beyond an end, p₋₁ = 3p₀ − 3p₁ + p₂ (`p0` the end node, `p1`, `p2`
/// the next inwards): what [`taps`] folds into its end weights. Computed as 3(p₀ − p₁) + p₂:
/// one rounding fewer (p₀ − p₁ is exact for close nodes), and the form a GPU compiler keeps
/// (the shader's copy of 3p₀ − 3p₁ was factored into this by lavapipe, which rounds
/// differently, so 1 % of its inversions differed from the CPU's in the last bit).
#[inline]
pub(crate) fn end_ghost(p0: f32, p1: f32, p2: f32) -> f32 {
    3.0 * (p0 - p1) + p2
}

/// The same taps as [`taps`], as four *consecutive* columns starting at the returned index
/// (zero weight on the one that falls outside at either end), so a lookup reads one contiguous
/// run of four values. Needs `n ≥ 4`.
#[inline(always)]
#[cfg(test)]
pub(crate) fn taps_run(s: f32, n: usize) -> (usize, [f32; 4]) {
    taps_run_on(s, n.saturating_sub(1) as f32, n)
}

/// [`taps_run`] with `last` = (n − 1) as f32 given.
#[inline(always)]
pub(crate) fn taps_run_on(s: f32, last_f: f32, n: usize) -> (usize, [f32; 4]) {
    let (idx, w) = taps_on(s, last_f, n);
    if idx[0] == idx[1] {
        // First interval: columns 0, 1, 2 (the ghost folded into them), then a zero.
        (0, [w[1], w[2], w[3], 0.0])
    } else if idx[3] == idx[2] {
        // Last interval: columns last − 2 … last, then a zero; start one earlier.
        (idx[0].saturating_sub(1), [0.0, w[0], w[1], w[2]])
    } else {
        (idx[0], w)
    }
}

/// Coefficients [a, b, c, d] of the Catmull-Rom cubic a + t(b + t(c + t d)) between p1
/// (t = 0) and p2 (t = 1), its neighbours p0 and p3: the same function as the weights of
/// [`taps`] applied to the four values.
#[inline]
pub(crate) fn interval_cubic(p0: f32, p1: f32, p2: f32, p3: f32) -> [f32; 4] {
    [
        p1,
        0.5 * (p2 - p0),
        0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3),
        0.5 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3),
    ]
}

/// Coefficients [a, b, c, d] (f32) of the cubic a + t(b + t(c + t d)) through the values `f` at
/// t = 0, ⅓, ⅔, 1 (values only: no finite differences, whose rounding would dominate).
pub(crate) fn cubic_through_thirds(f: [f64; 4]) -> [f32; 4] {
    cubic_through_thirds_f64(f).map(|c| c as f32)
}

/// [`cubic_through_thirds`] in f64.
pub(crate) fn cubic_through_thirds_f64([f0, f1, f2, f3]: [f64; 4]) -> [f64; 4] {
    [
        f0,
        0.5 * (-11.0 * f0 + 18.0 * f1 - 9.0 * f2 + 2.0 * f3),
        4.5 * (2.0 * f0 - 5.0 * f1 + 4.0 * f2 - f3),
        4.5 * (-f0 + 3.0 * f1 - 3.0 * f2 + f3),
    ]
}

/// f16 bits to f32, exact for zero, subnormal and normal values (validation rules out ∞ and
/// NaN): the bits move to f32 position and the exponent bias is fixed by one multiply by 2¹¹²
/// (about twice as fast as a general conversion, which must branch on the class).
#[inline(always)]
pub(crate) fn f16_bits_to_f32(h: u16) -> f32 {
    let h = u32::from(h);
    let magnitude = f32::from_bits((h & 0x7fff) << 13) * f32::from_bits(0x7780_0000);
    // The sign bit moved into place (no branch).
    f32::from_bits(magnitude.to_bits() | ((h & 0x8000) << 16))
}

/// A row-major `rows × cols` grid of f16 or f32 values inside the table bytes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Grid<'a> {
    bytes: &'a [u8],
    cols: usize,
    /// cols − 1 as f32.
    last: f32,
    precision: Precision,
}

impl<'a> Grid<'a> {
    /// A view of `bytes` (exactly the section).
    pub(crate) fn new(bytes: &'a [u8], cols: usize, precision: Precision) -> Self {
        Grid {
            bytes,
            cols,
            last: cols.saturating_sub(1) as f32,
            precision,
        }
    }

    /// Value at flat index `i` (0 when out of range, which validation rules out), by the fast
    /// conversion that assumes the finite values validation guarantees.
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> f32 {
        match self.precision {
            Precision::F16 => match self.bytes.get(2 * i..2 * i + 2) {
                Some(b) => f16_bits_to_f32(u16::from_le_bytes([b[0], b[1]])),
                None => 0.0,
            },
            Precision::F32 => f32_at(self.bytes, 4 * i),
        }
    }

    /// Value at flat index `i` with a full conversion that keeps ∞ and NaN (for validation:
    /// the fast conversion of [`get`](Self::get) assumes finite values).
    pub(crate) fn get_checked(&self, i: usize) -> f32 {
        match self.precision {
            Precision::F16 => match self.bytes.get(2 * i..2 * i + 2) {
                Some(b) => half::f16::from_le_bytes([b[0], b[1]]).to_f32(),
                None => f32::NAN,
            },
            Precision::F32 => match self.bytes.get(4 * i..4 * i + 4) {
                Some(_) => f32_at(self.bytes, 4 * i),
                None => f32::NAN,
            },
        }
    }

    /// Value at (row, col).
    #[inline(always)]
    pub(crate) fn at(&self, row: usize, col: usize) -> f32 {
        self.get(row * self.cols + col)
    }

    /// Number of values.
    pub(crate) fn len(&self) -> usize {
        self.bytes.len() / self.precision.size()
    }

    /// Bicubic value: albedo taps across rows, Catmull-Rom along the row at column position `s`.
    ///
    /// Reads one run of four consecutive values per row (one bounds check each); the sum runs
    /// in the same order as over [`taps`], so the result is the same to the bit.
    #[inline(always)]
    pub(crate) fn bicubic(&self, rows: &([usize; 4], [f32; 4]), s: f32) -> f32 {
        let (c0, cw) = taps_run_on(s, self.last, self.cols);
        let mut acc = 0.0;
        for k in 0..4 {
            let wr = rows.1[k];
            if wr == 0.0 {
                continue;
            }
            let first = rows.0[k] * self.cols + c0;
            let v = match self.precision {
                Precision::F16 => match self.bytes.get(2 * first..2 * first + 8) {
                    Some(b) => {
                        let h = |j: usize| {
                            f16_bits_to_f32(u16::from_le_bytes([b[2 * j], b[2 * j + 1]]))
                        };
                        cw[0] * h(0) + cw[1] * h(1) + cw[2] * h(2) + cw[3] * h(3)
                    }
                    None => 0.0,
                },
                Precision::F32 => match self.bytes.get(4 * first..4 * first + 16) {
                    Some(b) => {
                        let f = |j: usize| f32_at(b, 4 * j);
                        cw[0] * f(0) + cw[1] * f(1) + cw[2] * f(2) + cw[3] * f(3)
                    }
                    None => 0.0,
                },
            };
            acc += wr * v;
        }
        acc
    }
}

/// `n` little-endian f32 values inside the table bytes.
#[derive(Clone, Copy, Debug)]
pub(crate) struct F32s<'a>(pub &'a [u8]);

impl F32s<'_> {
    /// Value `i` (0 when out of range).
    #[inline(always)]
    pub(crate) fn get(&self, i: usize) -> f32 {
        f32_at(self.0, 4 * i)
    }
    /// Number of values.
    pub(crate) fn len(&self) -> usize {
        self.0.len() / 4
    }
    /// Σ wₖ·v[idx_k · stride + offset].
    #[inline(always)]
    pub(crate) fn weighted(
        &self,
        taps: &([usize; 4], [f32; 4]),
        stride: usize,
        offset: usize,
    ) -> f32 {
        let mut acc = 0.0;
        for k in 0..4 {
            if taps.1[k] != 0.0 {
                acc += taps.1[k] * self.get(taps.0[k] * stride + offset);
            }
        }
        acc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_quadratics_everywhere() {
        let n = 10;
        let f = |x: f32| 0.5 * x * x * x - x * x + 2.0 * x - 1.0;
        let vals: [f32; 10] = core::array::from_fn(|i| f(i as f32));
        let eval = |s: f32| {
            let (i, w) = taps(s, n);
            (0..4).map(|k| w[k] * vals[i[k]]).sum::<f32>()
        };
        for s in [0.0, 1.0, 3.0, 9.0] {
            assert!((eval(s) - f(s)).abs() < 1e-4, "node {s}");
        }
        // Catmull-Rom reproduces quadratics exactly, and so do the quadratic ghosts at the ends.
        let g = |x: f32| x * x - 3.0 * x;
        let vals: [f32; 10] = core::array::from_fn(|i| g(i as f32));
        for s in [0.25, 0.5, 4.3, 8.6] {
            let (i, w) = taps(s, n);
            let v: f32 = (0..4).map(|k| w[k] * vals[i[k]]).sum();
            assert!((v - g(s)).abs() < 1e-4, "{s}: {v}");
        }
        // Weights always sum to one, whatever s is.
        for s in [f32::NAN, -5.0, 0.2, 8.7, 9.0, 1e30] {
            let (_, w) = taps(s, n);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{s}");
        }
    }

    #[test]
    fn f16_fast_conversion_is_exact_for_every_finite_value() {
        for h in 0..=u16::MAX {
            let x = half::f16::from_bits(h);
            if x.is_finite() {
                assert_eq!(
                    f16_bits_to_f32(h).to_bits(),
                    x.to_f32().to_bits(),
                    "{h:#06x}"
                );
            }
        }
    }

    #[test]
    fn run_taps_are_the_same_sum_as_index_taps() {
        // The contiguous-run form must give the same bits as summing over `taps` in order.
        for n in [4usize, 5, 10, 72] {
            let vals: [f32; 72] = core::array::from_fn(|i| 1.0 + libm::sinf(i as f32 * 0.37));
            for k in 0..=400 {
                let s = (n - 1) as f32 * k as f32 / 400.0;
                let (i, w) = taps(s, n);
                let mut a = 0.0f32;
                for j in 0..4 {
                    a += w[j] * vals[i[j]];
                }
                let (c0, wr) = taps_run(s, n);
                let b = wr[0] * vals[c0]
                    + wr[1] * vals[c0 + 1]
                    + wr[2] * vals[c0 + 2]
                    + wr[3] * vals[c0 + 3];
                assert_eq!(a.to_bits(), b.to_bits(), "n={n} s={s}");
            }
        }
    }
}
