#!/usr/bin/env bash
# Builds the register-map fuzz target with libFuzzer + ASan + UBSan (Debian clang 14) and
# runs it for a bounded time. Exits non-zero when the fuzzer finds a crash, a leak or an
# oracle violation. Usage: tests/fuzz/run.sh [seconds] [build dir]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${1:-30}"
out="${2:-$root/build-fuzz}"
mkdir -p "$out/corpus"
cxx="${CXX_FUZZ:-clang++}"
"$cxx" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined \
  -I"$root" "$here/register_map_fuzz.cpp" "$root/io/modbus/pdu.cpp" -o "$out/register_map_fuzz"
# Seed corpus: one request of each kind (length byte, then the PDU).
printf '\x05\x03\x00\x00\x00\x11' > "$out/corpus/read_holding"
printf '\x05\x04\x00\x00\x00\x0e' > "$out/corpus/read_input"
printf '\x05\x06\x00\x00\x00\x06\x05\x06\x00\x00\x00\x07\x05\x06\x00\x00\x00\x0f' > "$out/corpus/enable"
printf '\x0a\x10\x00\x02\x00\x02\x04\x07\x27\x0e\x07' > "$out/corpus/write_target"
printf '\x0a\x10\x00\x6e\x00\x02\x04\x00\x00\x00\x01' > "$out/corpus/write_param"
"$out/register_map_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$out/" "$out/corpus"
