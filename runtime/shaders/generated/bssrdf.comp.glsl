#version 450 core
#extension GL_ARB_compute_shader : require
#extension GL_ARB_shader_storage_buffer_object : require
layout(local_size_x = 64, local_size_y = 1, local_size_z = 1) in;

struct BssrdfTable {
    bool ok;
    uint grid_precision;
    uint origin_order;
    uint n_albedo;
    uint n_radius;
    uint n_u;
    uint n_rho;
    uint rows;
    uint inverse_albedo;
    uint profile;
    uint forward;
    uint inverse_;
    float albedo_d;
    float albedo_k;
    float albedo_b;
    float r0_;
    float k;
    float r1_;
    float albedo_last;
    float albedo_w_one;
    float albedo_scale;
    float rho_last;
    float radius_last;
    float u_last;
    float inv_rho_max;
    float inv_tau_top;
    float inv_tail_factor;
    float inv_r0_;
};
struct BssrdfAlbedo {
    float albedo;
    float absorption;
};
struct BssrdfTaps {
    uvec4 idx;
    vec4 w;
};
struct BssrdfRow {
    BssrdfTaps taps;
    float r_end;
    float inv_r_end;
    float inv_w_end;
};
struct BssrdfMaterial {
    vec3 albedo;
    vec3 absorption;
    vec3 sigma_t;
    vec3 inv_sigma_t;
};
struct BssrdfChannelU {
    uint channel;
    float u;
};
struct BssrdfChannelRadius {
    uint channel;
    float radius;
};
struct BssrdfFrame {
    vec3 tangent;
    vec3 bitangent;
    vec3 normal;
};
struct BssrdfAxisU {
    uint axis;
    float u;
};
struct BssrdfProbeMaterial {
    BssrdfMaterial m;
    vec3 r_max;
    vec3 kept;
};
struct BssrdfProbe {
    vec3 origin;
    vec3 direction;
    float length_;
    uint channel;
    uint axis;
    float radius;
};
struct BssrdfQuery {
    uvec4 w0_;
    uvec4 w1_;
    uvec4 w2_;
    uvec4 w3_;
};
struct BssrdfResult {
    uvec4 lo;
    uvec4 hi;
};
struct BssrdfOut {
    vec4 lo;
    vec4 hi;
};
const uint BSSRDF_FORMAT_VERSION = 4u;
const uint BSSRDF_HEADER_LEN = 104u;
const uint BSSRDF_ROW_FIELDS = 5u;
const uint BSSRDF_MAGIC_0_ = 1381192514u;
const uint BSSRDF_MAGIC_1_ = 1651787332u;
const float BSSRDF_INVERSE_SCALE = 32768.0;
const float BSSRDF_INV_INVERSE_SCALE = 3.0517578e-5;
const float BSSRDF_MIN_PROFILE_RADIUS = 1e-6;
const float BSSRDF_R_MAX_QUANTILE = 0.999;
const float BSSRDF_TWO_PI = 6.2831855;
const float BSSRDF_SIGMA_T_MIN = 1e-10;
const float BSSRDF_SIGMA_T_MAX = 10000000000.0;
const uint BSSRDF_OP_RHO_EFF = 0u;
const uint BSSRDF_OP_PDF = 1u;
const uint BSSRDF_OP_PROFILE = 2u;
const uint BSSRDF_OP_CDF = 3u;
const uint BSSRDF_OP_SAMPLE = 4u;
const uint BSSRDF_OP_R_MAX = 5u;
const uint BSSRDF_OP_ALBEDO_FROM_RHO_EFF = 6u;
const uint BSSRDF_OP_R_END = 7u;
const uint BSSRDF_OP_SAMPLE_RADIUS = 8u;
const uint BSSRDF_OP_PDF_RADIUS = 9u;
const uint BSSRDF_OP_SAMPLE_PROBE = 10u;
const uint BSSRDF_OP_PROBE_INDICES = 11u;
const uint BSSRDF_OP_PROBE_PDF = 12u;
const uint BSSRDF_OP_ABSORPTION = 256u;

layout(std430, binding = 0) readonly buffer type_1_block_0Compute { uint _group_0_binding_0_cs[]; };

layout(std430, binding = 1) readonly buffer type_9_block_1Compute { BssrdfQuery _group_0_binding_1_cs[]; };

layout(std430, binding = 2) buffer type_10_block_2Compute { BssrdfResult _group_0_binding_2_cs[]; };


uint bssrdf_word(uint i_1) {
    if ((i_1 < uint(_group_0_binding_0_cs.length()))) {
        uint _e6 = _group_0_binding_0_cs[i_1];
        return _e6;
    }
    return 0u;
}

float bssrdf_f32_at(uint i_2) {
    uint _e1 = bssrdf_word(i_2);
    return uintBitsToFloat(_e1);
}

bool bssrdf_is_nan(float x) {
    return ((floatBitsToUint(x) & 2147483647u) > 2139095040u);
}

bool bssrdf_is_finite(float x_1) {
    return ((floatBitsToUint(x_1) & 2147483647u) < 2139095040u);
}

float bssrdf_unit(float x_2) {
    bool _e1 = bssrdf_is_nan(x_2);
    if (_e1) {
        return 0.0;
    }
    bool _e3 = bssrdf_is_finite(x_2);
    if (_e3) {
        return clamp(x_2, 0.0, 1.0);
    }
    return ((x_2 > 0.0) ? 1.0 : 0.0);
}

float bssrdf_clamp_or(float x_3, float lo, float hi, float nan_to) {
    bool _e4 = bssrdf_is_nan(x_3);
    if (_e4) {
        return nan_to;
    }
    bool _e5 = bssrdf_is_finite(x_3);
    if (_e5) {
        return clamp(x_3, lo, hi);
    }
    return ((x_3 > 0.0) ? hi : lo);
}

float bssrdf_div_rn(float a, float b) {
    uint ma = 0u;
    int e = 0;
    uint rem = 0u;
    uint q = 0u;
    uint i_3 = 0u;
    bool local_1 = false;
    bool local_2 = false;
    bool local_3 = false;
    uint ba = floatBitsToUint(a);
    uint bb = floatBitsToUint(b);
    ma = ((ba & 8388607u) | 8388608u);
    uint mb = ((bb & 8388607u) | 8388608u);
    e = ((int(((ba >> 23u) & 255u)) - int(((bb >> 23u) & 255u))) + 127);
    uint _e27 = ma;
    if ((_e27 < mb)) {
        uint _e29 = ma;
        ma = (_e29 << 1u);
        int _e32 = e;
        e = (_e32 - 1);
    }
    uint _e35 = ma;
    rem = _e35;
    bool loop_init = true;
    while(true) {
        if (!loop_init) {
            uint _e58 = i_3;
            i_3 = (_e58 + 1u);
        }
        loop_init = false;
        uint _e41 = i_3;
        if ((_e41 < 24u)) {
        } else {
            break;
        }
        {
            uint _e44 = q;
            q = (_e44 << 1u);
            uint _e47 = rem;
            if ((_e47 >= mb)) {
                uint _e49 = rem;
                rem = (_e49 - mb);
                uint _e51 = q;
                q = (_e51 | 1u);
            }
            uint _e54 = rem;
            rem = (_e54 << 1u);
        }
    }
    uint _e60 = rem;
    if (!((_e60 > mb))) {
        uint _e65 = rem;
        if ((_e65 == mb)) {
            uint _e69 = q;
            local_2 = ((_e69 & 1u) == 1u);
        } else {
            local_2 = false;
        }
        bool _e75 = local_2;
        local_1 = _e75;
    } else {
        local_1 = true;
    }
    bool _e77 = local_1;
    if (_e77) {
        uint _e78 = q;
        q = (_e78 + 1u);
        uint _e81 = q;
        if ((_e81 == 16777216u)) {
            uint _e84 = q;
            q = (_e84 >> 1u);
            int _e87 = e;
            e = (_e87 + 1);
        }
    }
    int _e90 = e;
    if (!((_e90 <= 0))) {
        int _e96 = e;
        local_3 = (_e96 >= 255);
    } else {
        local_3 = true;
    }
    bool _e100 = local_3;
    if (_e100) {
        int _e101 = e;
        return ((_e101 >= 255) ? 3.4028235e38 : 0.0);
    }
    int _e107 = e;
    uint _e111 = q;
    return uintBitsToFloat(((uint(_e107) << 23u) | (_e111 & 8388607u)));
}

float bssrdf_exp(float x_in) {
    float x_8 = clamp(x_in, -87.0, 88.0);
    float n_2 = roundEven((x_8 * 1.442695));
    float r_9 = ((x_8 - (n_2 * 0.69314575)) - (n_2 * 1.4286068e-6));
    float p_5 = (1.0 + (r_9 * (1.0 + (r_9 * (0.5 + (r_9 * (0.16666517 + (r_9 * (0.04166626 + (r_9 * (0.008369152 + (r_9 * 0.0013946447))))))))))));
    float scale = uintBitsToFloat((uint((int(n_2) + 127)) << 23u));
    return (p_5 * scale);
}

float bssrdf_one_minus_exp_neg(float t) {
    float x_4 = 0.0;
    int k = 0;
    float c = 0.0;
    float hi_1 = 0.0;
    float lo_1 = 0.0;
    float e_1 = 0.0;
    x_4 = -(t);
    float _e3 = x_4;
    uint hx = (floatBitsToUint(_e3) & 2147483647u);
    if ((hx >= 1100331076u)) {
        return 1.0;
    }
    if ((hx > 1051816472u)) {
        if ((hx < 1065686418u)) {
            float _e20 = x_4;
            hi_1 = (_e20 + 0.6931381);
            lo_1 = -9.058001e-6;
            k = -1;
        } else {
            float _e25 = x_4;
            k = int(((1.442695 * _e25) - 0.5));
            int _e31 = k;
            float tk = float(_e31);
            float _e33 = x_4;
            hi_1 = (_e33 - (tk * 0.6931381));
            lo_1 = (tk * 9.058001e-6);
        }
        float _e39 = hi_1;
        float _e40 = lo_1;
        x_4 = (_e39 - _e40);
        float _e42 = hi_1;
        float _e43 = x_4;
        float _e45 = lo_1;
        c = ((_e42 - _e43) - _e45);
    } else {
        if ((hx < 855638016u)) {
            float _e49 = x_4;
            return -(_e49);
        }
    }
    float _e51 = x_4;
    float hfx = (0.5 * _e51);
    float _e54 = x_4;
    float hxs = (_e54 * hfx);
    float r1_ = (1.0 + (hxs * (-0.033333212 + (hxs * 0.001580717))));
    float t3_ = (3.0 - (r1_ * hfx));
    float _e67 = x_4;
    e_1 = (hxs * ((r1_ - t3_) / (6.0 - (_e67 * t3_))));
    int _e74 = k;
    if ((_e74 == 0)) {
        float _e77 = x_4;
        float _e78 = x_4;
        float _e79 = e_1;
        return -((_e77 - ((_e78 * _e79) - hxs)));
    }
    float _e84 = x_4;
    float _e85 = e_1;
    float _e86 = c;
    float _e89 = c;
    e_1 = ((_e84 * (_e85 - _e86)) - _e89);
    float _e91 = e_1;
    e_1 = (_e91 - hxs);
    int _e93 = k;
    if ((_e93 == -1)) {
        float _e96 = x_4;
        float _e97 = e_1;
        return -(((0.5 * (_e96 - _e97)) - 0.5));
    }
    int _e104 = k;
    float twopk = uintBitsToFloat((uint((127 + _e104)) << 23u));
    float _e111 = x_4;
    float _e112 = e_1;
    float y_1 = (((_e111 - _e112) + 1.0) * twopk);
    return -((y_1 - 1.0));
}

float bssrdf_estrin8_(float c0_, float c1_, float c2_, float c3_, float c4_, float c5_, float c6_, float c7_, float m) {
    float m2_ = (m * m);
    float m4_ = (m2_ * m2_);
    float lo_3 = ((c0_ + (c1_ * m)) + (m2_ * (c2_ + (c3_ * m))));
    float hi_3 = ((c4_ + (c5_ * m)) + (m2_ * (c6_ + (c7_ * m))));
    return (lo_3 + (m4_ * hi_3));
}

float bssrdf_mantissa_poly(float m_1) {
    float _e9 = bssrdf_estrin8_(1.4426941, -0.7212528, 0.47923604, -0.3488153, 0.24376634, -0.1383674, 0.05182799, -0.009088954, m_1);
    return (m_1 * _e9);
}

float bssrdf_plog2_(float x_5) {
    uint b_3 = floatBitsToUint(x_5);
    int e_2 = (int(((b_3 >> 23u) & 255u)) - 127);
    float m_8 = (uintBitsToFloat(((b_3 & 8388607u) | 1065353216u)) - 1.0);
    float _e17 = bssrdf_mantissa_poly(m_8);
    return (float(e_2) + _e17);
}

vec2 bssrdf_plog2_d(float x_6) {
    uint b_4 = floatBitsToUint(x_6);
    uint biased = ((b_4 >> 23u) & 255u);
    float m_9 = (uintBitsToFloat(((b_4 & 8388607u) | 1065353216u)) - 1.0);
    float inv_scale = uintBitsToFloat(((biased <= 254u) ? ((254u - biased) << 23u) : 0u));
    float _e30 = bssrdf_estrin8_(1.4426941, -1.4425056, 1.4377081, -1.3952612, 1.2188317, -0.83020437, 0.36279592, -0.07271163, m_9);
    float _e35 = bssrdf_mantissa_poly(m_9);
    return vec2((float((int(biased) - 127)) + _e35), (_e30 * inv_scale));
}

float bssrdf_tau(float u) {
    float _e9 = bssrdf_estrin8_(1.4426941, 0.7215479, 0.47430778, 0.44386813, -0.2250149, 1.92398, -2.6731062, 2.3267722, u);
    float low = (u * _e9);
    float _e13 = bssrdf_plog2_((1.0 - u));
    float high = -(_e13);
    return ((u <= 0.5) ? low : high);
}

bool bssrdf_in_range(float v, float lo_2, float hi_2) {
    bool local_4 = false;
    bool local_5 = false;
    bool _e3 = bssrdf_is_finite(v);
    if (_e3) {
        local_4 = (v >= lo_2);
    } else {
        local_4 = false;
    }
    bool _e8 = local_4;
    if (_e8) {
        local_5 = (v <= hi_2);
    } else {
        local_5 = false;
    }
    bool _e13 = local_5;
    return _e13;
}

BssrdfTable bssrdf_finish_load(BssrdfTable t_in, float rho_max, float tail_factor, float tau_top) {
    BssrdfTable t_1 = BssrdfTable(false, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    t_1 = t_in;
    uint _e7 = t_1.n_albedo;
    t_1.albedo_last = float((_e7 - 1u));
    float _e13 = t_1.albedo_b;
    float _e16 = bssrdf_plog2_((1.0 + _e13));
    t_1.albedo_w_one = -(_e16);
    float _e19 = t_1.albedo_d;
    float _e22 = bssrdf_plog2_((1.0 + _e19));
    float _e24 = t_1.albedo_k;
    float _e27 = t_1.albedo_b;
    float _e30 = bssrdf_plog2_((1.0 + _e27));
    float w_span = ((_e22 + _e24) + _e30);
    float _e34 = t_1.albedo_last;
    float _e35 = bssrdf_div_rn(_e34, w_span);
    t_1.albedo_scale = _e35;
    uint _e38 = t_1.n_rho;
    t_1.rho_last = float((_e38 - 1u));
    uint _e44 = t_1.n_radius;
    t_1.radius_last = float((_e44 - 1u));
    uint _e50 = t_1.n_u;
    t_1.u_last = float((_e50 - 1u));
    float _e56 = bssrdf_div_rn(1.0, rho_max);
    t_1.inv_rho_max = _e56;
    float _e59 = bssrdf_div_rn(1.0, tau_top);
    t_1.inv_tau_top = _e59;
    float _e62 = bssrdf_div_rn(1.0, tail_factor);
    t_1.inv_tail_factor = _e62;
    float _e66 = t_1.r0_;
    float _e67 = bssrdf_div_rn(1.0, _e66);
    t_1.inv_r0_ = _e67;
    BssrdfTable _e68 = t_1;
    return _e68;
}

BssrdfTable bssrdf_load() {
    BssrdfTable t_2 = BssrdfTable(false, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0u, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
    bool local_6 = false;
    bool local_7 = false;
    bool local_8 = false;
    bool local_9 = false;
    bool local_10 = false;
    bool ok = false;
    bool local_11 = false;
    bool local_12 = false;
    bool local_13 = false;
    bool local_14 = false;
    bool local_15 = false;
    bool local_16 = false;
    bool local_17 = false;
    bool local_18 = false;
    bool local_19 = false;
    bool local_20 = false;
    bool local_21 = false;
    bool local_22 = false;
    bool local_23 = false;
    bool local_24 = false;
    bool local_25 = false;
    bool local_26 = false;
    bool local_27 = false;
    bool local_28 = false;
    uint _e2 = bssrdf_word(2u);
    uint _e4 = bssrdf_word(3u);
    uint _e6 = bssrdf_word(6u);
    uint _e8 = bssrdf_word(7u);
    t_2.grid_precision = ((_e4 >> 16u) & 255u);
    t_2.origin_order = ((_e4 >> 24u) & 255u);
    t_2.n_albedo = (_e6 & 65535u);
    t_2.n_radius = (_e6 >> 16u);
    t_2.n_u = (_e8 & 65535u);
    t_2.n_rho = (_e8 >> 16u);
    float _e33 = bssrdf_f32_at(8u);
    t_2.albedo_d = _e33;
    float _e36 = bssrdf_f32_at(9u);
    t_2.r0_ = _e36;
    float _e39 = bssrdf_f32_at(10u);
    t_2.k = _e39;
    float _e41 = bssrdf_f32_at(11u);
    float _e43 = bssrdf_f32_at(12u);
    float _e46 = bssrdf_f32_at(19u);
    t_2.albedo_b = _e46;
    float _e48 = bssrdf_f32_at(20u);
    float _e51 = bssrdf_f32_at(21u);
    t_2.albedo_k = _e51;
    float _e54 = bssrdf_f32_at(24u);
    t_2.r1_ = _e54;
    uint _e56 = bssrdf_word(0u);
    if ((_e56 == BSSRDF_MAGIC_0_)) {
        uint _e62 = bssrdf_word(1u);
        local_6 = (_e62 == BSSRDF_MAGIC_1_);
    } else {
        local_6 = false;
    }
    bool _e66 = local_6;
    if (_e66) {
        local_7 = (_e2 == 6815748u);
    } else {
        local_7 = false;
    }
    bool _e72 = local_7;
    if (_e72) {
        uint _e76 = t_2.grid_precision;
        if (!((_e76 == 1u))) {
            uint _e83 = t_2.grid_precision;
            local_9 = (_e83 == 2u);
        } else {
            local_9 = true;
        }
        bool _e87 = local_9;
        local_8 = _e87;
    } else {
        local_8 = false;
    }
    bool _e89 = local_8;
    if (_e89) {
        uint _e93 = t_2.origin_order;
        local_10 = (_e93 <= 1u);
    } else {
        local_10 = false;
    }
    bool _e97 = local_10;
    ok = _e97;
    uint _e100 = t_2.n_albedo;
    uint _e102 = t_2.n_radius;
    uint _e104 = t_2.n_u;
    uint _e106 = t_2.n_rho;
    uvec4 sizes = uvec4(_e100, _e102, _e104, _e106);
    bool _e108 = ok;
    if (_e108) {
        local_11 = all(greaterThanEqual(sizes, uvec4(4u)));
    } else {
        local_11 = false;
    }
    bool _e116 = local_11;
    if (_e116) {
        local_12 = all(lessThanEqual(sizes, uvec4(4096u)));
    } else {
        local_12 = false;
    }
    bool _e124 = local_12;
    ok = _e124;
    bool _e125 = ok;
    if (_e125) {
        float _e129 = t_2.albedo_d;
        bool _e132 = bssrdf_in_range(_e129, 1.0, 1000000000.0);
        local_13 = _e132;
    } else {
        local_13 = false;
    }
    bool _e134 = local_13;
    if (_e134) {
        float _e138 = t_2.albedo_k;
        bool _e141 = bssrdf_in_range(_e138, 0.0, 1000.0);
        local_14 = _e141;
    } else {
        local_14 = false;
    }
    bool _e143 = local_14;
    if (_e143) {
        float _e147 = t_2.albedo_b;
        bool _e150 = bssrdf_in_range(_e147, 0.0, 1000000000.0);
        local_15 = _e150;
    } else {
        local_15 = false;
    }
    bool _e152 = local_15;
    if (_e152) {
        float _e156 = t_2.r0_;
        bool _e159 = bssrdf_in_range(_e156, 1e-6, 1000.0);
        local_16 = _e159;
    } else {
        local_16 = false;
    }
    bool _e161 = local_16;
    if (_e161) {
        float _e165 = t_2.k;
        bool _e168 = bssrdf_in_range(_e165, 0.0, 1000.0);
        local_17 = _e168;
    } else {
        local_17 = false;
    }
    bool _e170 = local_17;
    if (_e170) {
        float _e174 = t_2.r1_;
        float _e176 = t_2.r0_;
        bool _e178 = bssrdf_in_range(_e174, _e176, 10000000.0);
        local_18 = _e178;
    } else {
        local_18 = false;
    }
    bool _e180 = local_18;
    if (_e180) {
        bool _e185 = bssrdf_in_range(_e41, 1e-6, 4.0);
        local_19 = _e185;
    } else {
        local_19 = false;
    }
    bool _e187 = local_19;
    if (_e187) {
        bool _e192 = bssrdf_in_range(_e43, 1.0, 1000.0);
        local_20 = _e192;
    } else {
        local_20 = false;
    }
    bool _e194 = local_20;
    if (_e194) {
        bool _e199 = bssrdf_in_range(_e48, 0.1, 120.0);
        local_21 = _e199;
    } else {
        local_21 = false;
    }
    bool _e201 = local_21;
    ok = _e201;
    uint _e205 = t_2.grid_precision;
    uint p_6 = ((_e205 == 1u) ? 2u : 4u);
    uint _e211 = t_2.n_albedo;
    uint inverse_albedo = (BSSRDF_HEADER_LEN + ((_e211 * BSSRDF_ROW_FIELDS) * 4u));
    uint _e218 = t_2.n_rho;
    uint profile = (inverse_albedo + (_e218 * 4u));
    uint _e223 = t_2.n_albedo;
    uint _e225 = t_2.n_radius;
    uint forward = (profile + ((_e223 * _e225) * p_6));
    uint _e230 = t_2.n_albedo;
    uint _e232 = t_2.n_radius;
    uint inverse_ = (forward + ((_e230 * _e232) * p_6));
    uint _e237 = t_2.n_albedo;
    uint _e239 = t_2.n_u;
    uint len = (inverse_ + ((_e237 * _e239) * p_6));
    bool _e243 = ok;
    if (_e243) {
        uint _e247 = bssrdf_word(13u);
        local_22 = (_e247 == BSSRDF_HEADER_LEN);
    } else {
        local_22 = false;
    }
    bool _e250 = local_22;
    if (_e250) {
        uint _e254 = bssrdf_word(14u);
        local_23 = (_e254 == inverse_albedo);
    } else {
        local_23 = false;
    }
    bool _e257 = local_23;
    if (_e257) {
        uint _e261 = bssrdf_word(15u);
        local_24 = (_e261 == profile);
    } else {
        local_24 = false;
    }
    bool _e264 = local_24;
    if (_e264) {
        uint _e268 = bssrdf_word(16u);
        local_25 = (_e268 == forward);
    } else {
        local_25 = false;
    }
    bool _e271 = local_25;
    if (_e271) {
        uint _e275 = bssrdf_word(17u);
        local_26 = (_e275 == inverse_);
    } else {
        local_26 = false;
    }
    bool _e278 = local_26;
    if (_e278) {
        uint _e282 = bssrdf_word(18u);
        local_27 = (_e282 == len);
    } else {
        local_27 = false;
    }
    bool _e285 = local_27;
    if (_e285) {
        local_28 = (len <= (4u * uint(_group_0_binding_0_cs.length())));
    } else {
        local_28 = false;
    }
    bool _e294 = local_28;
    ok = _e294;
    bool _e296 = ok;
    t_2.ok = _e296;
    bool _e297 = ok;
    if (!(_e297)) {
        t_2.n_albedo = 4u;
        t_2.n_radius = 4u;
        t_2.n_u = 4u;
        t_2.n_rho = 4u;
        t_2.albedo_d = 1.0;
        t_2.albedo_k = 0.0;
        t_2.albedo_b = 0.0;
        t_2.r0_ = 1.0;
        t_2.k = 0.0;
        t_2.r1_ = 1.0;
        BssrdfTable _e319 = t_2;
        BssrdfTable _e323 = bssrdf_finish_load(_e319, 1.0, 1.0, 1.0);
        return _e323;
    }
    t_2.rows = (BSSRDF_HEADER_LEN / 4u);
    t_2.inverse_albedo = (inverse_albedo / 4u);
    t_2.profile = (profile / 4u);
    t_2.forward = (forward / 4u);
    t_2.inverse_ = (inverse_ / 4u);
    BssrdfTable _e339 = t_2;
    BssrdfTable _e340 = bssrdf_finish_load(_e339, _e41, _e43, _e48);
    return _e340;
}

BssrdfAlbedo bssrdf_albedo(float albedo) {
    float _e1 = bssrdf_unit(albedo);
    return BssrdfAlbedo(_e1, (1.0 - _e1));
}

BssrdfAlbedo bssrdf_albedo_from_absorption(float absorption) {
    float _e1 = bssrdf_unit(absorption);
    return BssrdfAlbedo((1.0 - _e1), _e1);
}

BssrdfTaps bssrdf_taps(float s_in, float last_f, uint n) {
    BssrdfTaps r = BssrdfTaps(uvec4(0u), vec4(0.0));
    uint last = (n - 1u);
    float _e7 = bssrdf_clamp_or(s_in, 0.0, last_f, 0.0);
    uint i_8 = min(uint(roundEven((_e7 - 0.5))), (last - 1u));
    float t_31 = (_e7 - float(i_8));
    float t2_ = (t_31 * t_31);
    float t3_1 = ((t_31 * t_31) * t_31);
    r.w.x = (0.5 * ((-(t_31) + (2.0 * t2_)) - t3_1));
    r.w.y = (0.5 * ((2.0 - (5.0 * t2_)) + (3.0 * t3_1)));
    r.w.z = (0.5 * ((t_31 + (4.0 * t2_)) - (3.0 * t3_1)));
    r.w.w = (0.5 * (-(t2_) + t3_1));
    r.idx.x = ((i_8 == 0u) ? 0u : (i_8 - 1u));
    r.idx.y = i_8;
    r.idx.z = (i_8 + 1u);
    r.idx.w = (i_8 + 2u);
    if ((i_8 == 0u)) {
        float _e79 = r.w.y;
        float _e82 = r.w.x;
        r.w.y = (_e79 + (3.0 * _e82));
        float _e88 = r.w.z;
        float _e91 = r.w.x;
        r.w.z = (_e88 - (3.0 * _e91));
        float _e97 = r.w.w;
        float _e100 = r.w.x;
        r.w.w = (_e97 + _e100);
        r.w.x = 0.0;
        r.idx.x = 0u;
    }
    if (((i_8 + 2u) > last)) {
        float _e113 = r.w.z;
        float _e116 = r.w.w;
        r.w.z = (_e113 + (3.0 * _e116));
        float _e122 = r.w.y;
        float _e125 = r.w.w;
        r.w.y = (_e122 - (3.0 * _e125));
        float _e131 = r.w.x;
        float _e134 = r.w.w;
        r.w.x = (_e131 + _e134);
        r.w.w = 0.0;
        r.idx.w = last;
    }
    BssrdfTaps _e141 = r;
    return _e141;
}

BssrdfTaps bssrdf_taps_run(float s, float last_f_1, uint n_1) {
    BssrdfTaps r_1 = BssrdfTaps(uvec4(0u), vec4(0.0));
    BssrdfTaps _e3 = bssrdf_taps(s, last_f_1, n_1);
    if ((_e3.idx.x == _e3.idx.y)) {
        r_1.idx.x = 0u;
        r_1.w.x = _e3.w.y;
        r_1.w.y = _e3.w.z;
        r_1.w.z = _e3.w.w;
        r_1.w.w = 0.0;
    } else {
        if ((_e3.idx.w == _e3.idx.z)) {
            r_1.idx.x = ((_e3.idx.x == 0u) ? 0u : (_e3.idx.x - 1u));
            r_1.w.x = 0.0;
            r_1.w.y = _e3.w.x;
            r_1.w.z = _e3.w.y;
            r_1.w.w = _e3.w.z;
        } else {
            r_1 = _e3;
        }
    }
    BssrdfTaps _e60 = r_1;
    return _e60;
}

float bssrdf_weighted(uint base, BssrdfTaps taps, uint stride, uint offset) {
    float acc = 0.0;
    uint k_1 = 0u;
    bool loop_init_1 = true;
    while(true) {
        if (!loop_init_1) {
            uint _e30 = k_1;
            k_1 = (_e30 + 1u);
        }
        loop_init_1 = false;
        uint _e8 = k_1;
        if ((_e8 < 4u)) {
        } else {
            break;
        }
        {
            uint _e12 = k_1;
            if ((taps.w[_e12] != 0.0)) {
                float _e16 = acc;
                uint _e18 = k_1;
                uint _e21 = k_1;
                float _e26 = bssrdf_f32_at(((base + (taps.idx[_e21] * stride)) + offset));
                acc = (_e16 + (taps.w[_e18] * _e26));
            }
        }
    }
    float _e32 = acc;
    return _e32;
}

float bssrdf_half(uint h) {
    float normal_2 = unpackHalf2x16((h & 65535u)).x;
    float sub = (float((h & 1023u)) * 5.9604645e-8);
    float v_4 = (((h & 31744u) == 0u) ? sub : normal_2);
    return (((h & 32768u) != 0u) ? -(v_4) : v_4);
}

float bssrdf_grid(BssrdfTable t_3, uint base_1, uint i_4) {
    if ((t_3.grid_precision == 1u)) {
        uint _e9 = bssrdf_word((base_1 + (i_4 >> 1u)));
        float _e17 = bssrdf_half((((i_4 & 1u) == 1u) ? (_e9 >> 16u) : _e9));
        return _e17;
    }
    float _e19 = bssrdf_f32_at((base_1 + i_4));
    return _e19;
}

float bssrdf_bicubic(BssrdfTable t_4, uint base_2, uint cols, BssrdfTaps rows, float s_1) {
    float acc_1 = 0.0;
    uint k_2 = 0u;
    BssrdfTaps _e8 = bssrdf_taps_run(s_1, float((cols - 1u)), cols);
    uint c0_1 = _e8.idx.x;
    bool loop_init_2 = true;
    while(true) {
        if (!loop_init_2) {
            uint _e57 = k_2;
            k_2 = (_e57 + 1u);
        }
        loop_init_2 = false;
        uint _e15 = k_2;
        if ((_e15 < 4u)) {
        } else {
            break;
        }
        {
            uint _e19 = k_2;
            float wr = rows.w[_e19];
            if ((wr == 0.0)) {
                continue;
            }
            uint _e24 = k_2;
            uint first = ((rows.idx[_e24] * cols) + c0_1);
            float _e30 = bssrdf_grid(t_4, base_2, first);
            float _e36 = bssrdf_grid(t_4, base_2, (first + 1u));
            float _e43 = bssrdf_grid(t_4, base_2, (first + 2u));
            float _e50 = bssrdf_grid(t_4, base_2, (first + 3u));
            float v_5 = ((((_e8.w.x * _e30) + (_e8.w.y * _e36)) + (_e8.w.z * _e43)) + (_e8.w.w * _e50));
            float _e53 = acc_1;
            acc_1 = (_e53 + (wr * v_5));
        }
    }
    float _e59 = acc_1;
    return _e59;
}

BssrdfTaps bssrdf_row_taps(BssrdfTable t_5, BssrdfAlbedo a_1) {
    float delta = sqrt(a_1.absorption);
    float _e8 = bssrdf_plog2_((1.0 + (t_5.albedo_d * delta)));
    float _e17 = bssrdf_plog2_((1.0 + (t_5.albedo_b * a_1.albedo)));
    float w = ((_e8 + (t_5.albedo_k * delta)) - _e17);
    BssrdfTaps _e25 = bssrdf_taps(((w - t_5.albedo_w_one) * t_5.albedo_scale), t_5.albedo_last, t_5.n_albedo);
    return _e25;
}

BssrdfRow bssrdf_row(BssrdfTable t_6, BssrdfAlbedo a_2) {
    BssrdfRow p = BssrdfRow(BssrdfTaps(uvec4(0u), vec4(0.0)), 0.0, 0.0, 0.0);
    BssrdfTaps _e4 = bssrdf_row_taps(t_6, a_2);
    p.taps = _e4;
    BssrdfTaps _e7 = p.taps;
    float _e10 = bssrdf_weighted(t_6.rows, _e7, BSSRDF_ROW_FIELDS, 0u);
    float _e12 = bssrdf_exp(_e10);
    p.r_end = _e12;
    float _e15 = bssrdf_exp(-(_e10));
    p.inv_r_end = _e15;
    BssrdfTaps _e19 = p.taps;
    float _e22 = bssrdf_weighted(t_6.rows, _e19, BSSRDF_ROW_FIELDS, 4u);
    p.inv_w_end = _e22;
    BssrdfRow _e23 = p;
    return _e23;
}

vec2 bssrdf_radial(BssrdfTable t_7, float r_2, BssrdfRow p_1) {
    vec2 _e7 = bssrdf_plog2_d((1.0 + (r_2 * t_7.inv_r0_)));
    float w_1 = (_e7.x + ((t_7.k * r_2) * p_1.inv_r_end));
    float dw = ((_e7.y * t_7.inv_r0_) + (t_7.k * p_1.inv_r_end));
    return vec2((w_1 * p_1.inv_w_end), (dw * p_1.inv_w_end));
}

float bssrdf_rho_eff_at(BssrdfTable t_8, BssrdfAlbedo a_3, BssrdfTaps taps_1) {
    float _e7 = bssrdf_weighted(t_8.rows, taps_1, BSSRDF_ROW_FIELDS, 2u);
    return max((a_3.albedo * _e7), 0.0);
}

float bssrdf_rho_eff(BssrdfTable t_9, BssrdfAlbedo a_4) {
    if (!(t_9.ok)) {
        return 0.0;
    }
    BssrdfTaps _e5 = bssrdf_row_taps(t_9, a_4);
    float _e6 = bssrdf_rho_eff_at(t_9, a_4, _e5);
    return _e6;
}

float bssrdf_pdf_at(BssrdfTable t_10, BssrdfRow p_2, float r_3) {
    bool local_29 = false;
    bool local_30 = false;
    bool _e3 = bssrdf_is_finite(r_3);
    if (!(!(_e3))) {
        if ((r_3 >= 0.0)) {
            local_30 = (r_3 < p_2.r_end);
        } else {
            local_30 = false;
        }
        bool _e15 = local_30;
        local_29 = !(_e15);
    } else {
        local_29 = true;
    }
    bool _e18 = local_29;
    if (_e18) {
        return 0.0;
    }
    vec2 _e20 = bssrdf_radial(t_10, r_3, p_2);
    float _e27 = bssrdf_bicubic(t_10, t_10.profile, t_10.n_radius, p_2.taps, (_e20.x * t_10.radius_last));
    float stored_1 = max(_e27, 0.0);
    float num = ((t_10.origin_order == 1u) ? r_3 : (r_3 + t_10.r0_));
    return max((((stored_1 * num) / (r_3 + t_10.r1_)) * _e20.y), 0.0);
}

float bssrdf_pdf(BssrdfTable t_11, BssrdfAlbedo a_5, float r_4) {
    if (!(t_11.ok)) {
        return 0.0;
    }
    BssrdfRow _e6 = bssrdf_row(t_11, a_5);
    float _e7 = bssrdf_pdf_at(t_11, _e6, r_4);
    return _e7;
}

float bssrdf_profile(BssrdfTable t_12, BssrdfAlbedo a_6, float r_in) {
    if (!(t_12.ok)) {
        return 0.0;
    }
    float _e9 = bssrdf_clamp_or(r_in, BSSRDF_MIN_PROFILE_RADIUS, 3.4028235e38, BSSRDF_MIN_PROFILE_RADIUS);
    BssrdfRow _e10 = bssrdf_row(t_12, a_6);
    float _e11 = bssrdf_pdf_at(t_12, _e10, _e9);
    if ((_e11 == 0.0)) {
        return 0.0;
    }
    float _e16 = bssrdf_rho_eff_at(t_12, a_6, _e10.taps);
    return ((_e16 * _e11) / (BSSRDF_TWO_PI * _e9));
}

float bssrdf_cdf(BssrdfTable t_13, BssrdfAlbedo a_7, float r_5) {
    bool local_31 = false;
    bool local_32 = false;
    bool local_33 = false;
    if (!(!(t_13.ok))) {
        bool _e8 = bssrdf_is_nan(r_5);
        local_31 = _e8;
    } else {
        local_31 = true;
    }
    bool _e10 = local_31;
    if (!(_e10)) {
        local_32 = !((r_5 > 0.0));
    } else {
        local_32 = true;
    }
    bool _e18 = local_32;
    if (_e18) {
        return 0.0;
    }
    BssrdfRow _e20 = bssrdf_row(t_13, a_7);
    bool _e21 = bssrdf_is_finite(r_5);
    if (!(!(_e21))) {
        local_33 = (r_5 >= _e20.r_end);
    } else {
        local_33 = true;
    }
    bool _e29 = local_33;
    if (_e29) {
        return 1.0;
    }
    vec2 _e31 = bssrdf_radial(t_13, r_5, _e20);
    float _e38 = bssrdf_bicubic(t_13, t_13.forward, t_13.n_radius, _e20.taps, (_e31.x * t_13.radius_last));
    float tt = max(_e38, 0.0);
    float _e41 = bssrdf_one_minus_exp_neg(tt);
    return _e41;
}

float bssrdf_sample_row(BssrdfTable t_14, BssrdfRow p_3, float u_in) {
    float stored = 0.0;
    float _e3 = bssrdf_unit(u_in);
    float _e4 = bssrdf_tau(_e3);
    float nu2_ = min((_e4 * t_14.inv_tau_top), 1.0);
    float s_3 = (sqrt(nu2_) * t_14.u_last);
    if ((s_3 >= 1.0)) {
        float _e18 = bssrdf_bicubic(t_14, t_14.inverse_, t_14.n_u, p_3.taps, s_3);
        stored = _e18;
    } else {
        float _e23 = bssrdf_bicubic(t_14, t_14.inverse_, t_14.n_u, p_3.taps, 1.0);
        stored = (_e23 * (s_3 * s_3));
    }
    float _e26 = stored;
    float _e28 = stored;
    float y_2 = ((t_14.origin_order == 1u) ? _e28 : (_e26 * nu2_));
    return (sqrt((clamp(y_2, 0.0, BSSRDF_INVERSE_SCALE) * BSSRDF_INV_INVERSE_SCALE)) * p_3.r_end);
}

float bssrdf_sample(BssrdfTable t_15, BssrdfAlbedo a_8, float u_1) {
    if (!(t_15.ok)) {
        return 0.0;
    }
    BssrdfRow _e6 = bssrdf_row(t_15, a_8);
    float _e7 = bssrdf_sample_row(t_15, _e6, u_1);
    return _e7;
}

float bssrdf_r_max(BssrdfTable t_16, BssrdfAlbedo a_9, float q_1) {
    if (!(t_16.ok)) {
        return 0.0;
    }
    BssrdfRow _e6 = bssrdf_row(t_16, a_9);
    if ((q_1 == BSSRDF_R_MAX_QUANTILE)) {
        return (_e6.r_end * t_16.inv_tail_factor);
    }
    float _e12 = bssrdf_sample_row(t_16, _e6, q_1);
    return _e12;
}

float bssrdf_r_end(BssrdfTable t_17, BssrdfAlbedo a_10) {
    if (!(t_17.ok)) {
        return 0.0;
    }
    BssrdfRow _e5 = bssrdf_row(t_17, a_10);
    return _e5.r_end;
}

float bssrdf_inverse_albedo_node(BssrdfTable t_18, int j) {
    int n_3 = int(t_18.n_rho);
    int k_3 = min(max(j, 0), (n_3 - 1));
    float _e11 = bssrdf_f32_at((t_18.inverse_albedo + uint(k_3)));
    if ((j < 0)) {
        float _e17 = bssrdf_f32_at((t_18.inverse_albedo + 1u));
        float _e21 = bssrdf_f32_at((t_18.inverse_albedo + 2u));
        return ((3.0 * (_e11 - _e17)) + _e21);
    }
    if ((j >= n_3)) {
        float _e32 = bssrdf_f32_at((t_18.inverse_albedo + uint((n_3 - 2))));
        float _e38 = bssrdf_f32_at((t_18.inverse_albedo + uint((n_3 - 3))));
        return ((3.0 * (_e11 - _e32)) + _e38);
    }
    return _e11;
}

float bssrdf_inverse_albedo_cubic(BssrdfTable t_19, float s_2) {
    uint i_9 = min(uint(roundEven((s_2 - 0.5))), (t_19.n_rho - 2u));
    float f_4 = (s_2 - float(i_9));
    int j_1 = int(i_9);
    float _e15 = bssrdf_inverse_albedo_node(t_19, (j_1 - 1));
    float _e16 = bssrdf_inverse_albedo_node(t_19, j_1);
    float _e19 = bssrdf_inverse_albedo_node(t_19, (j_1 + 1));
    float _e22 = bssrdf_inverse_albedo_node(t_19, (j_1 + 2));
    float b_5 = (0.5 * (_e19 - _e15));
    float c_6 = (0.5 * ((((2.0 * _e15) - (5.0 * _e16)) + (4.0 * _e19)) - _e22));
    float d_1 = (0.5 * (((-(_e15) + (3.0 * _e16)) - (3.0 * _e19)) + _e22));
    return ((_e16 + (f_4 * b_5)) + ((f_4 * f_4) * (c_6 + (f_4 * d_1))));
}

BssrdfAlbedo bssrdf_albedo_for_rho_eff(BssrdfTable t_20, float rho) {
    bool local_34 = false;
    bool local_35 = false;
    float y = 0.0;
    if (!(!(t_20.ok))) {
        bool _e7 = bssrdf_is_nan(rho);
        local_34 = _e7;
    } else {
        local_34 = true;
    }
    bool _e9 = local_34;
    if (!(_e9)) {
        local_35 = !((rho > 0.0));
    } else {
        local_35 = true;
    }
    bool _e17 = local_35;
    if (_e17) {
        return BssrdfAlbedo(0.0, 1.0);
    }
    bool _e21 = bssrdf_is_finite(rho);
    if (!(_e21)) {
        return BssrdfAlbedo(1.0, 0.0);
    }
    float s_4 = (sqrt((rho * t_20.inv_rho_max)) * t_20.rho_last);
    if (!((s_4 < t_20.rho_last))) {
        return BssrdfAlbedo(1.0, 0.0);
    }
    if ((t_20.n_rho <= 128u)) {
        float _e41 = bssrdf_inverse_albedo_cubic(t_20, s_4);
        y = _e41;
    } else {
        BssrdfTaps _e45 = bssrdf_taps(s_4, t_20.rho_last, t_20.n_rho);
        float _e48 = bssrdf_weighted(t_20.inverse_albedo, _e45, 1u, 0u);
        y = _e48;
    }
    float _e49 = y;
    float yc = clamp(_e49, 0.0, 1.0);
    BssrdfAlbedo _e54 = bssrdf_albedo_from_absorption((yc * yc));
    return _e54;
}

float bssrdf_albedo_from_rho_eff(BssrdfTable t_21, float rho_1) {
    BssrdfAlbedo _e2 = bssrdf_albedo_for_rho_eff(t_21, rho_1);
    return _e2.albedo;
}

BssrdfMaterial bssrdf_material(vec3 albedo_1, vec3 sigma_t_prime) {
    BssrdfMaterial m_2 = BssrdfMaterial(vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
    uint c_1 = 0u;
    bool loop_init_3 = true;
    while(true) {
        if (!loop_init_3) {
            uint _e34 = c_1;
            c_1 = (_e34 + 1u);
        }
        loop_init_3 = false;
        uint _e5 = c_1;
        if ((_e5 < 3u)) {
        } else {
            break;
        }
        {
            uint _e8 = c_1;
            BssrdfAlbedo _e10 = bssrdf_albedo(albedo_1[_e8]);
            uint _e12 = c_1;
            m_2.albedo[_e12] = _e10.albedo;
            uint _e16 = c_1;
            m_2.absorption[_e16] = _e10.absorption;
            uint _e19 = c_1;
            float _e24 = bssrdf_clamp_or(sigma_t_prime[_e19], BSSRDF_SIGMA_T_MIN, BSSRDF_SIGMA_T_MAX, 1.0);
            uint _e26 = c_1;
            m_2.sigma_t[_e26] = _e24;
            uint _e29 = c_1;
            float _e32 = bssrdf_div_rn(1.0, _e24);
            m_2.inv_sigma_t[_e29] = _e32;
        }
    }
    BssrdfMaterial _e36 = m_2;
    return _e36;
}

BssrdfAlbedo bssrdf_material_albedo(BssrdfMaterial m_3, uint c_2) {
    return BssrdfAlbedo(m_3.albedo[c_2], m_3.absorption[c_2]);
}

BssrdfChannelU bssrdf_select_channel(float u_2) {
    float _e4 = bssrdf_clamp_or(u_2, 0.0, 1.0, 0.0);
    float u3_ = (_e4 * 3.0);
    uint c_7 = ((u3_ < 1.0) ? 0u : ((u3_ < 2.0) ? 1u : 2u));
    return BssrdfChannelU(c_7, clamp((u3_ - float(c_7)), 0.0, 1.0));
}

BssrdfChannelRadius bssrdf_sample_radius(BssrdfTable t_22, BssrdfMaterial m_4, float u_3) {
    BssrdfChannelU _e3 = bssrdf_select_channel(u_3);
    BssrdfAlbedo _e5 = bssrdf_material_albedo(m_4, _e3.channel);
    float _e7 = bssrdf_sample(t_22, _e5, _e3.u);
    float r_10 = (_e7 * m_4.inv_sigma_t[_e3.channel]);
    return BssrdfChannelRadius(_e3.channel, r_10);
}

vec3 bssrdf_pdf_rgb(BssrdfTable t_23, BssrdfMaterial m_5, float r_6) {
    vec3 p_4 = vec3(0.0);
    uint c_3 = 0u;
    bool loop_init_4 = true;
    while(true) {
        if (!loop_init_4) {
            uint _e20 = c_3;
            c_3 = (_e20 + 1u);
        }
        loop_init_4 = false;
        uint _e6 = c_3;
        if ((_e6 < 3u)) {
        } else {
            break;
        }
        {
            uint _e10 = c_3;
            float s_5 = m_5.sigma_t[_e10];
            uint _e12 = c_3;
            uint _e14 = c_3;
            BssrdfAlbedo _e15 = bssrdf_material_albedo(m_5, _e14);
            float _e17 = bssrdf_pdf(t_23, _e15, (r_6 * s_5));
            p_4[_e12] = (s_5 * _e17);
        }
    }
    vec3 _e22 = p_4;
    return _e22;
}

float bssrdf_pdf_radius(BssrdfTable t_24, BssrdfMaterial m_6, float r_7) {
    vec3 _e3 = bssrdf_pdf_rgb(t_24, m_6, r_7);
    return (((_e3.x + _e3.y) + _e3.z) / 3.0);
}

float bssrdf_div(float a_11, float b_1) {
    if (!((abs(a_11) >= 1.1754944e-38))) {
        return 0.0;
    }
    float _e9 = bssrdf_div_rn(abs(a_11), abs(b_1));
    return (((a_11 < 0.0) != (b_1 < 0.0)) ? -(_e9) : _e9);
}

float bssrdf_dot(vec3 a_12, vec3 b_2) {
    return (((a_12.x * b_2.x) + (a_12.y * b_2.y)) + (a_12.z * b_2.z));
}

bool bssrdf_all_finite(vec3 v_1) {
    bool local_36 = false;
    bool local_37 = false;
    bool _e2 = bssrdf_is_finite(v_1.x);
    if (_e2) {
        bool _e6 = bssrdf_is_finite(v_1.y);
        local_36 = _e6;
    } else {
        local_36 = false;
    }
    bool _e8 = local_36;
    if (_e8) {
        bool _e12 = bssrdf_is_finite(v_1.z);
        local_37 = _e12;
    } else {
        local_37 = false;
    }
    bool _e14 = local_37;
    return _e14;
}

vec3 bssrdf_unit_or(vec3 v_2, vec3 fallback) {
    bool _e2 = bssrdf_all_finite(v_2);
    if (!(_e2)) {
        return fallback;
    }
    float big = max(abs(v_2.x), max(abs(v_2.y), abs(v_2.z)));
    if (!((big >= 1.1754944e-38))) {
        return fallback;
    }
    float _e16 = bssrdf_div(v_2.x, big);
    float _e18 = bssrdf_div(v_2.y, big);
    float _e20 = bssrdf_div(v_2.z, big);
    vec3 w_2 = vec3(_e16, _e18, _e20);
    float _e23 = bssrdf_dot(w_2, w_2);
    float _e25 = bssrdf_div(1.0, sqrt(_e23));
    return (w_2 * _e25);
}

BssrdfFrame bssrdf_frame(vec3 normal) {
    BssrdfFrame f = BssrdfFrame(vec3(0.0), vec3(0.0), vec3(0.0));
    vec3 _e5 = bssrdf_unit_or(normal, vec3(0.0, 0.0, 1.0));
    float sgn = (((floatBitsToUint(_e5.z) >> 31u) == 0u) ? 1.0 : -1.0);
    float _e18 = bssrdf_div(-1.0, (sgn + _e5.z));
    float b_6 = ((_e5.x * _e5.y) * _e18);
    f.tangent = vec3((1.0 + (((sgn * _e5.x) * _e5.x) * _e18)), (sgn * b_6), (-(sgn) * _e5.x));
    f.bitangent = vec3(b_6, (sgn + ((_e5.y * _e5.y) * _e18)), -(_e5.y));
    f.normal = _e5;
    BssrdfFrame _e47 = f;
    return _e47;
}

vec3 bssrdf_to_local(BssrdfFrame f_1, vec3 v_3) {
    float _e3 = bssrdf_dot(v_3, f_1.tangent);
    float _e5 = bssrdf_dot(v_3, f_1.bitangent);
    float _e7 = bssrdf_dot(v_3, f_1.normal);
    return vec3(_e3, _e5, _e7);
}

vec2 bssrdf_sincos(float x_7) {
    float k_4 = roundEven((x_7 * 0.63661975));
    float r_11 = (((x_7 - (k_4 * 1.5703125)) - (k_4 * 0.0004837513)) - (k_4 * 7.54979e-8));
    float z = (r_11 * r_11);
    float s_6 = (r_11 + ((r_11 * z) * (-0.16666655 + (z * (0.008332161 + (z * -0.00019515296))))));
    float c_8 = ((1.0 - (0.5 * z)) + ((z * z) * (0.041666646 + (z * (-0.0013887316 + (z * 2.4433157e-5))))));
    switch((uint(k_4) & 3u)) {
        case 0u: {
            return vec2(s_6, c_8);
        }
        case 1u: {
            return vec2(c_8, -(s_6));
        }
        case 2u: {
            return vec2(-(s_6), -(c_8));
        }
        default: {
            return vec2(-(c_8), s_6);
        }
    }
}

BssrdfAxisU bssrdf_select_axis(float u_in_1) {
    float _e4 = bssrdf_clamp_or(u_in_1, 0.0, 1.0, 0.0);
    if ((_e4 < 0.5)) {
        return BssrdfAxisU(2u, (_e4 * 2.0));
    }
    if ((_e4 < 0.75)) {
        return BssrdfAxisU(0u, min(((_e4 - 0.5) * 4.0), 1.0));
    }
    return BssrdfAxisU(1u, clamp((((_e4 - 0.5) - 0.25) * 4.0), 0.0, 1.0));
}

float bssrdf_axis_probability(uint i_5) {
    return ((i_5 >= 2u) ? 0.5 : 0.25);
}

BssrdfProbeMaterial bssrdf_probe_material(BssrdfTable t_25, BssrdfMaterial m_7) {
    BssrdfProbeMaterial pm = BssrdfProbeMaterial(BssrdfMaterial(vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0)), vec3(0.0), vec3(0.0));
    uint c_4 = 0u;
    pm.m = m_7;
    bool loop_init_5 = true;
    while(true) {
        if (!loop_init_5) {
            uint _e27 = c_4;
            c_4 = (_e27 + 1u);
        }
        loop_init_5 = false;
        uint _e6 = c_4;
        if ((_e6 < 3u)) {
        } else {
            break;
        }
        {
            uint _e9 = c_4;
            BssrdfAlbedo _e10 = bssrdf_material_albedo(m_7, _e9);
            float _e12 = bssrdf_r_max(t_25, _e10, BSSRDF_R_MAX_QUANTILE);
            uint _e14 = c_4;
            uint _e17 = c_4;
            float _e19 = bssrdf_div(_e12, m_7.sigma_t[_e17]);
            pm.r_max[_e14] = _e19;
            uint _e21 = c_4;
            float _e23 = bssrdf_cdf(t_25, _e10, _e12);
            pm.kept[_e21] = max(_e23, 0.5);
        }
    }
    BssrdfProbeMaterial _e29 = pm;
    return _e29;
}

BssrdfProbe bssrdf_sample_probe(BssrdfTable t_26, BssrdfProbeMaterial pm_1, BssrdfFrame f_2, vec3 p_in, float u_axis, vec2 u_disk) {
    vec3 a1_ = vec3(0.0);
    vec3 a2_ = vec3(0.0);
    vec3 a3_ = vec3(0.0);
    BssrdfProbe probe = BssrdfProbe(vec3(0.0), vec3(0.0), 0.0, 0u, 0u, 0.0);
    BssrdfAxisU _e6 = bssrdf_select_axis(u_axis);
    uint axis_1 = _e6.axis;
    BssrdfChannelU _e9 = bssrdf_select_channel(u_disk.x);
    uint c_9 = _e9.channel;
    float _e15 = bssrdf_clamp_or(_e9.u, 0.0, 1.0, 0.0);
    float u_4 = (_e15 * pm_1.kept[c_9]);
    BssrdfAlbedo _e20 = bssrdf_material_albedo(pm_1.m, c_9);
    float _e21 = bssrdf_sample(t_26, _e20, u_4);
    float r_12 = min((_e21 * pm_1.m.inv_sigma_t[c_9]), pm_1.r_max[c_9]);
    float r_max = pm_1.r_max[c_9];
    float _e36 = bssrdf_clamp_or(u_disk.y, 0.0, 1.0, 0.0);
    float phi = (BSSRDF_TWO_PI * _e36);
    vec2 _e38 = bssrdf_sincos(phi);
    a1_ = f_2.tangent;
    a2_ = f_2.bitangent;
    a3_ = f_2.normal;
    if ((axis_1 == 0u)) {
        a1_ = f_2.bitangent;
        a2_ = f_2.normal;
        a3_ = f_2.tangent;
    } else {
        if ((axis_1 == 1u)) {
            a1_ = f_2.normal;
            a2_ = f_2.tangent;
            a3_ = f_2.bitangent;
        }
    }
    float half_ = sqrt(max(((r_max * r_max) - (r_12 * r_12)), 0.0));
    bool _e63 = bssrdf_all_finite(p_in);
    vec3 p_7 = (_e63 ? p_in : vec3(0.0));
    vec3 _e68 = a1_;
    vec3 _e71 = a2_;
    vec3 _e76 = a3_;
    probe.origin = ((p_7 + (r_12 * ((_e38.y * _e68) + (_e38.x * _e71)))) - (half_ * _e76));
    vec3 _e80 = a3_;
    probe.direction = _e80;
    probe.length_ = (2.0 * half_);
    probe.channel = c_9;
    probe.axis = axis_1;
    probe.radius = r_12;
    BssrdfProbe _e87 = probe;
    return _e87;
}

vec3 bssrdf_disk_pdf(BssrdfTable t_27, BssrdfProbeMaterial pm_2, float r_8) {
    vec3 d = vec3(0.0);
    uint c_5 = 0u;
    bool _e6 = bssrdf_is_finite(r_8);
    if (!(_e6)) {
        vec3 _e8 = d;
        return _e8;
    }
    bool loop_init_6 = true;
    while(true) {
        if (!loop_init_6) {
            uint _e52 = c_5;
            c_5 = (_e52 + 1u);
        }
        loop_init_6 = false;
        uint _e11 = c_5;
        if ((_e11 < 3u)) {
        } else {
            break;
        }
        {
            uint _e15 = c_5;
            if ((r_8 < pm_2.r_max[_e15])) {
                uint _e20 = c_5;
                float s_7 = pm_2.m.sigma_t[_e20];
                float _e26 = bssrdf_clamp_or((r_8 * s_7), BSSRDF_MIN_PROFILE_RADIUS, 3.4028235e38, BSSRDF_MIN_PROFILE_RADIUS);
                uint _e29 = c_5;
                float rr = (_e26 * pm_2.m.inv_sigma_t[_e29]);
                uint _e33 = c_5;
                BssrdfAlbedo _e34 = bssrdf_material_albedo(pm_2.m, _e33);
                float _e36 = bssrdf_pdf(t_27, _e34, (rr * s_7));
                float pdf_1 = (s_7 * _e36);
                float area = min((pdf_1 / (BSSRDF_TWO_PI * rr)), 3.4028235e38);
                uint _e43 = c_5;
                uint _e46 = c_5;
                d[_e43] = min((area / pm_2.kept[_e46]), 3.4028235e38);
            }
        }
    }
    vec3 _e54 = d;
    return _e54;
}

float bssrdf_probe_pdf(BssrdfTable t_28, BssrdfProbeMaterial pm_3, BssrdfFrame f_3, vec3 offset_1, vec3 normal_1) {
    bool local_38 = false;
    float pdf = 0.0;
    uint axis = 0u;
    bool _e5 = bssrdf_all_finite(offset_1);
    if (!(!(_e5))) {
        bool _e10 = bssrdf_all_finite(normal_1);
        local_38 = !(_e10);
    } else {
        local_38 = true;
    }
    bool _e13 = local_38;
    if (_e13) {
        return 0.0;
    }
    vec3 _e15 = bssrdf_to_local(f_3, offset_1);
    vec3 _e18 = bssrdf_unit_or(normal_1, vec3(0.0));
    vec3 _e19 = bssrdf_to_local(f_3, _e18);
    vec3 projected = vec3(sqrt(((_e15.y * _e15.y) + (_e15.z * _e15.z))), sqrt(((_e15.z * _e15.z) + (_e15.x * _e15.x))), sqrt(((_e15.x * _e15.x) + (_e15.y * _e15.y))));
    vec3 cosines = abs(_e19);
    bool loop_init_7 = true;
    while(true) {
        if (!loop_init_7) {
            uint _e76 = axis;
            axis = (_e76 + 1u);
        }
        loop_init_7 = false;
        uint _e50 = axis;
        if ((_e50 < 3u)) {
        } else {
            break;
        }
        {
            uint _e53 = axis;
            if ((cosines[_e53] == 0.0)) {
                continue;
            }
            uint _e57 = axis;
            vec3 _e59 = bssrdf_disk_pdf(t_28, pm_3, projected[_e57]);
            float _e60 = pdf;
            uint _e61 = axis;
            float _e62 = bssrdf_axis_probability(_e61);
            uint _e63 = axis;
            pdf = (_e60 + (((_e62 * cosines[_e63]) * ((_e59.x + _e59.y) + _e59.z)) / 3.0));
        }
    }
    float _e78 = pdf;
    float _e79 = pdf;
    bool _e80 = bssrdf_is_finite(_e79);
    return (_e80 ? _e78 : 0.0);
}

uint bssrdf_op(BssrdfQuery q_2) {
    return q_2.w0_.x;
}

float bssrdf_arg(BssrdfQuery q_3, uint i_6) {
    uint j_2 = min((i_6 + 1u), 15u);
    uvec4 v_6 = ((j_2 < 4u) ? q_3.w0_ : ((j_2 < 8u) ? q_3.w1_ : ((j_2 < 12u) ? q_3.w2_ : q_3.w3_)));
    return uintBitsToFloat(v_6[(j_2 & 3u)]);
}

vec3 bssrdf_arg3_(BssrdfQuery q_4, uint i_7) {
    float _e2 = bssrdf_arg(q_4, i_7);
    float _e5 = bssrdf_arg(q_4, (i_7 + 1u));
    float _e8 = bssrdf_arg(q_4, (i_7 + 2u));
    return vec3(_e2, _e5, _e8);
}

BssrdfOut bssrdf_run_probe(BssrdfTable t_29, BssrdfQuery q_5) {
    BssrdfOut out_1 = BssrdfOut(vec4(0.0), vec4(0.0));
    uint _e8 = bssrdf_op(q_5);
    uint op = (_e8 & 255u);
    vec3 _e12 = bssrdf_arg3_(q_5, 0u);
    vec3 _e14 = bssrdf_arg3_(q_5, 3u);
    BssrdfMaterial _e15 = bssrdf_material(_e12, _e14);
    BssrdfProbeMaterial _e16 = bssrdf_probe_material(t_29, _e15);
    vec3 _e18 = bssrdf_arg3_(q_5, 6u);
    BssrdfFrame _e19 = bssrdf_frame(_e18);
    if ((op == BSSRDF_OP_PROBE_PDF)) {
        vec3 _e25 = bssrdf_arg3_(q_5, 9u);
        vec3 _e27 = bssrdf_arg3_(q_5, 12u);
        float _e28 = bssrdf_probe_pdf(t_29, _e16, _e19, _e25, _e27);
        out_1.lo.x = _e28;
        BssrdfOut _e29 = out_1;
        return _e29;
    }
    vec3 _e31 = bssrdf_arg3_(q_5, 9u);
    float _e33 = bssrdf_arg(q_5, 12u);
    float _e35 = bssrdf_arg(q_5, 13u);
    float _e37 = bssrdf_arg(q_5, 14u);
    BssrdfProbe _e39 = bssrdf_sample_probe(t_29, _e16, _e19, _e31, _e33, vec2(_e35, _e37));
    if ((op == BSSRDF_OP_PROBE_INDICES)) {
        out_1.lo.x = float(_e39.channel);
        out_1.lo.y = float(_e39.axis);
        BssrdfOut _e50 = out_1;
        return _e50;
    }
    out_1.lo = vec4(_e39.origin, _e39.direction.x);
    out_1.hi = vec4(_e39.direction.y, _e39.direction.z, _e39.length_, _e39.radius);
    BssrdfOut _e64 = out_1;
    return _e64;
}

vec2 bssrdf_run(BssrdfTable t_30, BssrdfQuery q_6) {
    BssrdfAlbedo a_13 = BssrdfAlbedo(0.0, 0.0);
    uint _e2 = bssrdf_op(q_6);
    uint op_1 = (_e2 & 255u);
    float _e6 = bssrdf_arg(q_6, 0u);
    float _e8 = bssrdf_arg(q_6, 1u);
    BssrdfAlbedo _e9 = bssrdf_albedo(_e6);
    a_13 = _e9;
    uint _e11 = bssrdf_op(q_6);
    if (((_e11 & BSSRDF_OP_ABSORPTION) != 0u)) {
        BssrdfAlbedo _e16 = bssrdf_albedo_from_absorption(_e6);
        a_13 = _e16;
    }
    switch(op_1) {
        case 0u: {
            BssrdfAlbedo _e17 = a_13;
            float _e18 = bssrdf_rho_eff(t_30, _e17);
            return vec2(_e18, 0.0);
        }
        case 1u: {
            BssrdfAlbedo _e21 = a_13;
            float _e22 = bssrdf_pdf(t_30, _e21, _e8);
            return vec2(_e22, 0.0);
        }
        case 2u: {
            BssrdfAlbedo _e25 = a_13;
            float _e26 = bssrdf_profile(t_30, _e25, _e8);
            return vec2(_e26, 0.0);
        }
        case 3u: {
            BssrdfAlbedo _e29 = a_13;
            float _e30 = bssrdf_cdf(t_30, _e29, _e8);
            return vec2(_e30, 0.0);
        }
        case 4u: {
            BssrdfAlbedo _e33 = a_13;
            float _e34 = bssrdf_sample(t_30, _e33, _e8);
            return vec2(_e34, 0.0);
        }
        case 5u: {
            BssrdfAlbedo _e37 = a_13;
            float _e38 = bssrdf_r_max(t_30, _e37, _e8);
            return vec2(_e38, 0.0);
        }
        case 6u: {
            BssrdfAlbedo _e41 = bssrdf_albedo_for_rho_eff(t_30, _e6);
            return vec2(_e41.albedo, _e41.absorption);
        }
        case 7u: {
            BssrdfAlbedo _e45 = a_13;
            float _e46 = bssrdf_r_end(t_30, _e45);
            return vec2(_e46, 0.0);
        }
        case 8u:
        case 9u: {
            vec3 _e50 = bssrdf_arg3_(q_6, 0u);
            vec3 _e52 = bssrdf_arg3_(q_6, 3u);
            BssrdfMaterial _e53 = bssrdf_material(_e50, _e52);
            if ((op_1 == 8u)) {
                float _e57 = bssrdf_arg(q_6, 6u);
                BssrdfChannelRadius _e58 = bssrdf_sample_radius(t_30, _e53, _e57);
                return vec2(_e58.radius, float(_e58.channel));
            }
            float _e64 = bssrdf_arg(q_6, 6u);
            float _e65 = bssrdf_pdf_radius(t_30, _e53, _e64);
            return vec2(_e65, 0.0);
        }
        default: {
            return vec2(0.0, 0.0);
        }
    }
}

void main() {
    uvec3 gid = gl_GlobalInvocationID;
    uvec3 groups = gl_NumWorkGroups;
    uint i = 0u;
    BssrdfOut out_ = BssrdfOut(vec4(0.0), vec4(0.0));
    bool local = false;
    BssrdfTable _e2 = bssrdf_load();
    uint n_4 = min(uint(_group_0_binding_1_cs.length()), uint(_group_0_binding_2_cs.length()));
    uint stride_1 = (groups.x * 64u);
    i = gid.x;
    bool loop_init_8 = true;
    while(true) {
        if (!loop_init_8) {
            uint _e52 = i;
            i = (_e52 + stride_1);
        }
        loop_init_8 = false;
        uint _e13 = i;
        if ((_e13 < n_4)) {
        } else {
            break;
        }
        {
            uint _e16 = i;
            BssrdfQuery q_7 = _group_0_binding_1_cs[_e16];
            out_ = BssrdfOut(vec4(0.0), vec4(0.0));
            uint _e25 = bssrdf_op(q_7);
            uint op_2 = (_e25 & 255u);
            if ((op_2 >= BSSRDF_OP_SAMPLE_PROBE)) {
                local = (op_2 <= BSSRDF_OP_PROBE_PDF);
            } else {
                local = false;
            }
            bool _e35 = local;
            if (_e35) {
                BssrdfOut _e36 = bssrdf_run_probe(_e2, q_7);
                out_ = _e36;
            } else {
                vec2 _e37 = bssrdf_run(_e2, q_7);
                out_.lo = vec4(_e37, 0.0, 0.0);
            }
            vec4 _e43 = out_.lo;
            vec4 _e46 = out_.hi;
            BssrdfResult res = BssrdfResult(floatBitsToUint(_e43), floatBitsToUint(_e46));
            uint _e50 = i;
            _group_0_binding_2_cs[_e50] = res;
        }
    }
    return;
}

