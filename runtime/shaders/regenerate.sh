#!/usr/bin/env bash
# Regenerates the naga translations of bssrdf.wgsl (HLSL SM 6.0, GLSL 450, MSL 2.0, SPIR-V 1.0,
# and naga's WGSL rewrite) into generated/ — or into the directory given as $1, which is how CI
# checks that the committed files reproduce byte for byte.
set -euo pipefail
cd "$(dirname "$0")/../.."
out=${1:-runtime/shaders/generated}
mkdir -p "$out"
cargo run -q --release -p bssrdf-gpu-tests --bin bssrdf-shader -- --out-dir "$out"
