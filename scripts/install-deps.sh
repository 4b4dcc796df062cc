#!/usr/bin/env bash
# Installs the Debian packages servopneu needs to build, test and run (Debian 12, root).
# Idempotent: packages already present are skipped quickly.
set -euo pipefail
packages=(
  build-essential cmake pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libmodbus-dev libcpp-httplib-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  clang libclang-rt-14-dev clang-format
  # callgrind's client requests (bench/firmware_instructions_bench.cpp) and the count itself
  valgrind
  # pymodbus's serial (RTU) client needs serial_asyncio, which Debian only recommends and
  # --no-install-recommends leaves out
  mbpoll socat python3-pymodbus python3-serial-asyncio python3-numpy
  # the Python package (python/, docs/python.md): the module, its examples and the Dask sweep
  pybind11-dev python3-dev python3-matplotlib python3-distributed python3-pytest
  # make bench: the twin's physics in Python with scipy's LSODA (bench/twin_lsoda.py)
  python3-scipy
  chromium
)
# Node.js: the machine's own (which may bundle npm) when there is one, else Debian's.
command -v npm >/dev/null 2>&1 || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
