//! Catmull-Rom interpolation on uniform grids, and typed views of the payload bytes.

use crate::format::{Precision, f32_at};

/// Catmull-Rom taps for position `s` (in node units) on a grid of `n ≥ 4` nodes: four node
/// indices and weights, with the missing neighbour at either end replaced by quadratic
/// extrapolation (p₋₁ = 3p₀ − 3p₁ + p₂) and folded into the weights, so the end intervals
/// keep second-order slopes (a linear ghost makes the slope at the end first-order, which is
/// what limits relative accuracy of a profile that starts like r). `s` is clamped into
/// [0, n − 1].
#[inline]
pub fn taps(s: f32, n: usize) -> ([usize; 4], [f32; 4]) {
    let last = n.saturating_sub(1);
    let s = if s.is_nan() {
        0.0
    } else {
        s.clamp(0.0, last as f32)
    };
    let i = (s as usize).min(last.saturating_sub(1));
    let t = s - i as f32;
    let (t2, t3) = (t * t, t * t * t);
    let mut w = [
        0.5 * (-t + 2.0 * t2 - t3),
        0.5 * (2.0 - 5.0 * t2 + 3.0 * t3),
        0.5 * (t + 4.0 * t2 - 3.0 * t3),
        0.5 * (-t2 + t3),
    ];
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

/// A row-major `rows × cols` grid of f16 or f32 values inside the table bytes.
#[derive(Clone, Copy, Debug)]
pub struct Grid<'a> {
    bytes: &'a [u8],
    cols: usize,
    precision: Precision,
}

impl<'a> Grid<'a> {
    /// A view of `bytes` (exactly the section).
    pub fn new(bytes: &'a [u8], cols: usize, precision: Precision) -> Self {
        Grid {
            bytes,
            cols,
            precision,
        }
    }

    /// Value at flat index `i` (0 when out of range, which validation rules out).
    #[inline]
    pub fn get(&self, i: usize) -> f32 {
        match self.precision {
            Precision::F16 => match self.bytes.get(2 * i..2 * i + 2) {
                Some(b) => half::f16::from_le_bytes([b[0], b[1]]).to_f32(),
                None => 0.0,
            },
            Precision::F32 => f32_at(self.bytes, 4 * i),
        }
    }

    /// Value at (row, col).
    #[inline]
    pub fn at(&self, row: usize, col: usize) -> f32 {
        self.get(row * self.cols + col)
    }

    /// Number of values.
    pub fn len(&self) -> usize {
        self.bytes.len() / self.precision.size()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Bicubic value: albedo taps across rows, Catmull-Rom along the row at column position `s`.
    #[inline]
    pub fn bicubic(&self, rows: &([usize; 4], [f32; 4]), s: f32) -> f32 {
        let (ci, cw) = taps(s, self.cols);
        let mut acc = 0.0;
        for k in 0..4 {
            let wr = rows.1[k];
            if wr == 0.0 {
                continue;
            }
            let base = rows.0[k] * self.cols;
            let mut v = 0.0;
            for j in 0..4 {
                v += cw[j] * self.get(base + ci[j]);
            }
            acc += wr * v;
        }
        acc
    }
}

/// `n` little-endian f32 values inside the table bytes.
#[derive(Clone, Copy, Debug)]
pub struct F32s<'a>(pub &'a [u8]);

impl F32s<'_> {
    /// Value `i` (0 when out of range).
    #[inline]
    pub fn get(&self, i: usize) -> f32 {
        f32_at(self.0, 4 * i)
    }
    /// Number of values.
    pub fn len(&self) -> usize {
        self.0.len() / 4
    }
    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    /// Σ wₖ·v[idx_k · stride + offset].
    #[inline]
    pub fn weighted(&self, taps: &([usize; 4], [f32; 4]), stride: usize, offset: usize) -> f32 {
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
}
