# Cross build for the robot's own computer: a Raspberry Pi-class arm64 board running Debian 12.
# Debian's cross compiler (crossbuild-essential-arm64) and the arm64 -dev packages installed
# next to the host's by multiarch (scripts/setup_arm64.sh), so the arm64 libraries and their
# CMake package files stand under /usr/lib/aarch64-linux-gnu. yaml-cpp's -dev package is not
# co-installable with the host's (it is not Multi-Arch: same), so setup_arm64.sh unpacks it
# under POISE_ARM64_EXTRA_ROOT instead. Test programs run under qemu-user (the emulator below,
# and binfmt_misc for the programs that tests start themselves).
#
#   cmake -S . -B build-arm64 -G Ninja -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake \
#     -DPOISE_WITH_SIM=OFF -DPOISE_WITH_BENCH=OFF
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

set(POISE_ARM64_EXTRA_ROOT /opt/poise-arm64 CACHE PATH
    "Where scripts/setup_arm64.sh unpacked the arm64 -dev packages multiarch cannot install")

# Search the target's libraries and packages only (the multiarch directories under / and the
# unpacked root); programs (idlc, python3) are the host's.
set(CMAKE_FIND_ROOT_PATH / ${POISE_ARM64_EXTRA_ROOT})
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)
list(APPEND CMAKE_PREFIX_PATH ${POISE_ARM64_EXTRA_ROOT}/usr)
# pkg-config (libsystemd, urdfdom): the arm64 .pc files, never the host's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)

find_program(POISE_QEMU_AARCH64 NAMES qemu-aarch64-static qemu-aarch64 REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR ${POISE_QEMU_AARCH64})
