find_package(benchmark REQUIRED)
add_executable(ag_bench bench_pipeline.cpp)
target_link_libraries(ag_bench PRIVATE ag_warnings ag_core benchmark::benchmark)
target_compile_definitions(ag_bench PRIVATE AG_SOURCE_DIR="${AG_SOURCE_DIR}")
