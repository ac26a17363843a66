# SPDX-License-Identifier: GPL-3.0-or-later
# install.package: cmake --install into a temporary prefix, then build the external program consumer.c
# against the installed tree with find_package(trisurf) (shared and static) and with pkg-config (shared
# and static) after moving the prefix elsewhere, and run each on a small tape (install.sh says what is
# checked). Not registered in sanitizer builds: the installed libraries are then instrumented and an
# uninstrumented program cannot load them.
if(NOT TS_SANITIZE)
  add_test(NAME install.package
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_COMMAND} ${CMAKE_C_COMPILER})
  set_tests_properties(install.package PROPERTIES LABELS "install" TIMEOUT 300)
endif()
