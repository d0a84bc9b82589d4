#!/usr/bin/env python3
"""Checks a table's EXR twin with the OpenEXR reference tools, independently of the Rust exr crate.

    tables/check_exr.py [--queries BIN] [--bake BIN] TABLE.bssrdf TABLE.exr [TABLE.bssrdf TABLE.exr ...]

For each pair:
  1. `exrheader` (Debian package openexr) lists the four parts, their channels with their pixel
     types, and the table's identity attributes (format version, model, eta).
  2. The OpenEXR Python bindings (`pip install OpenEXR`, 3.x: `OpenEXR.File`) read every part:
     - the physical channels R, pdf, cdf (part `radius`) and radius_of_u (part `u`), and the
       per-row attributes rho_eff, r_max, r_end, equal bit for bit what the Rust runtime answers
       at the stated axes (albedo rows from the `absorption` attribute, columns from `radius` /
       `u`), printed as f32 bit patterns by the example `table_queries` (--queries);
     - on the rows whose f32 alpha' carries the same absorption (where `bssrdf-bake query
       --albedo` asks exactly the same question), the same values equal what `bssrdf-bake query
       --stdin` prints (--bake);
     - the encoded parts equal the .bssrdf file's PROFILE, FORWARD, INVERSE, ROWS and
       INVERSE_ALBEDO sections, decoded here from the file bytes (runtime/FORMAT.md);
     - the format version attribute equals the table file's version field;
     - physics that ties the channels to their names: R = rho_eff * pdf / (2 pi r) (f32
       rounding), cdf in [0, 1], non-decreasing to 1e-5, and within 2e-3 of the trapezoid integral of pdf
       on the radius axis, radius_of_u non-decreasing (to 2^-10 relative, one f16 unit of the stored Y at the clamp).
The physics tolerances (cdf steps back <= 1e-5, |cdf - integral| <= 2e-3) are measured on the
default tables (tables/*.exr, what CI checks); a coarse, noisy table can exceed them where its
Catmull-Rom interpolation overshoots (a 2^16-photon Monte Carlo table on 24 radial nodes: the
runtime's cdf steps back by 2.8e-3). Exits 1 on the first failure, naming it.
"""

import argparse
import json
import math
import re
import struct
import subprocess
import sys

import numpy as np
import OpenEXR


def fail(msg):
    print(f"FAIL {msg}", file=sys.stderr)
    sys.exit(1)


def bits(a):
    return np.asarray(a, dtype=np.float32).view(np.uint32)


def same_bits(what, got, want):
    got, want = np.asarray(got, dtype=np.float32), np.asarray(want, dtype=np.float32)
    if got.shape != want.shape:
        fail(f"{what}: shape {got.shape}, want {want.shape}")
    diff = np.nonzero(bits(got).ravel() != bits(want).ravel())[0]
    if diff.size:
        i = diff[0]
        fail(f"{what}: {diff.size} values differ, first at flat index {i}: "
             f"EXR {got.ravel()[i]!r}, runtime {want.ravel()[i]!r}")


def check_exrheader(exr, n_albedo, version, model):
    out = subprocess.run(["exrheader", exr], check=True, capture_output=True, text=True).stdout
    parts = re.split(r"\n part \d+:\n", out)[1:]
    names = [re.search(r'^name \(type string\): "(.*)"$', p, re.M).group(1) for p in parts]
    if names != ["radius", "u", "encoded_radial", "encoded_inverse"]:
        fail(f"{exr}: exrheader parts {names}")
    want_channels = {
        "radius": ["R", "cdf", "pdf"],
        "u": ["radius_of_u"],
        "encoded_radial": ["forward", "profile"],
        "encoded_inverse": ["inverse"],
    }
    for name, p in zip(names, parts):
        chans = re.findall(r"^    (\w+), (\d+)-bit floating-point", p, re.M)
        if [c for c, _ in chans] != want_channels[name]:
            fail(f"{exr}: exrheader part {name} channels {chans}")
        if name in ("radius", "u") and any(b != "32" for _, b in chans):
            fail(f"{exr}: part {name} is not f32: {chans}")
        for line in (f"bssrdf_format_version (type int): {version}",
                     f'bssrdf_model (type string): "{model}"',
                     "albedo (type floatvector)", "absorption (type floatvector)",
                     "bssrdf_eta (type float)", "bssrdf_units (type string)",
                     "comments (type string)"):
            if line not in p:
                fail(f"{exr}: exrheader part {name} lacks `{line}`")
        window = re.search(r"^dataWindow \(type box2i\): \(0 0\) - \((\d+) (\d+)\)$", p, re.M)
        if int(window.group(2)) + 1 != n_albedo:
            fail(f"{exr}: part {name} has {int(window.group(2)) + 1} rows, table {n_albedo}")
    extra = {"radius": ["radius", "rho_eff", "r_max", "r_end"], "u": ["u"],
             "encoded_radial": ["rows", "inverse_albedo", "header_values"],
             "encoded_inverse": ["rows", "inverse_albedo", "header_values"]}
    for name, p in zip(names, parts):
        for a in extra[name]:
            if f"\n{a} (type floatvector)" not in "\n" + p:
                fail(f"{exr}: exrheader part {name} lacks floatvector {a}")


def table_sections(path):
    """The sections of a .bssrdf file, decoded from its bytes (runtime/FORMAT.md, v4)."""
    b = open(path, "rb").read()
    if b[:8] != b"BSSRDFtb":
        fail(f"{path}: not a table")
    version, = struct.unpack_from("<H", b, 8)
    model, variant, precision, origin_order = b[12], b[13], b[14], b[15]
    eta, g = struct.unpack_from("<ff", b, 16)
    na, nr, nu, nrho = struct.unpack_from("<4H", b, 24)
    rows_at, inv_alb_at, prof_at, fwd_at, inv_at, length = struct.unpack_from("<6I", b, 52)
    grid_t = {1: "<f2", 2: "<f4"}[precision]
    grid = lambda at, n, w: np.frombuffer(b, grid_t, n * w, at).astype(np.float32).reshape(n, w)
    return {
        "version": version, "model": model, "variant": variant, "precision": precision,
        "origin_order": origin_order, "eta": eta, "g": g, "na": na, "nr": nr, "nu": nu, "nrho": nrho,
        "rows": np.frombuffer(b, "<f4", na * 5, rows_at),
        "inverse_albedo": np.frombuffer(b, "<f4", nrho, inv_alb_at),
        "profile": grid(prof_at, na, nr), "forward": grid(fwd_at, na, nr),
        "inverse": grid(inv_at, na, nu),
    }


MODEL_NAMES = {1: "dipole", 2: "better-dipole", 3: "pbd", 4: "burley", 5: "mc"}


def runtime_answers(queries, table, absorption, radius, u):
    line = lambda v: " ".join(str(int(x)) for x in bits(v))
    stdin = "\n".join([line(absorption), line(radius), line(u)]) + "\n"
    out = subprocess.run([queries, table], input=stdin, check=True, capture_output=True,
                         text=True).stdout
    ans = {}
    for l in out.splitlines():
        name, *vals = l.split()
        ans[name] = np.array([int(v) for v in vals], dtype=np.uint32).view(np.float32)
    return ans


def cli_answers(bake, table, albedo, radius, u):
    """`bssrdf-bake query --stdin` at f32 albedos (as the CLI takes them) on the nodes."""
    qs = []
    for a in albedo:
        a = float(np.float32(a))
        qs += [{"albedo": a, "radius": float(r)} for r in radius]
        qs += [{"albedo": a, "u": float(x)} for x in u]
    stdin = "\n".join(json.dumps(q) for q in qs) + "\n"
    out = subprocess.run([bake, "query", table, "--stdin"], input=stdin, capture_output=True,
                         text=True)
    res = [json.loads(l) for l in out.stdout.splitlines()]
    if len(res) != len(qs):
        fail(f"bssrdf-bake query: {len(res)} answers to {len(qs)} queries: {out.stderr}")
    nr, nu = len(radius), len(u)
    f = lambda key, sl: np.array([np.float32(r.get(key) if r.get(key) is not None else np.inf)
                                  for r in sl], dtype=np.float32)
    R, pdf, cdf, sample, rho, rmax = [], [], [], [], [], []
    for y in range(len(albedo)):
        block = res[y * (nr + nu):(y + 1) * (nr + nu)]
        R.append(f("profile", block[:nr]))
        pdf.append(f("pdf", block[:nr]))
        cdf.append(f("cdf", block[:nr]))
        sample.append(f("sample", block[nr:]))
        rho.append(np.float32(block[0]["rho_eff"]))
        rmax.append(np.float32(block[0]["r_max"]))
    return {"R": np.array(R), "pdf": np.array(pdf), "cdf": np.array(cdf),
            "radius_of_u": np.array(sample), "rho_eff": np.array(rho), "r_max": np.array(rmax)}


def check(table, exr, queries, bake):
    sec = table_sections(table)
    na = sec["na"]
    model = MODEL_NAMES[sec["model"]]
    check_exrheader(exr, na, sec["version"], model)
    f = OpenEXR.File(exr, separate_channels=True)
    parts = {p.name(): p for p in f.parts}
    if list(parts) != ["radius", "u", "encoded_radial", "encoded_inverse"]:
        fail(f"{exr}: parts {list(parts)}")
    for name, p in parts.items():
        h = p.header
        if h["bssrdf_format_version"] != sec["version"]:
            fail(f"{exr}: part {name}: format version {h['bssrdf_format_version']}, "
                 f"table {sec['version']}")
        if h["bssrdf_model"] != model or np.float32(h["bssrdf_eta"]) != np.float32(sec["eta"]):
            fail(f"{exr}: part {name}: model/eta {h['bssrdf_model']} {h['bssrdf_eta']}")
    rad, up = parts["radius"], parts["u"]
    absorption = np.array(rad.header["absorption"], dtype=np.float32)
    albedo = np.array(rad.header["albedo"], dtype=np.float32)
    radius = np.array(rad.header["radius"], dtype=np.float32)
    u = np.array(up.header["u"], dtype=np.float32)
    same_bits("u part's absorption", up.header["absorption"], absorption)
    if len(absorption) != na or absorption[0] != 0 or absorption[-1] != 1:
        fail(f"{exr}: absorption axis {absorption}")
    same_bits("albedo = 1 - absorption", albedo, np.float32(1) - absorption)
    ch = lambda p, c: p.channels[c].pixels
    for p, c in ((rad, "R"), (rad, "pdf"), (rad, "cdf"), (up, "radius_of_u")):
        if ch(p, c).dtype != np.float32:
            fail(f"{exr}: {c} is {ch(p, c).dtype}, want float32")
    exr_vals = {"R": ch(rad, "R"), "pdf": ch(rad, "pdf"), "cdf": ch(rad, "cdf"),
                "radius_of_u": ch(up, "radius_of_u")}
    for k in ("rho_eff", "r_max", "r_end"):
        exr_vals[k] = np.array(rad.header[k], dtype=np.float32)

    # 1. The runtime's answers at the stated nodes, bit for bit.
    ans = runtime_answers(queries, table, absorption, radius, u)
    for k, v in exr_vals.items():
        want = ans[k].reshape(v.shape)
        same_bits(f"{exr}: {k} against the runtime", v, want)
    n_values = sum(v.size for v in exr_vals.values())

    # 2. The user-facing CLI, on the rows where an f32 alpha' asks the same question.
    exact_rows = [y for y in range(na)
                  if np.float32(1) - albedo[y] == absorption[y]]
    if bake and exact_rows:
        cli = cli_answers(bake, table, albedo[exact_rows], radius, u)
        for k in ("R", "pdf", "cdf", "radius_of_u", "rho_eff", "r_max"):
            same_bits(f"{exr}: {k} against bssrdf-bake query (rows {exact_rows})",
                      exr_vals[k][exact_rows], cli[k])

    # 3. The encoded parts against the table file's bytes.
    enc_r, enc_i = parts["encoded_radial"], parts["encoded_inverse"]
    want_type = np.float16 if sec["precision"] == 1 else np.float32
    for p, c, key in ((enc_r, "profile", "profile"), (enc_r, "forward", "forward"),
                      (enc_i, "inverse", "inverse")):
        px = ch(p, c)
        if px.dtype != want_type:
            fail(f"{exr}: encoded {c} is {px.dtype}, table precision {want_type}")
        same_bits(f"{exr}: encoded {c} against the table bytes", px.astype(np.float32), sec[key])
    for p in (enc_r, enc_i):
        same_bits(f"{exr}: {p.name()} rows", p.header["rows"], sec["rows"])
        same_bits(f"{exr}: {p.name()} inverse_albedo", p.header["inverse_albedo"],
                  sec["inverse_albedo"])
        fields = dict(zip(p.header["header_fields"], p.header["header_values"]))
        for k, key in (("n_albedo", "na"), ("n_radius", "nr"), ("n_u", "nu"), ("n_rho", "nrho")):
            if fields[k] != sec[key]:
                fail(f"{exr}: header_values {k} = {fields[k]}, table {sec[key]}")

    # 4. Physics tying the channels to their names.
    R, pdf, cdf = (exr_vals[k].astype(np.float64) for k in ("R", "pdf", "cdf"))
    rho = exr_vals["rho_eff"].astype(np.float64)[:, None]
    r = radius.astype(np.float64)[None, :]
    want_R = rho * pdf / (2 * math.pi * r)
    rel = np.abs(R - want_R) / np.maximum(np.abs(want_R), 1e-30)
    if np.nanmax(np.where(want_R > 1e-30, rel, 0)) > 1e-5:
        fail(f"{exr}: R != rho_eff pdf / (2 pi r): worst relative {np.nanmax(rel):.2e}")
    # Catmull-Rom between monotone nodes may overshoot: the Monte Carlo table's noisy tail
    # steps back by up to 1.8e-6 between nodes; allow 1e-5.
    step_back = float(max(0.0, -np.diff(cdf, axis=1).min()))
    if (cdf < 0).any() or (cdf > 1).any() or step_back > 1e-5:
        fail(f"{exr}: cdf not a non-decreasing function in [0, 1] (steps back {step_back:.1e})")
    # Non-decreasing up to rounding: where the inverse CDF reaches the clamp at r_end
    # (alpha' ~ 1) the stored Y/nu^2 may step back by one f16 unit (FORMAT.md allows 2^-9 in
    # Y), i.e. 2^-10 relative in r; measured: 1.6e-4 (PBD), an f32 ulp (dipole).
    ru = exr_vals["radius_of_u"].astype(np.float64)
    ru_back = float(max(0.0, (-np.diff(ru, axis=1) / np.maximum(ru[:, 1:], 1e-30)).max()))
    if ru_back > 2.0 ** -10:
        fail(f"{exr}: radius_of_u decreasing by {ru_back:.1e} relative")
    r_end = exr_vals["r_end"].astype(np.float64)
    worst = 0.0
    for y in range(na):
        inside = radius < r_end[y]
        x, p_ = radius[inside].astype(np.float64), pdf[y, inside]
        # Below the first column the density goes like r (origin order 1: the dipoles) or
        # is flat (order 0: 1/r profiles), so the mass there is pdf(x0) x0 / 2 or pdf(x0) x0.
        first = p_[0] * x[0] * (0.5 if sec["origin_order"] == 1 else 1.0)
        integral = first + np.concatenate(
            [[0.0], np.cumsum(0.5 * (p_[1:] + p_[:-1]) * np.diff(x))])
        worst = max(worst, float(np.max(np.abs(integral - cdf[y, inside]))))
    if worst > 2e-3:
        fail(f"{exr}: cdf differs from the integral of pdf by {worst:.2e}")
    print(f"ok   {exr}: {n_values} values = runtime bit for bit; "
          f"{len(exact_rows)} rows also = bssrdf-bake query; encoded parts = table bytes; "
          f"|cdf - integral of pdf| <= {worst:.1e}; cdf steps back <= {step_back:.1e}, "
          f"radius_of_u <= {ru_back:.1e} relative")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--queries", default="target/release/examples/table_queries")
    ap.add_argument("--bake", default="target/release/bssrdf-bake")
    ap.add_argument("files", nargs="+")
    a = ap.parse_args()
    if len(a.files) % 2:
        fail("give TABLE.bssrdf TABLE.exr pairs")
    print(f"OpenEXR Python bindings {OpenEXR.__version__}, numpy {np.__version__}")
    for table, exr in zip(a.files[::2], a.files[1::2]):
        check(table, exr, a.queries, a.bake)


if __name__ == "__main__":
    main()
