#pragma once
/// @file preprocess.hpp
/// Step 1: denoising of the occupancy grid.
#include "ag/params.hpp"
#include "ag/types.hpp"

namespace ag {

struct CleanGrid {
    OccupancyGrid grid;    ///< the denoised grid (specks turned free)
    int specksRemoved = 0; ///< obstacle components removed
    long cellsCleared = 0; ///< cells turned free
    long freeCells = 0;
    long obstacleCells = 0;
};

/// Removes obstacle components (8-connected) not larger than p.speckMaxAreaM2 that touch free space.
/// Unknown cells become obstacles when `unknownIsObstacle`.
CleanGrid preprocess(const OccupancyGrid &grid, const PreprocessParams &p, bool unknownIsObstacle);

} // namespace ag
