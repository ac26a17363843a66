# SPDX-License-Identifier: GPL-3.0-or-later
# Tests of the public C API (include/trisurf/). unit.api links the API with the static layers (as the
# program does) and reads the VTU it writes with the io layer's reader; api.header checks that the
# public headers compile alone as C11 and C++ and include nothing but the C standard library.
add_executable(test_api test_api.c)
target_include_directories(test_api PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(test_api PRIVATE ts_api ts_io ts_core)
target_compile_definitions(test_api PRIVATE TS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                            TS_TRISURF_EXE="$<TARGET_FILE:trisurf>")
add_test(NAME unit.api COMMAND test_api WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(unit.api PROPERTIES LABELS "unit")

find_program(TS_CXX_FOR_TEST NAMES c++ g++ clang++)
add_test(NAME api.header
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/header_alone.sh ${PROJECT_SOURCE_DIR}/include ${CMAKE_C_COMPILER}
                 "${TS_CXX_FOR_TEST}")
set_tests_properties(api.header PROPERTIES LABELS "unit")
