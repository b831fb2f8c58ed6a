#pragma once
/// @file grid_ops.hpp
/// Raster operations on plain cell masks that several stages need, done once by OpenCV (kept out of the headers):
/// the exact Euclidean distance transform and 4-connected component labelling.
#include <cstdint>
#include <vector>

namespace ag {

/// Distance from every cell centre to the nearest blocked cell's centre, exact Euclidean [px].
/// @param[in] blocked row-major, nonzero = blocked, size w * h
/// @return per cell; 0 on blocked cells, 1e10 everywhere when no cell is blocked
std::vector<float> distanceToBlocked(const std::vector<uint8_t> &blocked, int w, int h);

/// Component labels of a cell mask.
struct Components {
    std::vector<int32_t> id; ///< per cell its component, -1 outside the set
    int32_t count = 0;       ///< number of components
};

/// 4-connected components of the set cells of a mask, numbered 0, 1, ... in raster order of their first cell.
/// @param[in] mask row-major, nonzero = in the set, size w * h
Components components4(const std::vector<uint8_t> &mask, int w, int h);

} // namespace ag
