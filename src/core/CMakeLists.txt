# Embed the default map (maps/office.pgm + .yaml) into the binary.
set(AG_DEFAULT_MAP_PGM "${AG_SOURCE_DIR}/maps/office.pgm")
set(AG_DEFAULT_MAP_YAML "${AG_SOURCE_DIR}/maps/office.yaml")
set(_embed "${CMAKE_CURRENT_BINARY_DIR}/default_map_data.cpp")
add_custom_command(
  OUTPUT ${_embed}
  COMMAND ${CMAKE_COMMAND} -DIN_PGM=${AG_DEFAULT_MAP_PGM} -DIN_YAML=${AG_DEFAULT_MAP_YAML} -DOUT=${_embed}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_map.cmake
  DEPENDS ${AG_DEFAULT_MAP_PGM} ${AG_DEFAULT_MAP_YAML} ${CMAKE_CURRENT_SOURCE_DIR}/embed_map.cmake
  COMMENT "Embedding default map")

# libspng (libspng-dev): PNG decoding and encoding with error codes, no stderr (image_io.cpp).
pkg_check_modules(SPNG REQUIRED IMPORTED_TARGET spng)
find_package(ZLIB REQUIRED) # crc32, to name the chunk whose CRC is wrong

add_library(ag_core STATIC
  params.cpp
  params_yaml.cpp
  fs_util.cpp
  map_io.cpp
  netpbm.cpp
  image_io.cpp
  preprocess.cpp
  voronoi.cpp
  rooms.cpp
  area_graph.cpp
  contacts.cpp
  area_neighbours.cpp
  polygon_valid.cpp
  grid_ops.cpp
  cell_classes.cpp
  pipeline.cpp
  eval.cpp
  result_json.cpp
  ${_embed})
target_include_directories(ag_core PUBLIC $<BUILD_INTERFACE:${AG_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ag_core
  PUBLIC nlohmann_json::nlohmann_json
  PRIVATE ag_warnings CGAL::CGAL ag_opencv yaml-cpp TBB::tbb GEOS::geos_c PkgConfig::SPNG ZLIB::ZLIB)
target_compile_definitions(ag_core PRIVATE CGAL_DISABLE_ROUNDING_MATH_CHECK)
