# ag_floorgen: seeded synthetic floor plans with room ground truth (test data generator, see README.md).
add_library(ag_floorgen_lib STATIC floorgen.cpp)
target_include_directories(ag_floorgen_lib PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(ag_floorgen_lib PUBLIC ag_opencv_imgcodecs nlohmann_json::nlohmann_json PRIVATE ag_warnings)

add_executable(ag_floorgen main.cpp)
target_link_libraries(ag_floorgen PRIVATE ag_warnings ag_floorgen_lib)

ag_add_test(floorgen_unit_tests unit
  floorgen_test.cpp
  LIBS ag_floorgen_lib)

# The CI share of the generated benchmark set: the pipeline on one map of each family.
ag_add_test(genset_e2e_tests e2e
  genset_quality_test.cpp
  LIBS ag_floorgen_lib)
