// The search over the Passage Graph (issue 14): costs from a query end to the passages of its area, whether a
// same-area query should leave its area, A* from the virtual start to the virtual goal, and a route's path.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag::plan_detail {

/// Whether the last grid search settled cell `c` (ws.g[c] is then its shortest distance) [c >= 0].
bool settledCell(const PlanWorkspace &ws, int32_t c) {
    return ws.seen[c] == ws.stamp && ws.closed[c] == ws.stamp;
}

/// The cells of an area's nodes (those that could be placed).
std::vector<int32_t> areaNodeCells(const PassageGraph &pg, int32_t area) {
    std::vector<int32_t> out;
    for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
        const int32_t c = pg.nodes[pg.areaNodes[k]].cell;
        if (c >= 0) {
            out.push_back(c);
        }
    }
    return out;
}

/// Costs from a search tree (already run, in ws.g for grid or ws.pg for points) to the nodes of one area.
std::vector<NodeCost> collectGridCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                       float extra) {
    return areaNodeCosts(pg, area, [&](int32_t n, int) {
        const int32_t c = pg.nodes[n].cell;
        return c >= 0 && settledCell(ws, c) ? static_cast<float>(ws.g[c] * res) + extra : kInf;
    });
}

std::vector<NodeCost> collectPointCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                        float extra) {
    return areaNodeCosts(pg, area, [&](int32_t n, int side) {
        const int32_t tp = pg.nodes[n].port[side];
        if (tp < 0 || ws.pseen[tp] != ws.pstamp || ws.pclosed[tp] != ws.pstamp) {
            return kInf;
        }
        const double px = ws.pg[tp] + pg.portLengthPx[2 * static_cast<size_t>(n) + side];
        return static_cast<float>(px * res) + extra;
    });
}

/// Whether a same-area query whose direct path is `directPx` long should also search the Passage Graph: only if
/// the area has two passage sides to leave and re-enter by and the direct path is not about straight (longer than
/// PlanParams::straightSlack x the straight distance; a path within it is taken as it is).
bool worthRouteAround(const PassageGraph &pg, int32_t area, double directPx, Point2 a, Point2 b, double straightSlack) {
    return pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area] >= 2 && directPx > straightSlack * dist(a, b);
}

std::vector<RouteStep> passageRoute(const PassageGraph &pg, const std::vector<NodeCost> &fromStart,
                                    const std::vector<NodeCost> &toGoal, Point2 goalPx, PlanWorkspace &ws,
                                    float &costM) {
    costM = kInf;
    const auto n = static_cast<int32_t>(pg.nodes.size());
    const int32_t goalNode = n;
    ensurePointBuffers(ws, static_cast<size_t>(n) + 1);
    if (ws.scratch.size() < static_cast<size_t>(n) + 1) {
        ws.scratch.resize(static_cast<size_t>(n) + 1);
    }
    std::vector<int32_t> &parentEdge = ws.scratch;
    const uint32_t st = nextStamp(ws.pseen, ws.pstamp);
    if (st == 1) {
        std::fill(ws.pclosed.begin(), ws.pclosed.end(), 0u);
    }
    const uint32_t gt = nextStamp(ws.ptarget, ws.ptargetStamp);
    for (const NodeCost &t : toGoal) {
        ws.ptarget[t.node] = gt; // "has a cost to the virtual goal"
    }
    const double res = pg.meta.resolutionM;
    auto heur = [&](int32_t v) {
        return v == goalNode ? 0.0f : fastDist(pg.nodes[v].p, goalPx) * static_cast<float>(res);
    };
    auto seed = [&](auto &&push) {
        for (const NodeCost &s : fromStart) {
            if (!(ws.pseen[s.node] == st && ws.pg[s.node] <= s.cost)) {
                parentEdge[s.node] = -1;
            }
            push(s.node, s.cost);
        }
    };
    // The virtual goal is entered from the nodes with a cost to it; every other step is a Passage Graph edge.
    auto expand = [&](int32_t v, float gv, auto &&relax) {
        if (ws.ptarget[v] == gt) {
            for (const NodeCost &t : toGoal) {
                if (t.node == v && relax(goalNode, gv + t.cost)) {
                    parentEdge[goalNode] = -1;
                }
            }
        }
        for (int32_t k = pg.adjOffset[v]; k < pg.adjOffset[v + 1]; ++k) {
            const int32_t e = pg.adjEdge[k];
            const PassageEdge &edge = pg.edges[e];
            const int32_t u = edge.a == v ? edge.b : edge.a;
            if (relax(u, gv + static_cast<float>(edge.lengthM))) {
                parentEdge[u] = e;
            }
        }
    };
    const bool reached =
        bestFirstSearch(
            SearchArrays{ws.pg.data(), ws.pparent.data(), ws.pseen.data(), ws.pclosed.data(), st}, ws.heap, seed,
            expand, [](int32_t) { return true; }, heur, [goalNode](int32_t v) { return v == goalNode; }, 1) >= 0;
    std::vector<RouteStep> route;
    if (!reached) {
        return route;
    }
    costM = ws.pg[goalNode];
    for (int32_t v = ws.pparent[goalNode]; v >= 0; v = ws.pparent[v]) {
        route.push_back({v, parentEdge[v]});
    }
    std::reverse(route.begin(), route.end());
    return route;
}

/// Appends the stored edge paths of a route (nodes after the first entered through route[i].edge).
void appendRoute(std::vector<Point2> &out, const PassageGraph &pg, const std::vector<RouteStep> &route) {
    for (size_t i = 1; i < route.size(); ++i) {
        const PassageEdge &e = pg.edges[route[i].edge];
        appendPoints(out, edgePoints(pg, e), e.a != route[i - 1].node);
    }
}

} // namespace ag::plan_detail
