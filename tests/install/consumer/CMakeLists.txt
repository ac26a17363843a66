# SPDX-License-Identifier: GPL-3.0-or-later
# An external project built against an installed trisurf (tests/install/install.sh).
cmake_minimum_required(VERSION 3.16)
project(trisurf_consumer LANGUAGES C)
find_package(trisurf 0.1 REQUIRED)
add_executable(consumer ../consumer.c)
target_link_libraries(consumer PRIVATE trisurf::trisurf m) # m: the consumer's own sqrt and lround
if(NOT TARGET trisurf::trisurf_static)
  message(FATAL_ERROR "find_package(trisurf) gave no trisurf::trisurf_static")
endif()
add_executable(consumer_static ../consumer.c)
target_link_libraries(consumer_static PRIVATE trisurf::trisurf_static m)
