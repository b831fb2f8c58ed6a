# ag_render: figure layers, Cairo/SVG canvases, styles. Links ag_core; Cairo/Pango/yaml-cpp stay private.
set(_styles
  ${AG_SOURCE_DIR}/styles/paper.yaml
  ${AG_SOURCE_DIR}/styles/debug.yaml
  ${AG_SOURCE_DIR}/styles/slides.yaml
  ${AG_SOURCE_DIR}/styles/test.yaml)
set(_styles_cpp "${CMAKE_CURRENT_BINARY_DIR}/styles_data.cpp")
ag_embed_text(${_styles_cpp} "" ag::render::embedded StyleText kStyles kStyleCount NAME_WE
              "Embedding built-in styles" ${_styles})

find_package(ZLIB REQUIRED) # adler32, crc32 for the figures' PNG writer

add_library(ag_render STATIC
  canvas.cpp
  png_writer.cpp
  cairo_canvas.cpp
  svg_canvas.cpp
  style_yaml.cpp
  layers.cpp
  colour_vision.cpp
  figure.cpp
  ${_styles_cpp})
target_include_directories(ag_render PUBLIC $<BUILD_INTERFACE:${AG_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ag_render
  PUBLIC ag_core
  PRIVATE ag_warnings PkgConfig::CAIRO PkgConfig::PANGOCAIRO yaml-cpp TBB::tbb ZLIB::ZLIB) # TBB: the figure files are rendered at once (figure.cpp)
