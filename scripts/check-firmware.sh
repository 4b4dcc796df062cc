#!/usr/bin/env bash
# Compiles every header under firmware/ on its own for the Cortex-M4F (arm-none-eabi-g++,
# -fno-exceptions -fno-rtti, warnings as errors), and checks that firmware/ includes only
# firmware/ headers and the freestanding-safe standard headers of the embedded rules.
# Exit 0: all good; 1: a header failed or the ARM compiler is missing (never skipped).
set -uo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
source "$root/targets/cortex-m4/flags.sh"
require_tools check-firmware "$ARM_CXX"
# <utility> is for std::index_sequence (compile-time only, part of the freestanding library).
allowed='^(cstdint|cstddef|cmath|array|limits|algorithm|concepts|type_traits|utility)$'
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
count=0
while IFS= read -r header; do
  rel=${header#"$root/"}
  count=$((count + 1))
  # Includes: "firmware/..." or an allowed <...> header, nothing else.
  while IFS= read -r inc; do
    name=$(sed -E 's/^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]([^>"]+)[>"].*/\1/' <<<"$inc")
    if [[ $inc == *'"'* ]]; then
      [[ $name == firmware/* ]] && continue
    elif [[ $name =~ $allowed ]]; then
      continue
    fi
    echo "check-firmware: $rel: include not allowed in firmware/: $name"
    fail=1
  done < <(grep -E '^[[:space:]]*#[[:space:]]*include' "$header")
  printf '#include "%s"\n' "$rel" >"$tmp/tu.cpp"
  if ! out=$("$ARM_CXX" "${ARM_CXX_FLAGS[@]}" -Os -I"$root" -fsyntax-only "$tmp/tu.cpp" 2>&1) \
      || [[ -n $out ]]; then
    echo "check-firmware: $rel does not compile on its own for the Cortex-M4:"
    echo "$out"
    fail=1
  fi
done < <(find "$root/firmware" -name '*.hpp' | sort)
if ((count == 0)); then
  echo "check-firmware: no headers found under firmware/"
  exit 1
fi
if ((fail)); then
  echo "check-firmware: FAILED ($count headers)"
  exit 1
fi
echo "check-firmware: $count headers compile on their own with $("$ARM_CXX" -dumpversion) for cortex-m4"
