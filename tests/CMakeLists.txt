# SPDX-License-Identifier: GPL-3.0-or-later
# One executable per tests/unit/test_<name>.c, registered as ctest case unit.<name>.
# Files named test_slow_<name>.c are labelled "slow" (run with ctest -L slow).
file(GLOB TS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${TS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  string(REGEX REPLACE "^test_" "" suite ${name})
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE ts_io ts_core LibXml2::LibXml2 ZLIB::ZLIB)
  target_compile_definitions(${name} PRIVATE
    TS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TS_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TS_TRISURF_EXE="$<TARGET_FILE:trisurf>")
  add_test(NAME unit.${suite} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  if(suite MATCHES "^slow_")
    # a high COST: ctest -j starts the minute-long tests first, beside the short ones, instead of
    # leaving one of them to run alone at the end (a fresh build has no timing data to go by)
    set_tests_properties(unit.${suite} PROPERTIES LABELS "slow" COST 1000)
  else()
    set_tests_properties(unit.${suite} PROPERTIES LABELS "unit")
  endif()
endforeach()

# CLI tests: shell scripts tests/cli/*.sh run with the built program.
file(GLOB TS_CLI_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.sh)
foreach(script ${TS_CLI_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME cli.${name}
           COMMAND sh ${script} $<TARGET_FILE:trisurf> ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS "cli")
endforeach()
add_subdirectory(fuzz)
