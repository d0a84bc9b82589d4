// bssrdf.wgsl: the BSSRDF table sampler of crate bssrdf-runtime, for GPUs.
//
// One source for every shading language: HLSL, GLSL, MSL and SPIR-V under generated/ are
// naga translations of this file (regenerate.sh), reproduced byte for byte in CI.
//
// It reads a table file (format version 4, runtime/FORMAT.md) uploaded UNCHANGED as a
// storage buffer of u32 words (zero-padded to a multiple of 4 bytes, as buffer sizes must be),
// and answers the queries of the CPU `Table` with the CPU's arithmetic, operation for
// operation: rho_eff, pdf, profile, cdf, sample, r_max, albedo_from_rho_eff, r_end, plus the
// RGB channel-MIS step of `Material` (pick a channel and a radius from one u; the three-channel
// pdf and its mean) and probe-ray sampling with its pdf (probe.rs). Optical units
// (radius × σ't) for the table queries, physical units for the material ones, as on the CPU.
//
// Use:
//   let t = bssrdf_load();                       // header + reciprocals, once per invocation
//   let a = bssrdf_albedo(0.99);                 // or bssrdf_albedo_from_absorption(1e-9)
//   let r = bssrdf_sample(t, a, u);              // radius with cdf(r) = u
//   let w = bssrdf_profile(t, a, r) * 6.2831855 * r / bssrdf_pdf(t, a, r);
//
// Bindings: the table is `bssrdf_table_words` at @group(0) @binding(0); the batch kernel at
// the end (used by the GPU test, and the entry point that makes the translations complete
// shaders) adds bindings 1 and 2. An engine that includes this file may renumber them.
//
// Totality. Every query returns a finite value for every input, as the CPU does: NaN, ±inf
// and out-of-range arguments get the CPU runtime's documented results (albedo clamped into
// [0, 1] with NaN → 0, u clamped with NaN → 0, NaN or negative radii give pdf 0 and cdf 0,
// and so on). WGSL lets an implementation assume that no NaN or infinity occurs, and leaves
// min/max/clamp of a NaN implementation-defined, so this file never relies on either: every
// argument is classified by its BITS (bssrdf_is_nan, bssrdf_is_finite) before any float
// operation, and the arithmetic after that sees finite numbers only. Every buffer read goes
// through bssrdf_word, which returns 0 beyond arrayLength, and the header's sizes are checked
// (magic, version, header length, precision, origin order, axis sizes 4..4096, the section
// offsets and the file length against the buffer): a buffer that is not a version-4 table
// makes every query return 0 (albedo_from_rho_eff: α' = 0). The checksum and the payload
// checks of Table::from_bytes are not repeated per query: validate a file on the CPU once.
//
// Precision. f16 grids are decoded exactly (unpack2x16float for normal halves, an exact
// integer path for subnormal ones, which some GPUs flush). The CPU's own exp (Cody-Waite +
// degree-6 polynomial) and libm's expm1f are reproduced here rather than calling WGSL's exp,
// whose stated accuracy (3 + 2|x| ulp) is far looser; the reciprocals of header values are
// correctly rounded divisions done in integers (bssrdf_div_rn), as the CPU's are IEEE
// divisions. Probe sampling's sin/cos are Cephes' f32 polynomials (a few ulp from libm's
// sinf/cosf; WGSL's sin/cos promise only 2^-11 absolute). What remains implementation-defined: sqrt (WGSL: inherited from
// 1/inverseSqrt, i.e. not necessarily correctly rounded), the divisions on the query path
// (WGSL: 2.5 ulp) and the fusing of a*b + c into one rounding, which WGSL permits. The GPU
// test (tests/gpu) measures the difference to the CPU on a real device.

// ---------------------------------------------------------------------------------------
// The table buffer.

@group(0) @binding(0) var<storage, read> bssrdf_table_words: array<u32>;

/// The format version this shader reads (crate bssrdf-runtime: format::VERSION).
const BSSRDF_FORMAT_VERSION: u32 = 4u;
/// Header length in bytes (format::HEADER_LEN).
const BSSRDF_HEADER_LEN: u32 = 104u;
/// Floats per row record (format::ROW_FIELDS).
const BSSRDF_ROW_FIELDS: u32 = 5u;
/// "BSSRDFtb" as two little-endian words.
const BSSRDF_MAGIC_0: u32 = 0x52535342u;
const BSSRDF_MAGIC_1: u32 = 0x62744644u;
/// INVERSE_SCALE = 2^15 and its reciprocal (a power of two: multiplying is dividing exactly).
const BSSRDF_INVERSE_SCALE: f32 = 32768.0;
const BSSRDF_INV_INVERSE_SCALE: f32 = 0.000030517578125;
/// MIN_PROFILE_RADIUS = 1e-6 as the f32 the CPU uses (0x358637bd).
const BSSRDF_MIN_PROFILE_RADIUS: f32 = 9.999999974752427e-7;
/// R_MAX_QUANTILE = 0.999 as f32 (0x3f7fbe77).
const BSSRDF_R_MAX_QUANTILE: f32 = 0.9990000128746033;
/// 2π as the CPU's f32 `2.0 * PI` (0x40c90fdb).
const BSSRDF_TWO_PI: f32 = 6.2831854820251465;
/// material::SIGMA_T_MIN, SIGMA_T_MAX.
const BSSRDF_SIGMA_T_MIN: f32 = 1.000000013351432e-10;
const BSSRDF_SIGMA_T_MAX: f32 = 10000000000.0;

/// Word `i` of the table buffer; 0 beyond its end (never an out-of-bounds read).
fn bssrdf_word(i: u32) -> u32 {
    if i < arrayLength(&bssrdf_table_words) {
        return bssrdf_table_words[i];
    }
    return 0u;
}

/// The f32 at word `i`.
fn bssrdf_f32_at(i: u32) -> f32 {
    return bitcast<f32>(bssrdf_word(i));
}

// ---------------------------------------------------------------------------------------
// Classification by bits (immune to a compiler's no-NaN / no-inf assumptions).

fn bssrdf_is_nan(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) > 0x7f800000u;
}

fn bssrdf_is_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7fffffffu) < 0x7f800000u;
}

/// x clamped into [0, 1], NaN → 0 (the CPU's `unit`: max(NaN, 0) = 0).
fn bssrdf_unit(x: f32) -> f32 {
    if bssrdf_is_nan(x) {
        return 0.0;
    }
    if bssrdf_is_finite(x) {
        return clamp(x, 0.0, 1.0);
    }
    return select(0.0, 1.0, x > 0.0);
}

/// NaN → `nan_to`, then clamped into [lo, hi] (the CPU's `clamp_or`); ±inf go to the bounds.
fn bssrdf_clamp_or(x: f32, lo: f32, hi: f32, nan_to: f32) -> f32 {
    if bssrdf_is_nan(x) {
        return nan_to;
    }
    if bssrdf_is_finite(x) {
        return clamp(x, lo, hi);
    }
    return select(lo, hi, x > 0.0);
}

// ---------------------------------------------------------------------------------------
// Arithmetic the CPU does exactly so (runtime/src/math.rs, axis.rs).

/// a / b correctly rounded (round to nearest, ties to even) for positive normal a, b with a
/// normal quotient: the CPU's IEEE division, by integer long division (WGSL's `/` may be
/// 2.5 ulp off). Used for the reciprocals of header values, not on the query path.
fn bssrdf_div_rn(a: f32, b: f32) -> f32 {
    let ba = bitcast<u32>(a);
    let bb = bitcast<u32>(b);
    var ma = (ba & 0x007fffffu) | 0x00800000u;
    let mb = (bb & 0x007fffffu) | 0x00800000u;
    var e = i32((ba >> 23u) & 0xffu) - i32((bb >> 23u) & 0xffu) + 127;
    if ma < mb {
        ma = ma << 1u;
        e = e - 1;
    }
    // Quotient ma/mb ∈ [1, 2): 24 bits, then the remainder decides the rounding.
    var rem = ma;
    var q = 0u;
    for (var i = 0u; i < 24u; i++) {
        q = q << 1u;
        if rem >= mb {
            rem = rem - mb;
            q = q | 1u;
        }
        rem = rem << 1u;
    }
    if rem > mb || (rem == mb && (q & 1u) == 1u) {
        q = q + 1u;
        if q == 0x01000000u {
            q = q >> 1u;
            e = e + 1;
        }
    }
    if e <= 0 || e >= 255 {
        // Outside what this helper is used for (header values are range-checked).
        return select(0.0, 3.4028234663852886e38, e >= 255);
    }
    return bitcast<f32>((u32(e) << 23u) | (q & 0x007fffffu));
}

/// e^x as the CPU's `math::exp`: x clamped into [−87, 88], Cody–Waite reduction, degree-6
/// polynomial, 2^n from the exponent bits. `round` is WGSL's round-half-to-even, the same
/// integer the CPU gets by adding and removing 1.5·2²³.
fn bssrdf_exp(x_in: f32) -> f32 {
    let x = clamp(x_in, -87.0, 88.0);
    let n = round(x * 1.4426950216293335);
    let r = (x - n * 0.693145751953125) - n * 1.428606765330187e-6;
    let p = 1.0 + r * (1.0 + r * (0.5 + r * (0.16666516661643982 + r * (0.04166626185178757
        + r * (0.008369152434170246 + r * 0.0013946447288617492)))));
    let scale = bitcast<f32>(u32(i32(n) + 127) << 23u);
    return p * scale;
}

/// −expm1(−t) = 1 − e^{−t} for t ≥ 0 (finite): libm's expm1f (FreeBSD s_expm1f.c), the
/// branches a non-positive argument takes.
fn bssrdf_one_minus_exp_neg(t: f32) -> f32 {
    var x = -t;
    let hx = bitcast<u32>(x) & 0x7fffffffu;
    if hx >= 0x4195b844u {
        // |x| ≥ 27 ln 2: expm1 = −1.
        return 1.0;
    }
    var k = 0;
    var c = 0.0;
    if hx > 0x3eb17218u {
        var hi: f32;
        var lo: f32;
        if hx < 0x3f851592u {
            hi = x + 0.6931381225585938;
            lo = -9.05800061445916e-6;
            k = -1;
        } else {
            k = i32(1.4426950216293335 * x - 0.5);
            let tk = f32(k);
            hi = x - tk * 0.6931381225585938;
            lo = tk * 9.05800061445916e-6;
        }
        x = hi - lo;
        c = (hi - x) - lo;
    } else if hx < 0x33000000u {
        return -x;
    }
    let hfx = 0.5 * x;
    let hxs = x * hfx;
    let r1 = 1.0 + hxs * (-0.03333321213722229 + hxs * 0.0015807170420885086);
    let t3 = 3.0 - r1 * hfx;
    var e = hxs * ((r1 - t3) / (6.0 - x * t3));
    if k == 0 {
        return -(x - (x * e - hxs));
    }
    e = x * (e - c) - c;
    e = e - hxs;
    if k == -1 {
        return -(0.5 * (x - e) - 0.5);
    }
    // k ≤ −2 here (|x| < 27 ln 2, so k > −28).
    let twopk = bitcast<f32>(u32(127 + k) << 23u);
    let y = (x - e + 1.0) * twopk;
    return -(y - 1.0);
}

/// Σ c[i] mⁱ of eight coefficients by Estrin's scheme, in the CPU's order.
fn bssrdf_estrin8(c0: f32, c1: f32, c2: f32, c3: f32, c4: f32, c5: f32, c6: f32, c7: f32, m: f32) -> f32 {
    let m2 = m * m;
    let m4 = m2 * m2;
    let lo = (c0 + c1 * m) + m2 * (c2 + c3 * m);
    let hi = (c4 + c5 * m) + m2 * (c6 + c7 * m);
    return lo + m4 * hi;
}

/// P(m) of the pseudo-logarithm (axis::MANTISSA_POLY as f32).
fn bssrdf_mantissa_poly(m: f32) -> f32 {
    return m * bssrdf_estrin8(1.442694067955017, -0.7212527990341187, 0.47923603653907776,
        -0.34881529211997986, 0.24376633763313293, -0.1383673995733261, 0.051827989518642426,
        -0.009088953956961632, m);
}

/// λ(x) = e + P(m), the pseudo-log₂ from the float's bits (axis::plog2).
fn bssrdf_plog2(x: f32) -> f32 {
    let b = bitcast<u32>(x);
    let e = i32((b >> 23u) & 0xffu) - 127;
    let m = bitcast<f32>((b & 0x007fffffu) | 0x3f800000u) - 1.0;
    return f32(e) + bssrdf_mantissa_poly(m);
}

/// λ(x) and λ'(x) (axis::plog2_with_derivative).
fn bssrdf_plog2_d(x: f32) -> vec2<f32> {
    let b = bitcast<u32>(x);
    let biased = (b >> 23u) & 0xffu;
    let m = bitcast<f32>((b & 0x007fffffu) | 0x3f800000u) - 1.0;
    let inv_scale = bitcast<f32>(select(0u, (254u - biased) << 23u, biased <= 254u));
    let dp = bssrdf_estrin8(1.442694067955017, -1.4425055980682373, 1.4377081394195557,
        -1.3952611684799194, 1.2188316583633423, -0.8302043676376343, 0.3627959191799164,
        -0.07271163165569305, m);
    return vec2<f32>(f32(i32(biased) - 127) + bssrdf_mantissa_poly(m), dp * inv_scale);
}

/// τ(u), the pseudo −log₂(1 − u) of the inverse-CDF axis (axis::UAxis::tau), u ∈ [0, 1].
fn bssrdf_tau(u: f32) -> f32 {
    let low = u * bssrdf_estrin8(1.442694067955017, 0.7215479016304016, 0.4743077754974365,
        0.44386813044548035, -0.22501489520072937, 1.9239799976348877, -2.6731061935424805,
        2.3267722129821777, u);
    let high = -bssrdf_plog2(1.0 - u);
    return select(high, low, u <= 0.5);
}

// ---------------------------------------------------------------------------------------
// The header.

/// What every query needs from the header, with the reciprocals the CPU precomputes
/// (`Reciprocals` in table.rs). `ok` is false when the buffer is not a version-4 table.
struct BssrdfTable {
    ok: bool,
    /// 1 = f16 grids, 2 = f32.
    grid_precision: u32,
    origin_order: u32,
    n_albedo: u32,
    n_radius: u32,
    n_u: u32,
    n_rho: u32,
    /// Section starts, in words.
    rows: u32,
    inverse_albedo: u32,
    profile: u32,
    forward: u32,
    inverse: u32,
    albedo_d: f32,
    albedo_k: f32,
    albedo_b: f32,
    r0: f32,
    k: f32,
    r1: f32,
    albedo_last: f32,
    albedo_w_one: f32,
    albedo_scale: f32,
    rho_last: f32,
    radius_last: f32,
    u_last: f32,
    inv_rho_max: f32,
    inv_tau_top: f32,
    inv_tail_factor: f32,
    inv_r0: f32,
}

/// A header field is in [lo, hi] (false for NaN and ±inf).
fn bssrdf_in_range(v: f32, lo: f32, hi: f32) -> bool {
    return bssrdf_is_finite(v) && v >= lo && v <= hi;
}

/// Reads and checks the header of the bound table; call once per invocation and pass the
/// result to the queries.
fn bssrdf_load() -> BssrdfTable {
    var t: BssrdfTable;
    let w2 = bssrdf_word(2u);
    let w3 = bssrdf_word(3u);
    let n01 = bssrdf_word(6u);
    let n23 = bssrdf_word(7u);
    t.grid_precision = (w3 >> 16u) & 0xffu;
    t.origin_order = (w3 >> 24u) & 0xffu;
    t.n_albedo = n01 & 0xffffu;
    t.n_radius = n01 >> 16u;
    t.n_u = n23 & 0xffffu;
    t.n_rho = n23 >> 16u;
    t.albedo_d = bssrdf_f32_at(8u);
    t.r0 = bssrdf_f32_at(9u);
    t.k = bssrdf_f32_at(10u);
    let rho_max = bssrdf_f32_at(11u);
    let tail_factor = bssrdf_f32_at(12u);
    t.albedo_b = bssrdf_f32_at(19u);
    let tau_top = bssrdf_f32_at(20u);
    t.albedo_k = bssrdf_f32_at(21u);
    t.r1 = bssrdf_f32_at(24u);

    var ok = bssrdf_word(0u) == BSSRDF_MAGIC_0 && bssrdf_word(1u) == BSSRDF_MAGIC_1
        && w2 == (BSSRDF_FORMAT_VERSION | (BSSRDF_HEADER_LEN << 16u))
        && (t.grid_precision == 1u || t.grid_precision == 2u) && t.origin_order <= 1u;
    let sizes = vec4<u32>(t.n_albedo, t.n_radius, t.n_u, t.n_rho);
    ok = ok && all(sizes >= vec4<u32>(4u)) && all(sizes <= vec4<u32>(4096u));
    // The ranges Table::from_bytes checks on the fields the queries use.
    ok = ok && bssrdf_in_range(t.albedo_d, 1.0, 1e9) && bssrdf_in_range(t.albedo_k, 0.0, 1e3)
        && bssrdf_in_range(t.albedo_b, 0.0, 1e9) && bssrdf_in_range(t.r0, 1e-6, 1e3)
        && bssrdf_in_range(t.k, 0.0, 1e3) && bssrdf_in_range(t.r1, t.r0, 1e7)
        && bssrdf_in_range(rho_max, 1e-6, 4.0) && bssrdf_in_range(tail_factor, 1.0, 1e3)
        && bssrdf_in_range(tau_top, 0.1, 120.0);
    // The contiguous layout (FORMAT.md), in bytes, against the stored offsets and the buffer.
    let p = select(4u, 2u, t.grid_precision == 1u);
    let rows = BSSRDF_HEADER_LEN;
    let inverse_albedo = rows + t.n_albedo * BSSRDF_ROW_FIELDS * 4u;
    let profile = inverse_albedo + t.n_rho * 4u;
    let forward = profile + t.n_albedo * t.n_radius * p;
    let inverse = forward + t.n_albedo * t.n_radius * p;
    let len = inverse + t.n_albedo * t.n_u * p;
    ok = ok && bssrdf_word(13u) == rows && bssrdf_word(14u) == inverse_albedo
        && bssrdf_word(15u) == profile && bssrdf_word(16u) == forward
        && bssrdf_word(17u) == inverse && bssrdf_word(18u) == len
        && len <= 4u * arrayLength(&bssrdf_table_words);
    t.ok = ok;
    if !ok {
        // Harmless values: every query checks `ok` first.
        t.n_albedo = 4u;
        t.n_radius = 4u;
        t.n_u = 4u;
        t.n_rho = 4u;
        t.albedo_d = 1.0;
        t.albedo_k = 0.0;
        t.albedo_b = 0.0;
        t.r0 = 1.0;
        t.k = 0.0;
        t.r1 = 1.0;
        return bssrdf_finish_load(t, 1.0, 1.0, 1.0);
    }
    t.rows = rows / 4u;
    t.inverse_albedo = inverse_albedo / 4u;
    t.profile = profile / 4u;
    t.forward = forward / 4u;
    t.inverse = inverse / 4u;
    return bssrdf_finish_load(t, rho_max, tail_factor, tau_top);
}

/// The reciprocals (Table::from_bytes): correctly rounded, as the CPU's divisions are.
fn bssrdf_finish_load(t_in: BssrdfTable, rho_max: f32, tail_factor: f32, tau_top: f32) -> BssrdfTable {
    var t = t_in;
    t.albedo_last = f32(t.n_albedo - 1u);
    t.albedo_w_one = -bssrdf_plog2(1.0 + t.albedo_b);
    let w_span = (bssrdf_plog2(1.0 + t.albedo_d) + t.albedo_k) + bssrdf_plog2(1.0 + t.albedo_b);
    t.albedo_scale = bssrdf_div_rn(t.albedo_last, w_span);
    t.rho_last = f32(t.n_rho - 1u);
    t.radius_last = f32(t.n_radius - 1u);
    t.u_last = f32(t.n_u - 1u);
    t.inv_rho_max = bssrdf_div_rn(1.0, rho_max);
    t.inv_tau_top = bssrdf_div_rn(1.0, tau_top);
    t.inv_tail_factor = bssrdf_div_rn(1.0, tail_factor);
    t.inv_r0 = bssrdf_div_rn(1.0, t.r0);
    return t;
}

// ---------------------------------------------------------------------------------------
// Albedo (runtime/src/albedo.rs).

/// α' with its absorption fraction 1 − α' held apart (so 1 − α' = 1e-12 keeps its precision).
struct BssrdfAlbedo {
    albedo: f32,
    absorption: f32,
}

/// From α', clamped into [0, 1] (NaN → 0, +inf → 1): Albedo::new.
fn bssrdf_albedo(albedo: f32) -> BssrdfAlbedo {
    let a = bssrdf_unit(albedo);
    return BssrdfAlbedo(a, 1.0 - a);
}

/// From the absorption fraction 1 − α' = σa/σ't, clamped into [0, 1] (NaN → 0, i.e. α' = 1):
/// Albedo::from_absorption.
fn bssrdf_albedo_from_absorption(absorption: f32) -> BssrdfAlbedo {
    let x = bssrdf_unit(absorption);
    return BssrdfAlbedo(1.0 - x, x);
}

// ---------------------------------------------------------------------------------------
// Catmull-Rom taps (runtime/src/interp.rs).

struct BssrdfTaps {
    idx: vec4<u32>,
    w: vec4<f32>,
}

/// Taps at position s (node units) on n nodes, quadratic ghosts folded in at both ends; s is
/// clamped into [0, n − 1] (NaN → 0): interp::taps_on.
fn bssrdf_taps(s_in: f32, last_f: f32, n: u32) -> BssrdfTaps {
    let last = n - 1u;
    let s = bssrdf_clamp_or(s_in, 0.0, last_f, 0.0);
    // math::floor_index: s − ½ rounded half to even.
    let i = min(u32(round(s - 0.5)), last - 1u);
    let t = s - f32(i);
    let t2 = t * t;
    let t3 = t * t * t;
    var r: BssrdfTaps;
    r.w[0] = 0.5 * (-t + 2.0 * t2 - t3);
    r.w[1] = 0.5 * (2.0 - 5.0 * t2 + 3.0 * t3);
    r.w[2] = 0.5 * (t + 4.0 * t2 - 3.0 * t3);
    r.w[3] = 0.5 * (-t2 + t3);
    r.idx[0] = select(i - 1u, 0u, i == 0u);
    r.idx[1] = i;
    r.idx[2] = i + 1u;
    r.idx[3] = i + 2u;
    if i == 0u {
        r.w[1] += 3.0 * r.w[0];
        r.w[2] -= 3.0 * r.w[0];
        r.w[3] += r.w[0];
        r.w[0] = 0.0;
        r.idx[0] = 0u;
    }
    if i + 2u > last {
        r.w[2] += 3.0 * r.w[3];
        r.w[1] -= 3.0 * r.w[3];
        r.w[0] += r.w[3];
        r.w[3] = 0.0;
        r.idx[3] = last;
    }
    return r;
}

/// The same taps as four consecutive columns from `idx[0]` (interp::taps_run_on).
fn bssrdf_taps_run(s: f32, last_f: f32, n: u32) -> BssrdfTaps {
    let a = bssrdf_taps(s, last_f, n);
    var r: BssrdfTaps;
    if a.idx[0] == a.idx[1] {
        r.idx[0] = 0u;
        r.w[0] = a.w[1];
        r.w[1] = a.w[2];
        r.w[2] = a.w[3];
        r.w[3] = 0.0;
    } else if a.idx[3] == a.idx[2] {
        r.idx[0] = select(a.idx[0] - 1u, 0u, a.idx[0] == 0u);
        r.w[0] = 0.0;
        r.w[1] = a.w[0];
        r.w[2] = a.w[1];
        r.w[3] = a.w[2];
    } else {
        r = a;
    }
    return r;
}

/// Σ w_k · rows[idx_k · stride + offset] over the nonzero row taps (interp::F32s::weighted).
fn bssrdf_weighted(base: u32, taps: BssrdfTaps, stride: u32, offset: u32) -> f32 {
    var acc = 0.0;
    for (var k = 0u; k < 4u; k++) {
        if taps.w[k] != 0.0 {
            acc += taps.w[k] * bssrdf_f32_at(base + taps.idx[k] * stride + offset);
        }
    }
    return acc;
}

/// f16 bits (low 16 of h) to f32, exactly: unpack2x16float for normal halves; subnormal
/// halves (exponent 0) as mantissa · 2⁻²⁴ in normal f32 arithmetic, since a GPU may flush
/// f16 subnormals. The grids hold finite, non-negative values (Table::from_bytes).
fn bssrdf_half(h: u32) -> f32 {
    let normal = unpack2x16float(h & 0xffffu).x;
    let sub = f32(h & 0x3ffu) * 5.960464477539063e-8;
    let v = select(normal, sub, (h & 0x7c00u) == 0u);
    return select(v, -v, (h & 0x8000u) != 0u);
}

/// Grid value `i` of the section starting at word `base`.
fn bssrdf_grid(t: BssrdfTable, base: u32, i: u32) -> f32 {
    if t.grid_precision == 1u {
        let w = bssrdf_word(base + (i >> 1u));
        return bssrdf_half(select(w, w >> 16u, (i & 1u) == 1u));
    }
    return bssrdf_f32_at(base + i);
}

/// Bicubic value of a grid with `cols` columns: row taps × Catmull-Rom at column position s
/// (interp::Grid::bicubic, summed in its order).
fn bssrdf_bicubic(t: BssrdfTable, base: u32, cols: u32, rows: BssrdfTaps, s: f32) -> f32 {
    let c = bssrdf_taps_run(s, f32(cols - 1u), cols);
    let c0 = c.idx[0];
    var acc = 0.0;
    for (var k = 0u; k < 4u; k++) {
        let wr = rows.w[k];
        if wr == 0.0 {
            continue;
        }
        let first = rows.idx[k] * cols + c0;
        let v = c.w[0] * bssrdf_grid(t, base, first) + c.w[1] * bssrdf_grid(t, base, first + 1u)
            + c.w[2] * bssrdf_grid(t, base, first + 2u) + c.w[3] * bssrdf_grid(t, base, first + 3u);
        acc += wr * v;
    }
    return acc;
}

// ---------------------------------------------------------------------------------------
// Queries on one table (runtime/src/table.rs), optical units.

/// Per-albedo values every query needs first (table.rs `RowParams`).
struct BssrdfRow {
    taps: BssrdfTaps,
    r_end: f32,
    inv_r_end: f32,
    inv_w_end: f32,
}

fn bssrdf_row_taps(t: BssrdfTable, a: BssrdfAlbedo) -> BssrdfTaps {
    let delta = sqrt(a.absorption);
    let w = (bssrdf_plog2(1.0 + t.albedo_d * delta) + t.albedo_k * delta)
        - bssrdf_plog2(1.0 + t.albedo_b * a.albedo);
    return bssrdf_taps((w - t.albedo_w_one) * t.albedo_scale, t.albedo_last, t.n_albedo);
}

fn bssrdf_row(t: BssrdfTable, a: BssrdfAlbedo) -> BssrdfRow {
    var p: BssrdfRow;
    p.taps = bssrdf_row_taps(t, a);
    let ln_r_end = bssrdf_weighted(t.rows, p.taps, BSSRDF_ROW_FIELDS, 0u);
    p.r_end = bssrdf_exp(ln_r_end);
    p.inv_r_end = bssrdf_exp(-ln_r_end);
    p.inv_w_end = bssrdf_weighted(t.rows, p.taps, BSSRDF_ROW_FIELDS, 4u);
    return p;
}

/// ŵ(r) and dŵ/dr for 0 ≤ r < r_end (table.rs `radial`).
fn bssrdf_radial(t: BssrdfTable, r: f32, p: BssrdfRow) -> vec2<f32> {
    let l = bssrdf_plog2_d(1.0 + r * t.inv_r0);
    let w = l.x + t.k * r * p.inv_r_end;
    let dw = l.y * t.inv_r0 + t.k * p.inv_r_end;
    return vec2<f32>(w * p.inv_w_end, dw * p.inv_w_end);
}

fn bssrdf_rho_eff_at(t: BssrdfTable, a: BssrdfAlbedo, taps: BssrdfTaps) -> f32 {
    return max(a.albedo * bssrdf_weighted(t.rows, taps, BSSRDF_ROW_FIELDS, 2u), 0.0);
}

/// Effective albedo ρ_eff(α').
fn bssrdf_rho_eff(t: BssrdfTable, a: BssrdfAlbedo) -> f32 {
    if !t.ok {
        return 0.0;
    }
    return bssrdf_rho_eff_at(t, a, bssrdf_row_taps(t, a));
}

fn bssrdf_pdf_at(t: BssrdfTable, p: BssrdfRow, r: f32) -> f32 {
    // NaN, negative, +inf and r ≥ r_end: 0 (tested on the bits before any comparison).
    if !bssrdf_is_finite(r) || !(r >= 0.0 && r < p.r_end) {
        return 0.0;
    }
    let wd = bssrdf_radial(t, r, p);
    let stored = max(bssrdf_bicubic(t, t.profile, t.n_radius, p.taps, wd.x * t.radius_last), 0.0);
    let num = select(r + t.r0, r, t.origin_order == 1u);
    return max(stored * num / (r + t.r1) * wd.y, 0.0);
}

/// Radial density of bssrdf_sample at optical radius r: 0 for r < 0, r ≥ r_end, NaN, ±inf.
fn bssrdf_pdf(t: BssrdfTable, a: BssrdfAlbedo, r: f32) -> f32 {
    if !t.ok {
        return 0.0;
    }
    return bssrdf_pdf_at(t, bssrdf_row(t, a), r);
}

/// R(r) per unit area: ρ_eff · pdf / (2πr); r below 1e-6 (and NaN, −inf) evaluates there.
fn bssrdf_profile(t: BssrdfTable, a: BssrdfAlbedo, r_in: f32) -> f32 {
    if !t.ok {
        return 0.0;
    }
    let r = bssrdf_clamp_or(r_in, BSSRDF_MIN_PROFILE_RADIUS, 3.4028234663852886e38,
        BSSRDF_MIN_PROFILE_RADIUS);
    let p = bssrdf_row(t, a);
    let pdf = bssrdf_pdf_at(t, p, r);
    if pdf == 0.0 {
        // Beyond r_end (or +inf): the CPU's ρ·0/(2πr) = 0.
        return 0.0;
    }
    return bssrdf_rho_eff_at(t, a, p.taps) * pdf / (BSSRDF_TWO_PI * r);
}

/// ∫₀^r pdf: 0 for r ≤ 0, NaN, −inf; 1 for r ≥ r_end and +inf.
fn bssrdf_cdf(t: BssrdfTable, a: BssrdfAlbedo, r: f32) -> f32 {
    if !t.ok || bssrdf_is_nan(r) || !(r > 0.0) {
        return 0.0;
    }
    let p = bssrdf_row(t, a);
    if !bssrdf_is_finite(r) || r >= p.r_end {
        return 1.0;
    }
    let wd = bssrdf_radial(t, r, p);
    let tt = max(bssrdf_bicubic(t, t.forward, t.n_radius, p.taps, wd.x * t.radius_last), 0.0);
    return bssrdf_one_minus_exp_neg(tt);
}

/// The radius with cdf = u (u clamped into [0, 1], NaN → 0); never beyond r_end.
fn bssrdf_sample(t: BssrdfTable, a: BssrdfAlbedo, u: f32) -> f32 {
    if !t.ok {
        return 0.0;
    }
    return bssrdf_sample_row(t, bssrdf_row(t, a), u);
}

fn bssrdf_sample_row(t: BssrdfTable, p: BssrdfRow, u_in: f32) -> f32 {
    let u = bssrdf_unit(u_in);
    let nu2 = min(bssrdf_tau(u) * t.inv_tau_top, 1.0);
    let s = sqrt(nu2) * t.u_last;
    var stored: f32;
    if s >= 1.0 {
        stored = bssrdf_bicubic(t, t.inverse, t.n_u, p.taps, s);
    } else {
        // First interval: the power law s² (table.rs `sample`).
        stored = bssrdf_bicubic(t, t.inverse, t.n_u, p.taps, 1.0) * (s * s);
    }
    let y = select(stored * nu2, stored, t.origin_order == 1u);
    return sqrt(clamp(y, 0.0, BSSRDF_INVERSE_SCALE) * BSSRDF_INV_INVERSE_SCALE) * p.r_end;
}

/// The radius holding fraction q of the energy: at q = 0.999 the row records' r_end / tail
/// factor, otherwise bssrdf_sample(q).
fn bssrdf_r_max(t: BssrdfTable, a: BssrdfAlbedo, q: f32) -> f32 {
    if !t.ok {
        return 0.0;
    }
    let p = bssrdf_row(t, a);
    if q == BSSRDF_R_MAX_QUANTILE {
        return p.r_end * t.inv_tail_factor;
    }
    return bssrdf_sample_row(t, p, q);
}

/// The last tabulated radius r_end(α').
fn bssrdf_r_end(t: BssrdfTable, a: BssrdfAlbedo) -> f32 {
    if !t.ok {
        return 0.0;
    }
    return bssrdf_row(t, a).r_end;
}

/// The albedo whose ρ_eff is rho, with its absorption fraction in full precision: ρ ≤ 0 or
/// NaN → α' = 0; ρ ≥ ρ_eff(1) or +inf → α' = 1 (Table::albedo_for_rho_eff).
fn bssrdf_albedo_for_rho_eff(t: BssrdfTable, rho: f32) -> BssrdfAlbedo {
    if !t.ok || bssrdf_is_nan(rho) || !(rho > 0.0) {
        return BssrdfAlbedo(0.0, 1.0);
    }
    if !bssrdf_is_finite(rho) {
        return BssrdfAlbedo(1.0, 0.0);
    }
    let s = sqrt(rho * t.inv_rho_max) * t.rho_last;
    if !(s < t.rho_last) {
        return BssrdfAlbedo(1.0, 0.0);
    }
    var y: f32;
    if t.n_rho <= 128u {
        y = bssrdf_inverse_albedo_cubic(t, s);
    } else {
        y = bssrdf_weighted(t.inverse_albedo, bssrdf_taps(s, t.rho_last, t.n_rho), 1u, 0u);
    }
    let yc = clamp(y, 0.0, 1.0);
    return bssrdf_albedo_from_absorption(yc * yc);
}

/// Node j of the inverse-albedo section, j = −1 and n_rho being the quadratic end ghosts
/// (the padded row of CubicRow::from_nodes; interp::end_ghost's form 3(p₀ − p₁) + p₂).
fn bssrdf_inverse_albedo_node(t: BssrdfTable, j: i32) -> f32 {
    let n = i32(t.n_rho);
    let k = clamp(j, 0, n - 1);
    let v = bssrdf_f32_at(t.inverse_albedo + u32(k));
    if j < 0 {
        let v1 = bssrdf_f32_at(t.inverse_albedo + 1u);
        let v2 = bssrdf_f32_at(t.inverse_albedo + 2u);
        return 3.0 * (v - v1) + v2;
    }
    if j >= n {
        let v1 = bssrdf_f32_at(t.inverse_albedo + u32(n - 2));
        let v2 = bssrdf_f32_at(t.inverse_albedo + u32(n - 3));
        return 3.0 * (v - v1) + v2;
    }
    return v;
}

/// √(1 − α') at position s ∈ [0, n_rho − 1) as the CPU Table holds it for n_rho ≤ 128: the
/// interval's Catmull-Rom cubic in power form (interp::interval_cubic of its four padded
/// nodes), by Estrin's scheme (CubicRow::at_inside).
fn bssrdf_inverse_albedo_cubic(t: BssrdfTable, s: f32) -> f32 {
    let i = min(u32(round(s - 0.5)), t.n_rho - 2u);
    let f = s - f32(i);
    let j = i32(i);
    let p0 = bssrdf_inverse_albedo_node(t, j - 1);
    let p1 = bssrdf_inverse_albedo_node(t, j);
    let p2 = bssrdf_inverse_albedo_node(t, j + 1);
    let p3 = bssrdf_inverse_albedo_node(t, j + 2);
    let a = p1;
    let b = 0.5 * (p2 - p0);
    let c = 0.5 * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3);
    let d = 0.5 * (-p0 + 3.0 * p1 - 3.0 * p2 + p3);
    return (a + f * b) + (f * f) * (c + f * d);
}

/// α' whose ρ_eff is rho (Table::albedo_from_rho_eff).
fn bssrdf_albedo_from_rho_eff(t: BssrdfTable, rho: f32) -> f32 {
    return bssrdf_albedo_for_rho_eff(t, rho).albedo;
}

// ---------------------------------------------------------------------------------------
// RGB: one-sample MIS over colour channels (runtime/src/material.rs, answered by the table).

/// Per-channel α' (with absorption) and reduced extinction σ't (per length unit).
struct BssrdfMaterial {
    albedo: vec3<f32>,
    absorption: vec3<f32>,
    sigma_t: vec3<f32>,
    inv_sigma_t: vec3<f32>,
}

/// From α' (as bssrdf_albedo, per channel) and σ't (clamped into [1e-10, 1e10], NaN → 1):
/// Material::from_albedo.
fn bssrdf_material(albedo: vec3<f32>, sigma_t_prime: vec3<f32>) -> BssrdfMaterial {
    var m: BssrdfMaterial;
    for (var c = 0u; c < 3u; c++) {
        let a = bssrdf_albedo(albedo[c]);
        m.albedo[c] = a.albedo;
        m.absorption[c] = a.absorption;
        let s = bssrdf_clamp_or(sigma_t_prime[c], BSSRDF_SIGMA_T_MIN, BSSRDF_SIGMA_T_MAX, 1.0);
        m.sigma_t[c] = s;
        m.inv_sigma_t[c] = bssrdf_div_rn(1.0, s);
    }
    return m;
}

fn bssrdf_material_albedo(m: BssrdfMaterial, c: u32) -> BssrdfAlbedo {
    return BssrdfAlbedo(m.albedo[c], m.absorption[c]);
}

/// A channel and the number left for reuse: u ∈ [c/3, (c+1)/3) → (c, 3u − c); u clamped into
/// [0, 1], NaN → 0 (Material::select_channel).
struct BssrdfChannelU {
    channel: u32,
    u: f32,
}

fn bssrdf_select_channel(u: f32) -> BssrdfChannelU {
    let u3 = bssrdf_clamp_or(u, 0.0, 1.0, 0.0) * 3.0;
    let c = select(select(2u, 1u, u3 < 2.0), 0u, u3 < 1.0);
    return BssrdfChannelU(c, clamp(u3 - f32(c), 0.0, 1.0));
}

/// A sampled channel and physical radius.
struct BssrdfChannelRadius {
    channel: u32,
    radius: f32,
}

/// Picks a channel with u and samples its radius with the same number rescaled
/// (Material::sample_radius); its density is bssrdf_pdf_radius.
fn bssrdf_sample_radius(t: BssrdfTable, m: BssrdfMaterial, u: f32) -> BssrdfChannelRadius {
    let cu = bssrdf_select_channel(u);
    let r = bssrdf_sample(t, bssrdf_material_albedo(m, cu.channel), cu.u) * m.inv_sigma_t[cu.channel];
    return BssrdfChannelRadius(cu.channel, r);
}

/// Per-channel radial density at physical radius r: σ't · pdf(α', r σ't) (Material::pdf).
fn bssrdf_pdf_rgb(t: BssrdfTable, m: BssrdfMaterial, r: f32) -> vec3<f32> {
    var p: vec3<f32>;
    for (var c = 0u; c < 3u; c++) {
        let s = m.sigma_t[c];
        p[c] = s * bssrdf_pdf(t, bssrdf_material_albedo(m, c), r * s);
    }
    return p;
}

/// Density of bssrdf_sample_radius: the mean of the three channels' pdfs (Material::pdf_radius).
fn bssrdf_pdf_radius(t: BssrdfTable, m: BssrdfMaterial, r: f32) -> f32 {
    let p = bssrdf_pdf_rgb(t, m, r);
    return (p.x + p.y + p.z) / 3.0;
}

// ---------------------------------------------------------------------------------------
// Probe-ray sampling (runtime/src/probe.rs): axis ½ normal, ¼ each tangent; channel ⅓ each;
// radius from the channel's radial distribution truncated at its r_max, angle uniform.

/// a / b correctly rounded for finite a and a normal b with a normal (or zero) quotient; |a|
/// below the smallest normal counts as 0.
fn bssrdf_div(a: f32, b: f32) -> f32 {
    if !(abs(a) >= 1.1754943508222875e-38) {
        return 0.0;
    }
    let q = bssrdf_div_rn(abs(a), abs(b));
    return select(q, -q, (a < 0.0) != (b < 0.0));
}

/// a · b summed in the CPU's (glam's) order.
fn bssrdf_dot(a: vec3<f32>, b: vec3<f32>) -> f32 {
    return (a.x * b.x + a.y * b.y) + a.z * b.z;
}

fn bssrdf_all_finite(v: vec3<f32>) -> bool {
    return bssrdf_is_finite(v.x) && bssrdf_is_finite(v.y) && bssrdf_is_finite(v.z);
}

/// v normalised, or `fallback` when it has no direction (zero, NaN, infinite); rescaled by
/// its largest component first (probe.rs `unit_or`).
fn bssrdf_unit_or(v: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    if !bssrdf_all_finite(v) {
        return fallback;
    }
    let big = max(abs(v.x), max(abs(v.y), abs(v.z)));
    if !(big >= 1.1754943508222875e-38) {
        return fallback;
    }
    let w = vec3<f32>(bssrdf_div(v.x, big), bssrdf_div(v.y, big), bssrdf_div(v.z, big));
    let rcp = bssrdf_div(1.0, sqrt(bssrdf_dot(w, w)));
    return w * rcp;
}

/// An orthonormal shading frame.
struct BssrdfFrame {
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    normal: vec3<f32>,
}

/// The frame around `normal` (normalised; zero, NaN or infinite give +Z), tangents by Duff et
/// al.'s construction (Frame::from_normal).
fn bssrdf_frame(normal: vec3<f32>) -> BssrdfFrame {
    let n = bssrdf_unit_or(normal, vec3<f32>(0.0, 0.0, 1.0));
    let sgn = select(-1.0, 1.0, (bitcast<u32>(n.z) >> 31u) == 0u);
    let a = bssrdf_div(-1.0, sgn + n.z);
    let b = n.x * n.y * a;
    var f: BssrdfFrame;
    f.tangent = vec3<f32>(1.0 + sgn * n.x * n.x * a, sgn * b, -sgn * n.x);
    f.bitangent = vec3<f32>(b, sgn + n.y * n.y * a, -n.y);
    f.normal = n;
    return f;
}

/// World vector v in frame coordinates.
fn bssrdf_to_local(f: BssrdfFrame, v: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(bssrdf_dot(v, f.tangent), bssrdf_dot(v, f.bitangent), bssrdf_dot(v, f.normal));
}

/// sin and cos of x ∈ [0, 2π] (Cody–Waite reduction by π/2, Cephes' f32 polynomials; within
/// a few ulp of libm's sinf/cosf, which the CPU calls).
fn bssrdf_sincos(x: f32) -> vec2<f32> {
    let k = round(x * 0.6366197723675814);
    let r = ((x - k * 1.5703125) - k * 4.837512969970703e-4) - k * 7.549789954891882e-8;
    let z = r * r;
    let s = r + r * z * (-0.16666654611 + z * (0.0083321608736 + z * -0.00019515295891));
    let c = 1.0 - 0.5 * z + z * z * (0.041666645683 + z * (-0.0013887316255 + z * 0.000024433157118));
    switch u32(k) & 3u {
        case 0u: {
            return vec2<f32>(s, c);
        }
        case 1u: {
            return vec2<f32>(c, -s);
        }
        case 2u: {
            return vec2<f32>(-s, -c);
        }
        default: {
            return vec2<f32>(-c, s);
        }
    }
}

/// An axis and the number left for reuse: normal for u < ½, then tangent, bitangent
/// (probe::select_axis; 0 tangent, 1 bitangent, 2 normal).
struct BssrdfAxisU {
    axis: u32,
    u: f32,
}

fn bssrdf_select_axis(u_in: f32) -> BssrdfAxisU {
    let u = bssrdf_clamp_or(u_in, 0.0, 1.0, 0.0);
    if u < 0.5 {
        return BssrdfAxisU(2u, u * 2.0);
    }
    if u < 0.75 {
        return BssrdfAxisU(0u, min((u - 0.5) * 4.0, 1.0));
    }
    return BssrdfAxisU(1u, clamp((u - 0.5 - 0.25) * 4.0, 0.0, 1.0));
}

/// Probability of projecting along axis i (0 tangent, 1 bitangent, 2 normal).
fn bssrdf_axis_probability(i: u32) -> f32 {
    return select(0.25, 0.5, i >= 2u);
}

/// A material with what probe sampling needs per channel: r_max = r_max(α', 0.999)/σ't and
/// the table cdf there (the mass the truncated distributions keep, at least ½).
struct BssrdfProbeMaterial {
    m: BssrdfMaterial,
    r_max: vec3<f32>,
    kept: vec3<f32>,
}

fn bssrdf_probe_material(t: BssrdfTable, m: BssrdfMaterial) -> BssrdfProbeMaterial {
    var pm: BssrdfProbeMaterial;
    pm.m = m;
    for (var c = 0u; c < 3u; c++) {
        let a = bssrdf_material_albedo(m, c);
        let r_opt = bssrdf_r_max(t, a, BSSRDF_R_MAX_QUANTILE);
        pm.r_max[c] = bssrdf_div(r_opt, m.sigma_t[c]);
        pm.kept[c] = max(bssrdf_cdf(t, a, r_opt), 0.5);
    }
    return pm;
}

/// A probe segment: search the scene along origin + t·direction, t ∈ [0, length].
struct BssrdfProbe {
    origin: vec3<f32>,
    direction: vec3<f32>,
    length: f32,
    channel: u32,
    axis: u32,
    radius: f32,
}

/// Samples a probe around exit point p (Material::sample_probe): u_axis picks the axis,
/// u_disk.x the channel and (rescaled) the radius, u_disk.y the angle. NaN numbers count as
/// 0; a non-finite p gives a probe around the origin.
fn bssrdf_sample_probe(t: BssrdfTable, pm: BssrdfProbeMaterial, f: BssrdfFrame, p_in: vec3<f32>,
                       u_axis: f32, u_disk: vec2<f32>) -> BssrdfProbe {
    let axis = bssrdf_select_axis(u_axis).axis;
    let cu = bssrdf_select_channel(u_disk.x);
    let c = cu.channel;
    let u = bssrdf_clamp_or(cu.u, 0.0, 1.0, 0.0) * pm.kept[c];
    let r = min(bssrdf_sample(t, bssrdf_material_albedo(pm.m, c), u) * pm.m.inv_sigma_t[c], pm.r_max[c]);
    let r_max = pm.r_max[c];
    let phi = BSSRDF_TWO_PI * bssrdf_clamp_or(u_disk.y, 0.0, 1.0, 0.0);
    let sc = bssrdf_sincos(phi);
    var a1 = f.tangent;
    var a2 = f.bitangent;
    var a3 = f.normal;
    if axis == 0u {
        a1 = f.bitangent;
        a2 = f.normal;
        a3 = f.tangent;
    } else if axis == 1u {
        a1 = f.normal;
        a2 = f.tangent;
        a3 = f.bitangent;
    }
    let half = sqrt(max(r_max * r_max - r * r, 0.0));
    let p = select(vec3<f32>(0.0), p_in, bssrdf_all_finite(p_in));
    var probe: BssrdfProbe;
    probe.origin = p + r * (sc.y * a1 + sc.x * a2) - half * a3;
    probe.direction = a3;
    probe.length = 2.0 * half;
    probe.channel = c;
    probe.axis = axis;
    probe.radius = r;
    return probe;
}

/// Per-channel density on a probe disk (per unit area) at radius r: the truncated radial
/// density over 2πr, r raised to 1e-6/σ't; 0 at and beyond the channel's r_max
/// (Material::disk_pdf).
fn bssrdf_disk_pdf(t: BssrdfTable, pm: BssrdfProbeMaterial, r: f32) -> vec3<f32> {
    var d = vec3<f32>(0.0);
    if !bssrdf_is_finite(r) {
        return d;
    }
    for (var c = 0u; c < 3u; c++) {
        if r < pm.r_max[c] {
            let s = pm.m.sigma_t[c];
            let rr = bssrdf_clamp_or(r * s, BSSRDF_MIN_PROFILE_RADIUS, 3.4028234663852886e38,
                BSSRDF_MIN_PROFILE_RADIUS) * pm.m.inv_sigma_t[c];
            let pdf = s * bssrdf_pdf(t, bssrdf_material_albedo(pm.m, c), rr * s);
            let area = min(pdf / (BSSRDF_TWO_PI * rr), 3.4028234663852886e38);
            d[c] = min(area / pm.kept[c], 3.4028234663852886e38);
        }
    }
    return d;
}

/// Area density of finding a hit at offset = p_i − p_o with surface normal `normal` among the
/// probe's hits, summed over the 3 axes and 3 channels (Material::probe_pdf); 0 for
/// non-finite input.
fn bssrdf_probe_pdf(t: BssrdfTable, pm: BssrdfProbeMaterial, f: BssrdfFrame, offset: vec3<f32>,
                    normal: vec3<f32>) -> f32 {
    if !bssrdf_all_finite(offset) || !bssrdf_all_finite(normal) {
        return 0.0;
    }
    let d = bssrdf_to_local(f, offset);
    let n = bssrdf_to_local(f, bssrdf_unit_or(normal, vec3<f32>(0.0)));
    let projected = vec3<f32>(sqrt(d.y * d.y + d.z * d.z), sqrt(d.z * d.z + d.x * d.x),
        sqrt(d.x * d.x + d.y * d.y));
    let cosines = abs(n);
    var pdf = 0.0;
    for (var axis = 0u; axis < 3u; axis++) {
        if cosines[axis] == 0.0 {
            continue;
        }
        let disk = bssrdf_disk_pdf(t, pm, projected[axis]);
        pdf += bssrdf_axis_probability(axis) * cosines[axis] * (disk.x + disk.y + disk.z) / 3.0;
    }
    return select(0.0, pdf, bssrdf_is_finite(pdf));
}

// ---------------------------------------------------------------------------------------
// Batch kernel: one query per record (the GPU test's entry point; also what makes the
// translations complete shaders). Arguments are raw f32 bits, so NaN payloads and ±inf arrive
// unchanged; results are raw bits too.

/// op (low 8 bits: the BSSRDF_OP_* below; + BSSRDF_OP_ABSORPTION: the albedo argument is the
/// absorption fraction 1 − α') and fifteen arguments (f32 bits).
/// Sixteen words as four vectors (word 0 is the op): naga's GLSL front end cannot read a
/// struct holding an array back from a buffer.
struct BssrdfQuery {
    w0: vec4<u32>,
    w1: vec4<u32>,
    w2: vec4<u32>,
    w3: vec4<u32>,
}

/// Eight result words per query (f32 bits; unused ones 0).
struct BssrdfResult {
    lo: vec4<u32>,
    hi: vec4<u32>,
}

/// Eight results as floats (two vectors, not an array: glslang's HLSL front end rejects the
/// zero-initialised local arrays naga writes).
struct BssrdfOut {
    lo: vec4<f32>,
    hi: vec4<f32>,
}

/// (a = α') → ρ_eff
const BSSRDF_OP_RHO_EFF: u32 = 0u;
/// (a = α', b = r) → pdf
const BSSRDF_OP_PDF: u32 = 1u;
/// (a = α', b = r) → profile
const BSSRDF_OP_PROFILE: u32 = 2u;
/// (a = α', b = r) → cdf
const BSSRDF_OP_CDF: u32 = 3u;
/// (a = α', b = u) → sample
const BSSRDF_OP_SAMPLE: u32 = 4u;
/// (a = α', b = q) → r_max
const BSSRDF_OP_R_MAX: u32 = 5u;
/// (a = ρ) → (α', 1 − α') of albedo_for_rho_eff
const BSSRDF_OP_ALBEDO_FROM_RHO_EFF: u32 = 6u;
/// (a = α') → r_end
const BSSRDF_OP_R_END: u32 = 7u;
/// (a, b, c = α' RGB; d, e, f = σ't RGB; g = u) → (radius, channel) of sample_radius
const BSSRDF_OP_SAMPLE_RADIUS: u32 = 8u;
/// (a, b, c = α' RGB; d, e, f = σ't RGB; g = r) → pdf_radius
const BSSRDF_OP_PDF_RADIUS: u32 = 9u;
/// (a, b, c = α' RGB; d, e, f = σ't RGB; frame normal ×3; p ×3; u_axis; u_disk ×2) →
/// (origin ×3, direction ×3, length, radius), channel and axis in BSSRDF_OP_PROBE_INDICES
const BSSRDF_OP_SAMPLE_PROBE: u32 = 10u;
/// the same arguments → (channel, axis) of sample_probe
const BSSRDF_OP_PROBE_INDICES: u32 = 11u;
/// (α' ×3, σ't ×3, frame normal ×3, offset ×3, hit normal ×3) → probe_pdf
const BSSRDF_OP_PROBE_PDF: u32 = 12u;
/// Flag: the albedo argument is the absorption fraction.
const BSSRDF_OP_ABSORPTION: u32 = 256u;

@group(0) @binding(1) var<storage, read> bssrdf_queries: array<BssrdfQuery>;
@group(0) @binding(2) var<storage, read_write> bssrdf_results: array<BssrdfResult>;

fn bssrdf_op(q: BssrdfQuery) -> u32 {
    return q.w0.x;
}

/// Argument i (word i + 1) as f32.
fn bssrdf_arg(q: BssrdfQuery, i: u32) -> f32 {
    let j = min(i + 1u, 15u);
    let v = select(select(select(q.w3, q.w2, j < 12u), q.w1, j < 8u), q.w0, j < 4u);
    return bitcast<f32>(v[j & 3u]);
}

fn bssrdf_arg3(q: BssrdfQuery, i: u32) -> vec3<f32> {
    return vec3<f32>(bssrdf_arg(q, i), bssrdf_arg(q, i + 1u), bssrdf_arg(q, i + 2u));
}

/// The probe queries: eight results.
fn bssrdf_run_probe(t: BssrdfTable, q: BssrdfQuery) -> BssrdfOut {
    var out = BssrdfOut(vec4<f32>(0.0), vec4<f32>(0.0));
    let op = bssrdf_op(q) & 0xffu;
    let m = bssrdf_material(bssrdf_arg3(q, 0u), bssrdf_arg3(q, 3u));
    let pm = bssrdf_probe_material(t, m);
    let f = bssrdf_frame(bssrdf_arg3(q, 6u));
    if op == BSSRDF_OP_PROBE_PDF {
        out.lo.x = bssrdf_probe_pdf(t, pm, f, bssrdf_arg3(q, 9u), bssrdf_arg3(q, 12u));
        return out;
    }
    let p = bssrdf_sample_probe(t, pm, f, bssrdf_arg3(q, 9u), bssrdf_arg(q, 12u),
        vec2<f32>(bssrdf_arg(q, 13u), bssrdf_arg(q, 14u)));
    if op == BSSRDF_OP_PROBE_INDICES {
        out.lo.x = f32(p.channel);
        out.lo.y = f32(p.axis);
        return out;
    }
    out.lo = vec4<f32>(p.origin, p.direction.x);
    out.hi = vec4<f32>(p.direction.y, p.direction.z, p.length, p.radius);
    return out;
}

fn bssrdf_run(t: BssrdfTable, q: BssrdfQuery) -> vec2<f32> {
    let op = bssrdf_op(q) & 0xffu;
    let x = bssrdf_arg(q, 0u);
    let y = bssrdf_arg(q, 1u);
    var a = bssrdf_albedo(x);
    if (bssrdf_op(q) & BSSRDF_OP_ABSORPTION) != 0u {
        a = bssrdf_albedo_from_absorption(x);
    }
    switch op {
        case 0u: {
            return vec2<f32>(bssrdf_rho_eff(t, a), 0.0);
        }
        case 1u: {
            return vec2<f32>(bssrdf_pdf(t, a, y), 0.0);
        }
        case 2u: {
            return vec2<f32>(bssrdf_profile(t, a, y), 0.0);
        }
        case 3u: {
            return vec2<f32>(bssrdf_cdf(t, a, y), 0.0);
        }
        case 4u: {
            return vec2<f32>(bssrdf_sample(t, a, y), 0.0);
        }
        case 5u: {
            return vec2<f32>(bssrdf_r_max(t, a, y), 0.0);
        }
        case 6u: {
            let b = bssrdf_albedo_for_rho_eff(t, x);
            return vec2<f32>(b.albedo, b.absorption);
        }
        case 7u: {
            return vec2<f32>(bssrdf_r_end(t, a), 0.0);
        }
        case 8u, 9u: {
            let m = bssrdf_material(bssrdf_arg3(q, 0u), bssrdf_arg3(q, 3u));
            if op == 8u {
                let s = bssrdf_sample_radius(t, m, bssrdf_arg(q, 6u));
                return vec2<f32>(s.radius, f32(s.channel));
            }
            return vec2<f32>(bssrdf_pdf_radius(t, m, bssrdf_arg(q, 6u)), 0.0);
        }
        default: {
            return vec2<f32>(0.0, 0.0);
        }
    }
}

/// Answers every record of bssrdf_queries into bssrdf_results (grid-stride loop: any
/// dispatch size covers any number of queries).
@compute @workgroup_size(64)
fn bssrdf_batch(@builtin(global_invocation_id) gid: vec3<u32>,
                @builtin(num_workgroups) groups: vec3<u32>) {
    let t = bssrdf_load();
    let n = min(arrayLength(&bssrdf_queries), arrayLength(&bssrdf_results));
    let stride = groups.x * 64u;
    for (var i = gid.x; i < n; i += stride) {
        let q = bssrdf_queries[i];
        var out = BssrdfOut(vec4<f32>(0.0), vec4<f32>(0.0));
        let op = bssrdf_op(q) & 0xffu;
        if op >= BSSRDF_OP_SAMPLE_PROBE && op <= BSSRDF_OP_PROBE_PDF {
            out = bssrdf_run_probe(t, q);
        } else {
            let r = bssrdf_run(t, q);
            out.lo = vec4<f32>(r, 0.0, 0.0);
        }
        let res = BssrdfResult(bitcast<vec4<u32>>(out.lo), bitcast<vec4<u32>>(out.hi));
        bssrdf_results[i] = res;
    }
}
