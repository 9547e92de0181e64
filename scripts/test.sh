#!/usr/bin/env bash
# Builds poise and runs every test: the Release build's full ctest suite, a one-minute soak
# (scripts/soak.sh) and a three-minute one under a fast churn of monitors, the Debian package
# (built, installed, run and removed again), the lock-free structures' two-thread stress tests
# again under ThreadSanitizer, the robot's own arm64 build with its tests under qemu-user
# (scripts/test_arm64.sh), then (where present) a short run of every fuzz target.
# Run scripts/setup.sh first (the README's command does).
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc)

echo "== Release build and ctest"
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$jobs"
ctest --test-dir build --output-on-failure -j"$jobs" --timeout 600

echo "== Soak: one minute of poised in real time, telemetry, --record, a monitor killed every 10 s"
bash scripts/soak.sh 1 build/soak

echo "== Soak, monitor churn: three minutes with a monitor killed every 0.5 s, poised's memory flat"
bash scripts/soak.sh 3 build/soak-churn 0.5

echo "== Debian package: build, install, run, verify the unit, remove"
bash scripts/package.sh --check

echo "== ThreadSanitizer: rings, mailbox, loop"
cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DPOISE_TSAN=ON -DPOISE_WITH_SIM=OFF \
  -DPOISE_WITH_BENCH=OFF
cmake --build build-tsan -j"$jobs" --target test_rt
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" \
  ./build-tsan/bin/test_rt --gtest_filter='SpscRing.*:Mailbox.*:FixedRateLoop.*'

echo "== arm64, the robot's computer: cross build without the simulator, its tests under qemu"
bash scripts/test_arm64.sh build-arm64

if [ -f tests/fuzz/run.sh ]; then
  echo "== fuzz targets (short runs)"
  bash tests/fuzz/run.sh 10
fi
echo "scripts/test.sh: all tests passed"
