#pragma once
/// @file rosmap.hpp
/// The label image as a ROS map_server map: labels.pgm (8-bit binary PGM, rows top to bottom as in the
/// source image) and labels.yaml (same resolution and origin as the source map, mode raw, negate 0).
///
/// Value mapping: a cell of area k has value (k mod 254) + 1, so 1..254; every other cell (obstacle,
/// unknown, free but outside every area) is 0. 255 is never written. Up to 254 areas the value is
/// unique; beyond, ids wrap (labels.png keeps exact 16-bit ids). In raw mode map_server publishes the
/// value unchanged as the cell's data.
#include "ag/area_graph.hpp"

#include <cstdint>
#include <string>

namespace ag {

/// PGM value of area `id` (>= 0); 0 for id < 0.
uint8_t rosLabelValue(int32_t id);

/// labels.pgm bytes for `g` (size g.meta.width x g.meta.height).
/// @throws InternalError if g.labels is neither empty (then all 0) nor width * height long.
std::string labelsPgm(const AreaGraph &g);

/// labels.yaml text for a map with `meta`, pointing at `imageName` (relative to the YAML).
std::string labelsYaml(const MapMeta &meta, const std::string &imageName);

} // namespace ag
