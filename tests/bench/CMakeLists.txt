find_package(benchmark REQUIRED)
add_executable(ag_bench bench_pipeline.cpp)
target_link_libraries(ag_bench PRIVATE ag_warnings ag_core ag_opencv benchmark::benchmark)
target_compile_definitions(ag_bench PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}")

# Rendering (issue 3): all layers of a ~4 MP map; ratio vs PNG-encoding the bare map, same run.
add_executable(ag_bench_render bench_render.cpp)
target_link_libraries(ag_bench_render PRIVATE ag_warnings ag_render ag_report benchmark::benchmark)
target_compile_definitions(ag_bench_render PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}")

# Sweeps (issue 5): 3 x 3 sweep on a ~1 MP map, -j 2 vs -j 1 in the same run (spawns the areagraph binary).
add_executable(ag_bench_sweep bench_sweep.cpp)
target_link_libraries(ag_bench_sweep PRIVATE ag_warnings ag_core benchmark::benchmark)
target_compile_definitions(ag_bench_sweep PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}" AG_CLI="$<TARGET_FILE:areagraph>")
add_dependencies(ag_bench_sweep areagraph)

# Planning (issue 4): Passage Graph build on ~1 MP, grid / astar / voronoi queries on ~4 MP, ratios in one run.
add_executable(ag_bench_plan bench_plan.cpp)
target_link_libraries(ag_bench_plan PRIVATE ag_warnings ag_plan benchmark::benchmark)
target_compile_definitions(ag_bench_plan PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}")

# Image I/O (issue 16): map load (PNG, PGM) and the label PNG round trip on ~4 MP.
add_executable(ag_bench_io bench_io.cpp)
target_link_libraries(ag_bench_io PRIVATE ag_warnings ag_core ag_opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(ag_bench_io PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}")

# Whole command (issues 13, 14): `areagraph run` with default outputs on the ROS maps and the office map; wall time,
# wall / logged pipeline total, and a distance-transform baseline of each map measured in the same run.
add_executable(ag_bench_run bench_run.cpp)
target_link_libraries(ag_bench_run PRIVATE ag_warnings ag_core ag_opencv benchmark::benchmark)
target_compile_definitions(ag_bench_run PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}" AG_CLI="$<TARGET_FILE:areagraph>")
add_dependencies(ag_bench_run areagraph)
