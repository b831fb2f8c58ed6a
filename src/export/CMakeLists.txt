# ag_export (issue 7): GeoJSON, osmAG, GraphML, dot and ROS label-map writers.
add_library(ag_export STATIC
  export.cpp
  geojson.cpp
  osmag.cpp
  graph_export.cpp
  rosmap.cpp)
target_link_libraries(ag_export
  PUBLIC ag_core ag_plan nlohmann_json::nlohmann_json
  PRIVATE ag_warnings pugixml::pugixml)
