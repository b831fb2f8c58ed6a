add_executable(areagraph
  main.cpp
  cmd_run.cpp
  cmd_eval.cpp
  cmd_plan.cpp
  cmd_sweep.cpp
  figure_flags.cpp
  map_flags.cpp)
target_link_libraries(areagraph PRIVATE ag_warnings ag_core ag_plan ag_render ag_export ag_report CLI11::CLI11 TBB::tbb)
