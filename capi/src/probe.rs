//! Shading frames, probe-ray sampling and its area density.

use crate::guard::guard;
use crate::material::{BssrdfMaterial, material, query};
use crate::ptr::{get, put};
use crate::status::BssrdfStatus;
use crate::types::{BssrdfFrame, BssrdfProbe, BssrdfVec3};
use bssrdf_runtime::glam::Vec2;
use bssrdf_runtime::probe::Frame;

fn to_frame(f: &BssrdfFrame) -> Frame {
    Frame {
        tangent: f.tangent.into(),
        bitangent: f.bitangent.into(),
        normal: f.normal.into(),
    }
}

/// An orthonormal frame around `normal` (normalised; zero, NaN or infinite give +Z).
///
/// # Safety
///
/// `out` NULL or valid for writing a [`BssrdfFrame`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_frame_from_normal(
    normal: BssrdfVec3,
    out: *mut BssrdfFrame,
) -> BssrdfStatus {
    guard(|| {
        let f = Frame::from_normal(normal.into());
        let frame = BssrdfFrame {
            tangent: f.tangent.into(),
            bitangent: f.bitangent.into(),
            normal: f.normal.into(),
        };
        // SAFETY: the caller's contract for `out`; NULL and alignment checked.
        unsafe { put(out, frame, "out") }
    })
}

/// Samples a probe segment around exit point `p`: `u_axis` picks the frame axis, `u_disk_x`
/// the channel and radius, `u_disk_y` the angle.
///
/// # Safety
///
/// `material` NULL or a live handle; `frame` NULL or valid for reading a [`BssrdfFrame`];
/// `out` NULL or valid for writing a [`BssrdfProbe`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_sample_probe(
    material: *const BssrdfMaterial,
    frame: *const BssrdfFrame,
    p: BssrdfVec3,
    u_axis: f32,
    u_disk_x: f32,
    u_disk_y: f32,
    out: *mut BssrdfProbe,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { self::material(material) }?;
        // SAFETY: as above.
        let f = to_frame(unsafe { get(frame, "frame") }?);
        let probe = m.sample_probe(&f, p.into(), u_axis, Vec2::new(u_disk_x, u_disk_y));
        let probe = BssrdfProbe {
            origin: probe.origin.into(),
            direction: probe.direction.into(),
            length: probe.length,
            channel: probe.channel as u32,
            axis: probe.axis as u32,
            radius: probe.radius,
        };
        // SAFETY: as above.
        unsafe { put(out, probe, "out") }
    })
}

/// Area density of finding a hit at `offset` = p_i − p_o with surface normal `normal` among
/// the hits of [`bssrdf_material_sample_probe`] (summed over axes and channels).
///
/// # Safety
///
/// `material` NULL or a live handle; `frame` NULL or valid for reading a [`BssrdfFrame`];
/// `out` NULL or valid for writing a float.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_probe_pdf(
    material: *const BssrdfMaterial,
    frame: *const BssrdfFrame,
    offset: BssrdfVec3,
    normal: BssrdfVec3,
    out: *mut f32,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { self::material(material) }?;
        // SAFETY: as above.
        let f = to_frame(unsafe { get(frame, "frame") }?);
        let pdf = m.probe_pdf(&f, offset.into(), normal.into());
        // SAFETY: as above.
        unsafe { put(out, pdf, "out") }
    })
}

/// Per-channel density on a probe disk (per unit area) at radius `r`.
///
/// # Safety
///
/// `material` NULL or a live handle; `out` NULL or valid for writing a [`BssrdfVec3`].
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_disk_pdf(
    material: *const BssrdfMaterial,
    r: f32,
    out: *mut BssrdfVec3,
) -> BssrdfStatus {
    // SAFETY: forwarded contract.
    unsafe { query(material, out, |m| m.disk_pdf(r).into()) }
}
