# ag_plan: filled in by its issue; an interface target until then.
add_library(ag_plan INTERFACE)
target_link_libraries(ag_plan INTERFACE ag_core)
