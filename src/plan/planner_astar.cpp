// The astar planner (issue 4): the query ends' grid costs to the passages of their areas, A* over the astar
// Passage Graph, and each passage crossing re-planned on the grid.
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

PlanResult planAStar(const PlanGrid &g, const PassageGraph &pg, Endpoints &ep, const PlanParams &params,
                     PlanWorkspace &ws) {
    PlanResult r;
    r.planner = PlannerKind::kAStar;
    const int32_t as = g.labels[ep.s1];
    const int32_t ag = g.labels[ep.g1];
    std::vector<int32_t> cells;
    auto finish = [&](std::vector<Point2> mid) {
        appendCells(r.path, g, ep.prefix);
        appendPoints(r.path, mid);
        appendCells(r.path, g, ep.suffix, true);
        r.found = true;
        return r;
    };
    const double res = g.meta.resolutionM;
    const bool fields = !pg.fields.empty();
    const int w = g.meta.width;
    auto areaSearch = [&](int32_t from, int32_t area) {
        searchTargets(g, ws, from, areaNodeCells(pg, area),
                      [&](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]); });
        return collectGridCosts(pg, area, ws, res, 0.0f);
    };
    // With distance fields: the cost from a cell to every node of its area is one lookup each.
    auto fieldCosts = [&](int32_t cell, int32_t area) {
        return areaNodeCosts(pg, area, [&](int32_t n, int side) {
            const float d = pg.fields[2 * static_cast<size_t>(n) + side].at(cell % w, cell / w);
            return d < kInf ? static_cast<float>(d * res) : kInf;
        });
    };
    // Steepest descent on a node's field from `cell` to the node (each step follows a Dijkstra tree edge).
    auto descend = [&](int32_t cell, int32_t node, int32_t area, std::vector<int32_t> &out) {
        return descendField(g, pg.fields[2 * static_cast<size_t>(node) + sideOf(pg.nodes[node], area)], cell, out);
    };
    std::vector<NodeCost> fromStart;
    std::vector<NodeCost> toGoal;
    float routeM = kInf;
    std::vector<RouteStep> route;
    bool routed = false;
    auto findRoute = [&] {
        fromStart = fields ? fieldCosts(ep.s1, as) : areaSearch(ep.s1, as);
        toGoal = fields ? fieldCosts(ep.g1, ag) : areaSearch(ep.g1, ag);
        route = passageRoute(pg, fromStart, toGoal, cellCentre(g, ep.g1), ws, routeM);
        routed = true;
    };
    // Same area: the direct path inside it. A route out through its passages and back can still be shorter
    // (an area bent around a wall with a gap), so unless the direct path is about straight, the Passage Graph is
    // searched as well and the shorter of the two taken.
    std::vector<Point2> direct;
    double directM = kInf;
    if (as == ag) {
        // With distance fields the route out and back costs a few lookups, so it is found first
        // (PlanParams::sameAreaRouteBound): a direct path no shorter than it loses to it anyway, so the search inside
        // the area stops at its length instead of running the area's whole detour (where the area's own way round
        // is much longer than the map's, that search settled more cells than grid A* on the whole map).
        float directBoundPx = kInf;
        if (fields && params.sameAreaRouteBound && pg.areaNodeOffset[as + 1] - pg.areaNodeOffset[as] >= 2) {
            findRoute();
            if (!route.empty()) {
                // The search prunes on its weighted f: a path of length D has f <= gridTieWeight x D on its way.
                directBoundPx = static_cast<float>(routeM / res * params.gridTieWeight * (1.0 + 1e-5));
            }
        }
        // Ties on f broken towards the goal (PlanParams::gridTieWeight): on open floor one shortest path is
        // followed instead of their whole parallelogram.
        double directPx = kInf;
        if (gridPath(
                g, ep.s1, ep.g1, ws, [&](int32_t u) { return usableInArea(pg, as, g.labels[u], pg.zone[u]); }, cells,
                directBoundPx, std::numeric_limits<int64_t>::max(), static_cast<float>(params.gridTieWeight))) {
            appendCells(direct, g, cells);
            directPx = polylineLengthPx(direct);
        }
        // The length guarantee against the whole map (as voronoi's): in an area that leaks (grid A* may leave it
        // where it touches another without a passage, PassageGraph::areaLeaks), a direct path longer than
        // maxDetour x its chord gets one grid A* on the whole map bounded by its length (or the route's, if that is
        // shorter or the direct path was cut off at it) / maxDetour; finding a way replaces it. In one that does
        // not, the direct path is the shortest inside the area already, and a way out runs through its passages,
        // which the Passage Graph search below compares.
        const double checkPx = std::min(directPx, static_cast<double>(directBoundPx));
        if (areaLeaks(pg, as) && checkPx < kInf &&
            checkPx > params.maxDetour * dist(cellCentre(g, ep.s1), cellCentre(g, ep.g1)) &&
            gridPath(
                g, ep.s1, ep.g1, ws, [](int32_t) { return true; }, cells,
                static_cast<float>(checkPx / params.maxDetour), static_cast<int64_t>(params.refineCells))) {
            direct.clear();
            appendCells(direct, g, cells);
            directPx = polylineLengthPx(direct);
        }
        if (!direct.empty()) {
            directM = directPx * res;
            if (!worthRouteAround(pg, as, directPx, cellCentre(g, ep.s1), cellCentre(g, ep.g1), params.straightSlack)) {
                return finish(std::move(direct));
            }
        }
    }
    if (!routed) {
        findRoute();
    }
    if (!direct.empty() && (route.empty() || routeM >= directM)) {
        return finish(std::move(direct));
    }
    if (route.empty()) {
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, "no route in the astar Passage Graph");
    }
    std::vector<Point2> mid;
    const PassageNode &first = pg.nodes[route.front().node];
    const PassageNode &last = pg.nodes[route.back().node];
    auto inArea = [&](int32_t area) {
        return [&, area](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]); };
    };
    if (fields ? !descend(ep.s1, route.front().node, as, cells)
               : !gridPath(g, ep.s1, first.cell, ws, inArea(as), cells)) {
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: start leg vanished");
    }
    appendCells(mid, g, cells);
    appendRoute(mid, pg, route);
    if (fields) {
        if (!descend(ep.g1, route.back().node, ag, cells)) {
            return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: goal leg vanished");
        }
        std::reverse(cells.begin(), cells.end());
    } else if (!gridPath(g, last.cell, ep.g1, ws, inArea(ag), cells)) {
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: goal leg vanished");
    }
    appendCells(mid, g, cells);
    // The route crosses each passage at its node; the grid path may cross it anywhere along the passage. Around
    // each node (PlanParams::astarCrossReplanM of path either side, counted in grid cells) one grid A* inside the
    // window's areas, shorter than the piece it replaces, finds where (repairCrossings).
    CrossingRepair how;
    how.reach = std::ceil(params.astarCrossReplanM / res);
    how.byPoint = true;
    how.maxSpan = std::ceil(params.crossWindowMaxM / res);
    how.boundMarginPx = 1e-3;
    how.cellsPerPx = params.astarCrossCellsPerPx;
    how.maxCells = params.refineCells;
    // Ties on f broken towards the window's end (a piece at most 0.1 % over the shortest; it replaces the window's
    // only when shorter): without this a window across open floor settles every cell of its shortest paths'
    // parallelogram, which the cell budget does not allow.
    how.heurWeight = static_cast<float>(params.gridTieWeight);
    repairCrossings(g, pg, route, how, ws, mid, [&](const std::vector<int32_t> &found, Point2, Point2) {
        std::vector<Point2> piece;
        appendCells(piece, g, found);
        return piece;
    });
    return finish(std::move(mid));
}

} // namespace ag::plan_detail
