# ag_report: per-run report.html, sweeps (job planning + process runner), results table and gallery (issue 5).
# The pages' markup, stylesheets and scripts are mustache templates in templates/, embedded at build time and
# rendered with kainjow::mustache (issue 16), so the binary writes self-contained pages without any file beside it.
set(_templates base.css report.html.mustache report.css report.js plan_document.mustache object_table.mustache
               row.mustache gallery.html.mustache gallery_grid.mustache gallery_jobs.mustache
               gallery_job_rows.mustache gallery.css gallery.js)
list(TRANSFORM _templates PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/templates/)
set(_templates_cpp "${CMAKE_CURRENT_BINARY_DIR}/templates_data.cpp")
set(_templates_hpp "${CMAKE_CURRENT_BINARY_DIR}/templates_data.hpp")
ag_embed_text(${_templates_cpp} ${_templates_hpp} ag::report::embedded TemplateText kTemplates kTemplateCount NAME
              "Embedding report and gallery templates" ${_templates})

add_library(ag_report STATIC
  html_util.cpp
  template.cpp
  report_html.cpp
  sweep.cpp
  slurm.cpp
  compare.cpp
  gallery.cpp
  thumbnail.cpp
  ${_templates_cpp}
  ${_templates_hpp})
target_include_directories(ag_report PUBLIC $<BUILD_INTERFACE:${AG_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                           PRIVATE ${CMAKE_CURRENT_BINARY_DIR} ${KAINJOW_MUSTACHE_INCLUDE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(ag_report
  PUBLIC ag_core nlohmann_json::nlohmann_json
  PRIVATE ag_warnings ag_opencv Threads::Threads)
