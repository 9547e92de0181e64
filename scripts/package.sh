#!/usr/bin/env bash
# Builds the Debian package (build/package/poise_VERSION_ARCH.deb) from the Release build in
# build/: the programs in /usr/bin, the configuration in /etc/poise (conffiles), the systemd
# unit, the udev rule; installing it creates the `poise` system user.
# Usage: scripts/package.sh [--check]   --check also installs it on this machine (root), runs
# the installed poised against the simulator for 1 s, verifies the unit and removes it again.
set -euo pipefail
cd "$(dirname "$0")/.."
[ -f build/CPackConfig.cmake ] || { echo "package.sh: build/ not configured (run scripts/test.sh or cmake first)" >&2; exit 2; }
cmake --build build -j"$(nproc)" --target installed-programs >/dev/null
(cd build && cpack -G DEB -B package >/dev/null)
deb=$(ls build/package/poise_*.deb)
echo "package.sh: $deb"
[ "${1:-}" = "--check" ] || exit 0

export DEBIAN_FRONTEND=noninteractive
apt-get install -y -q "./$deb" >/dev/null
trap 'apt-get purge -y -q poise >/dev/null 2>&1 || true' EXIT
systemd-analyze verify /usr/lib/systemd/system/poised.service
getent passwd poise >/dev/null || { echo "package.sh: the poise user was not created" >&2; exit 1; }
test -f /etc/poise/tigerbot.yaml
poised --config /etc/poise/tigerbot.yaml --driver sim --deterministic --duration 1 \
  --no-telemetry --report /tmp/poise-package-check.json >/dev/null
apt-get purge -y -q poise >/dev/null
trap - EXIT
if [ -e /usr/bin/poised ] || [ -e /etc/poise ] || getent passwd poise >/dev/null; then
  echo "package.sh: purge left poised, /etc/poise or the poise user behind" >&2; exit 1
fi
echo "package.sh: installed, ran, verified and removed $deb"
