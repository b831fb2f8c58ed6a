find_package(GTest REQUIRED)
find_package(ZLIB REQUIRED) # the PNG writer's tests inflate its streams
include(GoogleTest)

# ag_add_test(NAME LABEL sources... [LIBS libs...]) : one gtest executable per part, labelled for ctest -L.
function(ag_add_test name label)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ag_warnings ag_core GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}"
                             AG_BINARY_DIR="${CMAKE_BINARY_DIR}" AG_CLI="$<TARGET_FILE:areagraph>")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

# --- core (issue 2) ---
ag_add_test(core_unit_tests unit
  unit/params_test.cpp
  unit/map_io_test.cpp
  unit/image_io_test.cpp
  unit/preprocess_test.cpp
  unit/voronoi_test.cpp
  unit/rooms_test.cpp
  unit/area_graph_test.cpp
  unit/eval_test.cpp
  LIBS CGAL::CGAL)
# voronoi_test checks the mesh's alpha filtration against CGAL::Alpha_shape_2 itself.
target_compile_definitions(core_unit_tests PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
ag_add_test(core_e2e_tests e2e
  e2e/pipeline_e2e_test.cpp
  e2e/cli_e2e_test.cpp)
add_dependencies(core_e2e_tests areagraph)

# The areagraph process's heap set-up (src/cli/heap_pages.hpp, header only).
ag_add_test(cli_unit_tests unit
  unit/heap_pages_test.cpp
  LIBS TBB::tbb)
target_include_directories(cli_unit_tests PRIVATE ${AG_SOURCE_DIR}/src/cli)

# --- CLI robustness (issue 6): bad-input catalogue, degenerate maps, atomic outputs, determinism ---
ag_add_test(cli_bad_input_tests e2e
  e2e/bad_input_test.cpp)
add_dependencies(cli_bad_input_tests areagraph)
# Every fuzz seed (tests/fuzz/corpus/NAME) through its fuzz target without libFuzzer, in every build.
foreach(_fz map_image map_yaml config pipeline)
  add_executable(fuzz_replay_${_fz} fuzz/fuzz_${_fz}.cpp fuzz/replay_main.cpp)
  target_link_libraries(fuzz_replay_${_fz} PRIVATE ag_warnings ag_core)
  target_include_directories(fuzz_replay_${_fz} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/fuzz)
  add_test(NAME fuzz_replay_${_fz} COMMAND fuzz_replay_${_fz} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${_fz})
  set_tests_properties(fuzz_replay_${_fz} PROPERTIES LABELS unit)
endforeach()

# --- planning (issue 4) ---
ag_add_test(plan_unit_tests unit
  unit/plan_test.cpp
  LIBS ag_plan)
# The unit tests compare the planners' private walks (src/plan/plan_internal.hpp) with references.
target_include_directories(plan_unit_tests PRIVATE ${AG_SOURCE_DIR}/src)
ag_add_test(plan_e2e_tests e2e
  e2e/plan_e2e_test.cpp
  LIBS ag_plan TBB::tbb) # TBB: a build on one thread against one on all
add_dependencies(plan_e2e_tests areagraph)

# --- exports (issue 7): GeoJSON, osmAG, GraphML, dot, ROS label map; round trips ---
ag_add_test(export_unit_tests unit
  unit/export_test.cpp
  LIBS ag_export pugixml::pugixml)
ag_add_test(export_e2e_tests e2e
  e2e/export_e2e_test.cpp
  LIBS ag_export pugixml::pugixml)
add_dependencies(export_e2e_tests areagraph)

# --- figures (issue 3): canvases, layers, styles on hand-built data; golden images on maps/office.yaml ---
ag_add_test(render_unit_tests unit
  unit/render_test.cpp
  unit/png_writer_test.cpp
  LIBS ag_render pugixml::pugixml ZLIB::ZLIB)
target_include_directories(render_unit_tests PRIVATE ${AG_SOURCE_DIR}/src) # render/png_writer.hpp
ag_add_test(render_golden_tests golden
  golden/golden_test.cpp
  golden/cli_figures_test.cpp
  LIBS ag_render pugixml::pugixml)
add_dependencies(render_golden_tests areagraph)

# --- reports, sweeps, galleries (issue 5): fixtures, fake job runner, real sweeps; headless Chromium ---
ag_add_test(report_e2e_tests e2e
  e2e/sweep_test.cpp
  LIBS ag_report)
add_dependencies(report_e2e_tests areagraph)

# --- sweeps on Slurm (issue 17): the generated batch scripts; a real single-node cluster (skips without one) ---
ag_add_test(slurm_unit_tests unit
  unit/slurm_script_test.cpp
  LIBS ag_report)
# --- the comparing gallery (issue 15, item 9): areas matched to a reference run; thumbnails and the pages'
# templates (issue 16) ---
ag_add_test(compare_unit_tests unit
  unit/compare_test.cpp
  unit/thumbnail_test.cpp
  unit/template_test.cpp
  LIBS ag_report)
target_include_directories(compare_unit_tests PRIVATE ${AG_SOURCE_DIR}/src)
ag_add_test(slurm_e2e_tests e2e
  e2e/slurm_test.cpp
  LIBS ag_report)
add_dependencies(slurm_e2e_tests areagraph)
add_subdirectory(browser)
add_subdirectory(gen)

if(AG_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# --- valid GIS polygons (issue 16): the repair step on hand-made outlines, and every writer's polygons on maps ---
ag_add_test(geometry_unit_tests unit
  unit/polygon_valid_test.cpp
  unit/grid_ops_test.cpp
  unit/cell_classes_test.cpp
  LIBS GEOS::geos_c)
target_include_directories(geometry_unit_tests PRIVATE ${AG_SOURCE_DIR}/src)
ag_add_test(gis_e2e_tests e2e
  e2e/gis_valid_test.cpp
  LIBS ag_export pugixml::pugixml GEOS::geos_c)

# --- install (issue 16): cmake --install into a temporary prefix, the README example built against it and run ---
# A sanitized or fuzzing build's libraries need the same runtime at the example's link.
set(_example_link "")
if(AG_SANITIZE)
  string(REPLACE ";" "," _san "${AG_SANITIZE}")
  set(_example_link "-fsanitize=${_san}")
endif()
if(AG_BUILD_FUZZ)
  set(_example_link "${_example_link} -fsanitize=fuzzer-no-link")
endif()
add_test(NAME install_package
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${AG_SOURCE_DIR}
                 "-DLINK_FLAGS=${_example_link}"
                 -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test -DCXX=${CMAKE_CXX_COMPILER}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install/install_test.cmake)
set_tests_properties(install_package PROPERTIES LABELS e2e TIMEOUT 900)
