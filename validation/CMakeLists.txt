# SPDX-License-Identifier: GPL-3.0-or-later
# The validation tool (issue 6; docs/validation.md, docs/accuracy.md). Built by default so that
# validation/run.sh and CI can regenerate the CSV files and charts.
add_library(ts_validation STATIC schemes.c vgeom.c spectrum.c vstats.c)
target_include_directories(ts_validation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ts_validation PUBLIC ts_core GSL::gsl)

add_executable(ts_validate ts_validate.c failmap.c scene.c ulm2fit.c)
target_link_libraries(ts_validate PRIVATE ts_validation ts_io ts_core)

# tests/unit/test_slow_kappa.c (defined by tests/CMakeLists.txt) uses the spectrum estimator.
if(TARGET test_slow_kappa)
  target_link_libraries(test_slow_kappa PRIVATE ts_validation)
endif()
