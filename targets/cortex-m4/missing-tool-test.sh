#!/usr/bin/env bash
# The firmware_target checks fail, never skip, where a tool of the cross-build is missing:
# each script run with one tool renamed to a name nobody has must exit 1 and name that
# tool and the Debian package to install.
set -uo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
here=$root/targets/cortex-m4
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fail=0
# expect_failure WHAT PACKAGE_WORD ENV... -- COMMAND...
expect_failure() {
  local what=$1 package=$2
  shift 2
  local env=()
  while [[ $1 != -- ]]; do env+=("$1"); shift; done
  shift
  local text rc
  text=$(env "${env[@]}" "$@" 2>&1)
  rc=$?
  if ((rc != 1)) || [[ $text != *"$what not found"* ]] || [[ $text != *"$package"* ]]; then
    echo "missing-tool-test: $* with $what missing: exit $rc (expected 1 naming $what and $package):"
    echo "$text"
    fail=1
  else
    echo "missing-tool-test: ok: $(head -1 <<<"$text")"
  fi
}
no_cxx=servopneu-test-missing-arm-none-eabi-g++
expect_failure "$no_cxx" gcc-arm-none-eabi ARM_CXX=$no_cxx -- bash "$root/scripts/check-firmware.sh"
expect_failure "$no_cxx" gcc-arm-none-eabi ARM_CXX=$no_cxx -- bash "$here/build-image.sh" "$out"
no_nm=servopneu-test-missing-arm-none-eabi-nm
expect_failure "$no_nm" binutils-arm-none-eabi ARM_NM=$no_nm -- bash "$here/build-image.sh" "$out"
# qemu: a PATH holding only bash's own directory and the ARM tools' (qemu is in /usr/bin
# on Debian, as the ARM compiler is, so the test links the ARM tools into a folder of its own).
mkdir -p "$out/bin"
for tool in arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-size; do
  found=$(command -v "$tool") && ln -s "$found" "$out/bin/$tool"
done
for tool in bash env mkdir rm dirname head timeout; do ln -s "$(command -v "$tool")" "$out/bin/$tool"; done
expect_failure qemu-system-arm qemu-system-arm PATH=$out/bin -- \
  bash "$here/run-qemu-replay.sh" "$out/qemu" /bin/false
exit $fail
