# ag_report: per-run report.html, sweeps (job planning + process runner), results table and gallery (issue 5).
add_library(ag_report STATIC
  html_util.cpp
  report_html.cpp
  sweep.cpp
  slurm.cpp
  compare.cpp
  gallery.cpp
  thumbnail.cpp)
target_include_directories(ag_report PUBLIC $<BUILD_INTERFACE:${AG_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(ag_report
  PUBLIC ag_core nlohmann_json::nlohmann_json
  PRIVATE ag_warnings ag_opencv Threads::Threads)
