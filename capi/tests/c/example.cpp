// The C ABI from C++17: a thin RAII wrapper (errors become exceptions carrying the status and
// the library's message), a material from a preset, a path tracer's radial step, probe rays and
// screen-space kernel taps; then a few values checked against the Rust runtime's own output
// (reference.rs) and the error paths seen through the wrapper.
// Usage: example TABLE.bssrdf REFERENCE.txt
#include "bssrdf.h"
#include "common.h"

#include <array>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace bssrdf {

struct Error : std::runtime_error {
    BssrdfStatus status;
    Error(BssrdfStatus s, const std::string &what) : std::runtime_error(what), status(s) {}
};

// Throws on any status but BSSRDF_OK, with the calling thread's detailed message.
inline void ok(BssrdfStatus s) {
    if (s == BSSRDF_OK) return;
    std::string msg(bssrdf_last_error_message(nullptr, 0) + 1, '\0');
    bssrdf_last_error_message(msg.data(), msg.size());
    msg.pop_back();
    throw Error(s, std::string(bssrdf_status_name(s)) + ": " + msg);
}

class Table {
  public:
    // Borrows `bytes` (no copy): keep them alive while this table or its materials live.
    Table(const void *bytes, size_t len) {
        BssrdfTable *t = nullptr;
        ok(bssrdf_table_load(static_cast<const uint8_t *>(bytes), len, &t));
        handle_.reset(t);
    }
    float rho_eff(float albedo) const { float v; ok(bssrdf_table_rho_eff(get(), albedo, &v)); return v; }
    float sample(float albedo, float u) const { float v; ok(bssrdf_table_sample(get(), albedo, u, &v)); return v; }
    float cdf(float albedo, float r) const { float v; ok(bssrdf_table_cdf(get(), albedo, r, &v)); return v; }
    const BssrdfTable *get() const { return handle_.get(); }

  private:
    struct Free { void operator()(BssrdfTable *t) const { bssrdf_table_free(t); } };
    std::unique_ptr<BssrdfTable, Free> handle_;
};

class Material {
  public:
    Material(const Table &t, const char *preset) {
        BssrdfMaterial *m = nullptr;
        ok(bssrdf_material_from_preset(t.get(), preset, &m));
        handle_.reset(m);
    }
    BssrdfRgbStep rgb_step(float u) const { BssrdfRgbStep s; ok(bssrdf_material_rgb_step(get(), u, &s)); return s; }
    BssrdfProbe probe(const BssrdfFrame &f, BssrdfVec3 p, float u0, float u1, float u2) const {
        BssrdfProbe pr; ok(bssrdf_material_sample_probe(get(), &f, p, u0, u1, u2, &pr)); return pr;
    }
    std::vector<BssrdfKernelTap> kernel(size_t n) const {
        std::vector<BssrdfKernelTap> taps(n);
        ok(bssrdf_material_kernel_taps(get(), taps.data(), taps.size()));
        return taps;
    }
    BssrdfMaterialInfo info() const { BssrdfMaterialInfo i; ok(bssrdf_material_info(get(), &i)); return i; }
    const BssrdfMaterial *get() const { return handle_.get(); }

  private:
    struct Free { void operator()(BssrdfMaterial *m) const { bssrdf_material_free(m); } };
    std::unique_ptr<BssrdfMaterial, Free> handle_;
};

}  // namespace bssrdf

static int passed = 0, failed = 0;
static void check(bool ok, const std::string &what) {
    if (ok) { passed++; } else { failed++; std::printf("FAIL %s\n", what.c_str()); }
}
static void same(const char *key, double got) {
    double want = ref(key);
    check(std::fabs(got - want) <= 4e-7 * std::fabs(want) + 1e-30, std::string(key) + " = " + std::to_string(got));
}
template <class F> static void throws(BssrdfStatus want, const char *what, F f) {
    try { f(); check(false, std::string(what) + " did not throw"); }
    catch (const bssrdf::Error &e) { check(e.status == want, std::string(what) + ": " + e.what()); }
}

int main(int argc, char **argv) {
    if (argc != 3) { std::fprintf(stderr, "usage: %s TABLE.bssrdf REFERENCE.txt\n", argv[0]); return 2; }
    size_t len;
    std::unique_ptr<unsigned char, decltype(&std::free)> bytes(read_file(argv[1], &len), &std::free);
    load_refs(argv[2]);

    bssrdf::Table table(bytes.get(), len);
    same("table.rho_eff(0.99)", table.rho_eff(0.99f));
    same("table.sample(0.9,0.5)", table.sample(0.9f, 0.5f));

    bssrdf::Material skin(table, "skin1");
    BssrdfRgbStep s = skin.rgb_step(0.42f);  // radial estimator: weight = profile·2πr / pdf_radius
    same("skin1.sample_radius(0.42).radius", s.radius);
    same("skin1.sample_radius(0.42).channel", s.channel);
    BssrdfFrame frame;
    bssrdf::ok(bssrdf_frame_from_normal(BssrdfVec3{0, 0, 1}, &frame));
    BssrdfProbe probe = skin.probe(frame, BssrdfVec3{0, 0, 0}, 0.3f, 0.6f, 0.1f);
    same("skin1.probe.length", probe.length);
    auto taps = skin.kernel(24);
    same("skin1.taps[23].radius", taps[23].radius);
    std::array<double, 3> sum{};
    for (const auto &t : taps) { sum[0] += t.weight.x; sum[1] += t.weight.y; sum[2] += t.weight.z; }
    check(std::fabs(sum[0] - 1) < 1e-4 && std::fabs(sum[1] - 1) < 1e-4 && std::fabs(sum[2] - 1) < 1e-4, "weights sum to 1");
    BssrdfMaterialInfo info = skin.info();
    same("skin1.rho_eff.x", info.rho_eff.x);
    std::printf("skin1: rho_eff %.4f %.4f %.4f, r_max %.2f %.2f %.2f mm, probe length %.3f mm\n", info.rho_eff.x,
                info.rho_eff.y, info.rho_eff.z, info.r_max.x, info.r_max.y, info.r_max.z, probe.length);

    // Errors come back as exceptions carrying the status and the library's message.
    throws(BSSRDF_LENGTH_MISMATCH, "truncated table", [&] { bssrdf::Table(bytes.get(), len - 1); });
    throws(BSSRDF_TOO_SHORT, "short buffer", [&] { bssrdf::Table(bytes.get(), 16); });
    throws(BSSRDF_NULL_POINTER, "NULL bytes", [&] { bssrdf::Table(nullptr, len); });
    throws(BSSRDF_UNKNOWN_PRESET, "unknown preset", [&] { bssrdf::Material(table, "unobtainium"); });
    throws(BSSRDF_BAD_LENGTH, "too many taps", [&] { skin.kernel(BSSRDF_MAX_KERNEL_TAPS + 1); });
    std::vector<unsigned char> corrupt(bytes.get(), bytes.get() + len);
    corrupt[len / 2] ^= 1;
    throws(BSSRDF_CHECKSUM_MISMATCH, "corrupted table", [&] { bssrdf::Table(corrupt.data(), corrupt.size()); });
    corrupt[0] = '#';
    throws(BSSRDF_BAD_MAGIC, "bad magic", [&] { bssrdf::Table(corrupt.data(), corrupt.size()); });

    std::printf("c++-example: %d passed, %d failed\n", passed, failed);
    return failed ? 1 : 0;
}
