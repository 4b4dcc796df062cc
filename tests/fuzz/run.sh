#!/usr/bin/env bash
# Builds a fuzz target with libFuzzer + ASan + UBSan (Debian clang 14) and runs it for a
# bounded time. Exits non-zero when the fuzzer finds a crash, a leak or an oracle
# violation. Usage: tests/fuzz/run.sh [seconds] [build dir] [register_map | scenario | http_api]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
seconds="${1:-30}"
out="${2:-$root/build-fuzz}"
target="${3:-register_map}"
cxx="${CXX_FUZZ:-clang++}"
flags=(-std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
       -I"$root")
corpus="$out/corpus-$target"
mkdir -p "$corpus"
case "$target" in
  register_map)
    "$cxx" "${flags[@]}" "$here/register_map_fuzz.cpp" "$root/io/modbus/pdu.cpp" \
      -o "$out/register_map_fuzz"
    # Seed corpus: one request of each kind (length byte, then the PDU).
    printf '\x05\x03\x00\x00\x00\x11' > "$corpus/read_holding"
    printf '\x05\x04\x00\x00\x00\x0e' > "$corpus/read_input"
    printf '\x05\x06\x00\x00\x00\x06\x05\x06\x00\x00\x00\x07\x05\x06\x00\x00\x00\x0f' > "$corpus/enable"
    printf '\x0a\x10\x00\x02\x00\x02\x04\x07\x27\x0e\x07' > "$corpus/write_target"
    printf '\x0a\x10\x00\x6e\x00\x02\x04\x00\x00\x00\x01' > "$corpus/write_param"
    # smc.configuration = 5 (holding 1601): its preset rewrites other smc.* rows (the crash
    # a fresh-machine run found in the oracle, 2026-12-23).
    printf '\x05\x06\x06\x41\x00\x05' > "$corpus/smc_preset"
    ;;
  scenario)
    # The scenario loader with what it reads: the sim's key tables, the twin's parameter
    # checks, the unit setup. Objects are kept while no source or header changed (the
    # build is the slow part).
    objdir="$out/scenario-objects"
    # Every key table (sim/*_keys.cpp), so that a new section's file is fuzzed as it lands.
    sources=("$root"/sim/*_keys.cpp "$root"/sim/{scenario,toml_file,unit_setup,prefault,object_docs,plc_object_docs}.cpp
             "$root"/plant/*.cpp "$here/scenario_fuzz.cpp")
    stamp="$(cat "$0" "${sources[@]}" $(find "$root"/sim "$root"/plant "$root"/firmware -name '*.hpp' | sort) | sha1sum)"
    if [[ "$(cat "$objdir/stamp" 2>/dev/null)" != "$stamp" ]]; then
      rm -rf "$objdir" && mkdir -p "$objdir"
      for src in "${sources[@]}"; do
        "$cxx" "${flags[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}" \
          $(pkg-config --cflags tomlplusplus) -c "$src" -o "$objdir/$(basename "${src%.cpp}").o"
      done
      echo "$stamp" > "$objdir/stamp"
    fi
    objects=("$objdir"/*.o)
    "$cxx" "${flags[@]}" "${objects[@]}" $(pkg-config --libs tomlplusplus) -o "$out/scenario_fuzz"
    for f in "$root"/scenarios/*/*.toml; do  # folder in the name: two folders share names
      cp "$f" "$corpus/$(basename "$(dirname "$f")")_$(basename "$f")"
    done
    ;;
  http_api)
    # The operating window's guard and API handlers (http_api_fuzz.cpp) on a ticking
    # unit. cpp-httplib is Debian's shared library (not instrumented); its flags fix the
    # ABI. Objects are kept while no source or header changed.
    objdir="$out/http_api-objects"
    # Every file of io/web/, so that a new handler is fuzzed as it lands; the step figures
    # come from sim/metrics.
    sources=("$root"/io/web/*.cpp "$root"/sim/{metrics,trace}.cpp
             "$root"/io/modbus/{register_mailbox,persistence_worker}.cpp "$here/http_api_fuzz.cpp")
    read -r -a httplib_cflags <<< "$(pkg-config --cflags cpp-httplib)"
    stamp="$(cat "$0" "${sources[@]}" $(find "$root"/io "$root"/firmware "$root"/tests/firmware -name '*.hpp' | sort) | sha1sum)"
    if [[ "$(cat "$objdir/stamp" 2>/dev/null)" != "$stamp" ]]; then
      rm -rf "$objdir" && mkdir -p "$objdir"
      for src in "${sources[@]}"; do
        "$cxx" "${flags[@]/-fsanitize=fuzzer,/-fsanitize=fuzzer-no-link,}" "${httplib_cflags[@]}" \
          -DSERVOPNEU_WEB_DIST_DIR='""' -c "$src" -o "$objdir/$(basename "${src%.cpp}").o"
      done
      echo "$stamp" > "$objdir/stamp"
    fi
    objects=("$objdir"/*.o)
    "$cxx" "${flags[@]}" "${objects[@]}" $(pkg-config --libs cpp-httplib) -lpthread \
      -o "$out/http_api_fuzz"
    # Seed corpus: each route once, in the target's text form (see http_api_fuzz.cpp).
    own=$'Host: 127.0.0.1:8080\nContent-Type: application/json\nOrigin: http://127.0.0.1:8080\n\n'
    printf '%s' "GET /api/state"$'\n'"$own" > "$corpus/state"
    printf '%s' "GET /api/parameters"$'\n'"$own" > "$corpus/parameters"
    printf '%s' "GET /api/record?seconds=1"$'\n'"$own" > "$corpus/record"
    printf '%s' "GET /api/stream?backlog=10"$'\n'"$own" > "$corpus/stream"
    printf '%s\0%s' "POST /api/command"$'\n'"$own"'{"command":"enable"}' \
      "POST /api/command"$'\n'"$own"'{"command":"go_to","position_mm":120,"velocity_mm_s":50}' \
      > "$corpus/go_to"
    printf '%s' "POST /api/parameters"$'\n'"$own"'{"valve_limit":0.5}' > "$corpus/set_parameter"
    printf '%s' "POST /api/latency"$'\n'"$own"'{"page":1,"latency_ms":[1,2],"frames":3}' \
      > "$corpus/latency"
    printf '%s' "GET /api/state"$'\n'$'Host: attacker.example:8080\n\n' > "$corpus/rebinding"
    ;;
  *) echo "run.sh: unknown target '$target' (register_map, scenario, http_api)" >&2; exit 2 ;;
esac
"$out/${target}_fuzz" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
  -artifact_prefix="$out/$target-" "$corpus"
