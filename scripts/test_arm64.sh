#!/usr/bin/env bash
# The robot's own build for its arm64 computer: cross-compiled with Debian's arm64 toolchain
# (cmake/toolchains/aarch64-linux-gnu.cmake, without the simulator or the benchmarks, as the
# robot runs it) and its whole test suite run under qemu-user. scripts/setup_arm64.sh installs
# what it needs; scripts/test.sh runs it. Prints each step's time (docs/hardware.md).
#   scripts/test_arm64.sh [BUILD_DIR]   (default build-arm64)
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)
dir=${1:-build-arm64}

start=$SECONDS
cmake -S . -B "$dir" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
  -DCMAKE_BUILD_TYPE=Release -DPOISE_WITH_SIM=OFF -DPOISE_WITH_BENCH=OFF
cmake --build "$dir" -j"$jobs"
built=$SECONDS
ctest --test-dir "$dir" --output-on-failure -j"$jobs" --timeout 600
echo "test_arm64.sh: build $((built - start)) s, tests under qemu $((SECONDS - built)) s"
