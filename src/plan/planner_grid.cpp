// The grid planner (grid A* over the whole planning grid), also the other planners' fallback.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace ag::plan_detail {

PlanResult fallbackGrid(const PlanGrid &g, int32_t s, int32_t t, PlanWorkspace &ws, const PlanParams &params,
                        PlanResult r, const std::string &why) {
    // Ties on f broken towards the goal (PlanParams::gridTieWeight): the path is at most that much over grid A*'s,
    // and the search settles fewer cells than the grid planner's on open floor.
    std::vector<int32_t> cells;
    r.path.clear();
    if (gridPath(
            g, s, t, ws, [](int32_t) { return true; }, cells, kInf, std::numeric_limits<int64_t>::max(),
            static_cast<float>(params.gridTieWeight))) {
        appendCells(r.path, g, cells);
    }
    r.found = !r.path.empty();
    r.fallback = true;
    r.note = why + "; fell back to grid A* on the whole grid";
    return r;
}

} // namespace ag::plan_detail

namespace ag {

using namespace plan_detail;

std::vector<Point2> gridAStar(const PlanGrid &grid, int32_t startCell, int32_t goalCell, PlanWorkspace &ws) {
    std::vector<int32_t> cells;
    std::vector<Point2> out;
    if (gridPath(
            grid, startCell, goalCell, ws, [](int32_t) { return true; }, cells)) {
        appendCells(out, grid, cells);
    }
    return out;
}

} // namespace ag
