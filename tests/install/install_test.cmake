# Installs the build (BUILD_DIR) into a temporary prefix, configures and builds tests/install/example against the
# installed package, runs it on the embedded map and checks its output (issue 16). Called by ctest:
#   cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... -DCXX=... -P install_test.cmake
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_out "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
foreach(f bin/areagraph include/ag/pipeline.hpp include/ag/map_io.hpp share/areagraph/styles/paper.yaml
          lib/cmake/areagraph/areagraphConfig.cmake lib/cmake/areagraph/areagraphTargets.cmake)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
run("installed areagraph --help" "${prefix}/bin/areagraph" --help)

# The example, configured with nothing but the prefix (no access to the source or build tree).
run("configure the example" ${CMAKE_COMMAND} -S "${SOURCE_DIR}/tests/install/example" -B "${WORK_DIR}/example"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CXX}
    "-DCMAKE_EXE_LINKER_FLAGS=${LINK_FLAGS}")
run("build the example" ${CMAKE_COMMAND} --build "${WORK_DIR}/example" -j2)
run("run the example" "${WORK_DIR}/example/print_areas")
string(REGEX MATCHALL "area [0-9]+: (room|corridor|pocket|sliver|unknown), [0-9.]+ m2" lines "${last_out}")
list(LENGTH lines n)
if(n LESS 5)
  message(FATAL_ERROR "the example printed ${n} areas for the embedded office map:\n${last_out}")
endif()
message(STATUS "installed package works: the example printed ${n} areas")
file(REMOVE_RECURSE "${WORK_DIR}")
