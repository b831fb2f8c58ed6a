#pragma once
/// @file area_neighbours.hpp
/// Which areas of an Area Graph are neighbours: the input of the figures' area colouring. Computed once in the
/// pipeline (after step 5, PipelineResult::areaNeighbours), so no figure or layer scans the label grid again.
#include "ag/area_graph.hpp"

#include <cstdint>
#include <vector>

namespace ag {

struct AreaNeighbours {
    /// Per area: the areas joined to it by a passage or listed in its Area::neighbours (ascending, no repeats).
    /// Such areas never share a fill colour.
    std::vector<std::vector<int32_t>> joined;
    /// Per area: the areas facing it across a wall up to `facingWallM` thick (the next other label along a row or a
    /// column of the label grid within that many cells; ascending, no repeats; joined areas may be listed too).
    /// They may share a fill colour but should not look alike.
    std::vector<std::vector<int32_t>> facing;
    bool operator==(const AreaNeighbours &) const = default;
};

/// Neighbours of every area of `graph`. `facingWallM` [m] is turned into cells with graph.meta (at least 2 cells).
AreaNeighbours findAreaNeighbours(const AreaGraph &graph, double facingWallM = 0.5);

} // namespace ag
