#!/usr/bin/env bash
# Installs every Debian 12 package that poise's build, tools and tests need.
# Run as root on a fresh machine. Nothing is downloaded at build time.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git python3
  libeigen3-dev                    # all maths
  libyaml-cpp-dev                  # configuration
  nlohmann-json3-dev               # JSON reports
  liburdfdom-dev                   # robot description
  cyclonedds-dev cyclonedds-tools  # telemetry (idlc)
  libmujoco-dev libqhull-dev libgl-dev libegl-dev libgles-dev libglx-dev  # simulated robot
  libegl-mesa0 libgl1-mesa-dri libpng-dev  # offscreen pictures (EGL surfaceless, PNG) in poise-ga
  libgtest-dev libgmock-dev libbenchmark-dev  # tests and benchmarks
  libboost-dev                     # boost::lockfree reference in poise-bench
  libsystemd-dev                   # sd_notify watchdog for the systemd unit
  libpagmo-dev libtbb-dev          # optimisers to compare the thesis GA against
  libopenmpi-dev openmpi-bin       # spreading optimisation over machines
  rt-tests                         # cyclictest, the timing reference
  clang libclang-rt-14-dev         # libFuzzer targets
  gcc-avr avr-libc binutils-avr    # the current-sense board's firmware (drivers/firmware)
  simavr libsimavr-dev libsimavrparts1  # that firmware image run in an ATmega2560 (tools/avr_board)
)

if [ "$(id -u)" -ne 0 ]; then
  echo "setup.sh: run as root (it installs Debian packages)" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "setup.sh: all ${#packages[@]} packages present"

# Test-only tools from npm: an MCAP reader independent of poise (Foxglove's @mcap/core and its
# ROS 2 CDR decoder) for tests/tools_export, which looks for them here.
node_dir=/opt/poise-test-node
node_packages=(@mcap/core@2.2.2 @foxglove/rosmsg@5.0.5 @foxglove/rosmsg2-serialization@3.1.0)
if ! command -v npm >/dev/null; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get install -y -q --no-install-recommends nodejs npm
fi
missing_node=0
for p in "${node_packages[@]}"; do
  name=${p%@*}
  version=${p##*@}
  installed=$(node -p "require('$node_dir/node_modules/$name/package.json').version" 2>/dev/null \
              || true)
  [ "$installed" = "$version" ] || missing_node=1
done
if [ $missing_node -ne 0 ]; then
  mkdir -p "$node_dir"
  npm install --prefix "$node_dir" --no-audit --no-fund --no-save "${node_packages[@]}"
fi
echo "setup.sh: npm test tools present in $node_dir"

# The robot's own build for its arm64 computer: cross compiler, qemu-user and the arm64
# libraries beside the host's (scripts/test.sh runs that build's tests under qemu).
bash "$(dirname "$0")/setup_arm64.sh"
