# ag_plan: planning grid, Passage Graph (astar / voronoi variants) and path queries (issue 4).
add_library(ag_plan STATIC
  plan_grid.cpp
  passage_graph.cpp
  plan.cpp
  query_ends.cpp
  passage_search.cpp
  crossings.cpp
  planner_grid.cpp
  planner_astar.cpp
  planner_voronoi.cpp
  shorten.cpp
  planning.cpp
  plan_bench.cpp
  plan_json.cpp)
target_include_directories(ag_plan PUBLIC $<BUILD_INTERFACE:${AG_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ag_plan PUBLIC ag_core PRIVATE ag_warnings TBB::tbb) # TBB: the bent-edge checks of the voronoi build
