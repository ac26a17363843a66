# SPDX-License-Identifier: GPL-3.0-or-later
# libtrisurf: the public API (include/trisurf/) as a shared library (libtrisurf.so.<ABI>) and a static
# one (libtrisurf.a), built from position-independent copies of the layers with hidden visibility, so
# that only the functions marked TRISURF_API are exported. The trisurf program and the tests keep
# linking the non-PIC static layers (ts_base, ts_core, ts_io, ts_api). Included from the root
# CMakeLists.txt; the layering of the copies is the same (each sees only its folder and those below).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# One position-independent object library per layer, from the same sources as the static layer.
function(ts_pic_layer name from)
  get_target_property(srcs ${from} SOURCES)
  add_library(${name} OBJECT ${srcs})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON C_VISIBILITY_PRESET hidden
                                           VISIBILITY_INLINES_HIDDEN ON)
  target_include_directories(${name} PRIVATE ${ARGN})
  target_link_libraries(${name} PRIVATE GSL::gsl)
  add_dependencies(${name} ts_version)
endfunction()

set(TS_GEN ${CMAKE_CURRENT_BINARY_DIR}/generated)
ts_pic_layer(ts_base_pic ts_base src/base ${TS_GEN})
ts_pic_layer(ts_core_pic ts_core src/core src/base ${TS_GEN})
ts_pic_layer(ts_io_pic ts_io src/io src/core src/base ${TS_GEN})
target_link_libraries(ts_io_pic PRIVATE PkgConfig::CONFUSE LibXml2::LibXml2 ZLIB::ZLIB)
ts_pic_layer(ts_api_pic ts_api include src/api src/io src/core src/base ${TS_GEN})
target_compile_definitions(ts_api_pic PRIVATE TRISURF_BUILDING_SHARED)

set(TS_PIC_OBJECTS $<TARGET_OBJECTS:ts_base_pic> $<TARGET_OBJECTS:ts_core_pic> $<TARGET_OBJECTS:ts_io_pic>
    $<TARGET_OBJECTS:ts_api_pic>)
set(TS_LIB_DEPS GSL::gsl PkgConfig::CONFUSE LibXml2::LibXml2 ZLIB::ZLIB Threads::Threads)
if(MATH_LIBRARY)
  list(APPEND TS_LIB_DEPS m)
endif()

add_library(trisurf_shared SHARED ${TS_PIC_OBJECTS})
set_target_properties(trisurf_shared PROPERTIES OUTPUT_NAME trisurf EXPORT_NAME trisurf
                      VERSION ${PROJECT_VERSION} SOVERSION ${TRISURF_ABI_VERSION}
                      C_VISIBILITY_PRESET hidden)
target_link_libraries(trisurf_shared PRIVATE ${TS_LIB_DEPS})
if(CMAKE_C_COMPILER_ID MATCHES "GNU|Clang")
  # every symbol resolved at link time: a missing dependency fails here, not in a user's program
  target_link_options(trisurf_shared PRIVATE -Wl,--no-undefined)
  # A version script made from the header's TRISURF_API declarations: the exported names are exactly
  # the API's, versioned TRISURF_<ABI>. Hidden visibility alone is not enough: GCC gives the load-time
  # dispatchers of the multiversioned kernels (TS_HOT, target_clones) default visibility.
  file(STRINGS ${PROJECT_SOURCE_DIR}/include/trisurf/trisurf.h TS_API_LINES REGEX "^TRISURF_API ")
  set(TS_API_NAMES "")
  foreach(line ${TS_API_LINES})
    string(REGEX MATCH "([A-Za-z_][A-Za-z_0-9]*)\\(" m "${line}")
    string(REGEX REPLACE "\\($" "" fn "${m}")
    string(APPEND TS_API_NAMES "    ${fn};\n")
  endforeach()
  set(TS_VERSION_SCRIPT ${CMAKE_CURRENT_BINARY_DIR}/trisurf.map)
  file(WRITE ${TS_VERSION_SCRIPT} "TRISURF_${TRISURF_ABI_VERSION} {\n  global:\n${TS_API_NAMES}  local:\n    *;\n};\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/trisurf/trisurf.h)
  target_link_options(trisurf_shared PRIVATE -Wl,--version-script=${TS_VERSION_SCRIPT})
  set_property(TARGET trisurf_shared APPEND PROPERTY LINK_DEPENDS ${TS_VERSION_SCRIPT})
endif()

add_library(trisurf_static STATIC ${TS_PIC_OBJECTS})
set_target_properties(trisurf_static PROPERTIES OUTPUT_NAME trisurf EXPORT_NAME trisurf_static)
target_link_libraries(trisurf_static PRIVATE ${TS_LIB_DEPS})

foreach(t trisurf_shared trisurf_static)
  target_include_directories(${t} INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endforeach()
add_library(trisurf::trisurf ALIAS trisurf_shared)
add_library(trisurf::trisurf_static ALIAS trisurf_static)

# cmake --install (the program: root CMakeLists.txt): the libraries, the headers, the CMake package and the pkg-config file.
set(TS_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/trisurf)
install(TARGETS trisurf_shared EXPORT trisurfTargets
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS trisurf_static EXPORT trisurfStaticTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/trisurf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(EXPORT trisurfTargets NAMESPACE trisurf:: DESTINATION ${TS_CMAKE_DIR})
install(EXPORT trisurfStaticTargets NAMESPACE trisurf:: DESTINATION ${TS_CMAKE_DIR})
configure_package_config_file(cmake/trisurfConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/trisurfConfig.cmake
                              INSTALL_DESTINATION ${TS_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/trisurfConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trisurfConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/trisurfConfigVersion.cmake
        DESTINATION ${TS_CMAKE_DIR})
# pkg-config: relocatable (the prefix is found from the file's own place, ${pcfiledir})
file(RELATIVE_PATH TS_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" TS_PC_TO_PREFIX "${TS_PC_TO_PREFIX}")
configure_file(cmake/trisurf.pc.in ${CMAKE_CURRENT_BINARY_DIR}/trisurf.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/trisurf.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
