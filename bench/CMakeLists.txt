# SPDX-License-Identifier: GPL-3.0-or-later
# Benchmark program (option TS_BUILD_BENCHMARKS). Not a test: ctest only runs a smoke case that keeps
# it building and running; timings are never asserted. See docs/performance.md.
add_executable(ts_bench ts_bench.c)
target_link_libraries(ts_bench PRIVATE ts_io ts_core)
# statistics row against an iteration of sweeps (docs/output.md, statistics.csv, "Cost")
add_executable(stats_cost stats_cost.c)
target_link_libraries(stats_cost PRIVATE ts_io ts_core)
# issue 21: the vertex move on a prototype data model against the core's (docs/performance.md, round 11)
add_executable(proto_slots proto_slots.c)
target_link_libraries(proto_slots PRIVATE ts_core)

# Record how the core was compiled in every CSV row.
if(CMAKE_BUILD_TYPE)
  string(TOUPPER "${CMAKE_BUILD_TYPE}" TS_BENCH_BT)
  set(TS_BENCH_FLAGS_STR "${CMAKE_C_FLAGS} ${CMAKE_C_FLAGS_${TS_BENCH_BT}}")
else()
  set(TS_BENCH_FLAGS_STR "${CMAKE_C_FLAGS}")
endif()
get_directory_property(TS_BENCH_OPTS DIRECTORY ${PROJECT_SOURCE_DIR} COMPILE_OPTIONS)
string(REPLACE ";" " " TS_BENCH_OPTS "${TS_BENCH_OPTS}")
string(STRIP "${TS_BENCH_FLAGS_STR} ${TS_BENCH_OPTS}" TS_BENCH_FLAGS_STR)
target_compile_definitions(ts_bench PRIVATE
  TS_BENCH_FLAGS="${TS_BENCH_FLAGS_STR}"
  TS_BENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

if(TS_BUILD_TESTS OR BUILD_TESTING)
  add_test(NAME bench.smoke COMMAND ts_bench --smoke)
  set_tests_properties(bench.smoke PROPERTIES LABELS "bench")
  # the alternating mode: its row ends in the two settings' phase times and their ratio
  add_test(NAME bench.smoke_ab COMMAND ts_bench --smoke --scenario passive --look-ahead ab)
  set_tests_properties(bench.smoke_ab PROPERTIES LABELS "bench"
                       PASS_REGULAR_EXPRESSION ",ab,[0-9.]+,[0-9.]+,[0-9.]+,[0-9.]+,[0-9.]+,[0-9.]+,[0-9.]+")
  # two meshes in turns: a row per repetition and one of medians
  add_test(NAME bench.smoke_pair COMMAND ts_bench --scenario passive --nshell 4 --pair 3 --reps 3 --sweeps 4
                                         --warmup 4)
  set_tests_properties(bench.smoke_pair PROPERTIES LABELS "bench"
                       PASS_REGULAR_EXPRESSION "passive,3,4,median,[0-9]+,4(,[0-9.]+)+,[0-9a-f]")
  # a statistics row against an iteration: one CSV row ending in the ratio
  add_test(NAME bench.smoke_stats_cost COMMAND stats_cost tapes/default.tape nshell=4 2 2
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(bench.smoke_stats_cost PROPERTIES LABELS "bench" ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}"
                       PASS_REGULAR_EXPRESSION "tapes/default.tape,nshell=4,82,50,2,2(,[0-9.]+)+")
  # issue 21's prototype of another data model: its energy changes agree with the core's (exit status)
  add_test(NAME bench.proto_slots COMMAND proto_slots 4 1 2)
  set_tests_properties(bench.proto_slots PROPERTIES LABELS "bench")
  # snapshot writes: a row with times, the file's size, its ASCII size and their ratio below 1
  add_test(NAME bench.smoke_vtu COMMAND ts_bench --vtu 2 --scenario vicsek --nshell 4 --warmup 2)
  set_tests_properties(bench.smoke_vtu PROPERTIES LABELS "bench" ENVIRONMENT "TMPDIR=${CMAKE_CURRENT_BINARY_DIR}"
                       PASS_REGULAR_EXPRESSION "vicsek,4,82,2,[0-9.]+,[0-9.]+,[0-9.]+,[0-9.]+,[0-9]+,[0-9]+,0\\.[0-9]+,[0-9a-f]")
endif()
