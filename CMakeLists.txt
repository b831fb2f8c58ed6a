cmake_minimum_required(VERSION 3.20)
project(areagraph VERSION 0.1.0 LANGUAGES C CXX)

option(AG_BUILD_TESTS "Build unit and end-to-end tests" ON)
option(AG_BUILD_BENCH "Build the benchmark program" ON)
option(AG_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(AG_WERROR "Treat warnings as errors" OFF)
set(AG_SANITIZE "" CACHE STRING "Sanitizers, e.g. address;undefined")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

find_package(CGAL REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(pugixml REQUIRED)
find_package(TBB REQUIRED)
find_package(GEOS 3.10 CONFIG REQUIRED) # polygon repair (GEOSMakeValidWithParams)
# Mustache templates of report.html and the sweep gallery (header-only: libkainjow-mustache-dev)
find_path(KAINJOW_MUSTACHE_INCLUDE_DIR kainjow/mustache.hpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo)

# OpenCV: only core/imgproc (and imgcodecs for test tools) are needed (Debian's per-module -dev packages ship no CMake config).
find_path(OpenCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
foreach(m core imgproc imgcodecs)
  find_library(OpenCV_${m}_LIB opencv_${m} REQUIRED)
endforeach()
add_library(ag_opencv INTERFACE)
target_include_directories(ag_opencv SYSTEM INTERFACE ${OpenCV_INCLUDE_DIR})
target_link_libraries(ag_opencv INTERFACE ${OpenCV_core_LIB} ${OpenCV_imgproc_LIB})
# imgcodecs only for test tools (ag_floorgen, ag_bench_io): linked into areagraph it loads ~140 more shared
# libraries (GDAL, GDCM, HEIF, ...) at every start (issue 15: start-up cost); images go through ag/image_io.hpp.
add_library(ag_opencv_imgcodecs INTERFACE)
target_link_libraries(ag_opencv_imgcodecs INTERFACE ag_opencv ${OpenCV_imgcodecs_LIB})

# Warnings and sanitizers for first-party targets.
add_library(ag_warnings INTERFACE)
target_compile_options(ag_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow $<$<BOOL:${AG_WERROR}>:-Werror>)
if(AG_SANITIZE)
  string(REPLACE ";" "," _san "${AG_SANITIZE}")
  add_compile_options(-fsanitize=${_san} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${_san})
endif()

set(AG_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

# ag_embed_text(CPP HPP NAMESPACE TYPE ARRAY COUNT NAME COMMENT FILES...): generates CPP (and HPP unless it is "")
# holding the text of FILES as {name, text} entries of ARRAY in NAMESPACE (src/embed_text.cmake; NAME is NAME_WE
# or NAME, how the entries are named), so the binary needs none of the files at run time.
function(ag_embed_text cpp hpp namespace type array count name comment)
  string(REPLACE ";" "|" _files "${ARGN}")
  add_custom_command(
    OUTPUT ${cpp} ${hpp}
    COMMAND ${CMAKE_COMMAND} "-DIN_FILES=${_files}" -DOUT=${cpp} -DOUT_HPP=${hpp} -DNAMESPACE=${namespace}
            -DTYPE=${type} -DARRAY=${array} -DCOUNT=${count} -DNAME=${name} -P ${AG_SOURCE_DIR}/src/embed_text.cmake
    DEPENDS ${ARGN} ${AG_SOURCE_DIR}/src/embed_text.cmake
    COMMENT "${comment}"
    VERBATIM)
endfunction()

include(GNUInstallDirs)

# libFuzzer: coverage instrumentation for every first-party target (tests/fuzz links the fuzzer runtime).
if(AG_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "AG_BUILD_FUZZ needs clang (CC=clang CXX=clang++)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

add_subdirectory(src/core)
add_subdirectory(src/plan)
add_subdirectory(src/render)
add_subdirectory(src/export)
add_subdirectory(src/report)
add_subdirectory(src/cli)

# --- install (issue 16): the tool, its styles, the public headers and a CMake package for C++ users ---
# find_package(areagraph) gives areagraph::core (maps, pipeline, results JSON), areagraph::plan (Passage Graph and
# planning), areagraph::export (GeoJSON, osmAG, GraphML, dot, ROS label maps), areagraph::render (figures) and
# areagraph::report (report.html, sweeps). The libraries are static, so their private dependencies are found again
# by areagraphConfig.cmake (find_dependency) for the link.
set_target_properties(ag_core PROPERTIES EXPORT_NAME core)
set_target_properties(ag_plan PROPERTIES EXPORT_NAME plan)
set_target_properties(ag_render PROPERTIES EXPORT_NAME render)
set_target_properties(ag_export PROPERTIES EXPORT_NAME export)
set_target_properties(ag_report PROPERTIES EXPORT_NAME report)
set_target_properties(ag_opencv PROPERTIES EXPORT_NAME opencv)
set_target_properties(ag_warnings PROPERTIES EXPORT_NAME warnings)
install(TARGETS areagraph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR} COMPONENT runtime)
install(TARGETS ag_core ag_plan ag_render ag_export ag_report ag_opencv ag_warnings
        EXPORT areagraphTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY include/ag DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev)
install(DIRECTORY styles/ DESTINATION ${CMAKE_INSTALL_DATADIR}/areagraph/styles COMPONENT runtime)
set(AG_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/areagraph)
install(EXPORT areagraphTargets NAMESPACE areagraph:: DESTINATION ${AG_CMAKE_DIR} COMPONENT dev)
include(CMakePackageConfigHelpers)
configure_package_config_file(src/areagraphConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/areagraphConfig.cmake
                              INSTALL_DESTINATION ${AG_CMAKE_DIR} PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/areagraphConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/areagraphConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/areagraphConfigVersion.cmake
        DESTINATION ${AG_CMAKE_DIR} COMPONENT dev)

# CPack: `cpack -G DEB` in the build folder gives areagraph_<version>_<arch>.deb (the tool, styles, headers,
# libraries and the CMake package; the -dev packages the package config finds are its dependencies).
set(CPACK_PACKAGE_NAME areagraph)
set(CPACK_PACKAGE_VENDOR "areagraph")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "Area Graph of 2D occupancy-grid maps: areas, passages, planning, figures, exports")
set(CPACK_PACKAGE_CONTACT "areagraph maintainers <areagraph@localhost>")
set(CPACK_GENERATOR DEB)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libcgal-dev, libgmp-dev, libmpfr-dev, libopencv-core-dev, libopencv-imgproc-dev, libopencv-imgcodecs-dev, \
libcairo2-dev, libpango1.0-dev, libpng-dev, libyaml-cpp-dev, nlohmann-json3-dev, libpugixml-dev, libtbb-dev, \
libgeos-dev, libspng-dev, fonts-dejavu-core")
include(CPack)

if(AG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(AG_BUILD_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
