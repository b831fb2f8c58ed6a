# ag_report: filled in by its issue; an interface target until then.
add_library(ag_report INTERFACE)
target_link_libraries(ag_report INTERFACE ag_core)
