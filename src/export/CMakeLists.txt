# ag_export: filled in by its issue; an interface target until then.
add_library(ag_export INTERFACE)
target_link_libraries(ag_export INTERFACE ag_core)
