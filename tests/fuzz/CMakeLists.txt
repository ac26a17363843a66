# SPDX-License-Identifier: GPL-3.0-or-later
# Fuzzing of the restart-file reader (src/io/restart.c), the tape reader (src/io/tape*.c) and the VTU
# reader with the restore from a snapshot (src/io/vtu.c, restore_vtu.c); figures in docs/validation.md.
#  - fuzz_{restart,tape,vtu}_replay: plain drivers that replay the committed corpora corpus/{restart,tape,vtu};
#    ctest cases fuzz.{restart,tape,vtu}_corpus.
#  - fuzz_make_corpus (not built by default): regenerates corpus/restart (see make_corpus.c).
#  - with Clang and -DTS_FUZZ=ON: fuzz_restart, a libFuzzer binary whose reader and core are built with
#    coverage instrumentation and with the CRC checks off (run: build/tests/fuzz/fuzz_restart NEW-DIR tests/fuzz/corpus/restart), and a
#    short ctest smoke run fuzz.restart_libfuzzer.
set(TS_FUZZ_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/restart)

add_executable(fuzz_restart_replay fuzz_main.c fuzz_restart.c)
target_link_libraries(fuzz_restart_replay PRIVATE ts_io ts_core)
add_test(NAME fuzz.restart_corpus COMMAND fuzz_restart_replay --check-names ${TS_FUZZ_CORPUS})
set_tests_properties(fuzz.restart_corpus PROPERTIES LABELS "fuzz")

foreach(t tape vtu)
  add_executable(fuzz_${t}_replay fuzz_main.c fuzz_${t}.c)
  target_compile_definitions(fuzz_${t}_replay PRIVATE TS_FUZZ_TARGET=ts_fuzz_${t}_one)
  target_link_libraries(fuzz_${t}_replay PRIVATE ts_io ts_core)
  add_test(NAME fuzz.${t}_corpus COMMAND fuzz_${t}_replay --check-names ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  set_tests_properties(fuzz.${t}_corpus PROPERTIES LABELS "fuzz")
endforeach()

add_executable(fuzz_make_corpus EXCLUDE_FROM_ALL make_corpus.c)
target_link_libraries(fuzz_make_corpus PRIVATE ts_io ts_core ZLIB::ZLIB)

option(TS_FUZZ "Build the libFuzzer target of the restart reader (Clang only)" OFF)
if(TS_FUZZ)
  if(CMAKE_C_COMPILER_ID MATCHES "Clang")
    file(GLOB TS_FUZZ_CORE_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/core/*.c)
    add_executable(fuzz_restart fuzz_restart.c ${PROJECT_SOURCE_DIR}/src/io/restart.c
                                ${PROJECT_SOURCE_DIR}/src/io/ioerr.c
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
    # the tape and VTU readers: the whole io layer and the core, instrumented
    file(GLOB TS_FUZZ_IO_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/io/*.c)
    foreach(t tape vtu)
      add_executable(fuzz_${t} fuzz_${t}.c ${TS_FUZZ_IO_SOURCES} ${PROJECT_SOURCE_DIR}/src/base/rng.c
                               ${TS_FUZZ_CORE_SOURCES})
      target_include_directories(fuzz_${t} PRIVATE ${PROJECT_SOURCE_DIR}/src/io ${PROJECT_SOURCE_DIR}/src/core
                                                   ${PROJECT_SOURCE_DIR}/src/base ${PROJECT_BINARY_DIR}/generated)
      target_compile_definitions(fuzz_${t} PRIVATE TS_LIBFUZZER)
      target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all)
      target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer,address,undefined)
      target_link_libraries(fuzz_${t} PRIVATE GSL::gsl ZLIB::ZLIB LibXml2::LibXml2 PkgConfig::CONFUSE)
      if(MATH_LIBRARY)
        target_link_libraries(fuzz_${t} PRIVATE ${MATH_LIBRARY})
      endif()
      set(TS_FUZZ_NEW_${t} ${CMAKE_CURRENT_BINARY_DIR}/${t}-new-inputs)
      file(MAKE_DIRECTORY ${TS_FUZZ_NEW_${t}})
      add_test(NAME fuzz.${t}_libfuzzer
               COMMAND fuzz_${t} -runs=5000 -max_len=65536 ${TS_FUZZ_NEW_${t}} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
      set_tests_properties(fuzz.${t}_libfuzzer PROPERTIES LABELS "fuzz")
    endforeach()
  else()
    message(WARNING "TS_FUZZ needs Clang (libFuzzer); the compiler is ${CMAKE_C_COMPILER_ID}: no libFuzzer target")
  endif()
endif()
