# libFuzzer targets (issue 6). Configure with CC=clang CXX=clang++ -DAG_BUILD_FUZZ=ON (usually together with
# -DAG_SANITIZE="address;undefined"); scripts/test.sh runs each on its seed corpus corpus/<name>/ for a bounded time.
function(ag_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ag_warnings ag_core)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction()

ag_add_fuzzer(map_image)  # image bytes -> ag::decodeMapImage
ag_add_fuzzer(map_yaml)   # ROS map YAML -> ag::loadMap
ag_add_fuzzer(config)     # config YAML -> ag::loadParamsYaml + ag::validate
ag_add_fuzzer(pipeline)   # small image bytes -> decodeMapImage -> runPipeline -> areagraph.json
