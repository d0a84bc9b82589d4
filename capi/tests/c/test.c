/* The C ABI from C11: loads a default table, checks queries against the values the Rust runtime
 * printed in the same run (reference.rs), checks properties that hold independently of both
 * (cdf(sample(u)) = u, kernel weights sum to 1, the colour round trip), and drives every error
 * path. Usage: test TABLE.bssrdf REFERENCE.txt. Prints "N passed, N failed". */
#include "bssrdf.h"
#include "common.h"

#include <stdint.h>

static int passed, failed;

static void check(int ok, const char *what) {
    if (ok) {
        passed++;
    } else {
        failed++;
        printf("FAIL %s\n", what);
    }
}

/* Same value as the Rust runtime (the ABI is a thin layer: equal up to 2 ulp-ish). */
static void same(const char *key, double got) {
    double want = ref(key);
    double tol = 4e-7 * fabs(want) + 1e-30;
    int ok = fabs(got - want) <= tol;
    if (!ok) printf("  %s: C ABI %.9g, Rust %.9g\n", key, got, want);
    check(ok, key);
}

static void same3(const char *key, BssrdfVec3 v) {
    char k[128];
    snprintf(k, sizeof k, "%s.x", key); same(k, v.x);
    snprintf(k, sizeof k, "%s.y", key); same(k, v.y);
    snprintf(k, sizeof k, "%s.z", key); same(k, v.z);
}

static void expect_status(BssrdfStatus got, BssrdfStatus want, const char *what) {
    int ok = got == want;
    if (!ok) printf("  %s: got %s, want %s\n", what, bssrdf_status_name(got), bssrdf_status_name(want));
    check(ok, what);
}

/* FNV-1a 64 over [0, 88) and [96, len), as FORMAT.md specifies: re-seals a tampered copy so
 * the payload checks (not the checksum) see the damage. */
static void reseal(unsigned char *b, size_t len) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (size_t i = 0; i < len; i++) {
        if (i >= 88 && i < 96) continue;
        h ^= b[i];
        h *= 0x100000001b3ull;
    }
    for (int i = 0; i < 8; i++) b[88 + i] = (unsigned char)(h >> (8 * i));
}

static uint32_t u32_at(const unsigned char *b, size_t at) {
    return (uint32_t)b[at] | (uint32_t)b[at + 1] << 8 | (uint32_t)b[at + 2] << 16 | (uint32_t)b[at + 3] << 24;
}

static void put_f32(unsigned char *b, size_t at, float v) {
    uint32_t u;
    memcpy(&u, &v, 4);
    for (int i = 0; i < 4; i++) b[at + i] = (unsigned char)(u >> (8 * i));
}

/* A damaged copy of the table must fail validation and loading with `want`. */
static void damaged(const unsigned char *bytes, size_t len, size_t copy_len,
                    void (*damage)(unsigned char *, size_t), BssrdfStatus want, const char *what) {
    unsigned char *c = (unsigned char *)malloc(copy_len + 1);
    memcpy(c, bytes, copy_len < len ? copy_len : len);
    if (copy_len > len) memset(c + len, 0, copy_len - len);
    if (damage) damage(c, copy_len);
    expect_status(bssrdf_table_validate(c, copy_len), want, what);
    BssrdfTable *t = (BssrdfTable *)(uintptr_t)1; /* must stay untouched on failure */
    expect_status(bssrdf_table_load(c, copy_len, &t), want, what);
    check(t == (BssrdfTable *)(uintptr_t)1, "out is not written on failure");
    char msg[256];
    size_t n = bssrdf_last_error_message(msg, sizeof msg);
    check(n > 0 && strlen(msg) > 0, "a failure leaves a message");
    free(c);
}

static void bad_magic(unsigned char *b, size_t n) { (void)n; b[0] = 'X'; }
static void bad_version(unsigned char *b, size_t n) { (void)n; b[8] = 0xff; b[9] = 0xff; }
static void bad_header_len(unsigned char *b, size_t n) { (void)n; b[10] = 95; }
static void bad_offset(unsigned char *b, size_t n) { (void)n; b[52] += 4; }
static void flip_last(unsigned char *b, size_t n) { b[n - 1] ^= 0x55; }
static void nan_row(unsigned char *b, size_t n) {
    put_f32(b, u32_at(b, 52), NAN); /* ROWS[0] = ln r_end */
    reseal(b, n);
}
static void rising_inverse(unsigned char *b, size_t n) {
    size_t at = u32_at(b, 56); /* INVERSE_ALBEDO must not increase */
    put_f32(b, at, 0.25f);
    put_f32(b, at + 4, 1.0f);
    reseal(b, n);
}

int main(int argc, char **argv) {
    if (argc != 3) { fprintf(stderr, "usage: %s TABLE.bssrdf REFERENCE.txt\n", argv[0]); return 2; }
    size_t len;
    unsigned char *bytes = read_file(argv[1], &len);
    load_refs(argv[2]);

    /* --- load, info --- */
    BssrdfTable *t = NULL;
    expect_status(bssrdf_table_validate(bytes, len), BSSRDF_OK, "validate the default table");
    expect_status(bssrdf_table_load(bytes, len, &t), BSSRDF_OK, "load the default table");
    if (!t) { printf("cannot continue without a table\n0 passed, 1 failed\n"); return 1; }
    BssrdfTableInfo info;
    expect_status(bssrdf_table_info(t, &info), BSSRDF_OK, "table info");
    same("table.model", info.model);
    same("table.n_albedo", info.n_albedo);
    same("table.byte_len", (double)info.byte_len);
    same("table.eta", info.eta);
    check(info.precision_bytes == 2 || info.precision_bytes == 4, "precision is f16 or f32");

    /* Any alignment: the same bytes one byte off a malloc boundary load too. */
    unsigned char *shifted = (unsigned char *)malloc(len + 1);
    memcpy(shifted + 1, bytes, len);
    BssrdfTable *t2 = NULL;
    expect_status(bssrdf_table_load(shifted + 1, len, &t2), BSSRDF_OK, "load at an odd address");
    float a1 = 0, a2 = 0;
    bssrdf_table_rho_eff(t, 0.9f, &a1);
    bssrdf_table_rho_eff(t2, 0.9f, &a2);
    check(a1 == a2, "same answers at an odd address");
    bssrdf_table_free(t2);
    free(shifted);

    /* --- every table query against the Rust runtime --- */
    const float albedos[4] = {0.5f, 0.9f, 0.99f, 0.999f};
    const char *names[4] = {"0.5", "0.9", "0.99", "0.999"};
    char k[128];
    for (int i = 0; i < 4; i++) {
        float a = albedos[i], v = -1;
        snprintf(k, sizeof k, "table.rho_eff(%s)", names[i]);
        expect_status(bssrdf_table_rho_eff(t, a, &v), BSSRDF_OK, k); same(k, v);
        snprintf(k, sizeof k, "table.profile(%s,0.5)", names[i]);
        expect_status(bssrdf_table_profile(t, a, 0.5f, &v), BSSRDF_OK, k); same(k, v);
        snprintf(k, sizeof k, "table.pdf(%s,0.5)", names[i]);
        expect_status(bssrdf_table_pdf(t, a, 0.5f, &v), BSSRDF_OK, k); same(k, v);
        snprintf(k, sizeof k, "table.cdf(%s,2)", names[i]);
        expect_status(bssrdf_table_cdf(t, a, 2.0f, &v), BSSRDF_OK, k); same(k, v);
        snprintf(k, sizeof k, "table.sample(%s,0.5)", names[i]);
        expect_status(bssrdf_table_sample(t, a, 0.5f, &v), BSSRDF_OK, k); same(k, v);
        /* Independent of the reference: the median's cdf is 1/2. */
        float c = -1;
        bssrdf_table_cdf(t, a, v, &c);
        check(fabsf(c - 0.5f) < 1e-3f, "cdf(sample(0.5)) = 0.5");
        snprintf(k, sizeof k, "table.r_max(%s,0.999)", names[i]);
        expect_status(bssrdf_table_r_max(t, a, 0.999f, &v), BSSRDF_OK, k); same(k, v);
        snprintf(k, sizeof k, "table.r_end(%s)", names[i]);
        expect_status(bssrdf_table_r_end(t, a, &v), BSSRDF_OK, k); same(k, v);
    }
    float alb = -1, rho = -1;
    expect_status(bssrdf_table_albedo_from_rho_eff(t, 0.5f, &alb), BSSRDF_OK, "albedo_from_rho_eff");
    same("table.albedo_from_rho_eff(0.5)", alb);
    bssrdf_table_rho_eff(t, alb, &rho);
    check(fabsf(rho - 0.5f) < 1e-3f, "rho_eff(albedo_from_rho_eff(0.5)) = 0.5");

    /* Slices: sample_many against Rust; the *_into forms against the scalar calls. */
    float us[5] = {0.1f, 0.5f, 0.9f, 0.99f, 0.3f}, rs[5];
    expect_status(bssrdf_table_sample_many(t, 0.95f, us, rs, 5), BSSRDF_OK, "sample_many");
    for (int i = 0; i < 5; i++) {
        snprintf(k, sizeof k, "table.sample_many(0.95)[%d]", i);
        same(k, rs[i]);
    }
    enum { N = 200 };
    float sa[N], sx[N], so[N];
    for (int i = 0; i < N; i++) { sa[i] = 1.0f - (float)i / N * (float)i / N; sx[i] = (float)i / N * 3.0f; }
    int agree = 1;
    bssrdf_table_profile_into(t, sa, sx, so, N);
    for (int i = 0; i < N; i++) { float v; bssrdf_table_profile(t, sa[i], sx[i], &v); agree &= v == so[i]; }
    bssrdf_table_pdf_into(t, sa, sx, so, N);
    for (int i = 0; i < N; i++) { float v; bssrdf_table_pdf(t, sa[i], sx[i], &v); agree &= v == so[i]; }
    bssrdf_table_cdf_into(t, sa, sx, so, N);
    for (int i = 0; i < N; i++) { float v; bssrdf_table_cdf(t, sa[i], sx[i], &v); agree &= v == so[i]; }
    for (int i = 0; i < N; i++) sx[i] = (float)i / N;
    bssrdf_table_sample_into(t, sa, sx, so, N);
    for (int i = 0; i < N; i++) { float v; bssrdf_table_sample(t, sa[i], sx[i], &v); agree &= v == so[i]; }
    check(agree, "slice queries equal the scalar queries");
    memcpy(so, sx, sizeof so); /* in place: out aliases u */
    bssrdf_table_sample_into(t, sa, so, so, N);
    for (int i = 0; i < N; i++) { float v; bssrdf_table_sample(t, sa[i], sx[i], &v); agree &= v == so[i]; }
    check(agree, "slice queries work in place");

    /* --- a prepared table (decoded once): the table's answers within 3e-5 --- */
    BssrdfPreparedTable *pt = NULL;
    expect_status(bssrdf_prepared_new(t, &pt), BSSRDF_OK, "prepared_new");
    expect_status(bssrdf_prepared_new(NULL, &pt), BSSRDF_NULL_POINTER, "prepared_new(NULL)");
    int close = 1;
    for (int i = 0; i < N; i++) {
        float a = sa[i], x = sx[i] * 3.0f, pv, tv;
        bssrdf_prepared_pdf(pt, a, x, &pv); bssrdf_table_pdf(t, a, x, &tv);
        close &= fabsf(pv - tv) <= 3e-5f * tv + 1e-30f;
        bssrdf_prepared_sample(pt, a, sx[i], &pv); bssrdf_table_sample(t, a, sx[i], &tv);
        close &= fabsf(pv - tv) <= 4e-6f * tv + 1e-30f;
        bssrdf_prepared_rho_eff(pt, a, &pv); bssrdf_table_rho_eff(t, a, &tv);
        close &= fabsf(pv - tv) <= 1e-6f;
    }
    check(close, "prepared queries agree with the table's");
    float pu[3] = {0.1f, 0.5f, 0.9f}, pres[3], p1 = -1;
    expect_status(bssrdf_prepared_sample_many(pt, 0.95f, pu, pres, 3), BSSRDF_OK, "prepared sample_many");
    bssrdf_prepared_sample(pt, 0.95f, 0.5f, &p1);
    check(pres[1] == p1, "prepared sample_many is the scalar sample");
    expect_status(bssrdf_prepared_sample(pt, 0.5f, 0.5f, NULL), BSSRDF_NULL_POINTER, "prepared NULL out");
    bssrdf_prepared_free(pt);
    bssrdf_prepared_free(NULL);

    /* --- a prepared channel (one albedo's rows blended once) --- */
    BssrdfChannel *chan = NULL;
    expect_status(bssrdf_table_channel(t, 0.97f, &chan), BSSRDF_OK, "channel");
    float ca = -1, crho = -1, cend = -1, cv = -1;
    expect_status(bssrdf_channel_info(chan, &ca, &crho, &cend), BSSRDF_OK, "channel info");
    check(ca == 0.97f, "channel albedo");
    same("channel(0.97).rho_eff", crho);
    same("channel(0.97).r_end", cend);
    bssrdf_channel_pdf(chan, 1.0f, &cv); same("channel(0.97).pdf(1)", cv);
    bssrdf_channel_profile(chan, 1.0f, &cv); same("channel(0.97).profile(1)", cv);
    bssrdf_channel_cdf(chan, 1.0f, &cv); same("channel(0.97).cdf(1)", cv);
    expect_status(bssrdf_channel_sample(chan, 0.5f, &cv), BSSRDF_OK, "channel sample");
    same("channel(0.97).sample(0.5)", cv);
    float cu[3] = {0.1f, 0.5f, 0.9f}, cr[3];
    expect_status(bssrdf_channel_sample_many(chan, cu, cr, 3), BSSRDF_OK, "channel sample_many");
    check(cr[1] == cv, "channel sample_many = sample");
    expect_status(bssrdf_table_channel(NULL, 0.97f, &chan), BSSRDF_NULL_POINTER, "NULL table (channel)");
    expect_status(bssrdf_table_channel(t, 0.97f, NULL), BSSRDF_NULL_POINTER, "NULL out (channel)");
    expect_status(bssrdf_channel_pdf(NULL, 1.0f, &cv), BSSRDF_NULL_POINTER, "NULL channel");
    expect_status(bssrdf_channel_info(chan, &ca, NULL, &cend), BSSRDF_NULL_POINTER, "NULL out (channel info)");
    expect_status(bssrdf_channel_sample_many(chan, NULL, cr, 3), BSSRDF_NULL_POINTER, "NULL channel slice");
    bssrdf_channel_free(chan);
    bssrdf_channel_free(NULL);

    /* --- materials --- */
    BssrdfMaterial *skin = NULL;
    expect_status(bssrdf_material_from_preset(t, "skin1", &skin), BSSRDF_OK, "skin1 preset");
    BssrdfMaterialInfo mi;
    expect_status(bssrdf_material_info(skin, &mi), BSSRDF_OK, "material info");
    same3("skin1.rho_eff", mi.rho_eff);
    same3("skin1.r_max", mi.r_max);
    same3("skin1.sigma_t_prime", mi.sigma_t_prime);
    BssrdfVec3 v3;
    bssrdf_material_profile(skin, 1.0f, &v3); same3("skin1.profile(1)", v3);
    bssrdf_material_pdf(skin, 1.0f, &v3); same3("skin1.pdf(1)", v3);
    bssrdf_material_cdf(skin, 1.0f, &v3); same3("skin1.cdf(1)", v3);
    float f = -1, g = -1;
    bssrdf_material_sample(skin, 0, 0.5f, &f); same("skin1.sample(0,0.5)", f);
    uint32_t ch = 99;
    expect_status(bssrdf_material_sample_radius(skin, 0.42f, &ch, &f), BSSRDF_OK, "sample_radius");
    same("skin1.sample_radius(0.42).channel", ch);
    same("skin1.sample_radius(0.42).radius", f);
    float q = -1;
    expect_status(bssrdf_material_sample_radius_pdf(skin, 0.42f, &ch, &f, &q), BSSRDF_OK, "sample_radius_pdf");
    same("skin1.sample_radius(0.42).channel", ch);
    same("skin1.sample_radius(0.42).radius", f);
    same("skin1.sample_radius_pdf(0.42).pdf", q);
    bssrdf_material_pdf_radius(skin, f, &g);
    check(fabsf(q - g) <= 1e-4f * g, "sample_radius_pdf's pdf = pdf_radius at its radius (resampled)");
    expect_status(bssrdf_material_sample_radius_pdf(skin, 0.5f, &ch, &f, NULL), BSSRDF_NULL_POINTER, "NULL pdf out");
    bssrdf_material_pdf_radius(skin, 0.5f, &f); same("skin1.pdf_radius(0.5)", f);
    bssrdf_material_directional(skin, 0.7f, &f); same("skin1.directional(0.7)", f);
    /* Per-channel forms agree with the RGB ones; pdf_area = pdf / (2πr). */
    BssrdfVec3 pdf, area;
    bssrdf_material_pdf(skin, 0.8f, &pdf);
    bssrdf_material_pdf_area(skin, 0.8f, &area);
    bssrdf_material_pdf_channel(skin, 1, 0.8f, &f);
    bssrdf_material_profile_channel(skin, 1, 0.8f, &g);
    check(f == pdf.y, "pdf_channel = pdf.y");
    check(fabsf(area.y - pdf.y / (2.0f * 3.14159265f * 0.8f)) < 1e-5f * area.y, "pdf_area = pdf/(2πr)");
    check(fabsf(g - mi.rho_eff.y * area.y) < 1e-5f * g, "profile = ρ_eff · pdf_area");
    /* RGB step and its slice form. */
    BssrdfRgbStep step, steps[3];
    expect_status(bssrdf_material_rgb_step(skin, 0.42f, &step), BSSRDF_OK, "rgb_step");
    same("skin1.sample_radius(0.42).radius", step.radius);
    check(step.channel == ch, "rgb_step channel");
    check(fabsf(step.pdf_radius - (step.pdf.x + step.pdf.y + step.pdf.z) / 3.0f) < 1e-6f * step.pdf_radius,
          "rgb_step pdf_radius is the mean pdf");
    float su[3] = {0.1f, 0.42f, 0.9f}, pr[3];
    expect_status(bssrdf_material_rgb_step_many(skin, su, steps, 3), BSSRDF_OK, "rgb_step_many");
    check(steps[1].radius == step.radius && steps[1].channel == step.channel, "rgb_step_many = rgb_step");
    float radii[3] = {steps[0].radius, steps[1].radius, steps[2].radius};
    expect_status(bssrdf_material_pdf_radius_many(skin, radii, pr, 3), BSSRDF_OK, "pdf_radius_many");
    check(pr[2] == steps[2].pdf_radius, "pdf_radius_many = rgb_step's pdf_radius");

    /* Probes. */
    BssrdfFrame frame;
    BssrdfVec3 z = {0, 0, 1}, origin = {0, 0, 0};
    expect_status(bssrdf_frame_from_normal(z, &frame), BSSRDF_OK, "frame");
    BssrdfProbe probe;
    expect_status(bssrdf_material_sample_probe(skin, &frame, origin, 0.3f, 0.6f, 0.1f, &probe), BSSRDF_OK, "probe");
    same3("skin1.probe.origin", probe.origin);
    same3("skin1.probe.direction", probe.direction);
    same("skin1.probe.length", probe.length);
    same("skin1.probe.radius", probe.radius);
    BssrdfVec3 hit = {probe.origin.x + 0.5f * probe.length * probe.direction.x,
                      probe.origin.y + 0.5f * probe.length * probe.direction.y,
                      probe.origin.z + 0.5f * probe.length * probe.direction.z};
    expect_status(bssrdf_material_probe_pdf(skin, &frame, hit, z, &f), BSSRDF_OK, "probe_pdf");
    same("skin1.probe_pdf", f);
    expect_status(bssrdf_material_disk_pdf(skin, 0.5f, &v3), BSSRDF_OK, "disk_pdf");
    check(v3.x > 0 && v3.y > 0 && v3.z > 0, "disk_pdf positive inside r_max");

    /* Kernel taps: against Rust, and every channel's weights sum to 1. */
    BssrdfKernelTap taps[24];
    expect_status(bssrdf_material_kernel_taps(skin, taps, 24), BSSRDF_OK, "kernel taps");
    const int idx[4] = {0, 1, 2, 23};
    for (int i = 0; i < 4; i++) {
        snprintf(k, sizeof k, "skin1.taps[%d].radius", idx[i]); same(k, taps[idx[i]].radius);
        snprintf(k, sizeof k, "skin1.taps[%d].weight", idx[i]); same3(k, taps[idx[i]].weight);
    }
    double sum[3] = {0, 0, 0};
    for (int i = 0; i < 24; i++) { sum[0] += taps[i].weight.x; sum[1] += taps[i].weight.y; sum[2] += taps[i].weight.z; }
    check(fabs(sum[0] - 1) < 1e-4 && fabs(sum[1] - 1) < 1e-4 && fabs(sum[2] - 1) < 1e-4, "tap weights sum to 1");

    /* Other constructors: an artist's colour comes back as ρ_eff; the others build. */
    BssrdfMaterial *paint = NULL, *m2 = NULL, *m3 = NULL, *m4 = NULL;
    BssrdfVec3 colour = {0.8f, 0.5f, 0.3f}, one = {1, 1, 1}, sa3 = {0.01f, 0.02f, 0.03f}, ss3 = {1, 1.5f, 2};
    expect_status(bssrdf_material_from_color(t, colour, one, 1.3f, &paint), BSSRDF_OK, "from_color");
    bssrdf_material_info(paint, &mi);
    same3("paint.albedo", mi.albedo);
    same3("paint.rho_eff", mi.rho_eff);
    check(fabsf(mi.rho_eff.x - 0.8f) < 1e-3f && fabsf(mi.rho_eff.z - 0.3f) < 1e-3f, "colour round trip");
    expect_status(bssrdf_material_from_albedo(t, mi.albedo, one, 1.3f, &m2), BSSRDF_OK, "from_albedo");
    expect_status(bssrdf_material_from_reduced(t, sa3, ss3, 1.3f, &m3), BSSRDF_OK, "from_reduced");
    expect_status(bssrdf_material_from_coefficients(t, sa3, ss3, 0.0f, 1.3f, &m4), BSSRDF_OK, "from_coefficients");
    BssrdfMaterialInfo i3, i4;
    bssrdf_material_info(m3, &i3);
    bssrdf_material_info(m4, &i4);
    check(i3.albedo.y == i4.albedo.y && i3.sigma_t_prime.y == i4.sigma_t_prime.y, "from_coefficients(g=0) = from_reduced");
    check(fabsf(i3.sigma_t_prime.y - 1.52f) < 1e-6f, "σ't = σa + σ's");
    /* Length scale: lengths × s. */
    BssrdfMaterialInfo before, after;
    bssrdf_material_info(skin, &before);
    expect_status(bssrdf_material_set_length_scale(skin, 0.001f), BSSRDF_OK, "length scale");
    bssrdf_material_info(skin, &after);
    check(fabsf(after.r_max.x - before.r_max.x * 0.001f) < 1e-6f * before.r_max.x, "r_max scales with length");
    check(fabsf(bssrdf_fresnel_reflectance(0.5f, 1.3f) - (float)ref("fresnel.reflectance(0.5,1.3)")) < 1e-7f, "fresnel.reflectance");
    same("fresnel.first_moment(1.3)", bssrdf_fresnel_first_moment(1.3f));
    check(fabsf(bssrdf_fresnel_transmittance(0.5f, 1.3f) + bssrdf_fresnel_reflectance(0.5f, 1.3f) - 1.0f) < 1e-6f, "T + R = 1");

    /* --- every error path --- */
    /* Bad table bytes. */
    expect_status(bssrdf_table_validate(NULL, len), BSSRDF_NULL_POINTER, "NULL bytes (validate)");
    expect_status(bssrdf_table_load(NULL, len, &t2), BSSRDF_NULL_POINTER, "NULL bytes (load)");
    expect_status(bssrdf_table_load(bytes, len, NULL), BSSRDF_NULL_POINTER, "NULL out (load)");
    expect_status(bssrdf_table_validate(bytes, (size_t)PTRDIFF_MAX + 1), BSSRDF_BAD_LENGTH, "length beyond isize::MAX");
    damaged(bytes, len, 0, NULL, BSSRDF_TOO_SHORT, "empty buffer");
    damaged(bytes, len, 10, NULL, BSSRDF_TOO_SHORT, "10-byte buffer");
    damaged(bytes, len, 95, NULL, BSSRDF_TOO_SHORT, "buffer one byte short of a header");
    damaged(bytes, len, len - 1, NULL, BSSRDF_LENGTH_MISMATCH, "truncated by one byte");
    damaged(bytes, len, len + 1, NULL, BSSRDF_LENGTH_MISMATCH, "one byte of padding");
    damaged(bytes, len, len, bad_magic, BSSRDF_BAD_MAGIC, "bad magic");
    damaged(bytes, len, len, bad_version, BSSRDF_UNSUPPORTED_VERSION, "version 65535");
    damaged(bytes, len, len, bad_header_len, BSSRDF_BAD_HEADER_FIELD, "header length 95");
    damaged(bytes, len, len, bad_offset, BSSRDF_BAD_OFFSET, "ROWS offset moved");
    damaged(bytes, len, len, flip_last, BSSRDF_CHECKSUM_MISMATCH, "a flipped payload byte");
    damaged(bytes, len, len, nan_row, BSSRDF_BAD_VALUE, "NaN in ROWS (resealed)");
    damaged(bytes, len, len, rising_inverse, BSSRDF_NOT_MONOTONE, "rising INVERSE_ALBEDO (resealed)");

    /* NULL and misaligned handles and out-pointers. */
    float out = 0;
    float *misaligned = (float *)(void *)((uintptr_t)&sa[1] + 1);
    expect_status(bssrdf_table_profile(NULL, 0.5f, 1.0f, &out), BSSRDF_NULL_POINTER, "NULL table");
    expect_status(bssrdf_table_profile(t, 0.5f, 1.0f, NULL), BSSRDF_NULL_POINTER, "NULL out");
    expect_status(bssrdf_table_profile(t, 0.5f, 1.0f, misaligned), BSSRDF_MISALIGNED, "misaligned out");
    expect_status(bssrdf_table_rho_eff((const BssrdfTable *)(void *)((uintptr_t)t + 1), 0.5f, &out),
                  BSSRDF_MISALIGNED, "misaligned table handle");
    expect_status(bssrdf_table_info(NULL, &info), BSSRDF_NULL_POINTER, "NULL table (info)");
    expect_status(bssrdf_table_info(t, NULL), BSSRDF_NULL_POINTER, "NULL out (info)");
    expect_status(bssrdf_material_from_preset(NULL, "skin1", &m2), BSSRDF_NULL_POINTER, "NULL table (material)");
    expect_status(bssrdf_material_from_preset(t, NULL, &m2), BSSRDF_NULL_POINTER, "NULL preset name");
    expect_status(bssrdf_material_from_preset(t, "skin1", NULL), BSSRDF_NULL_POINTER, "NULL out (material)");
    expect_status(bssrdf_material_from_color(t, colour, one, 1.3f, NULL), BSSRDF_NULL_POINTER, "NULL out (from_color)");
    expect_status(bssrdf_material_from_preset(t, "unobtainium", &m2), BSSRDF_UNKNOWN_PRESET, "unknown preset");
    expect_status(bssrdf_material_from_preset(t, "sk\xffin", &m2), BSSRDF_INVALID_UTF8, "non-UTF-8 preset name");
    expect_status(bssrdf_material_profile(NULL, 1.0f, &v3), BSSRDF_NULL_POINTER, "NULL material");
    expect_status(bssrdf_material_profile(skin, 1.0f, NULL), BSSRDF_NULL_POINTER, "NULL out (material)");
    expect_status(bssrdf_material_sample_radius(skin, 0.5f, NULL, &f), BSSRDF_NULL_POINTER, "NULL channel out");
    expect_status(bssrdf_material_sample_radius(skin, 0.5f, &ch, misaligned), BSSRDF_MISALIGNED, "misaligned radius out");
    expect_status(bssrdf_material_sample_probe(skin, NULL, origin, 0, 0, 0, &probe), BSSRDF_NULL_POINTER, "NULL frame");
    expect_status(bssrdf_material_probe_pdf(skin, &frame, hit, z, NULL), BSSRDF_NULL_POINTER, "NULL out (probe_pdf)");
    expect_status(bssrdf_frame_from_normal(z, NULL), BSSRDF_NULL_POINTER, "NULL out (frame)");
    expect_status(bssrdf_material_set_length_scale(NULL, 2.0f), BSSRDF_NULL_POINTER, "NULL material (length scale)");
    expect_status(bssrdf_material_info(NULL, &mi), BSSRDF_NULL_POINTER, "NULL material (info)");
    /* Slices: NULL with a count, misaligned, impossible counts; count 0 with NULL is fine. */
    expect_status(bssrdf_table_sample_into(t, NULL, sx, so, 3), BSSRDF_NULL_POINTER, "NULL albedo slice");
    expect_status(bssrdf_table_sample_into(t, sa, sx, NULL, 3), BSSRDF_NULL_POINTER, "NULL out slice");
    expect_status(bssrdf_table_pdf_into(t, sa, misaligned, so, 3), BSSRDF_MISALIGNED, "misaligned slice");
    expect_status(bssrdf_table_sample_many(t, 0.9f, sx, so, SIZE_MAX / 2), BSSRDF_BAD_LENGTH, "slice count beyond isize::MAX");
    expect_status(bssrdf_table_sample_into(t, NULL, NULL, NULL, 0), BSSRDF_OK, "count 0 with NULL slices");
    expect_status(bssrdf_material_rgb_step_many(skin, NULL, NULL, 0), BSSRDF_OK, "count 0 rgb_step_many");
    expect_status(bssrdf_material_rgb_step_many(skin, su, NULL, 3), BSSRDF_NULL_POINTER, "NULL rgb_step_many out");
    expect_status(bssrdf_material_pdf_radius_many(skin, NULL, pr, 3), BSSRDF_NULL_POINTER, "NULL pdf_radius_many input");
    expect_status(bssrdf_material_kernel_taps(skin, NULL, 24), BSSRDF_NULL_POINTER, "NULL taps");
    expect_status(bssrdf_material_kernel_taps(skin, taps, BSSRDF_MAX_KERNEL_TAPS + 1), BSSRDF_BAD_LENGTH, "too many taps");
    expect_status(bssrdf_material_kernel_taps(skin, taps, 0), BSSRDF_OK, "zero taps");

    /* Messages: the last failure's details, truncated like snprintf. */
    bssrdf_material_kernel_taps(skin, NULL, 24);
    char msg[256], tiny[8];
    size_t full = bssrdf_last_error_message(msg, sizeof msg);
    check(full == strlen(msg) && strstr(msg, "taps") != NULL, "message names the argument");
    check(bssrdf_last_error_message(NULL, 0) == full, "length query with NULL buffer");
    check(bssrdf_last_error_message(tiny, sizeof tiny) == full && strlen(tiny) == sizeof tiny - 1
          && strncmp(tiny, msg, sizeof tiny - 1) == 0, "truncated message");
    bssrdf_table_validate(bytes, len - 1);
    bssrdf_last_error_message(msg, sizeof msg);
    check(strstr(msg, "length") != NULL, "format error message");
    /* Every code has a name and a message; unknown codes say so. */
    for (BssrdfStatus s = BSSRDF_OK; s <= BSSRDF_INTERNAL_ERROR; s++) {
        check(strncmp(bssrdf_status_name(s), "BSSRDF_", 7) == 0 && strcmp(bssrdf_status_name(s), "BSSRDF_UNKNOWN_STATUS") != 0,
              "status name");
        check(strlen(bssrdf_status_message(s)) > 0 && strcmp(bssrdf_status_message(s), "unknown status") != 0, "status message");
    }
    check(strcmp(bssrdf_status_name(BSSRDF_TOO_SHORT), "BSSRDF_TOO_SHORT") == 0, "BSSRDF_TOO_SHORT name");
    check(strcmp(bssrdf_status_name(-1), "BSSRDF_UNKNOWN_STATUS") == 0, "unknown status name");
    check(strcmp(bssrdf_status_message(1000), "unknown status") == 0, "unknown status message");

    /* Materials outlive their table handle (they borrow the bytes). */
    bssrdf_table_free(t);
    check(bssrdf_material_pdf_radius(paint, 0.5f, &f) == BSSRDF_OK && f > 0, "material after table_free");
    bssrdf_material_free(skin);
    bssrdf_material_free(paint);
    bssrdf_material_free(m2);
    bssrdf_material_free(m3);
    bssrdf_material_free(m4);
    bssrdf_material_free(NULL);
    bssrdf_table_free(NULL);
    free(bytes);

    printf("c-abi: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
