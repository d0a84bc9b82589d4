//! Probe-ray sampling of the separable BSSRDF (the scheme of King et al. 2013, as in pbrt-v3).
//!
//! To find entry points p_i around an exit point p_o on arbitrary geometry, pick a projection
//! axis of the shading frame (normal ½, tangent ¼, bitangent ¼), a colour channel (⅓ each) and a
//! point on the disk perpendicular to that axis (radius from the channel's radial
//! distribution, angle uniform), then intersect the scene with the chord of the sphere of
//! radius r_max through that point, parallel to the axis. Every hit is a candidate p_i.
//!
//! **Densities.** A radial density p(r) (per unit radius, ∫ p dr = 1) becomes a density on the
//! disk (per unit area) as p(r) / (2π r). A hit at offset d = p_i − p_o with surface normal n
//! is reached through axis a and channel c with area density
//! P(a) · P(c) · p_c(r_a) / (2π r_a) · |n · a|, where r_a is the length of d projected onto
//! the disk of a; the factor |n · a| converts disk area to surface area. [`Material::probe_pdf`]
//! sums this over the 3 axes and 3 channels. It is the density of finding p_i among the probe's
//! hits, so Σ over all hits of f(p_i)/pdf(p_i) is an unbiased estimate of ∫ f dA.
//!
//! The radial distributions are truncated at each channel's r_max (0.999 of the energy) and
//! renormalised, so the probe chord always exists and, on a plane, the density integrates to 1
//! per axis exactly (the energy beyond r_max, 0.1 % per channel, is not sampled).
//!
//! ```
//! use bssrdf_runtime::probe::Frame;
//! use bssrdf_runtime::glam::{Vec2, Vec3};
//! use bssrdf_runtime::{Material, Preset, Table};
//! static BYTES: &[u8] = include_bytes!("../data/pbd-eta1.3.bssrdf");
//! let m = Material::from_preset(Table::from_bytes(BYTES)?, Preset::by_name("skin1").unwrap());
//! let frame = Frame::from_normal(Vec3::Z);
//! let probe = m.sample_probe(&frame, Vec3::ZERO, 0.3, Vec2::new(0.6, 0.1));
//! // ... intersect the scene with probe.origin + t·probe.direction, t ∈ [0, probe.length];
//! // for a hit at p with normal n:
//! let (p, n) = (probe.origin + 0.5 * probe.length * probe.direction, Vec3::Z);
//! let weight = m.profile(p.length()) / m.probe_pdf(&frame, p, n);
//! assert!(probe.length > 0.0 && weight.is_finite());
//! # Ok::<(), bssrdf_runtime::FormatError>(())
//! ```

use crate::material::{Material, component};
use crate::math::clamp_or;
use core::f32::consts::PI;
use glam::{Vec2, Vec3};

/// Probability of projecting along the normal; each tangent axis gets half the rest.
pub const NORMAL_AXIS_PROBABILITY: f32 = 0.5;

/// An orthonormal shading frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub tangent: Vec3,
    /// Second tangent (normal × tangent).
    pub bitangent: Vec3,
    /// Surface normal.
    pub normal: Vec3,
}

impl Frame {
    /// A frame around `normal` (normalised; zero, NaN or infinite normals give +Z), tangents
    /// from Duff et al.'s branchless construction.
    pub fn from_normal(normal: Vec3) -> Frame {
        let n = unit_or(normal, Vec3::Z);
        let (tangent, bitangent) = n.any_orthonormal_pair();
        Frame {
            tangent,
            bitangent,
            normal: n,
        }
    }

    /// Axis `i`: 0 tangent, 1 bitangent, 2 (or more) normal.
    pub fn axis(&self, i: usize) -> Vec3 {
        match i {
            0 => self.tangent,
            1 => self.bitangent,
            _ => self.normal,
        }
    }

    /// World vector `v` in frame coordinates (tangent, bitangent, normal).
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(
            v.dot(self.tangent),
            v.dot(self.bitangent),
            v.dot(self.normal),
        )
    }

    /// Frame coordinates back to world.
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.tangent + v.y * self.bitangent + v.z * self.normal
    }
}

/// `v` normalised, or `fallback` when it has no direction (zero, NaN, infinite). Rescales by
/// the largest component first, so tiny and huge vectors normalise without under/overflow.
#[inline]
pub(crate) fn unit_or(v: Vec3, fallback: Vec3) -> Vec3 {
    let big = v.abs().max_element();
    if !(big > 0.0 && big.is_finite()) {
        return fallback;
    }
    let n = (v / big).normalize_or_zero();
    if n == Vec3::ZERO { fallback } else { n }
}

/// Probability of choosing axis `i` (0 tangent, 1 bitangent, 2 normal).
#[inline]
pub fn axis_probability(i: usize) -> f32 {
    if i >= 2 {
        NORMAL_AXIS_PROBABILITY
    } else {
        0.5 * (1.0 - NORMAL_AXIS_PROBABILITY)
    }
}

/// Picks an axis with `u` and returns it with `u` rescaled to [0, 1] (normal for u < ½, then
/// tangent, bitangent). NaN counts as 0.
#[inline]
pub fn select_axis(u: f32) -> (usize, f32) {
    let u = clamp_or(u, 0.0, 1.0, 0.0);
    let p_n = NORMAL_AXIS_PROBABILITY;
    let p_t = 0.5 * (1.0 - p_n);
    if u < p_n {
        (2, u / p_n)
    } else if u < p_n + p_t {
        (0, ((u - p_n) / p_t).min(1.0))
    } else {
        (1, ((u - p_n - p_t) / p_t).clamp(0.0, 1.0))
    }
}

/// A probe segment: search the scene along `origin + t · direction`, t ∈ [0, `length`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Probe {
    /// Start of the segment (on the sphere of radius r_max around the exit point).
    pub origin: Vec3,
    /// Unit direction (the chosen frame axis).
    pub direction: Vec3,
    /// Segment length 2√(r_max² − r²) ≥ 0.
    pub length: f32,
    /// The colour channel whose distribution drew the radius.
    pub channel: usize,
    /// The frame axis (0 tangent, 1 bitangent, 2 normal).
    pub axis: usize,
    /// Radius on the disk.
    pub radius: f32,
}

impl Material<'_> {
    /// Samples a probe segment around exit point `p` in `frame`: `u_axis` picks the axis;
    /// `u_disk.x` picks the channel and, rescaled, the radius; `u_disk.y` the angle. Total:
    /// NaN random numbers count as 0 and a non-finite `p` gives a probe at the origin.
    pub fn sample_probe(&self, frame: &Frame, p: Vec3, u_axis: f32, u_disk: Vec2) -> Probe {
        let (axis, _) = select_axis(u_axis);
        let (channel, u_r) = Material::select_channel(u_disk.x);
        let r = self.sample_truncated(channel, u_r);
        let r_max = component(self.r_max(), channel);
        let phi = 2.0 * PI * clamp_or(u_disk.y, 0.0, 1.0, 0.0);
        let (s, c) = (libm::sinf(phi), libm::cosf(phi));
        let (a1, a2, a3) = match axis {
            0 => (frame.bitangent, frame.normal, frame.tangent),
            1 => (frame.normal, frame.tangent, frame.bitangent),
            _ => (frame.tangent, frame.bitangent, frame.normal),
        };
        let half = libm::sqrtf((r_max * r_max - r * r).max(0.0));
        let p = if p.is_finite() { p } else { Vec3::ZERO };
        Probe {
            origin: p + r * (c * a1 + s * a2) - half * a3,
            direction: a3,
            length: 2.0 * half,
            channel,
            axis,
            radius: r,
        }
    }

    /// Area density (per unit surface area) of finding a hit at offset `offset` = p_i − p_o with
    /// surface normal `normal` among the hits of [`sample_probe`](Self::sample_probe), summed
    /// over the 3 axes and 3 channels (see the module docs). 0 for non-finite input and for
    /// hits no probe can reach.
    pub fn probe_pdf(&self, frame: &Frame, offset: Vec3, normal: Vec3) -> f32 {
        if !(offset.is_finite() && normal.is_finite()) {
            return 0.0;
        }
        let d = frame.to_local(offset);
        let n = frame.to_local(unit_or(normal, Vec3::ZERO));
        let projected = [
            Vec2::new(d.y, d.z).length(),
            Vec2::new(d.z, d.x).length(),
            Vec2::new(d.x, d.y).length(),
        ];
        let cosines = [n.x.abs(), n.y.abs(), n.z.abs()];
        let mut pdf = 0.0;
        for axis in 0..3 {
            if cosines[axis] == 0.0 {
                continue;
            }
            let disk = self.disk_pdf(projected[axis]);
            pdf += axis_probability(axis) * cosines[axis] * (disk.x + disk.y + disk.z) / 3.0;
        }
        if pdf.is_finite() { pdf } else { 0.0 }
    }

    /// Per-channel density on a probe disk (per unit area) at radius `r`: the truncated radial
    /// density over 2π r ([`Material::pdf_area`], r raised to `MIN_PROFILE_RADIUS`/σ't (the 1/r models diverge
    /// at the centre) over the kept mass; 0 at and beyond the channel's r_max, and for NaN.
    #[inline]
    pub fn disk_pdf(&self, r: f32) -> Vec3 {
        // NaN r compares false: density 0.
        let inside = Vec3::splat(r).cmplt(self.r_max());
        // min: saturate rather than overflow (only extreme legal tables get near f32::MAX).
        let density = (self.pdf_area(r) / self.kept()).min(Vec3::splat(f32::MAX));
        Vec3::select(inside, density, Vec3::ZERO)
    }
}
