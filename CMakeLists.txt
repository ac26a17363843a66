# SPDX-License-Identifier: GPL-3.0-or-later
cmake_minimum_required(VERSION 3.21)
project(trisurf VERSION 0.1.0 LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(TS_WERROR "Treat compiler warnings as errors" OFF)
option(TS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TS_BUILD_TESTS "Build the test suite" ${PROJECT_IS_TOP_LEVEL})
option(TS_BUILD_BENCHMARKS "Build the benchmark program bench/ts_bench" OFF)
option(TS_MULTIVERSION "Compile the move kernels for AVX-512 and AVX2 too, chosen at load time (same results)" ON)

set(TS_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wmissing-prototypes)
if(TS_WERROR)
  list(APPEND TS_WARNINGS -Werror)
endif()
# The geometry kernels pass 32-byte vectors (GCC/Clang vector extensions) by value between
# always-inline helpers; the compilers' note that this ABI differs without AVX concerns calls that
# never happen.
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  list(APPEND TS_WARNINGS -Wno-psabi)
endif()
# Bit reproducibility, never -ffast-math. -ffp-contract=off: no fused multiply-add, so results do not
# depend on the target's FMA units.
# -fno-math-errno: sqrt and friends need not set errno (nothing reads it), so sqrt is one
# instruction; results, NaN and infinity handling are unchanged (unlike -ffast-math).
add_compile_options(${TS_WARNINGS} -ffp-contract=off -fno-math-errno)
if(TS_MULTIVERSION)
  add_compile_definitions(TS_MULTIVERSION)
endif()
if(CMAKE_BUILD_TYPE STREQUAL "RelWithDebInfo")
  string(REPLACE "-O2" "-O3" CMAKE_C_FLAGS_RELWITHDEBINFO "${CMAKE_C_FLAGS_RELWITHDEBINFO}")
endif()
if(TS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(GSL REQUIRED)
find_package(LibXml2 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CONFUSE REQUIRED IMPORTED_TARGET libconfuse)
find_library(MATH_LIBRARY m)

# Version header from git describe, written at configure time and refreshed at every build
# (cmake/version.cmake), so that outputs never carry an older revision than the code that wrote them.
find_package(Git QUIET)
set(TS_VERSION_ARGS -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DDST=${CMAKE_CURRENT_BINARY_DIR}/generated/ts_version.h
    -DPROJECT_VERSION=${PROJECT_VERSION} -DGIT_EXECUTABLE=${GIT_EXECUTABLE})
execute_process(COMMAND ${CMAKE_COMMAND} ${TS_VERSION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake)
add_custom_target(ts_version COMMAND ${CMAKE_COMMAND} ${TS_VERSION_ARGS} -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/version.cmake
                  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/generated/ts_version.h VERBATIM)

# base: the RNG wrapper (sole GSL rng user) and small utilities.
add_library(ts_base STATIC src/base/rng.c)
target_include_directories(ts_base PUBLIC src/base ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(ts_base PUBLIC GSL::gsl)
add_dependencies(ts_base ts_version)

# core: physics. Its include path holds only src/base and src/core; it links GSL and libm only.
file(GLOB TS_CORE_SOURCES CONFIGURE_DEPENDS src/core/*.c)
add_library(ts_core STATIC ${TS_CORE_SOURCES})
target_include_directories(ts_core PUBLIC src/core)
target_link_libraries(ts_core PUBLIC ts_base GSL::gsl)
if(MATH_LIBRARY)
  target_link_libraries(ts_core PUBLIC ${MATH_LIBRARY})
endif()

# io: tape (libconfuse), VTU/PVD (libxml2, zlib), statistics, restart files.
file(GLOB TS_IO_SOURCES CONFIGURE_DEPENDS src/io/*.c)
add_library(ts_io STATIC ${TS_IO_SOURCES})
target_include_directories(ts_io PUBLIC src/io)
target_link_libraries(ts_io PUBLIC ts_core PRIVATE PkgConfig::CONFUSE LibXml2::LibXml2 ZLIB::ZLIB)

# app: command line, run loop, exit codes.
file(GLOB TS_APP_SOURCES CONFIGURE_DEPENDS src/app/*.c)
add_executable(trisurf ${TS_APP_SOURCES})
target_link_libraries(trisurf PRIVATE ts_io ts_core)
# `trisurf plot` finds scripts/trisurf_plot.py installed or in this source tree (docs/analysis.md).
target_compile_definitions(trisurf PRIVATE TS_PLOT_SCRIPT_SOURCE="${CMAKE_CURRENT_SOURCE_DIR}/scripts/trisurf_plot.py"
                           TS_PLOT_SCRIPT_INSTALLED="${CMAKE_INSTALL_PREFIX}/share/trisurf/trisurf_plot.py")
install(PROGRAMS scripts/trisurf_plot.py DESTINATION share/trisurf)

if(TS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TS_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
add_subdirectory(validation)
