struct BssrdfTable {
    ok: bool,
    grid_precision: u32,
    origin_order: u32,
    n_albedo: u32,
    n_radius: u32,
    n_u: u32,
    n_rho: u32,
    rows: u32,
    inverse_albedo: u32,
    profile: u32,
    forward: u32,
    inverse: u32,
    albedo_d: f32,
    albedo_k: f32,
    albedo_b: f32,
    r0_: f32,
    k: f32,
    r1_: f32,
    albedo_last: f32,
    albedo_w_one: f32,
    albedo_scale: f32,
    rho_last: f32,
    radius_last: f32,
    u_last: f32,
    inv_rho_max: f32,
    inv_tau_top: f32,
    inv_tail_factor: f32,
    inv_r0_: f32,
}

struct BssrdfAlbedo {
    albedo: f32,
    absorption: f32,
}

struct BssrdfTaps {
    idx: vec4<u32>,
    w: vec4<f32>,
}

struct BssrdfRow {
    taps: BssrdfTaps,
    r_end: f32,
    inv_r_end: f32,
    inv_w_end: f32,
}

struct BssrdfMaterial {
    albedo: vec3<f32>,
    absorption: vec3<f32>,
    sigma_t: vec3<f32>,
    inv_sigma_t: vec3<f32>,
}

struct BssrdfChannelU {
    channel: u32,
    u: f32,
}

struct BssrdfChannelRadius {
    channel: u32,
    radius: f32,
}

struct BssrdfFrame {
    tangent: vec3<f32>,
    bitangent: vec3<f32>,
    normal: vec3<f32>,
}

struct BssrdfAxisU {
    axis: u32,
    u: f32,
}

struct BssrdfProbeMaterial {
    m: BssrdfMaterial,
    r_max: vec3<f32>,
    kept: vec3<f32>,
}

struct BssrdfProbe {
    origin: vec3<f32>,
    direction: vec3<f32>,
    length: f32,
    channel: u32,
    axis: u32,
    radius: f32,
}

struct BssrdfQuery {
    w0_: vec4<u32>,
    w1_: vec4<u32>,
    w2_: vec4<u32>,
    w3_: vec4<u32>,
}

struct BssrdfResult {
    lo: vec4<u32>,
    hi: vec4<u32>,
}

struct BssrdfOut {
    lo: vec4<f32>,
    hi: vec4<f32>,
}

const BSSRDF_FORMAT_VERSION: u32 = 4u;
const BSSRDF_HEADER_LEN: u32 = 104u;
const BSSRDF_ROW_FIELDS: u32 = 5u;
const BSSRDF_MAGIC_0_: u32 = 1381192514u;
const BSSRDF_MAGIC_1_: u32 = 1651787332u;
const BSSRDF_INVERSE_SCALE: f32 = 32768f;
const BSSRDF_INV_INVERSE_SCALE: f32 = 0.000030517578f;
const BSSRDF_MIN_PROFILE_RADIUS: f32 = 0.000001f;
const BSSRDF_R_MAX_QUANTILE: f32 = 0.999f;
const BSSRDF_TWO_PI: f32 = 6.2831855f;
const BSSRDF_SIGMA_T_MIN: f32 = 0.0000000001f;
const BSSRDF_SIGMA_T_MAX: f32 = 10000000000f;
const BSSRDF_OP_RHO_EFF: u32 = 0u;
const BSSRDF_OP_PDF: u32 = 1u;
const BSSRDF_OP_PROFILE: u32 = 2u;
const BSSRDF_OP_CDF: u32 = 3u;
const BSSRDF_OP_SAMPLE: u32 = 4u;
const BSSRDF_OP_R_MAX: u32 = 5u;
const BSSRDF_OP_ALBEDO_FROM_RHO_EFF: u32 = 6u;
const BSSRDF_OP_R_END: u32 = 7u;
const BSSRDF_OP_SAMPLE_RADIUS: u32 = 8u;
const BSSRDF_OP_PDF_RADIUS: u32 = 9u;
const BSSRDF_OP_SAMPLE_PROBE: u32 = 10u;
const BSSRDF_OP_PROBE_INDICES: u32 = 11u;
const BSSRDF_OP_PROBE_PDF: u32 = 12u;
const BSSRDF_OP_ABSORPTION: u32 = 256u;

@group(0) @binding(0) 
var<storage> bssrdf_table_words: array<u32>;
@group(0) @binding(1) 
var<storage> bssrdf_queries: array<BssrdfQuery>;
@group(0) @binding(2) 
var<storage, read_write> bssrdf_results: array<BssrdfResult>;

fn bssrdf_word(i_1: u32) -> u32 {
    if (i_1 < arrayLength((&bssrdf_table_words))) {
        let _e6: u32 = bssrdf_table_words[i_1];
        return _e6;
    }
    return 0u;
}

fn bssrdf_f32_at(i_2: u32) -> f32 {
    let _e1: u32 = bssrdf_word(i_2);
    return bitcast<f32>(_e1);
}

fn bssrdf_is_nan(x: f32) -> bool {
    return ((bitcast<u32>(x) & 2147483647u) > 2139095040u);
}

fn bssrdf_is_finite(x_1: f32) -> bool {
    return ((bitcast<u32>(x_1) & 2147483647u) < 2139095040u);
}

fn bssrdf_unit(x_2: f32) -> f32 {
    let _e1: bool = bssrdf_is_nan(x_2);
    if _e1 {
        return 0f;
    }
    let _e3: bool = bssrdf_is_finite(x_2);
    if _e3 {
        return clamp(x_2, 0f, 1f);
    }
    return select(0f, 1f, (x_2 > 0f));
}

fn bssrdf_clamp_or(x_3: f32, lo: f32, hi: f32, nan_to: f32) -> f32 {
    let _e4: bool = bssrdf_is_nan(x_3);
    if _e4 {
        return nan_to;
    }
    let _e5: bool = bssrdf_is_finite(x_3);
    if _e5 {
        return clamp(x_3, lo, hi);
    }
    return select(lo, hi, (x_3 > 0f));
}

fn bssrdf_div_rn(a: f32, b: f32) -> f32 {
    var ma: u32;
    var e: i32;
    var rem: u32;
    var q: u32 = 0u;
    var i_3: u32 = 0u;
    var local_1: bool;
    var local_2: bool;
    var local_3: bool;

    let ba: u32 = bitcast<u32>(a);
    let bb: u32 = bitcast<u32>(b);
    ma = ((ba & 8388607u) | 8388608u);
    let mb: u32 = ((bb & 8388607u) | 8388608u);
    e = ((i32(((ba >> 23u) & 255u)) - i32(((bb >> 23u) & 255u))) + 127i);
    let _e27: u32 = ma;
    if (_e27 < mb) {
        let _e29: u32 = ma;
        ma = (_e29 << 1u);
        let _e32: i32 = e;
        e = (_e32 - 1i);
    }
    let _e35: u32 = ma;
    rem = _e35;
    loop {
        let _e41: u32 = i_3;
        if (_e41 < 24u) {
        } else {
            break;
        }
        {
            let _e44: u32 = q;
            q = (_e44 << 1u);
            let _e47: u32 = rem;
            if (_e47 >= mb) {
                let _e49: u32 = rem;
                rem = (_e49 - mb);
                let _e51: u32 = q;
                q = (_e51 | 1u);
            }
            let _e54: u32 = rem;
            rem = (_e54 << 1u);
        }
        continuing {
            let _e58: u32 = i_3;
            i_3 = (_e58 + 1u);
        }
    }
    let _e60: u32 = rem;
    if !((_e60 > mb)) {
        let _e65: u32 = rem;
        if (_e65 == mb) {
            let _e69: u32 = q;
            local_2 = ((_e69 & 1u) == 1u);
        } else {
            local_2 = false;
        }
        let _e75: bool = local_2;
        local_1 = _e75;
    } else {
        local_1 = true;
    }
    let _e77: bool = local_1;
    if _e77 {
        let _e78: u32 = q;
        q = (_e78 + 1u);
        let _e81: u32 = q;
        if (_e81 == 16777216u) {
            let _e84: u32 = q;
            q = (_e84 >> 1u);
            let _e87: i32 = e;
            e = (_e87 + 1i);
        }
    }
    let _e90: i32 = e;
    if !((_e90 <= 0i)) {
        let _e96: i32 = e;
        local_3 = (_e96 >= 255i);
    } else {
        local_3 = true;
    }
    let _e100: bool = local_3;
    if _e100 {
        let _e101: i32 = e;
        return select(0f, 340282350000000000000000000000000000000f, (_e101 >= 255i));
    }
    let _e107: i32 = e;
    let _e111: u32 = q;
    return bitcast<f32>(((u32(_e107) << 23u) | (_e111 & 8388607u)));
}

fn bssrdf_exp(x_in: f32) -> f32 {
    let x_8: f32 = clamp(x_in, -87f, 88f);
    let n_2: f32 = round((x_8 * 1.442695f));
    let r_9: f32 = ((x_8 - (n_2 * 0.69314575f)) - (n_2 * 0.0000014286068f));
    let p_5: f32 = (1f + (r_9 * (1f + (r_9 * (0.5f + (r_9 * (0.16666517f + (r_9 * (0.04166626f + (r_9 * (0.008369152f + (r_9 * 0.0013946447f))))))))))));
    let scale: f32 = bitcast<f32>((u32((i32(n_2) + 127i)) << 23u));
    return (p_5 * scale);
}

fn bssrdf_one_minus_exp_neg(t: f32) -> f32 {
    var x_4: f32;
    var k: i32 = 0i;
    var c: f32 = 0f;
    var hi_1: f32;
    var lo_1: f32;
    var e_1: f32;

    x_4 = -(t);
    let _e3: f32 = x_4;
    let hx: u32 = (bitcast<u32>(_e3) & 2147483647u);
    if (hx >= 1100331076u) {
        return 1f;
    }
    if (hx > 1051816472u) {
        if (hx < 1065686418u) {
            let _e20: f32 = x_4;
            hi_1 = (_e20 + 0.6931381f);
            lo_1 = -0.000009058001f;
            k = -1i;
        } else {
            let _e25: f32 = x_4;
            k = i32(((1.442695f * _e25) - 0.5f));
            let _e31: i32 = k;
            let tk: f32 = f32(_e31);
            let _e33: f32 = x_4;
            hi_1 = (_e33 - (tk * 0.6931381f));
            lo_1 = (tk * 0.000009058001f);
        }
        let _e39: f32 = hi_1;
        let _e40: f32 = lo_1;
        x_4 = (_e39 - _e40);
        let _e42: f32 = hi_1;
        let _e43: f32 = x_4;
        let _e45: f32 = lo_1;
        c = ((_e42 - _e43) - _e45);
    } else {
        if (hx < 855638016u) {
            let _e49: f32 = x_4;
            return -(_e49);
        }
    }
    let _e51: f32 = x_4;
    let hfx: f32 = (0.5f * _e51);
    let _e54: f32 = x_4;
    let hxs: f32 = (_e54 * hfx);
    let r1_: f32 = (1f + (hxs * (-0.033333212f + (hxs * 0.001580717f))));
    let t3_: f32 = (3f - (r1_ * hfx));
    let _e67: f32 = x_4;
    e_1 = (hxs * ((r1_ - t3_) / (6f - (_e67 * t3_))));
    let _e74: i32 = k;
    if (_e74 == 0i) {
        let _e77: f32 = x_4;
        let _e78: f32 = x_4;
        let _e79: f32 = e_1;
        return -((_e77 - ((_e78 * _e79) - hxs)));
    }
    let _e84: f32 = x_4;
    let _e85: f32 = e_1;
    let _e86: f32 = c;
    let _e89: f32 = c;
    e_1 = ((_e84 * (_e85 - _e86)) - _e89);
    let _e91: f32 = e_1;
    e_1 = (_e91 - hxs);
    let _e93: i32 = k;
    if (_e93 == -1i) {
        let _e96: f32 = x_4;
        let _e97: f32 = e_1;
        return -(((0.5f * (_e96 - _e97)) - 0.5f));
    }
    let _e104: i32 = k;
    let twopk: f32 = bitcast<f32>((u32((127i + _e104)) << 23u));
    let _e111: f32 = x_4;
    let _e112: f32 = e_1;
    let y_1: f32 = (((_e111 - _e112) + 1f) * twopk);
    return -((y_1 - 1f));
}

fn bssrdf_estrin8_(c0_: f32, c1_: f32, c2_: f32, c3_: f32, c4_: f32, c5_: f32, c6_: f32, c7_: f32, m: f32) -> f32 {
    let m2_: f32 = (m * m);
    let m4_: f32 = (m2_ * m2_);
    let lo_3: f32 = ((c0_ + (c1_ * m)) + (m2_ * (c2_ + (c3_ * m))));
    let hi_3: f32 = ((c4_ + (c5_ * m)) + (m2_ * (c6_ + (c7_ * m))));
    return (lo_3 + (m4_ * hi_3));
}

fn bssrdf_mantissa_poly(m_1: f32) -> f32 {
    let _e9: f32 = bssrdf_estrin8_(1.4426941f, -0.7212528f, 0.47923604f, -0.3488153f, 0.24376634f, -0.1383674f, 0.05182799f, -0.009088954f, m_1);
    return (m_1 * _e9);
}

fn bssrdf_plog2_(x_5: f32) -> f32 {
    let b_3: u32 = bitcast<u32>(x_5);
    let e_2: i32 = (i32(((b_3 >> 23u) & 255u)) - 127i);
    let m_8: f32 = (bitcast<f32>(((b_3 & 8388607u) | 1065353216u)) - 1f);
    let _e17: f32 = bssrdf_mantissa_poly(m_8);
    return (f32(e_2) + _e17);
}

fn bssrdf_plog2_d(x_6: f32) -> vec2<f32> {
    let b_4: u32 = bitcast<u32>(x_6);
    let biased: u32 = ((b_4 >> 23u) & 255u);
    let m_9: f32 = (bitcast<f32>(((b_4 & 8388607u) | 1065353216u)) - 1f);
    let inv_scale: f32 = bitcast<f32>(select(0u, ((254u - biased) << 23u), (biased <= 254u)));
    let _e30: f32 = bssrdf_estrin8_(1.4426941f, -1.4425056f, 1.4377081f, -1.3952612f, 1.2188317f, -0.83020437f, 0.36279592f, -0.07271163f, m_9);
    let _e35: f32 = bssrdf_mantissa_poly(m_9);
    return vec2<f32>((f32((i32(biased) - 127i)) + _e35), (_e30 * inv_scale));
}

fn bssrdf_tau(u: f32) -> f32 {
    let _e9: f32 = bssrdf_estrin8_(1.4426941f, 0.7215479f, 0.47430778f, 0.44386813f, -0.2250149f, 1.92398f, -2.6731062f, 2.3267722f, u);
    let low: f32 = (u * _e9);
    let _e13: f32 = bssrdf_plog2_((1f - u));
    let high: f32 = -(_e13);
    return select(high, low, (u <= 0.5f));
}

fn bssrdf_in_range(v: f32, lo_2: f32, hi_2: f32) -> bool {
    var local_4: bool;
    var local_5: bool;

    let _e3: bool = bssrdf_is_finite(v);
    if _e3 {
        local_4 = (v >= lo_2);
    } else {
        local_4 = false;
    }
    let _e8: bool = local_4;
    if _e8 {
        local_5 = (v <= hi_2);
    } else {
        local_5 = false;
    }
    let _e13: bool = local_5;
    return _e13;
}

fn bssrdf_finish_load(t_in: BssrdfTable, rho_max: f32, tail_factor: f32, tau_top: f32) -> BssrdfTable {
    var t_1: BssrdfTable;

    t_1 = t_in;
    let _e7: u32 = t_1.n_albedo;
    t_1.albedo_last = f32((_e7 - 1u));
    let _e13: f32 = t_1.albedo_b;
    let _e16: f32 = bssrdf_plog2_((1f + _e13));
    t_1.albedo_w_one = -(_e16);
    let _e19: f32 = t_1.albedo_d;
    let _e22: f32 = bssrdf_plog2_((1f + _e19));
    let _e24: f32 = t_1.albedo_k;
    let _e27: f32 = t_1.albedo_b;
    let _e30: f32 = bssrdf_plog2_((1f + _e27));
    let w_span: f32 = ((_e22 + _e24) + _e30);
    let _e34: f32 = t_1.albedo_last;
    let _e35: f32 = bssrdf_div_rn(_e34, w_span);
    t_1.albedo_scale = _e35;
    let _e38: u32 = t_1.n_rho;
    t_1.rho_last = f32((_e38 - 1u));
    let _e44: u32 = t_1.n_radius;
    t_1.radius_last = f32((_e44 - 1u));
    let _e50: u32 = t_1.n_u;
    t_1.u_last = f32((_e50 - 1u));
    let _e56: f32 = bssrdf_div_rn(1f, rho_max);
    t_1.inv_rho_max = _e56;
    let _e59: f32 = bssrdf_div_rn(1f, tau_top);
    t_1.inv_tau_top = _e59;
    let _e62: f32 = bssrdf_div_rn(1f, tail_factor);
    t_1.inv_tail_factor = _e62;
    let _e66: f32 = t_1.r0_;
    let _e67: f32 = bssrdf_div_rn(1f, _e66);
    t_1.inv_r0_ = _e67;
    let _e68: BssrdfTable = t_1;
    return _e68;
}

fn bssrdf_load() -> BssrdfTable {
    var t_2: BssrdfTable;
    var local_6: bool;
    var local_7: bool;
    var local_8: bool;
    var local_9: bool;
    var local_10: bool;
    var ok: bool;
    var local_11: bool;
    var local_12: bool;
    var local_13: bool;
    var local_14: bool;
    var local_15: bool;
    var local_16: bool;
    var local_17: bool;
    var local_18: bool;
    var local_19: bool;
    var local_20: bool;
    var local_21: bool;
    var local_22: bool;
    var local_23: bool;
    var local_24: bool;
    var local_25: bool;
    var local_26: bool;
    var local_27: bool;
    var local_28: bool;

    let _e2: u32 = bssrdf_word(2u);
    let _e4: u32 = bssrdf_word(3u);
    let _e6: u32 = bssrdf_word(6u);
    let _e8: u32 = bssrdf_word(7u);
    t_2.grid_precision = ((_e4 >> 16u) & 255u);
    t_2.origin_order = ((_e4 >> 24u) & 255u);
    t_2.n_albedo = (_e6 & 65535u);
    t_2.n_radius = (_e6 >> 16u);
    t_2.n_u = (_e8 & 65535u);
    t_2.n_rho = (_e8 >> 16u);
    let _e33: f32 = bssrdf_f32_at(8u);
    t_2.albedo_d = _e33;
    let _e36: f32 = bssrdf_f32_at(9u);
    t_2.r0_ = _e36;
    let _e39: f32 = bssrdf_f32_at(10u);
    t_2.k = _e39;
    let _e41: f32 = bssrdf_f32_at(11u);
    let _e43: f32 = bssrdf_f32_at(12u);
    let _e46: f32 = bssrdf_f32_at(19u);
    t_2.albedo_b = _e46;
    let _e48: f32 = bssrdf_f32_at(20u);
    let _e51: f32 = bssrdf_f32_at(21u);
    t_2.albedo_k = _e51;
    let _e54: f32 = bssrdf_f32_at(24u);
    t_2.r1_ = _e54;
    let _e56: u32 = bssrdf_word(0u);
    if (_e56 == BSSRDF_MAGIC_0_) {
        let _e62: u32 = bssrdf_word(1u);
        local_6 = (_e62 == BSSRDF_MAGIC_1_);
    } else {
        local_6 = false;
    }
    let _e66: bool = local_6;
    if _e66 {
        local_7 = (_e2 == 6815748u);
    } else {
        local_7 = false;
    }
    let _e72: bool = local_7;
    if _e72 {
        let _e76: u32 = t_2.grid_precision;
        if !((_e76 == 1u)) {
            let _e83: u32 = t_2.grid_precision;
            local_9 = (_e83 == 2u);
        } else {
            local_9 = true;
        }
        let _e87: bool = local_9;
        local_8 = _e87;
    } else {
        local_8 = false;
    }
    let _e89: bool = local_8;
    if _e89 {
        let _e93: u32 = t_2.origin_order;
        local_10 = (_e93 <= 1u);
    } else {
        local_10 = false;
    }
    let _e97: bool = local_10;
    ok = _e97;
    let _e100: u32 = t_2.n_albedo;
    let _e102: u32 = t_2.n_radius;
    let _e104: u32 = t_2.n_u;
    let _e106: u32 = t_2.n_rho;
    let sizes: vec4<u32> = vec4<u32>(_e100, _e102, _e104, _e106);
    let _e108: bool = ok;
    if _e108 {
        local_11 = all((sizes >= vec4(4u)));
    } else {
        local_11 = false;
    }
    let _e116: bool = local_11;
    if _e116 {
        local_12 = all((sizes <= vec4(4096u)));
    } else {
        local_12 = false;
    }
    let _e124: bool = local_12;
    ok = _e124;
    let _e125: bool = ok;
    if _e125 {
        let _e129: f32 = t_2.albedo_d;
        let _e132: bool = bssrdf_in_range(_e129, 1f, 1000000000f);
        local_13 = _e132;
    } else {
        local_13 = false;
    }
    let _e134: bool = local_13;
    if _e134 {
        let _e138: f32 = t_2.albedo_k;
        let _e141: bool = bssrdf_in_range(_e138, 0f, 1000f);
        local_14 = _e141;
    } else {
        local_14 = false;
    }
    let _e143: bool = local_14;
    if _e143 {
        let _e147: f32 = t_2.albedo_b;
        let _e150: bool = bssrdf_in_range(_e147, 0f, 1000000000f);
        local_15 = _e150;
    } else {
        local_15 = false;
    }
    let _e152: bool = local_15;
    if _e152 {
        let _e156: f32 = t_2.r0_;
        let _e159: bool = bssrdf_in_range(_e156, 0.000001f, 1000f);
        local_16 = _e159;
    } else {
        local_16 = false;
    }
    let _e161: bool = local_16;
    if _e161 {
        let _e165: f32 = t_2.k;
        let _e168: bool = bssrdf_in_range(_e165, 0f, 1000f);
        local_17 = _e168;
    } else {
        local_17 = false;
    }
    let _e170: bool = local_17;
    if _e170 {
        let _e174: f32 = t_2.r1_;
        let _e176: f32 = t_2.r0_;
        let _e178: bool = bssrdf_in_range(_e174, _e176, 10000000f);
        local_18 = _e178;
    } else {
        local_18 = false;
    }
    let _e180: bool = local_18;
    if _e180 {
        let _e185: bool = bssrdf_in_range(_e41, 0.000001f, 4f);
        local_19 = _e185;
    } else {
        local_19 = false;
    }
    let _e187: bool = local_19;
    if _e187 {
        let _e192: bool = bssrdf_in_range(_e43, 1f, 1000f);
        local_20 = _e192;
    } else {
        local_20 = false;
    }
    let _e194: bool = local_20;
    if _e194 {
        let _e199: bool = bssrdf_in_range(_e48, 0.1f, 120f);
        local_21 = _e199;
    } else {
        local_21 = false;
    }
    let _e201: bool = local_21;
    ok = _e201;
    let _e205: u32 = t_2.grid_precision;
    let p_6: u32 = select(4u, 2u, (_e205 == 1u));
    let _e211: u32 = t_2.n_albedo;
    let inverse_albedo: u32 = (BSSRDF_HEADER_LEN + ((_e211 * BSSRDF_ROW_FIELDS) * 4u));
    let _e218: u32 = t_2.n_rho;
    let profile: u32 = (inverse_albedo + (_e218 * 4u));
    let _e223: u32 = t_2.n_albedo;
    let _e225: u32 = t_2.n_radius;
    let forward: u32 = (profile + ((_e223 * _e225) * p_6));
    let _e230: u32 = t_2.n_albedo;
    let _e232: u32 = t_2.n_radius;
    let inverse: u32 = (forward + ((_e230 * _e232) * p_6));
    let _e237: u32 = t_2.n_albedo;
    let _e239: u32 = t_2.n_u;
    let len: u32 = (inverse + ((_e237 * _e239) * p_6));
    let _e243: bool = ok;
    if _e243 {
        let _e247: u32 = bssrdf_word(13u);
        local_22 = (_e247 == BSSRDF_HEADER_LEN);
    } else {
        local_22 = false;
    }
    let _e250: bool = local_22;
    if _e250 {
        let _e254: u32 = bssrdf_word(14u);
        local_23 = (_e254 == inverse_albedo);
    } else {
        local_23 = false;
    }
    let _e257: bool = local_23;
    if _e257 {
        let _e261: u32 = bssrdf_word(15u);
        local_24 = (_e261 == profile);
    } else {
        local_24 = false;
    }
    let _e264: bool = local_24;
    if _e264 {
        let _e268: u32 = bssrdf_word(16u);
        local_25 = (_e268 == forward);
    } else {
        local_25 = false;
    }
    let _e271: bool = local_25;
    if _e271 {
        let _e275: u32 = bssrdf_word(17u);
        local_26 = (_e275 == inverse);
    } else {
        local_26 = false;
    }
    let _e278: bool = local_26;
    if _e278 {
        let _e282: u32 = bssrdf_word(18u);
        local_27 = (_e282 == len);
    } else {
        local_27 = false;
    }
    let _e285: bool = local_27;
    if _e285 {
        local_28 = (len <= (4u * arrayLength((&bssrdf_table_words))));
    } else {
        local_28 = false;
    }
    let _e294: bool = local_28;
    ok = _e294;
    let _e296: bool = ok;
    t_2.ok = _e296;
    let _e297: bool = ok;
    if !(_e297) {
        t_2.n_albedo = 4u;
        t_2.n_radius = 4u;
        t_2.n_u = 4u;
        t_2.n_rho = 4u;
        t_2.albedo_d = 1f;
        t_2.albedo_k = 0f;
        t_2.albedo_b = 0f;
        t_2.r0_ = 1f;
        t_2.k = 0f;
        t_2.r1_ = 1f;
        let _e319: BssrdfTable = t_2;
        let _e323: BssrdfTable = bssrdf_finish_load(_e319, 1f, 1f, 1f);
        return _e323;
    }
    t_2.rows = (BSSRDF_HEADER_LEN / 4u);
    t_2.inverse_albedo = (inverse_albedo / 4u);
    t_2.profile = (profile / 4u);
    t_2.forward = (forward / 4u);
    t_2.inverse = (inverse / 4u);
    let _e339: BssrdfTable = t_2;
    let _e340: BssrdfTable = bssrdf_finish_load(_e339, _e41, _e43, _e48);
    return _e340;
}

fn bssrdf_albedo(albedo: f32) -> BssrdfAlbedo {
    let _e1: f32 = bssrdf_unit(albedo);
    return BssrdfAlbedo(_e1, (1f - _e1));
}

fn bssrdf_albedo_from_absorption(absorption: f32) -> BssrdfAlbedo {
    let _e1: f32 = bssrdf_unit(absorption);
    return BssrdfAlbedo((1f - _e1), _e1);
}

fn bssrdf_taps(s_in: f32, last_f: f32, n: u32) -> BssrdfTaps {
    var r: BssrdfTaps;

    let last: u32 = (n - 1u);
    let _e7: f32 = bssrdf_clamp_or(s_in, 0f, last_f, 0f);
    let i_8: u32 = min(u32(round((_e7 - 0.5f))), (last - 1u));
    let t_31: f32 = (_e7 - f32(i_8));
    let t2_: f32 = (t_31 * t_31);
    let t3_1: f32 = ((t_31 * t_31) * t_31);
    r.w.x = (0.5f * ((-(t_31) + (2f * t2_)) - t3_1));
    r.w.y = (0.5f * ((2f - (5f * t2_)) + (3f * t3_1)));
    r.w.z = (0.5f * ((t_31 + (4f * t2_)) - (3f * t3_1)));
    r.w.w = (0.5f * (-(t2_) + t3_1));
    r.idx.x = select((i_8 - 1u), 0u, (i_8 == 0u));
    r.idx.y = i_8;
    r.idx.z = (i_8 + 1u);
    r.idx.w = (i_8 + 2u);
    if (i_8 == 0u) {
        let _e79: f32 = r.w.y;
        let _e82: f32 = r.w.x;
        r.w.y = (_e79 + (3f * _e82));
        let _e88: f32 = r.w.z;
        let _e91: f32 = r.w.x;
        r.w.z = (_e88 - (3f * _e91));
        let _e97: f32 = r.w.w;
        let _e100: f32 = r.w.x;
        r.w.w = (_e97 + _e100);
        r.w.x = 0f;
        r.idx.x = 0u;
    }
    if ((i_8 + 2u) > last) {
        let _e113: f32 = r.w.z;
        let _e116: f32 = r.w.w;
        r.w.z = (_e113 + (3f * _e116));
        let _e122: f32 = r.w.y;
        let _e125: f32 = r.w.w;
        r.w.y = (_e122 - (3f * _e125));
        let _e131: f32 = r.w.x;
        let _e134: f32 = r.w.w;
        r.w.x = (_e131 + _e134);
        r.w.w = 0f;
        r.idx.w = last;
    }
    let _e141: BssrdfTaps = r;
    return _e141;
}

fn bssrdf_taps_run(s: f32, last_f_1: f32, n_1: u32) -> BssrdfTaps {
    var r_1: BssrdfTaps;

    let _e3: BssrdfTaps = bssrdf_taps(s, last_f_1, n_1);
    if (_e3.idx.x == _e3.idx.y) {
        r_1.idx.x = 0u;
        r_1.w.x = _e3.w.y;
        r_1.w.y = _e3.w.z;
        r_1.w.z = _e3.w.w;
        r_1.w.w = 0f;
    } else {
        if (_e3.idx.w == _e3.idx.z) {
            r_1.idx.x = select((_e3.idx.x - 1u), 0u, (_e3.idx.x == 0u));
            r_1.w.x = 0f;
            r_1.w.y = _e3.w.x;
            r_1.w.z = _e3.w.y;
            r_1.w.w = _e3.w.z;
        } else {
            r_1 = _e3;
        }
    }
    let _e60: BssrdfTaps = r_1;
    return _e60;
}

fn bssrdf_weighted(base: u32, taps: BssrdfTaps, stride: u32, offset: u32) -> f32 {
    var acc: f32 = 0f;
    var k_1: u32 = 0u;

    loop {
        let _e8: u32 = k_1;
        if (_e8 < 4u) {
        } else {
            break;
        }
        {
            let _e12: u32 = k_1;
            if (taps.w[_e12] != 0f) {
                let _e16: f32 = acc;
                let _e18: u32 = k_1;
                let _e21: u32 = k_1;
                let _e26: f32 = bssrdf_f32_at(((base + (taps.idx[_e21] * stride)) + offset));
                acc = (_e16 + (taps.w[_e18] * _e26));
            }
        }
        continuing {
            let _e30: u32 = k_1;
            k_1 = (_e30 + 1u);
        }
    }
    let _e32: f32 = acc;
    return _e32;
}

fn bssrdf_half(h: u32) -> f32 {
    let normal_2: f32 = unpack2x16float((h & 65535u)).x;
    let sub: f32 = (f32((h & 1023u)) * 0.000000059604645f);
    let v_4: f32 = select(normal_2, sub, ((h & 31744u) == 0u));
    return select(v_4, -(v_4), ((h & 32768u) != 0u));
}

fn bssrdf_grid(t_3: BssrdfTable, base_1: u32, i_4: u32) -> f32 {
    if (t_3.grid_precision == 1u) {
        let _e9: u32 = bssrdf_word((base_1 + (i_4 >> 1u)));
        let _e17: f32 = bssrdf_half(select(_e9, (_e9 >> 16u), ((i_4 & 1u) == 1u)));
        return _e17;
    }
    let _e19: f32 = bssrdf_f32_at((base_1 + i_4));
    return _e19;
}

fn bssrdf_bicubic(t_4: BssrdfTable, base_2: u32, cols: u32, rows: BssrdfTaps, s_1: f32) -> f32 {
    var acc_1: f32 = 0f;
    var k_2: u32 = 0u;

    let _e8: BssrdfTaps = bssrdf_taps_run(s_1, f32((cols - 1u)), cols);
    let c0_1: u32 = _e8.idx.x;
    loop {
        let _e15: u32 = k_2;
        if (_e15 < 4u) {
        } else {
            break;
        }
        {
            let _e19: u32 = k_2;
            let wr: f32 = rows.w[_e19];
            if (wr == 0f) {
                continue;
            }
            let _e24: u32 = k_2;
            let first: u32 = ((rows.idx[_e24] * cols) + c0_1);
            let _e30: f32 = bssrdf_grid(t_4, base_2, first);
            let _e36: f32 = bssrdf_grid(t_4, base_2, (first + 1u));
            let _e43: f32 = bssrdf_grid(t_4, base_2, (first + 2u));
            let _e50: f32 = bssrdf_grid(t_4, base_2, (first + 3u));
            let v_5: f32 = ((((_e8.w.x * _e30) + (_e8.w.y * _e36)) + (_e8.w.z * _e43)) + (_e8.w.w * _e50));
            let _e53: f32 = acc_1;
            acc_1 = (_e53 + (wr * v_5));
        }
        continuing {
            let _e57: u32 = k_2;
            k_2 = (_e57 + 1u);
        }
    }
    let _e59: f32 = acc_1;
    return _e59;
}

fn bssrdf_row_taps(t_5: BssrdfTable, a_1: BssrdfAlbedo) -> BssrdfTaps {
    let delta: f32 = sqrt(a_1.absorption);
    let _e8: f32 = bssrdf_plog2_((1f + (t_5.albedo_d * delta)));
    let _e17: f32 = bssrdf_plog2_((1f + (t_5.albedo_b * a_1.albedo)));
    let w: f32 = ((_e8 + (t_5.albedo_k * delta)) - _e17);
    let _e25: BssrdfTaps = bssrdf_taps(((w - t_5.albedo_w_one) * t_5.albedo_scale), t_5.albedo_last, t_5.n_albedo);
    return _e25;
}

fn bssrdf_row(t_6: BssrdfTable, a_2: BssrdfAlbedo) -> BssrdfRow {
    var p: BssrdfRow;

    let _e4: BssrdfTaps = bssrdf_row_taps(t_6, a_2);
    p.taps = _e4;
    let _e7: BssrdfTaps = p.taps;
    let _e10: f32 = bssrdf_weighted(t_6.rows, _e7, BSSRDF_ROW_FIELDS, 0u);
    let _e12: f32 = bssrdf_exp(_e10);
    p.r_end = _e12;
    let _e15: f32 = bssrdf_exp(-(_e10));
    p.inv_r_end = _e15;
    let _e19: BssrdfTaps = p.taps;
    let _e22: f32 = bssrdf_weighted(t_6.rows, _e19, BSSRDF_ROW_FIELDS, 4u);
    p.inv_w_end = _e22;
    let _e23: BssrdfRow = p;
    return _e23;
}

fn bssrdf_radial(t_7: BssrdfTable, r_2: f32, p_1: BssrdfRow) -> vec2<f32> {
    let _e7: vec2<f32> = bssrdf_plog2_d((1f + (r_2 * t_7.inv_r0_)));
    let w_1: f32 = (_e7.x + ((t_7.k * r_2) * p_1.inv_r_end));
    let dw: f32 = ((_e7.y * t_7.inv_r0_) + (t_7.k * p_1.inv_r_end));
    return vec2<f32>((w_1 * p_1.inv_w_end), (dw * p_1.inv_w_end));
}

fn bssrdf_rho_eff_at(t_8: BssrdfTable, a_3: BssrdfAlbedo, taps_1: BssrdfTaps) -> f32 {
    let _e7: f32 = bssrdf_weighted(t_8.rows, taps_1, BSSRDF_ROW_FIELDS, 2u);
    return max((a_3.albedo * _e7), 0f);
}

fn bssrdf_rho_eff(t_9: BssrdfTable, a_4: BssrdfAlbedo) -> f32 {
    if !(t_9.ok) {
        return 0f;
    }
    let _e5: BssrdfTaps = bssrdf_row_taps(t_9, a_4);
    let _e6: f32 = bssrdf_rho_eff_at(t_9, a_4, _e5);
    return _e6;
}

fn bssrdf_pdf_at(t_10: BssrdfTable, p_2: BssrdfRow, r_3: f32) -> f32 {
    var local_29: bool;
    var local_30: bool;

    let _e3: bool = bssrdf_is_finite(r_3);
    if !(!(_e3)) {
        if (r_3 >= 0f) {
            local_30 = (r_3 < p_2.r_end);
        } else {
            local_30 = false;
        }
        let _e15: bool = local_30;
        local_29 = !(_e15);
    } else {
        local_29 = true;
    }
    let _e18: bool = local_29;
    if _e18 {
        return 0f;
    }
    let _e20: vec2<f32> = bssrdf_radial(t_10, r_3, p_2);
    let _e27: f32 = bssrdf_bicubic(t_10, t_10.profile, t_10.n_radius, p_2.taps, (_e20.x * t_10.radius_last));
    let stored_1: f32 = max(_e27, 0f);
    let num: f32 = select((r_3 + t_10.r0_), r_3, (t_10.origin_order == 1u));
    return max((((stored_1 * num) / (r_3 + t_10.r1_)) * _e20.y), 0f);
}

fn bssrdf_pdf(t_11: BssrdfTable, a_5: BssrdfAlbedo, r_4: f32) -> f32 {
    if !(t_11.ok) {
        return 0f;
    }
    let _e6: BssrdfRow = bssrdf_row(t_11, a_5);
    let _e7: f32 = bssrdf_pdf_at(t_11, _e6, r_4);
    return _e7;
}

fn bssrdf_profile(t_12: BssrdfTable, a_6: BssrdfAlbedo, r_in: f32) -> f32 {
    if !(t_12.ok) {
        return 0f;
    }
    let _e9: f32 = bssrdf_clamp_or(r_in, BSSRDF_MIN_PROFILE_RADIUS, 340282350000000000000000000000000000000f, BSSRDF_MIN_PROFILE_RADIUS);
    let _e10: BssrdfRow = bssrdf_row(t_12, a_6);
    let _e11: f32 = bssrdf_pdf_at(t_12, _e10, _e9);
    if (_e11 == 0f) {
        return 0f;
    }
    let _e16: f32 = bssrdf_rho_eff_at(t_12, a_6, _e10.taps);
    return ((_e16 * _e11) / (BSSRDF_TWO_PI * _e9));
}

fn bssrdf_cdf(t_13: BssrdfTable, a_7: BssrdfAlbedo, r_5: f32) -> f32 {
    var local_31: bool;
    var local_32: bool;
    var local_33: bool;

    if !(!(t_13.ok)) {
        let _e8: bool = bssrdf_is_nan(r_5);
        local_31 = _e8;
    } else {
        local_31 = true;
    }
    let _e10: bool = local_31;
    if !(_e10) {
        local_32 = !((r_5 > 0f));
    } else {
        local_32 = true;
    }
    let _e18: bool = local_32;
    if _e18 {
        return 0f;
    }
    let _e20: BssrdfRow = bssrdf_row(t_13, a_7);
    let _e21: bool = bssrdf_is_finite(r_5);
    if !(!(_e21)) {
        local_33 = (r_5 >= _e20.r_end);
    } else {
        local_33 = true;
    }
    let _e29: bool = local_33;
    if _e29 {
        return 1f;
    }
    let _e31: vec2<f32> = bssrdf_radial(t_13, r_5, _e20);
    let _e38: f32 = bssrdf_bicubic(t_13, t_13.forward, t_13.n_radius, _e20.taps, (_e31.x * t_13.radius_last));
    let tt: f32 = max(_e38, 0f);
    let _e41: f32 = bssrdf_one_minus_exp_neg(tt);
    return _e41;
}

fn bssrdf_sample_row(t_14: BssrdfTable, p_3: BssrdfRow, u_in: f32) -> f32 {
    var stored: f32;

    let _e3: f32 = bssrdf_unit(u_in);
    let _e4: f32 = bssrdf_tau(_e3);
    let nu2_: f32 = min((_e4 * t_14.inv_tau_top), 1f);
    let s_3: f32 = (sqrt(nu2_) * t_14.u_last);
    if (s_3 >= 1f) {
        let _e18: f32 = bssrdf_bicubic(t_14, t_14.inverse, t_14.n_u, p_3.taps, s_3);
        stored = _e18;
    } else {
        let _e23: f32 = bssrdf_bicubic(t_14, t_14.inverse, t_14.n_u, p_3.taps, 1f);
        stored = (_e23 * (s_3 * s_3));
    }
    let _e26: f32 = stored;
    let _e28: f32 = stored;
    let y_2: f32 = select((_e26 * nu2_), _e28, (t_14.origin_order == 1u));
    return (sqrt((clamp(y_2, 0f, BSSRDF_INVERSE_SCALE) * BSSRDF_INV_INVERSE_SCALE)) * p_3.r_end);
}

fn bssrdf_sample(t_15: BssrdfTable, a_8: BssrdfAlbedo, u_1: f32) -> f32 {
    if !(t_15.ok) {
        return 0f;
    }
    let _e6: BssrdfRow = bssrdf_row(t_15, a_8);
    let _e7: f32 = bssrdf_sample_row(t_15, _e6, u_1);
    return _e7;
}

fn bssrdf_r_max(t_16: BssrdfTable, a_9: BssrdfAlbedo, q_1: f32) -> f32 {
    if !(t_16.ok) {
        return 0f;
    }
    let _e6: BssrdfRow = bssrdf_row(t_16, a_9);
    if (q_1 == BSSRDF_R_MAX_QUANTILE) {
        return (_e6.r_end * t_16.inv_tail_factor);
    }
    let _e12: f32 = bssrdf_sample_row(t_16, _e6, q_1);
    return _e12;
}

fn bssrdf_r_end(t_17: BssrdfTable, a_10: BssrdfAlbedo) -> f32 {
    if !(t_17.ok) {
        return 0f;
    }
    let _e5: BssrdfRow = bssrdf_row(t_17, a_10);
    return _e5.r_end;
}

fn bssrdf_inverse_albedo_node(t_18: BssrdfTable, j: i32) -> f32 {
    let n_3: i32 = i32(t_18.n_rho);
    let k_3: i32 = clamp(j, 0i, (n_3 - 1i));
    let _e11: f32 = bssrdf_f32_at((t_18.inverse_albedo + u32(k_3)));
    if (j < 0i) {
        let _e17: f32 = bssrdf_f32_at((t_18.inverse_albedo + 1u));
        let _e21: f32 = bssrdf_f32_at((t_18.inverse_albedo + 2u));
        return ((3f * (_e11 - _e17)) + _e21);
    }
    if (j >= n_3) {
        let _e32: f32 = bssrdf_f32_at((t_18.inverse_albedo + u32((n_3 - 2i))));
        let _e38: f32 = bssrdf_f32_at((t_18.inverse_albedo + u32((n_3 - 3i))));
        return ((3f * (_e11 - _e32)) + _e38);
    }
    return _e11;
}

fn bssrdf_inverse_albedo_cubic(t_19: BssrdfTable, s_2: f32) -> f32 {
    let i_9: u32 = min(u32(round((s_2 - 0.5f))), (t_19.n_rho - 2u));
    let f_4: f32 = (s_2 - f32(i_9));
    let j_1: i32 = i32(i_9);
    let _e15: f32 = bssrdf_inverse_albedo_node(t_19, (j_1 - 1i));
    let _e16: f32 = bssrdf_inverse_albedo_node(t_19, j_1);
    let _e19: f32 = bssrdf_inverse_albedo_node(t_19, (j_1 + 1i));
    let _e22: f32 = bssrdf_inverse_albedo_node(t_19, (j_1 + 2i));
    let b_5: f32 = (0.5f * (_e19 - _e15));
    let c_6: f32 = (0.5f * ((((2f * _e15) - (5f * _e16)) + (4f * _e19)) - _e22));
    let d_1: f32 = (0.5f * (((-(_e15) + (3f * _e16)) - (3f * _e19)) + _e22));
    return ((_e16 + (f_4 * b_5)) + ((f_4 * f_4) * (c_6 + (f_4 * d_1))));
}

fn bssrdf_albedo_for_rho_eff(t_20: BssrdfTable, rho: f32) -> BssrdfAlbedo {
    var local_34: bool;
    var local_35: bool;
    var y: f32;

    if !(!(t_20.ok)) {
        let _e7: bool = bssrdf_is_nan(rho);
        local_34 = _e7;
    } else {
        local_34 = true;
    }
    let _e9: bool = local_34;
    if !(_e9) {
        local_35 = !((rho > 0f));
    } else {
        local_35 = true;
    }
    let _e17: bool = local_35;
    if _e17 {
        return BssrdfAlbedo(0f, 1f);
    }
    let _e21: bool = bssrdf_is_finite(rho);
    if !(_e21) {
        return BssrdfAlbedo(1f, 0f);
    }
    let s_4: f32 = (sqrt((rho * t_20.inv_rho_max)) * t_20.rho_last);
    if !((s_4 < t_20.rho_last)) {
        return BssrdfAlbedo(1f, 0f);
    }
    if (t_20.n_rho <= 128u) {
        let _e41: f32 = bssrdf_inverse_albedo_cubic(t_20, s_4);
        y = _e41;
    } else {
        let _e45: BssrdfTaps = bssrdf_taps(s_4, t_20.rho_last, t_20.n_rho);
        let _e48: f32 = bssrdf_weighted(t_20.inverse_albedo, _e45, 1u, 0u);
        y = _e48;
    }
    let _e49: f32 = y;
    let yc: f32 = clamp(_e49, 0f, 1f);
    let _e54: BssrdfAlbedo = bssrdf_albedo_from_absorption((yc * yc));
    return _e54;
}

fn bssrdf_albedo_from_rho_eff(t_21: BssrdfTable, rho_1: f32) -> f32 {
    let _e2: BssrdfAlbedo = bssrdf_albedo_for_rho_eff(t_21, rho_1);
    return _e2.albedo;
}

fn bssrdf_material(albedo_1: vec3<f32>, sigma_t_prime: vec3<f32>) -> BssrdfMaterial {
    var m_2: BssrdfMaterial;
    var c_1: u32 = 0u;

    loop {
        let _e5: u32 = c_1;
        if (_e5 < 3u) {
        } else {
            break;
        }
        {
            let _e8: u32 = c_1;
            let _e10: BssrdfAlbedo = bssrdf_albedo(albedo_1[_e8]);
            let _e12: u32 = c_1;
            m_2.albedo[_e12] = _e10.albedo;
            let _e16: u32 = c_1;
            m_2.absorption[_e16] = _e10.absorption;
            let _e19: u32 = c_1;
            let _e24: f32 = bssrdf_clamp_or(sigma_t_prime[_e19], BSSRDF_SIGMA_T_MIN, BSSRDF_SIGMA_T_MAX, 1f);
            let _e26: u32 = c_1;
            m_2.sigma_t[_e26] = _e24;
            let _e29: u32 = c_1;
            let _e32: f32 = bssrdf_div_rn(1f, _e24);
            m_2.inv_sigma_t[_e29] = _e32;
        }
        continuing {
            let _e34: u32 = c_1;
            c_1 = (_e34 + 1u);
        }
    }
    let _e36: BssrdfMaterial = m_2;
    return _e36;
}

fn bssrdf_material_albedo(m_3: BssrdfMaterial, c_2: u32) -> BssrdfAlbedo {
    return BssrdfAlbedo(m_3.albedo[c_2], m_3.absorption[c_2]);
}

fn bssrdf_select_channel(u_2: f32) -> BssrdfChannelU {
    let _e4: f32 = bssrdf_clamp_or(u_2, 0f, 1f, 0f);
    let u3_: f32 = (_e4 * 3f);
    let c_7: u32 = select(select(2u, 1u, (u3_ < 2f)), 0u, (u3_ < 1f));
    return BssrdfChannelU(c_7, clamp((u3_ - f32(c_7)), 0f, 1f));
}

fn bssrdf_sample_radius(t_22: BssrdfTable, m_4: BssrdfMaterial, u_3: f32) -> BssrdfChannelRadius {
    let _e3: BssrdfChannelU = bssrdf_select_channel(u_3);
    let _e5: BssrdfAlbedo = bssrdf_material_albedo(m_4, _e3.channel);
    let _e7: f32 = bssrdf_sample(t_22, _e5, _e3.u);
    let r_10: f32 = (_e7 * m_4.inv_sigma_t[_e3.channel]);
    return BssrdfChannelRadius(_e3.channel, r_10);
}

fn bssrdf_pdf_rgb(t_23: BssrdfTable, m_5: BssrdfMaterial, r_6: f32) -> vec3<f32> {
    var p_4: vec3<f32>;
    var c_3: u32 = 0u;

    loop {
        let _e6: u32 = c_3;
        if (_e6 < 3u) {
        } else {
            break;
        }
        {
            let _e10: u32 = c_3;
            let s_5: f32 = m_5.sigma_t[_e10];
            let _e12: u32 = c_3;
            let _e14: u32 = c_3;
            let _e15: BssrdfAlbedo = bssrdf_material_albedo(m_5, _e14);
            let _e17: f32 = bssrdf_pdf(t_23, _e15, (r_6 * s_5));
            p_4[_e12] = (s_5 * _e17);
        }
        continuing {
            let _e20: u32 = c_3;
            c_3 = (_e20 + 1u);
        }
    }
    let _e22: vec3<f32> = p_4;
    return _e22;
}

fn bssrdf_pdf_radius(t_24: BssrdfTable, m_6: BssrdfMaterial, r_7: f32) -> f32 {
    let _e3: vec3<f32> = bssrdf_pdf_rgb(t_24, m_6, r_7);
    return (((_e3.x + _e3.y) + _e3.z) / 3f);
}

fn bssrdf_div(a_11: f32, b_1: f32) -> f32 {
    if !((abs(a_11) >= 0.000000000000000000000000000000000000011754944f)) {
        return 0f;
    }
    let _e9: f32 = bssrdf_div_rn(abs(a_11), abs(b_1));
    return select(_e9, -(_e9), ((a_11 < 0f) != (b_1 < 0f)));
}

fn bssrdf_dot(a_12: vec3<f32>, b_2: vec3<f32>) -> f32 {
    return (((a_12.x * b_2.x) + (a_12.y * b_2.y)) + (a_12.z * b_2.z));
}

fn bssrdf_all_finite(v_1: vec3<f32>) -> bool {
    var local_36: bool;
    var local_37: bool;

    let _e2: bool = bssrdf_is_finite(v_1.x);
    if _e2 {
        let _e6: bool = bssrdf_is_finite(v_1.y);
        local_36 = _e6;
    } else {
        local_36 = false;
    }
    let _e8: bool = local_36;
    if _e8 {
        let _e12: bool = bssrdf_is_finite(v_1.z);
        local_37 = _e12;
    } else {
        local_37 = false;
    }
    let _e14: bool = local_37;
    return _e14;
}

fn bssrdf_unit_or(v_2: vec3<f32>, fallback: vec3<f32>) -> vec3<f32> {
    let _e2: bool = bssrdf_all_finite(v_2);
    if !(_e2) {
        return fallback;
    }
    let big: f32 = max(abs(v_2.x), max(abs(v_2.y), abs(v_2.z)));
    if !((big >= 0.000000000000000000000000000000000000011754944f)) {
        return fallback;
    }
    let _e16: f32 = bssrdf_div(v_2.x, big);
    let _e18: f32 = bssrdf_div(v_2.y, big);
    let _e20: f32 = bssrdf_div(v_2.z, big);
    let w_2: vec3<f32> = vec3<f32>(_e16, _e18, _e20);
    let _e23: f32 = bssrdf_dot(w_2, w_2);
    let _e25: f32 = bssrdf_div(1f, sqrt(_e23));
    return (w_2 * _e25);
}

fn bssrdf_frame(normal: vec3<f32>) -> BssrdfFrame {
    var f: BssrdfFrame;

    let _e5: vec3<f32> = bssrdf_unit_or(normal, vec3<f32>(0f, 0f, 1f));
    let sgn: f32 = select(-1f, 1f, ((bitcast<u32>(_e5.z) >> 31u) == 0u));
    let _e18: f32 = bssrdf_div(-1f, (sgn + _e5.z));
    let b_6: f32 = ((_e5.x * _e5.y) * _e18);
    f.tangent = vec3<f32>((1f + (((sgn * _e5.x) * _e5.x) * _e18)), (sgn * b_6), (-(sgn) * _e5.x));
    f.bitangent = vec3<f32>(b_6, (sgn + ((_e5.y * _e5.y) * _e18)), -(_e5.y));
    f.normal = _e5;
    let _e47: BssrdfFrame = f;
    return _e47;
}

fn bssrdf_to_local(f_1: BssrdfFrame, v_3: vec3<f32>) -> vec3<f32> {
    let _e3: f32 = bssrdf_dot(v_3, f_1.tangent);
    let _e5: f32 = bssrdf_dot(v_3, f_1.bitangent);
    let _e7: f32 = bssrdf_dot(v_3, f_1.normal);
    return vec3<f32>(_e3, _e5, _e7);
}

fn bssrdf_sincos(x_7: f32) -> vec2<f32> {
    let k_4: f32 = round((x_7 * 0.63661975f));
    let r_11: f32 = (((x_7 - (k_4 * 1.5703125f)) - (k_4 * 0.0004837513f)) - (k_4 * 0.0000000754979f));
    let z: f32 = (r_11 * r_11);
    let s_6: f32 = (r_11 + ((r_11 * z) * (-0.16666655f + (z * (0.008332161f + (z * -0.00019515296f))))));
    let c_8: f32 = ((1f - (0.5f * z)) + ((z * z) * (0.041666646f + (z * (-0.0013887316f + (z * 0.000024433157f))))));
    switch (u32(k_4) & 3u) {
        case 0u: {
            return vec2<f32>(s_6, c_8);
        }
        case 1u: {
            return vec2<f32>(c_8, -(s_6));
        }
        case 2u: {
            return vec2<f32>(-(s_6), -(c_8));
        }
        default: {
            return vec2<f32>(-(c_8), s_6);
        }
    }
}

fn bssrdf_select_axis(u_in_1: f32) -> BssrdfAxisU {
    let _e4: f32 = bssrdf_clamp_or(u_in_1, 0f, 1f, 0f);
    if (_e4 < 0.5f) {
        return BssrdfAxisU(2u, (_e4 * 2f));
    }
    if (_e4 < 0.75f) {
        return BssrdfAxisU(0u, min(((_e4 - 0.5f) * 4f), 1f));
    }
    return BssrdfAxisU(1u, clamp((((_e4 - 0.5f) - 0.25f) * 4f), 0f, 1f));
}

fn bssrdf_axis_probability(i_5: u32) -> f32 {
    return select(0.25f, 0.5f, (i_5 >= 2u));
}

fn bssrdf_probe_material(t_25: BssrdfTable, m_7: BssrdfMaterial) -> BssrdfProbeMaterial {
    var pm: BssrdfProbeMaterial;
    var c_4: u32 = 0u;

    pm.m = m_7;
    loop {
        let _e6: u32 = c_4;
        if (_e6 < 3u) {
        } else {
            break;
        }
        {
            let _e9: u32 = c_4;
            let _e10: BssrdfAlbedo = bssrdf_material_albedo(m_7, _e9);
            let _e12: f32 = bssrdf_r_max(t_25, _e10, BSSRDF_R_MAX_QUANTILE);
            let _e14: u32 = c_4;
            let _e17: u32 = c_4;
            let _e19: f32 = bssrdf_div(_e12, m_7.sigma_t[_e17]);
            pm.r_max[_e14] = _e19;
            let _e21: u32 = c_4;
            let _e23: f32 = bssrdf_cdf(t_25, _e10, _e12);
            pm.kept[_e21] = max(_e23, 0.5f);
        }
        continuing {
            let _e27: u32 = c_4;
            c_4 = (_e27 + 1u);
        }
    }
    let _e29: BssrdfProbeMaterial = pm;
    return _e29;
}

fn bssrdf_sample_probe(t_26: BssrdfTable, pm_1: BssrdfProbeMaterial, f_2: BssrdfFrame, p_in: vec3<f32>, u_axis: f32, u_disk: vec2<f32>) -> BssrdfProbe {
    var a1_: vec3<f32>;
    var a2_: vec3<f32>;
    var a3_: vec3<f32>;
    var probe: BssrdfProbe;

    let _e6: BssrdfAxisU = bssrdf_select_axis(u_axis);
    let axis_1: u32 = _e6.axis;
    let _e9: BssrdfChannelU = bssrdf_select_channel(u_disk.x);
    let c_9: u32 = _e9.channel;
    let _e15: f32 = bssrdf_clamp_or(_e9.u, 0f, 1f, 0f);
    let u_4: f32 = (_e15 * pm_1.kept[c_9]);
    let _e20: BssrdfAlbedo = bssrdf_material_albedo(pm_1.m, c_9);
    let _e21: f32 = bssrdf_sample(t_26, _e20, u_4);
    let r_12: f32 = min((_e21 * pm_1.m.inv_sigma_t[c_9]), pm_1.r_max[c_9]);
    let r_max: f32 = pm_1.r_max[c_9];
    let _e36: f32 = bssrdf_clamp_or(u_disk.y, 0f, 1f, 0f);
    let phi: f32 = (BSSRDF_TWO_PI * _e36);
    let _e38: vec2<f32> = bssrdf_sincos(phi);
    a1_ = f_2.tangent;
    a2_ = f_2.bitangent;
    a3_ = f_2.normal;
    if (axis_1 == 0u) {
        a1_ = f_2.bitangent;
        a2_ = f_2.normal;
        a3_ = f_2.tangent;
    } else {
        if (axis_1 == 1u) {
            a1_ = f_2.normal;
            a2_ = f_2.tangent;
            a3_ = f_2.bitangent;
        }
    }
    let half: f32 = sqrt(max(((r_max * r_max) - (r_12 * r_12)), 0f));
    let _e63: bool = bssrdf_all_finite(p_in);
    let p_7: vec3<f32> = select(vec3(0f), p_in, _e63);
    let _e68: vec3<f32> = a1_;
    let _e71: vec3<f32> = a2_;
    let _e76: vec3<f32> = a3_;
    probe.origin = ((p_7 + (r_12 * ((_e38.y * _e68) + (_e38.x * _e71)))) - (half * _e76));
    let _e80: vec3<f32> = a3_;
    probe.direction = _e80;
    probe.length = (2f * half);
    probe.channel = c_9;
    probe.axis = axis_1;
    probe.radius = r_12;
    let _e87: BssrdfProbe = probe;
    return _e87;
}

fn bssrdf_disk_pdf(t_27: BssrdfTable, pm_2: BssrdfProbeMaterial, r_8: f32) -> vec3<f32> {
    var d: vec3<f32> = vec3(0f);
    var c_5: u32 = 0u;

    let _e6: bool = bssrdf_is_finite(r_8);
    if !(_e6) {
        let _e8: vec3<f32> = d;
        return _e8;
    }
    loop {
        let _e11: u32 = c_5;
        if (_e11 < 3u) {
        } else {
            break;
        }
        {
            let _e15: u32 = c_5;
            if (r_8 < pm_2.r_max[_e15]) {
                let _e20: u32 = c_5;
                let s_7: f32 = pm_2.m.sigma_t[_e20];
                let _e26: f32 = bssrdf_clamp_or((r_8 * s_7), BSSRDF_MIN_PROFILE_RADIUS, 340282350000000000000000000000000000000f, BSSRDF_MIN_PROFILE_RADIUS);
                let _e29: u32 = c_5;
                let rr: f32 = (_e26 * pm_2.m.inv_sigma_t[_e29]);
                let _e33: u32 = c_5;
                let _e34: BssrdfAlbedo = bssrdf_material_albedo(pm_2.m, _e33);
                let _e36: f32 = bssrdf_pdf(t_27, _e34, (rr * s_7));
                let pdf_1: f32 = (s_7 * _e36);
                let area: f32 = min((pdf_1 / (BSSRDF_TWO_PI * rr)), 340282350000000000000000000000000000000f);
                let _e43: u32 = c_5;
                let _e46: u32 = c_5;
                d[_e43] = min((area / pm_2.kept[_e46]), 340282350000000000000000000000000000000f);
            }
        }
        continuing {
            let _e52: u32 = c_5;
            c_5 = (_e52 + 1u);
        }
    }
    let _e54: vec3<f32> = d;
    return _e54;
}

fn bssrdf_probe_pdf(t_28: BssrdfTable, pm_3: BssrdfProbeMaterial, f_3: BssrdfFrame, offset_1: vec3<f32>, normal_1: vec3<f32>) -> f32 {
    var local_38: bool;
    var pdf: f32 = 0f;
    var axis: u32 = 0u;

    let _e5: bool = bssrdf_all_finite(offset_1);
    if !(!(_e5)) {
        let _e10: bool = bssrdf_all_finite(normal_1);
        local_38 = !(_e10);
    } else {
        local_38 = true;
    }
    let _e13: bool = local_38;
    if _e13 {
        return 0f;
    }
    let _e15: vec3<f32> = bssrdf_to_local(f_3, offset_1);
    let _e18: vec3<f32> = bssrdf_unit_or(normal_1, vec3(0f));
    let _e19: vec3<f32> = bssrdf_to_local(f_3, _e18);
    let projected: vec3<f32> = vec3<f32>(sqrt(((_e15.y * _e15.y) + (_e15.z * _e15.z))), sqrt(((_e15.z * _e15.z) + (_e15.x * _e15.x))), sqrt(((_e15.x * _e15.x) + (_e15.y * _e15.y))));
    let cosines: vec3<f32> = abs(_e19);
    loop {
        let _e50: u32 = axis;
        if (_e50 < 3u) {
        } else {
            break;
        }
        {
            let _e53: u32 = axis;
            if (cosines[_e53] == 0f) {
                continue;
            }
            let _e57: u32 = axis;
            let _e59: vec3<f32> = bssrdf_disk_pdf(t_28, pm_3, projected[_e57]);
            let _e60: f32 = pdf;
            let _e61: u32 = axis;
            let _e62: f32 = bssrdf_axis_probability(_e61);
            let _e63: u32 = axis;
            pdf = (_e60 + (((_e62 * cosines[_e63]) * ((_e59.x + _e59.y) + _e59.z)) / 3f));
        }
        continuing {
            let _e76: u32 = axis;
            axis = (_e76 + 1u);
        }
    }
    let _e78: f32 = pdf;
    let _e79: f32 = pdf;
    let _e80: bool = bssrdf_is_finite(_e79);
    return select(0f, _e78, _e80);
}

fn bssrdf_op(q_2: BssrdfQuery) -> u32 {
    return q_2.w0_.x;
}

fn bssrdf_arg(q_3: BssrdfQuery, i_6: u32) -> f32 {
    let j_2: u32 = min((i_6 + 1u), 15u);
    let v_6: vec4<u32> = select(select(select(q_3.w3_, q_3.w2_, (j_2 < 12u)), q_3.w1_, (j_2 < 8u)), q_3.w0_, (j_2 < 4u));
    return bitcast<f32>(v_6[(j_2 & 3u)]);
}

fn bssrdf_arg3_(q_4: BssrdfQuery, i_7: u32) -> vec3<f32> {
    let _e2: f32 = bssrdf_arg(q_4, i_7);
    let _e5: f32 = bssrdf_arg(q_4, (i_7 + 1u));
    let _e8: f32 = bssrdf_arg(q_4, (i_7 + 2u));
    return vec3<f32>(_e2, _e5, _e8);
}

fn bssrdf_run_probe(t_29: BssrdfTable, q_5: BssrdfQuery) -> BssrdfOut {
    var out_1: BssrdfOut = BssrdfOut(vec4(0f), vec4(0f));

    let _e8: u32 = bssrdf_op(q_5);
    let op: u32 = (_e8 & 255u);
    let _e12: vec3<f32> = bssrdf_arg3_(q_5, 0u);
    let _e14: vec3<f32> = bssrdf_arg3_(q_5, 3u);
    let _e15: BssrdfMaterial = bssrdf_material(_e12, _e14);
    let _e16: BssrdfProbeMaterial = bssrdf_probe_material(t_29, _e15);
    let _e18: vec3<f32> = bssrdf_arg3_(q_5, 6u);
    let _e19: BssrdfFrame = bssrdf_frame(_e18);
    if (op == BSSRDF_OP_PROBE_PDF) {
        let _e25: vec3<f32> = bssrdf_arg3_(q_5, 9u);
        let _e27: vec3<f32> = bssrdf_arg3_(q_5, 12u);
        let _e28: f32 = bssrdf_probe_pdf(t_29, _e16, _e19, _e25, _e27);
        out_1.lo.x = _e28;
        let _e29: BssrdfOut = out_1;
        return _e29;
    }
    let _e31: vec3<f32> = bssrdf_arg3_(q_5, 9u);
    let _e33: f32 = bssrdf_arg(q_5, 12u);
    let _e35: f32 = bssrdf_arg(q_5, 13u);
    let _e37: f32 = bssrdf_arg(q_5, 14u);
    let _e39: BssrdfProbe = bssrdf_sample_probe(t_29, _e16, _e19, _e31, _e33, vec2<f32>(_e35, _e37));
    if (op == BSSRDF_OP_PROBE_INDICES) {
        out_1.lo.x = f32(_e39.channel);
        out_1.lo.y = f32(_e39.axis);
        let _e50: BssrdfOut = out_1;
        return _e50;
    }
    out_1.lo = vec4<f32>(_e39.origin, _e39.direction.x);
    out_1.hi = vec4<f32>(_e39.direction.y, _e39.direction.z, _e39.length, _e39.radius);
    let _e64: BssrdfOut = out_1;
    return _e64;
}

fn bssrdf_run(t_30: BssrdfTable, q_6: BssrdfQuery) -> vec2<f32> {
    var a_13: BssrdfAlbedo;

    let _e2: u32 = bssrdf_op(q_6);
    let op_1: u32 = (_e2 & 255u);
    let _e6: f32 = bssrdf_arg(q_6, 0u);
    let _e8: f32 = bssrdf_arg(q_6, 1u);
    let _e9: BssrdfAlbedo = bssrdf_albedo(_e6);
    a_13 = _e9;
    let _e11: u32 = bssrdf_op(q_6);
    if ((_e11 & BSSRDF_OP_ABSORPTION) != 0u) {
        let _e16: BssrdfAlbedo = bssrdf_albedo_from_absorption(_e6);
        a_13 = _e16;
    }
    switch op_1 {
        case 0u: {
            let _e17: BssrdfAlbedo = a_13;
            let _e18: f32 = bssrdf_rho_eff(t_30, _e17);
            return vec2<f32>(_e18, 0f);
        }
        case 1u: {
            let _e21: BssrdfAlbedo = a_13;
            let _e22: f32 = bssrdf_pdf(t_30, _e21, _e8);
            return vec2<f32>(_e22, 0f);
        }
        case 2u: {
            let _e25: BssrdfAlbedo = a_13;
            let _e26: f32 = bssrdf_profile(t_30, _e25, _e8);
            return vec2<f32>(_e26, 0f);
        }
        case 3u: {
            let _e29: BssrdfAlbedo = a_13;
            let _e30: f32 = bssrdf_cdf(t_30, _e29, _e8);
            return vec2<f32>(_e30, 0f);
        }
        case 4u: {
            let _e33: BssrdfAlbedo = a_13;
            let _e34: f32 = bssrdf_sample(t_30, _e33, _e8);
            return vec2<f32>(_e34, 0f);
        }
        case 5u: {
            let _e37: BssrdfAlbedo = a_13;
            let _e38: f32 = bssrdf_r_max(t_30, _e37, _e8);
            return vec2<f32>(_e38, 0f);
        }
        case 6u: {
            let _e41: BssrdfAlbedo = bssrdf_albedo_for_rho_eff(t_30, _e6);
            return vec2<f32>(_e41.albedo, _e41.absorption);
        }
        case 7u: {
            let _e45: BssrdfAlbedo = a_13;
            let _e46: f32 = bssrdf_r_end(t_30, _e45);
            return vec2<f32>(_e46, 0f);
        }
        case 8u, 9u: {
            let _e50: vec3<f32> = bssrdf_arg3_(q_6, 0u);
            let _e52: vec3<f32> = bssrdf_arg3_(q_6, 3u);
            let _e53: BssrdfMaterial = bssrdf_material(_e50, _e52);
            if (op_1 == 8u) {
                let _e57: f32 = bssrdf_arg(q_6, 6u);
                let _e58: BssrdfChannelRadius = bssrdf_sample_radius(t_30, _e53, _e57);
                return vec2<f32>(_e58.radius, f32(_e58.channel));
            }
            let _e64: f32 = bssrdf_arg(q_6, 6u);
            let _e65: f32 = bssrdf_pdf_radius(t_30, _e53, _e64);
            return vec2<f32>(_e65, 0f);
        }
        default: {
            return vec2<f32>(0f, 0f);
        }
    }
}

@compute @workgroup_size(64, 1, 1) 
fn bssrdf_batch(@builtin(global_invocation_id) gid: vec3<u32>, @builtin(num_workgroups) groups: vec3<u32>) {
    var i: u32;
    var out: BssrdfOut;
    var local: bool;

    let _e2: BssrdfTable = bssrdf_load();
    let n_4: u32 = min(arrayLength((&bssrdf_queries)), arrayLength((&bssrdf_results)));
    let stride_1: u32 = (groups.x * 64u);
    i = gid.x;
    loop {
        let _e13: u32 = i;
        if (_e13 < n_4) {
        } else {
            break;
        }
        {
            let _e16: u32 = i;
            let q_7: BssrdfQuery = bssrdf_queries[_e16];
            out = BssrdfOut(vec4(0f), vec4(0f));
            let _e25: u32 = bssrdf_op(q_7);
            let op_2: u32 = (_e25 & 255u);
            if (op_2 >= BSSRDF_OP_SAMPLE_PROBE) {
                local = (op_2 <= BSSRDF_OP_PROBE_PDF);
            } else {
                local = false;
            }
            let _e35: bool = local;
            if _e35 {
                let _e36: BssrdfOut = bssrdf_run_probe(_e2, q_7);
                out = _e36;
            } else {
                let _e37: vec2<f32> = bssrdf_run(_e2, q_7);
                out.lo = vec4<f32>(_e37, 0f, 0f);
            }
            let _e43: vec4<f32> = out.lo;
            let _e46: vec4<f32> = out.hi;
            let res: BssrdfResult = BssrdfResult(bitcast<vec4<u32>>(_e43), bitcast<vec4<u32>>(_e46));
            let _e50: u32 = i;
            bssrdf_results[_e50] = res;
        }
        continuing {
            let _e52: u32 = i;
            i = (_e52 + stride_1);
        }
    }
    return;
}
