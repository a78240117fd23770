#!/usr/bin/env bash
# Installs flsim's Debian packages, then configures and builds it into build/ (or $FLSIM_BUILD_DIR).
# Extra arguments go to CMake's configure step, e.g. tools/setup.sh -DFLSIM_SANITIZE=ON.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/install_deps.sh
build_dir="${FLSIM_BUILD_DIR:-build}"
cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="${FLSIM_BUILD_TYPE:-Release}" "$@" >/dev/null
cmake --build "$build_dir" -j"$(nproc)"
