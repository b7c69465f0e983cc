# Cross build for an arm64 (aarch64) Linux target: Debian's cross compiler (g++-aarch64-linux-gnu)
# against Debian's arm64 packages unpacked into a sysroot by `scripts/setup --target arm64`
# (mmdebstrap --variant=extract; not multiarch, see docs/target.md). The binaries run on an arm64
# board or here under user-mode emulation (qemu-aarch64-static, CMAKE_CROSSCOMPILING_EMULATOR: ctest
# and Catch's test discovery run every test executable through it).
#
#   cmake --preset arm64        (or -DCMAKE_TOOLCHAIN_FILE=cmake/toolchains/aarch64-linux-gnu.cmake)
#   FSVF_ARM64_SYSROOT=DIR      another sysroot (default: <source>/.cache/sysroot-arm64)
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

if(NOT FSVF_ARM64_SYSROOT)
  if(DEFINED ENV{FSVF_ARM64_SYSROOT})
    set(FSVF_ARM64_SYSROOT "$ENV{FSVF_ARM64_SYSROOT}")
  else()
    get_filename_component(FSVF_ARM64_SYSROOT "${CMAKE_CURRENT_LIST_DIR}/../../.cache/sysroot-arm64" ABSOLUTE)
  endif()
endif()
set(FSVF_ARM64_SYSROOT "${FSVF_ARM64_SYSROOT}" CACHE PATH "arm64 sysroot (scripts/setup --target arm64)")
if(NOT EXISTS "${FSVF_ARM64_SYSROOT}/.fsvf-sysroot")
  message(FATAL_ERROR "arm64 sysroot '${FSVF_ARM64_SYSROOT}' missing or incomplete: run scripts/setup --target arm64")
endif()
set(CMAKE_SYSROOT "${FSVF_ARM64_SYSROOT}")

# Headers, libraries and CMake packages from the sysroot only; programs (pkg-config, ccache) from the host.
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config (Ipopt, LAPACK, matio): the sysroot's .pc files, their -I/-L paths prefixed by the sysroot.
set(ENV{PKG_CONFIG_DIR} "")
set(ENV{PKG_CONFIG_PATH} "")
set(ENV{PKG_CONFIG_LIBDIR}
    "${CMAKE_SYSROOT}/usr/lib/aarch64-linux-gnu/pkgconfig:${CMAKE_SYSROOT}/usr/lib/pkgconfig:${CMAKE_SYSROOT}/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_SYSROOT_DIR} "${CMAKE_SYSROOT}")

# Shared libraries' own dependencies (libipopt -> MUMPS -> BLAS/LAPACK, gfortran) resolve in the sysroot.
set(_fsvf_lib "${CMAKE_SYSROOT}/usr/lib/aarch64-linux-gnu")
foreach(_flags IN ITEMS CMAKE_EXE_LINKER_FLAGS_INIT CMAKE_SHARED_LINKER_FLAGS_INIT)
  set(${_flags} "-Wl,-rpath-link,${_fsvf_lib}:${_fsvf_lib}/lapack:${_fsvf_lib}/blas:${CMAKE_SYSROOT}/usr/lib:${CMAKE_SYSROOT}/lib/aarch64-linux-gnu")
endforeach()

# Run target executables (tests, test discovery) under user-mode emulation; -L makes the guest's
# dynamic loader and libraries come from the sysroot. No binfmt registration needed. FSVF_EMULATOR
# tells a test it is emulated (what qemu-user does not translate, e.g. termios speeds > 460800).
find_program(FSVF_QEMU_AARCH64 qemu-aarch64-static REQUIRED)
find_program(FSVF_ENV env REQUIRED)
set(CMAKE_CROSSCOMPILING_EMULATOR "${FSVF_ENV};FSVF_EMULATOR=qemu-aarch64;${FSVF_QEMU_AARCH64};-L;${CMAKE_SYSROOT}")
