// The grid planner (grid A* over the whole planning grid), also the other planners' fallback.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag::plan_detail {

PlanResult fallbackGrid(const PlanGrid &g, int32_t s, int32_t t, PlanWorkspace &ws, PlanResult r,
                        const std::string &why) {
    r.path = gridAStar(g, s, t, ws);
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
