#pragma once
// Programmatic floor plans for the geometry tests: walls as filled rectangles in metres.
#include "ag/types.hpp"

#include <cmath>

namespace ag::test {

/// A free map of w x h metres at `res` m/cell with a one-cell wall around it.
struct FloorPlan {
    OccupancyGrid g;
    FloorPlan(double wM, double hM, double res = 0.05) {
        g.meta.name = "plan";
        g.meta.resolutionM = res;
        g.meta.width = static_cast<int>(std::lround(wM / res));
        g.meta.height = static_cast<int>(std::lround(hM / res));
        g.cells.assign(static_cast<size_t>(g.meta.width) * g.meta.height, Cell::kFree);
        g.grey.assign(g.cells.size(), 254);
        wall(0, 0, wM, res);
        wall(0, hM - res, wM, hM);
        wall(0, 0, res, hM);
        wall(wM - res, 0, wM, hM);
    }
    /// Fills [x0,x1) x [y0,y1) metres (y down, like the image) with obstacle (or free).
    FloorPlan &wall(double x0, double y0, double x1, double y1, Cell v = Cell::kOccupied) {
        const double r = g.meta.resolutionM;
        for (int row = static_cast<int>(std::floor(y0 / r)); row < static_cast<int>(std::ceil(y1 / r)); ++row) {
            for (int c = static_cast<int>(std::floor(x0 / r)); c < static_cast<int>(std::ceil(x1 / r)); ++c) {
                if (g.meta.inside(c, row)) {
                    g.cells[static_cast<size_t>(row) * g.meta.width + c] = v;
                    g.grey[static_cast<size_t>(row) * g.meta.width + c] = v == Cell::kFree ? 254 : 0;
                }
            }
        }
        return *this;
    }
    FloorPlan &open(double x0, double y0, double x1, double y1) { return wall(x0, y0, x1, y1, Cell::kFree); }
};

/// Two 4 x 4 m rooms side by side, split by a 0.1 m wall at x = 4 with a door of `doorM` at y = 1.5.
inline OccupancyGrid twoRooms(double doorM = 0.9) {
    FloorPlan p(8.1, 4.0);
    p.wall(4.0, 0, 4.1, 4.0).open(4.0, 1.5, 4.1, 1.5 + doorM);
    return p.g;
}

/// A 2 m wide corridor (y 4..6) with three 4 x 4 m rooms above it, each with a 0.9 m door.
inline OccupancyGrid corridorWithRooms() {
    FloorPlan p(12.2, 6.0);
    p.wall(0, 4.0, 12.2, 4.1);
    for (double x : {4.0, 8.1}) {
        p.wall(x, 0, x + 0.1, 4.0);
    }
    for (double x : {1.5, 5.5, 9.5}) {
        p.open(x, 4.0, x + 0.9, 4.1);
    }
    return p.g;
}

/// A 1.25 m corridor (y 3.1..4.35) between four 3 m deep rooms above and four below, 4 m wide each, with
/// 1.2 m doors: doors about as wide as the corridor, so where a door meets the corridor the alpha disk just
/// fits (a junction that is not a room).
inline OccupancyGrid narrowCorridorWideDoors() {
    FloorPlan p(16.1, 7.45);
    p.wall(0, 3.0, 16.1, 3.1).wall(0, 4.35, 16.1, 4.45);
    for (double x : {4.0, 8.0, 12.0}) {
        p.wall(x, 0, x + 0.1, 3.0).wall(x, 4.45, x + 0.1, 7.45);
    }
    for (double x : {1.4, 5.4, 9.4, 13.4}) {
        p.open(x, 3.0, x + 1.2, 3.1).open(x + 0.6, 4.35, x + 1.8, 4.45);
    }
    return p.g;
}

} // namespace ag::test
