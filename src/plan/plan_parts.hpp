#pragma once
// Private declarations shared by the query sources of src/plan (issue 14: one file per concern): the query ends
// (query_ends.cpp), the search over the Passage Graph (passage_search.cpp), the planners (planner_grid.cpp,
// planner_astar.cpp, planner_voronoi.cpp) and path shortening (shorten.cpp). planPath (plan.cpp) dispatches.
#include "plan_internal.hpp"

#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ag::plan_detail {

struct NodeCost {
    int32_t node;
    float cost; ///< [m]
};

inline void appendPoint(std::vector<Point2> &out, Point2 p) {
    if (out.empty() || out.back() != p) {
        out.push_back(p);
    }
}

inline void appendPoints(std::vector<Point2> &out, const std::vector<Point2> &pts, bool reversed = false) {
    if (reversed) {
        for (auto it = pts.rbegin(); it != pts.rend(); ++it) {
            appendPoint(out, *it);
        }
    } else {
        for (const Point2 &p : pts) {
            appendPoint(out, p);
        }
    }
}

inline void appendCells(std::vector<Point2> &out, const PlanGrid &g, const std::vector<int32_t> &cells,
                        bool reversed = false) {
    if (reversed) {
        for (auto it = cells.rbegin(); it != cells.rend(); ++it) {
            appendPoint(out, cellCentre(g, *it));
        }
    } else {
        for (const int32_t c : cells) {
            appendPoint(out, cellCentre(g, c));
        }
    }
}

inline std::string fmtPt(const PlanGrid &g, int32_t cell) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%d, %d)", cell % g.meta.width, cell / g.meta.width);
    return buf;
}

/// A query's cells: the start and goal cells and, for an end outside every area, the area cell it is joined to.
struct Endpoints {
    int32_t s = -1;  ///< start cell
    int32_t g = -1;  ///< goal cell
    int32_t s1 = -1; ///< start area cell (after joining)
    int32_t g1 = -1;
    std::vector<int32_t> prefix; ///< s .. s1
    std::vector<int32_t> suffix; ///< g .. g1 (reverse it to append)
};

// --- query ends (query_ends.cpp)

/// A cell outside every area is joined to the nearest area cell it can reach (grid Dijkstra over free space).
/// @return the area cell, or -1 if none is reachable; `cells` runs from `cell` to it.
int32_t joinArea(const PlanGrid &g, int32_t cell, PlanWorkspace &ws, std::vector<int32_t> &cells);

/// Joins both query ends to the Topology Graph inside their areas (PlanParams::linkCandidates points tried each).
/// @return false (with the reason) if one end reaches no Topology point there.
bool linkEnds(const PlanGrid &g, const PassageGraph &pg, const Endpoints &ep, int candidates, PlanWorkspace &ws,
              TopoLink &ls, TopoLink &lg, std::string &why);

/// A query end closer to obstacles than the clearance `thr` that sees no Topology point climbs the clearance field
/// (at most PlanParams::climbSteps cells) until it has the clearance or sees the graph; the cells climbed go onto
/// `cells` and `cell` becomes the last of them.
void climbIfBlind(const PlanGrid &g, const PassageGraph &pg, int32_t &cell, std::vector<int32_t> &cells, float thr,
                  const PlanParams &params, PlanWorkspace &ws);

/// Puts the query points themselves at the ends of a path planned between cell centres.
void attachQueryPoints(const PlanGrid &grid, std::vector<Point2> &path, Point2 startPx, Point2 goalPx);

// --- the search over the Passage Graph (passage_search.cpp)

/// Whether the last grid search settled cell `c` (ws.g[c] is then its shortest distance) [c >= 0].
bool settledCell(const PlanWorkspace &ws, int32_t c);

/// The cells of an area's nodes (those that could be placed).
std::vector<int32_t> areaNodeCells(const PassageGraph &pg, int32_t area);

/// Grid search from `from` to all of `targets`, through the cells `allowed` admits (targets are always in).
/// A* towards the nearest target when there are at most `heuristicGoals` distinct ones (the octile distance to
/// the nearest is consistent, so every settled target has its shortest distance), else Dijkstra. Stops once all
/// are settled, at key `maxKey`, or after `maxSettled` cells; read the result with settledCell, ws.g, traceCells.
template <class Allowed>
void searchTargets(const PlanGrid &g, PlanWorkspace &ws, int32_t from, const std::vector<int32_t> &targets,
                   Allowed &&allowed, size_t heuristicGoals = 0, float maxKey = kInf,
                   int64_t maxSettled = std::numeric_limits<int64_t>::max()) {
    ensureGridBuffers(ws, g.traversable.size());
    const uint32_t ts = nextStamp(ws.target, ws.targetStamp);
    std::vector<int32_t> distinct;
    for (const int32_t c : targets) {
        if (ws.target[c] != ts) {
            ws.target[c] = ts;
            distinct.push_back(c);
        }
    }
    if (distinct.empty()) {
        return;
    }
    const bool guided = distinct.size() <= heuristicGoals;
    const int w = g.meta.width;
    gridSearch(
        g, ws, &from, nullptr, 1, [&](int32_t u) { return ws.target[u] == ts || allowed(u); },
        [&](int32_t u) {
            float h = guided ? kInf : 0.0f;
            for (size_t i = 0; guided && i < distinct.size(); ++i) {
                h = std::min(h, octile(u, distinct[i], w));
            }
            return h;
        },
        [&](int32_t u) { return ws.target[u] == ts; }, static_cast<int>(distinct.size()), maxKey, maxSettled);
}

/// The costs from a query end to the nodes of one area, in the area's node order: `cost(node, side)` gives a node's
/// [m] (side: sideOf the area), infinity for a node the end does not reach (left out).
template <class Cost> std::vector<NodeCost> areaNodeCosts(const PassageGraph &pg, int32_t area, Cost &&cost) {
    std::vector<NodeCost> out;
    for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
        const int32_t n = pg.areaNodes[k];
        const float c = cost(n, sideOf(pg.nodes[n], area));
        if (c < kInf) {
            out.push_back({n, c});
        }
    }
    return out;
}

/// Costs from a search tree (already run, in ws.g for grid or ws.pg for points) to the nodes of one area.
/// `extra` [m] is added to every cost.
std::vector<NodeCost> collectGridCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                       float extra);
std::vector<NodeCost> collectPointCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                        float extra);

/// Whether a same-area query whose direct path is `directPx` long should also search the Passage Graph.
bool worthRouteAround(const PassageGraph &pg, int32_t area, double directPx, Point2 a, Point2 b, double straightSlack);

/// A* over the Passage Graph from the virtual start (costs `fromStart`) to the virtual goal (`toGoal`).
/// @return node sequence with the edge used to enter each node (-1 for the first); empty if no route. `costM`
/// gets the route's cost (start cost + edges + goal cost) [m], infinity if there is none.
struct RouteStep {
    int32_t node;
    int32_t edge;
};

/// A* over the Passage Graph from the virtual start (costs `fromStart`) to the virtual goal (`toGoal`): the route's
/// nodes with the edge used to enter each (-1 for the first), empty if none; `costM` gets its cost [m].
std::vector<RouteStep> passageRoute(const PassageGraph &pg, const std::vector<NodeCost> &fromStart,
                                    const std::vector<NodeCost> &toGoal, Point2 goalPx, PlanWorkspace &ws,
                                    float &costM);

/// Appends the stored edge paths of a route (nodes after the first entered through route[i].edge).
void appendRoute(std::vector<Point2> &out, const PassageGraph &pg, const std::vector<RouteStep> &route);

// --- passage crossings (crossings.cpp)

/// How repairCrossings re-plans a path around the passage crossings of its route.
struct CrossingRepair {
    double reach = 0.0;         ///< a window reaches this far either side of a crossing: path length [px], or with
                                ///< byPoint path points; <= 0 = no repair
    bool byPoint = false;       ///< reach counts path points (astar: one a grid cell) instead of path length
    double maxSpan = 0.0;       ///< a merged window spans at most this (units of reach); 0 = no limit
    double maxDetour = 1.0;     ///< a window is searched only if its piece is longer than this x its chord, by one
                                ///< grid A* bounded by the piece's length / this ...
    double boundMarginPx = 0.0; ///< ... minus this [px]
    double minGainPx = 0.0;     ///< ... and only if it is longer than its chord by at least this [px]
    double cellsPerPx = 0.0;    ///< the search settles at most this x the piece's length [px] cells (0: no limit) ...
    int64_t maxCells = std::numeric_limits<int64_t>::max(); ///< ... and at most this many
    float heurWeight = 1.0f; ///< the search's heuristic weight (gridPath: > 1 breaks ties towards the window's end)
    /// If set: a window whose chord passes this segment test becomes its chord, without a grid search.
    std::function<bool(Point2, Point2)> straight;
};

/// The stretch of a path around one or more crossings: from position a to position b (units of
/// CrossingRepair::byPoint) and the areas of its passages.
struct CrossingWindow {
    double a;
    double b;
    std::vector<int32_t> areas;
    double last = 0.0; ///< position of its last crossing
};

/// One window per crossing of the route found on `mid` (`pos`: each point's position, reach either side of the
/// node's point), those that overlap merged into one inside all their areas, while the merged window spans at most
/// maxSpan (> 0): a crossing that would make it longer starts the next window, the two meeting halfway between
/// their crossings (so the cells a query's re-plans settle grow with its length, not with its square).
std::vector<CrossingWindow> crossingWindows(const PassageGraph &pg, const std::vector<RouteStep> &route,
                                            const std::vector<Point2> &mid, const std::vector<double> &pos,
                                            double reach, double maxSpan);

/// A grid path found for a window (cells from the cell of `a` to that of `b`) made the piece that replaces it.
using CrossingPiece = std::function<std::vector<Point2>(const std::vector<int32_t> &cells, Point2 a, Point2 b)>;

/// The route crosses each passage at its node; the grid path may cross it anywhere along the passage (a wide door,
/// a long contact) or cut past its corner. Around each node found on `mid`, a window of `how.reach` either side;
/// windows that overlap are one, inside all their nodes' areas. A window's piece longer than how.maxDetour x its
/// chord becomes the chord if that passes how.straight, else gets one grid A* inside its areas (bounds in `how`); a way
/// found becomes a piece (`piece`) that replaces the window's when shorter. Only ever shortens `mid`. `searchedEnds`
/// (if given) gets the two ends of every window whose search found a way.
void repairCrossings(const PlanGrid &g, const PassageGraph &pg, const std::vector<RouteStep> &route,
                     const CrossingRepair &how, PlanWorkspace &ws, std::vector<Point2> &mid, const CrossingPiece &piece,
                     std::vector<Point2> *searchedEnds = nullptr);

// --- the planners (planner_*.cpp)

/// Grid A* over the whole grid from s to t (ties broken by PlanParams::gridTieWeight), as the result `r` of a
/// planner that found no route (`why`).
PlanResult fallbackGrid(const PlanGrid &g, int32_t s, int32_t t, PlanWorkspace &ws, const PlanParams &params,
                        PlanResult r, const std::string &why);

/// The astar planner on its Passage Graph.
PlanResult planAStar(const PlanGrid &g, const PassageGraph &pg, Endpoints &ep, const PlanParams &params,
                     PlanWorkspace &ws);

/// The voronoi planner on its Passage Graph.
PlanResult planVoronoi(const PlanGrid &g, const PassageGraph &pg, Endpoints &ep, const PlanParams &params,
                       PlanWorkspace &ws);

} // namespace ag::plan_detail
