// Path queries on the planning grid and the Passage Graph: planPath checks the ends and dispatches to a planner
// (planner_grid.cpp, planner_astar.cpp, planner_voronoi.cpp); the query ends are in query_ends.cpp, the search over
// the Passage Graph in passage_search.cpp, path shortening in shorten.cpp. Also the path checks (segment walk,
// areas crossed, length).
//
// A Passage Graph query (paper, step 6) adds the start and the goal as virtual passages of their areas: their
// costs to every passage of their area come from one search inside that area, then A* runs on the Passage Graph,
// and the path is the concatenation of the stored edge paths. Same-area queries are planned directly inside the
// area. Everything a query touches is a flat array reused through PlanWorkspace.
#include "ag/plan.hpp"

#include "ag/errors.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace ag {

using namespace plan_detail;

PlanResult planPath(PlannerKind kind, const PlanGrid &grid, const PassageGraph *graph, Point2 startPx, Point2 goalPx,
                    const PlanParams &params, PlanWorkspace &ws) {
    if (kind != PlannerKind::kGrid && (graph == nullptr || graph->kind != kind)) {
        throw InternalError(std::string("plan: planner ") + plannerName(kind) + " needs its Passage Graph");
    }
    const int32_t s = queryCell(grid, startPx, "start");
    const int32_t t = queryCell(grid, goalPx, "goal");
    const auto t0 = std::chrono::steady_clock::now();
    PlanResult r;
    r.planner = kind;
    // A short pair (ends at most plan.short_query_m apart) first tries grid A* within plan.short_query_cells.
    std::vector<int32_t> shortCells;
    auto shortPair = [&] {
        return params.shortQueryCells > 0 && dist(startPx, goalPx) * grid.meta.resolutionM <= params.shortQueryM &&
               gridPath(
                   grid, s, t, ws, [](int32_t) { return true; }, shortCells,
                   params.shortQueryDetour > 0.0 ? static_cast<float>(params.shortQueryDetour * params.gridTieWeight *
                                                                      octile(s, t, grid.meta.width))
                                                 : kInf,
                   static_cast<int64_t>(params.shortQueryCells), static_cast<float>(params.gridTieWeight));
    };
    // A pair whose ends see each other (the shortcut test shortening uses) is the straight segment: nothing is
    // shorter, and one segment walk costs less than the grid A* it replaces, which settles at least the cells
    // along that line (the pairs where grid A* is fastest).
    auto straightPair = [&] {
        if (!params.straightPairs) {
            return false;
        }
        const Point2 a = cellCentre(grid, s);
        const Point2 b = cellCentre(grid, t);
        const float ca = grid.clearancePx[s];
        const float cb = grid.clearancePx[t];
        return segmentOk(grid, a, b, ca, cb, static_cast<float>(params.minClearanceM / grid.meta.resolutionM),
                         EndRamp{a, b, ca, cb});
    };
    if (kind == PlannerKind::kGrid) {
        r.path = gridAStar(grid, s, t, ws);
        r.found = !r.path.empty();
        if (!r.found) {
            r.note = "goal unreachable from start";
        }
    } else if (grid.component[s] != grid.component[t]) {
        r.note = "goal unreachable from start (different connected components of free space)";
    } else if (straightPair()) {
        r.path = {cellCentre(grid, s), cellCentre(grid, t)};
        r.found = true;
    } else if (shortPair()) {
        // Grid A* found the goal within a few cells: faster than joining the Passage Graph would be.
        appendCells(r.path, grid, shortCells);
        r.found = true;
    } else {
        Endpoints ep;
        ep.s = s;
        ep.g = t;
        ep.s1 = joinArea(grid, s, ws, ep.prefix);
        ep.g1 = joinArea(grid, t, ws, ep.suffix);
        if (ep.s1 < 0 || ep.g1 < 0) {
            r = fallbackGrid(grid, s, t, ws, params, r,
                             std::string("the ") + (ep.s1 < 0 ? "start " + fmtPt(grid, s) : "goal " + fmtPt(grid, t)) +
                                 " cannot reach any area");
        } else if (kind == PlannerKind::kAStar) {
            r = planAStar(grid, *graph, ep, params, ws);
        } else {
            r = planVoronoi(grid, *graph, ep, params, ws);
        }
        r.planner = kind;
        if (!r.found && r.note.empty()) {
            r.note = "goal unreachable from start";
        }
    }
    if (r.found) {
        attachQueryPoints(grid, r.path, startPx, goalPx);
        r.lengthM = polylineLengthPx(r.path) * grid.meta.resolutionM;
        r.areas = areasAlong(grid, r.path);
    }
    r.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return r;
}

bool segmentTraversable(const PlanGrid &grid, Point2 a, Point2 b) {
    if (!endsInside(grid.meta, a, b)) {
        return false;
    }
    // As in segmentOk: the clearance field says how far on every cell is still traversable.
    const double sure = leastTraversableClearancePx(grid);
    return walkSegmentSkipping(a, b, [&](int c, int r) -> double {
        const int32_t idx = grid.index(c, r);
        return grid.traversable[idx] == 0 ? -1.0 : clearanceSkip(grid.clearancePx[idx], sure);
    });
}

std::vector<int32_t> areasAlong(const PlanGrid &grid, const std::vector<Point2> &path) {
    std::vector<int32_t> out;
    const MapMeta &m = grid.meta;
    auto visit = [&](int c, int r) {
        if (m.inside(c, r)) {
            const int32_t a = grid.labels[grid.index(c, r)];
            if (a >= 0 && std::find(out.begin(), out.end(), a) == out.end()) {
                out.push_back(a);
            }
        }
        return true;
    };
    if (path.size() == 1) {
        walkSegment(path[0], path[0], visit);
    }
    // Cells closer than labelRunPx to q cannot carry another label (with 2.5 px for the cell spans), so the walk
    // jumps over them. That holds along a path through traversable cells (a label change on it is a border of
    // traversable cells); at a blocked cell the walk goes cell by cell.
    const bool skip = grid.labelRunPx.size() == grid.labels.size();
    for (size_t i = 1; i < path.size(); ++i) {
        if (!skip) {
            walkSegment(path[i - 1], path[i], visit);
            continue;
        }
        walkSegmentSkipping(path[i - 1], path[i], [&](int c, int r) -> double {
            visit(c, r);
            if (!m.inside(c, r) || grid.traversable[grid.index(c, r)] == 0) {
                return 0.0;
            }
            const double run = grid.labelRunPx[grid.index(c, r)] - 2.5;
            return run >= 2.0 ? run : 0.0;
        });
    }
    return out;
}

double polylineLengthPx(const std::vector<Point2> &path) {
    double len = 0.0;
    for (size_t i = 1; i < path.size(); ++i) {
        const double dx = path[i].x - path[i - 1].x;
        const double dy = path[i].y - path[i - 1].y;
        len += std::sqrt(dx * dx + dy * dy);
    }
    return len;
}

} // namespace ag
