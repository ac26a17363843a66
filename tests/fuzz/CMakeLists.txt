# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzzing of the restart-file reader (src/io/restart.c).
#  - fuzz_restart_replay: a plain driver that replays the committed corpus; ctest case fuzz.restart_corpus.
#  - fuzz_make_corpus (not built by default): regenerates corpus/restart (see make_corpus.c).
#  - with Clang and -DTS_FUZZ=ON: fuzz_restart, a libFuzzer binary whose reader and core are built with
#    coverage instrumentation and with the CRC checks off (run: build/tests/fuzz/fuzz_restart NEW-DIR tests/fuzz/corpus/restart), and a
#    short ctest smoke run fuzz.restart_libfuzzer.
set(TS_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/restart)

add_executable(fuzz_restart_replay fuzz_main.c fuzz_restart.c)
target_link_libraries(fuzz_restart_replay PRIVATE ts_io ts_core)
add_test(NAME fuzz.restart_corpus COMMAND fuzz_restart_replay --check-names ${TS_FUZZ_CORPUS})
set_tests_properties(fuzz.restart_corpus PROPERTIES LABELS "fuzz")

add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.c)
target_link_libraries(fuzz_make_corpus PRIVATE ts_io ts_core ZLIB::ZLIB)

option(TS_FUZZ "Build the libFuzzer target of the restart reader (Clang only)" OFF)
if(TS_FUZZ)
  if(CMAKE_C_COMPILER_ID MATCHES "Clang")
    file(GLOB TS_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.c)
    add_executable(fuzz_restart fuzz_restart.c ${PROJECT_SOURCE_DIR}/src/io/restart.c
                                ${PROJECT_SOURCE_DIR}/src/base/rng.c ${TS_FUZZ_CORE_SOURCES})
    target_include_directories(fuzz_restart PRIVATE ${PROJECT_SOURCE_DIR}/src/io ${PROJECT_SOURCE_DIR}/src/core
                                                    ${PROJECT_SOURCE_DIR}/src/base ${PROJECT_BINARY_DIR}/generated)
    target_compile_options(fuzz_restart PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
    # wrong CRCs are accepted in this binary only, so that mutations reach the decoders (restart.c)
    target_compile_definitions(fuzz_restart PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
    target_link_options(fuzz_restart PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(fuzz_restart PRIVATE GSL::gsl ZLIB::ZLIB)
    if(MATH_LIBRARY)
      target_link_libraries(fuzz_restart PRIVATE ${MATH_LIBRARY})
    endif()
    set(TS_FUZZ_NEW ${CMAKE_CURRENT_BINARY_DIR}/restart-new-inputs)
    file(MAKE_DIRECTORY ${TS_FUZZ_NEW})
    add_test(NAME fuzz.restart_libfuzzer
             COMMAND fuzz_restart -runs=20000 -max_len=16384 ${TS_FUZZ_NEW} ${TS_FUZZ_CORPUS})
    set_tests_properties(fuzz.restart_libfuzzer PROPERTIES LABELS "fuzz")
  else()
    message(WARNING "TS_FUZZ needs Clang (libFuzzer); the compiler is ${CMAKE_C_COMPILER_ID}: no libFuzzer target")
  endif()
endif()
