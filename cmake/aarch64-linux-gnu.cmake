# Cross-compiling for aarch64 with Debian's cross toolchain (crossbuild-essential-arm64)
# against the arm64 -dev packages (dpkg --add-architecture arm64); tests run under
# qemu-aarch64-static (tools/scripts/test-aarch64.sh).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# The loader and libc of the arm64 packages (libc6:arm64, under /): the cross toolchain's own
# loader in /usr/aarch64-linux-gnu is another glibc build, and with that mix pthread_create spins.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static -L /)
# Highway 1.0's NEON target compiles with the AES extension enabled, and inlining its
# vector constructors into code built without it fails: the baseline must include it
# (every ARMv8 core with the crypto extension; the Raspberry Pi 4's Cortex-A72 lacks it).
set(CMAKE_CXX_FLAGS_INIT "-march=armv8-a+crypto")
# pkg-config (FindOpenSSL's first try) must see the arm64 .pc files, not the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
