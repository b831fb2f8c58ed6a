#pragma once
/// @file cell_classes.hpp
/// What each map cell shows in a figure: free space, the building's walls and obstacles (occupied or unknown, as
/// the map has them) and the space outside the building. Computed once in the pipeline (after step 3, which gives
/// the mapped region's boundary); the `map` layer only reads it.
#include "ag/params.hpp"
#include "ag/types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ag {

/// Figure class of a cell.
enum class CellClass : uint8_t { kFree = 0, kOccupied = 1, kUnknown = 2, kOutside = 3 };

/// Per-cell classes of a map, row-major like `OccupancyGrid::cells`.
struct CellClasses {
    int width = 0;
    int height = 0;
    std::vector<CellClass> cells; ///< size width * height (empty for an empty map)
    std::array<long, 4> count{};  ///< cells per class, indexed by CellClass
    int wallBandCells = 0;        ///< the wall band used (p.wallBandM in cells, rounded) [cells]
    [[nodiscard]] long of(CellClass c) const { return count[static_cast<size_t>(c)]; }
    bool operator==(const CellClasses &) const = default;
};

/// Classifies every cell of `grid`. A non-free cell is *outside* when it lies farther than `p.wallBandM` (rounded to
/// cells, chessboard metric) from every free cell inside the mapped region (so the building keeps walls of that
/// thickness where the map draws none, and thinner walls as drawn), and is reached, through such cells of its own
/// map class and grey (4-neighbours), from one that is on the map border (and two bands from free space, so no wall
/// cut by the image edge) or lies farther than `p.thickestObstacleM / 2` from free space (a courtyard, an unmapped
/// part: thicker than any wall or cupboard). A wall outline of another class or grey stops it, so what the map draws
/// behind it stays. Free cells stay free; all other cells keep the map's class. A map without free space in the
/// mapped region keeps its classes.
/// @param[in] grid the map as loaded
/// @param[in] boundary outline(s) of the mapped region (VoronoiResult::boundary) [px]; empty = the whole map
/// @param[in] p map parameters (wallBandM)
CellClasses classifyCells(const OccupancyGrid &grid, const std::vector<Ring> &boundary, const MapParams &p);

/// Cells whose centre lies inside `rings` (even-odd rule over all rings, so holes are holes), row-major, 1 = inside.
/// Scanline fill at the cell centres' rows.
std::vector<uint8_t> rasterizeRings(const std::vector<Ring> &rings, int width, int height);

} // namespace ag
