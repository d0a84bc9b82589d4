//! Screen-space kernel taps.

use crate::guard::guard;
use crate::material::{BssrdfMaterial, material};
use crate::ptr::check_many;
use crate::status::{BSSRDF_BAD_LENGTH, BssrdfStatus, fail};
use crate::types::BssrdfKernelTap;
use bssrdf_runtime::KernelTap;

/// Most taps [`bssrdf_material_kernel_taps`] fills in one call.
pub const BSSRDF_MAX_KERNEL_TAPS: usize = 65536;

/// Fills `taps[0..count]` with stratified radii and balance-heuristic weights (each channel's
/// weights sum to 1; tap i belongs to channel i mod 3). `count` = 0 does nothing; above
/// [`BSSRDF_MAX_KERNEL_TAPS`] is [`BSSRDF_BAD_LENGTH`].
///
/// # Safety
///
/// `material` NULL or a live handle; `taps` NULL or valid for writing `count` taps.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn bssrdf_material_kernel_taps(
    material: *const BssrdfMaterial,
    taps: *mut BssrdfKernelTap,
    count: usize,
) -> BssrdfStatus {
    guard(|| {
        // SAFETY: the caller's contract; NULL and alignment checked.
        let m = unsafe { self::material(material) }?;
        check_many(taps, count, "taps")?;
        if count > BSSRDF_MAX_KERNEL_TAPS {
            return Err(fail(
                BSSRDF_BAD_LENGTH,
                &format_args!("{count} taps requested, at most {BSSRDF_MAX_KERNEL_TAPS}"),
            ));
        }
        let mut buf = vec![KernelTap::default(); count];
        m.kernel_taps(&mut buf);
        for (i, t) in buf.iter().enumerate() {
            let tap = BssrdfKernelTap {
                radius: t.radius,
                weight: t.weight.into(),
            };
            // SAFETY: i < count; `taps` is valid for `count` aligned taps (checked
            // non-NULL/aligned, valid by contract).
            unsafe { taps.add(i).write(tap) };
        }
        Ok(())
    })
}
