#pragma once
/// @file map_io.hpp
/// Loading occupancy maps (ROS map_server YAML + PGM/PNG, or bare images) and writing label images.
#include "ag/params.hpp"
#include "ag/types.hpp"

#include <string>

namespace ag {

/// Loads a map. `path` is a ROS map_server YAML or a bare PGM/PNG (grey, grey+alpha, RGB, RGBA, 8 or 16 bit).
/// For bare images the resolution is `resolutionM` if > 0, else `p.defaultResolutionM`; origin (0,0).
/// Pixel classification follows map_server "trinary" mode: p = (255 - v)/255 (or v/255 if negate);
/// p > occupied_thresh -> occupied, p < free_thresh -> free, else unknown. Transparent pixels are unknown.
/// @throws InputError naming the file/key; TooLargeError if the map exceeds p.maxMegapixels / memory.
OccupancyGrid loadMap(const std::string &path, const MapParams &p, double resolutionM = 0.0);

/// Decodes a bare image from memory (used by loadMap and the fuzzers). `name` is used in messages.
OccupancyGrid decodeMapImage(const std::string &bytes, const std::string &name, const MapParams &p, double resolutionM,
                             bool negate, double occupiedThresh, double freeThresh);

/// The embedded default map (one of maps/, compiled into the binary).
OccupancyGrid defaultMap(const MapParams &p);

/// Reads a ground-truth image as 8-bit grey (alpha/colour flattened). @throws InputError.
std::vector<uint8_t> loadGreyImage(const std::string &path, int &width, int &height);

/// Reads a 16-bit (or 8-bit) single-channel label image. @throws InputError.
std::vector<uint16_t> loadLabelImage(const std::string &path, int &width, int &height);

/// Encodes a 16-bit single-channel PNG in memory.
std::string encodeLabelPng(const std::vector<uint16_t> &labels, int width, int height);

} // namespace ag
