#!/usr/bin/env bash
# The C ABI from C and C++: builds libbssrdf.a, prints the Rust runtime's reference values for a
# default table (examples/reference.rs), compiles the C11 test and the C++17 example with the
# system cc / c++ against the static library, and runs both against those values.
# Usage: capi/tests/c/run.sh [TABLE] (default tables/pbd-eta1.3.bssrdf). CI runs it.
set -euo pipefail
cd "$(dirname "$0")/../../.."
table=${1:-tables/pbd-eta1.3.bssrdf}
if ! command -v cc >/dev/null || ! command -v c++ >/dev/null; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "installing gcc g++ (no cc/c++ on this machine)"
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq gcc g++ >/dev/null
  fi
fi
for tool in cc c++; do
  command -v "$tool" >/dev/null || { echo "ERROR: no $tool: the C ABI tests need a C and a C++ compiler"; exit 1; }
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
cargo build --release -q -p bssrdf-capi
cargo run --release -q -p bssrdf-capi --example reference -- "$table" > "$out/reference.txt"
echo "reference: $(wc -l < "$out/reference.txt") values from the Rust runtime for $table"
# What Rust's std needs from the system when linked statically (`--print native-static-libs`).
libs=(target/release/libbssrdf.a -lgcc_s -lutil -lrt -lpthread -lm -ldl -lc)
cc --version | head -1
cc -std=c11 -Wall -Wextra -Werror -pedantic -Icapi/include -Icapi/tests/c \
  capi/tests/c/test.c "${libs[@]}" -o "$out/test"
c++ -std=c++17 -Wall -Wextra -Werror -pedantic -Icapi/include -Icapi/tests/c \
  capi/tests/c/example.cpp "${libs[@]}" -o "$out/example"
"$out/test" "$table" "$out/reference.txt"
"$out/example" "$table" "$out/reference.txt"
# Again under AddressSanitizer (+ leak check) and UndefinedBehaviorSanitizer: the C side of
# every call, error paths included, is free of memory errors, UB and leaked handles.
san=(-g -fsanitize=address,undefined -fno-sanitize-recover=all)
cc -std=c11 "${san[@]}" -Icapi/include capi/tests/c/test.c "${libs[@]}" -o "$out/test-san"
c++ -std=c++17 "${san[@]}" -Icapi/include capi/tests/c/example.cpp "${libs[@]}" -o "$out/example-san"
echo "under ASan + UBSan:"
"$out/test-san" "$table" "$out/reference.txt"
"$out/example-san" "$table" "$out/reference.txt"
