#!/usr/bin/env bash
# Shared by scripts/run, scripts/test and scripts/fuzz: installs the Debian packages the project
# needs (only those missing), then configures and builds in build/. Sourced, not run.
# SCOOTER_BUILD names another build folder and the array SCOOTER_CMAKE_ARGS adds its configure
# arguments
# (scripts/test --sanitize: build-asan/ with AddressSanitizer and UndefinedBehaviorSanitizer);
# SCOOTER_TARGET builds that target only. SCOOTER_TEST_SUITE=1 (scripts/test) adds the test
# suite's own packages.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${SCOOTER_BUILD:-$ROOT/build}"

PACKAGES=(
  build-essential cmake pkg-config
  libmujoco-dev libosmesa6-dev libeigen3-dev libpcl-dev libfcl-dev libompl-dev libopencv-dev
  liburdfdom-dev libtinyxml2-dev libcli11-dev nlohmann-json3-dev libyaml-cpp-dev
  libgtest-dev libgmock-dev libbenchmark-dev time
  slurm-wlm munge ${SCOOTER_EXTRA_PACKAGES:-}
)
# The test suite's: a real browser, headless, for the results pages (ctest report.browser,
# tests/report/), and python3 for its check of the DOM.
if [ "${SCOOTER_TEST_SUITE:-0}" = 1 ]; then
  PACKAGES+=(chromium python3)
fi

install_missing_packages() {
  local missing=()
  for p in "${PACKAGES[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "scooter-twin: installing Debian packages: ${missing[*]}"
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "scooter-twin: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -q
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"
}

build_project() {
  if [ ! -f "$BUILD/CMakeCache.txt" ]; then
    cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release \
      ${SCOOTER_CMAKE_ARGS[@]+"${SCOOTER_CMAKE_ARGS[@]}"}
  fi
  cmake --build "$BUILD" -j "$(nproc)" "$@"
}

install_missing_packages
# Only SCOOTER_TARGET (one target) reaches the build: a sourcing script's own arguments (ctest's,
# for scripts/test) are not the build's.
build_project ${SCOOTER_TARGET:+--target "$SCOOTER_TARGET"}
