#!/usr/bin/env bash
# Installs what the arm64 cross build (cmake/toolchains/aarch64-linux-gnu.cmake) and its
# tests under qemu-user need, on a Debian 12 x86-64 machine: Debian's cross compiler, qemu-user,
# and the arm64 libraries poised links, side by side with the host's (multiarch). Run as root;
# scripts/setup.sh runs it. docs/hardware.md, "The robot's own computer", says why each step.
set -euo pipefail

if [ "$(id -u)" -ne 0 ]; then
  echo "setup_arm64.sh: run as root (it installs Debian packages)" >&2
  exit 2
fi
export DEBIAN_FRONTEND=noninteractive

host_packages=(crossbuild-essential-arm64 qemu-user-static)
# Multi-Arch: same, so they install beside the host's own.
arm64_packages=(libyaml-cpp0.7 liburdfdom-dev cyclonedds-dev libsystemd-dev libgtest-dev
                libgmock-dev)
# libyaml-cpp-dev is not Multi-Arch: same: installing its arm64 build would remove the host's.
# Its files are unpacked under extra_root instead (the toolchain file searches there).
extra_root=/opt/poise-arm64
unpacked=(libyaml-cpp-dev libyaml-cpp0.7)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

dpkg --print-foreign-architectures | grep -qx arm64 || dpkg --add-architecture arm64
missing=()
for p in "${host_packages[@]}"; do installed "$p" || missing+=("$p"); done
for p in "${arm64_packages[@]}"; do installed "$p:arm64" || missing+=("$p:arm64"); done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -q  # the arm64 package lists too
  # The arm64 C library at the host's own version where the archive still has it: a Multi-Arch
  # pair must match, and a newer one would upgrade the host's libc6-dev too, whose changed
  # headers (pthread.h) make every compiler cache entry of every build on the machine miss.
  libc=libc6:arm64
  host_libc=$(dpkg-query -W -f='${Version}' libc6)
  if apt-cache show "libc6:arm64=$host_libc" >/dev/null 2>&1; then
    libc="libc6:arm64=$host_libc"
  fi
  apt-get install -y -q --no-install-recommends "${missing[@]}" "$libc"
fi

# The unpacked packages, at the version of the installed arm64 runtime library (so what is
# linked is what runs); redone when that version changes.
version=$(dpkg-query -W -f='${Version}' libyaml-cpp0.7:arm64)
stamp="$extra_root/.unpacked"
if [ "$(cat "$stamp" 2>/dev/null)" != "$version" ]; then
  tmp=$(mktemp -d)
  chown _apt "$tmp" 2>/dev/null || true  # apt downloads as its own user
  (cd "$tmp" && for p in "${unpacked[@]}"; do apt-get download -q "$p:arm64=$version"; done)
  rm -rf "$extra_root"
  mkdir -p "$extra_root"
  for deb in "$tmp"/*.deb; do dpkg-deb -x "$deb" "$extra_root"; done
  rm -rf "$tmp"
  echo "$version" >"$stamp"
fi

# Programs the tests start themselves (poised from a test, a Python driver) are arm64 too:
# binfmt_misc hands them to qemu. F: the kernel opens the interpreter now, so it is found
# from any mount namespace.
binfmt=/proc/sys/fs/binfmt_misc
if [ ! -e "$binfmt/register" ]; then
  mount -t binfmt_misc binfmt_misc "$binfmt" 2>/dev/null || true
fi
if [ -e "$binfmt/register" ] && [ ! -e "$binfmt/qemu-aarch64" ]; then
  grep -v '^#' /usr/lib/binfmt.d/qemu-aarch64.conf >"$binfmt/register" || true
fi
if [ -e "$binfmt/qemu-aarch64" ]; then
  echo "setup_arm64.sh: cross compiler, qemu-aarch64 (binfmt_misc), arm64 libraries present"
else
  echo "setup_arm64.sh: cross compiler and arm64 libraries present; binfmt_misc is not" \
       "available here, so only tests that start no program run under qemu" >&2
fi
