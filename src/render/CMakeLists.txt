# ag_render: filled in by its issue; an interface target until then.
add_library(ag_render INTERFACE)
target_link_libraries(ag_render INTERFACE ag_core)
