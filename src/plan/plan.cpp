// Path queries on the planning grid and the Passage Graph, and path shortening.
//
// A Passage Graph query (paper, step 6) adds the start and the goal as virtual passages of their areas: their
// costs to every passage of their area come from one search inside that area, then A* runs on the Passage Graph,
// and the path is the concatenation of the stored edge paths. Same-area queries are planned directly inside the
// area. Everything a query touches is a flat array reused through PlanWorkspace.
#include "ag/plan.hpp"

#include "ag/errors.hpp"
#include "plan_internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag {

using namespace plan_detail;

namespace {

struct NodeCost {
    int32_t node;
    float cost; ///< [m]
};

void appendPoint(std::vector<Point2> &out, Point2 p) {
    if (out.empty() || out.back() != p) {
        out.push_back(p);
    }
}

void appendPoints(std::vector<Point2> &out, const std::vector<Point2> &pts, bool reversed = false) {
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

void appendCells(std::vector<Point2> &out, const PlanGrid &g, const std::vector<int32_t> &cells,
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

std::string fmtPt(const PlanGrid &g, int32_t cell) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "(%d, %d)", cell % g.meta.width, cell / g.meta.width);
    return buf;
}

/// A cell outside every area is joined to the nearest area cell it can reach (grid Dijkstra over free space).
/// @return the area cell, or -1 if none is reachable; `cells` runs from `cell` to it.
int32_t joinArea(const PlanGrid &g, int32_t cell, PlanWorkspace &ws, std::vector<int32_t> &cells) {
    if (g.labels[cell] >= 0) {
        cells.assign(1, cell);
        return cell;
    }
    const int32_t hit = gridSearch(
        g, ws, &cell, nullptr, 1, [](int32_t) { return true; }, [](int32_t) { return 0.0f; },
        [&](int32_t u) { return g.labels[u] >= 0; }, 1);
    if (hit < 0) {
        cells.clear();
        return -1;
    }
    traceCells(ws, hit, cells);
    return hit;
}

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

/// Costs from a search tree (already run, in ws.g for grid or ws.pg for points) to the nodes of one area.
std::vector<NodeCost> collectGridCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                       float extra) {
    std::vector<NodeCost> out;
    for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
        const int32_t n = pg.areaNodes[k];
        const int32_t c = pg.nodes[n].cell;
        if (c >= 0 && settledCell(ws, c)) {
            out.push_back({n, static_cast<float>(ws.g[c] * res) + extra});
        }
    }
    return out;
}

std::vector<NodeCost> collectPointCosts(const PassageGraph &pg, int32_t area, const PlanWorkspace &ws, double res,
                                        float extra) {
    std::vector<NodeCost> out;
    for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
        const int32_t n = pg.areaNodes[k];
        const int side = sideOf(pg.nodes[n], area);
        const int32_t tp = pg.nodes[n].port[side];
        if (tp >= 0 && ws.pseen[tp] == ws.pstamp && ws.pclosed[tp] == ws.pstamp) {
            const double px = ws.pg[tp] + pg.portLengthPx[2 * static_cast<size_t>(n) + side];
            out.push_back({n, static_cast<float>(px * res) + extra});
        }
    }
    return out;
}

/// Whether a same-area query whose direct path is `directPx` long should also search the Passage Graph: only if
/// the area has two passage sides to leave and re-enter by and the direct path is not about straight (longer than
/// PlanParams::straightSlack x the straight distance; a path within it is taken as it is).
bool worthRouteAround(const PassageGraph &pg, int32_t area, double directPx, Point2 a, Point2 b, double straightSlack) {
    return pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area] >= 2 && directPx > straightSlack * dist(a, b);
}

/// A* over the Passage Graph from the virtual start (costs `fromStart`) to the virtual goal (`toGoal`).
/// @return node sequence with the edge used to enter each node (-1 for the first); empty if no route. `costM`
/// gets the route's cost (start cost + edges + goal cost) [m], infinity if there is none.
struct RouteStep {
    int32_t node;
    int32_t edge;
};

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

/// Topology point path inside an area (A* with the Euclidean heuristic); empty if none.
std::vector<Point2> topoPath(const PassageGraph &pg, int32_t from, int32_t to, int32_t area, PlanWorkspace &ws) {
    const TopoPointGraph &t = pg.topo;
    const Point2 goal = t.points[to];
    const int32_t hit = csrSearch(
        t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, &from, nullptr, 1,
        [&](int32_t u) { return u == to || usableInArea(pg, area, t.label[u], pg.zone[u]); },
        [&](int32_t u) { return fastDist(t.points[u], goal); }, [&](int32_t u) { return u == to; }, 1);
    std::vector<Point2> out;
    if (hit != to) {
        return out;
    }
    std::vector<int32_t> ids;
    tracePoints(ws, to, ids);
    out.reserve(ids.size());
    for (const int32_t i : ids) {
        out.push_back(t.points[i]);
    }
    return out;
}

/// Topology path inside an area between two query ends, each joining the graph at any point in its sight
/// (TopoLink::inSight): A* from all of the start's points (cost: the straight join) to the first of the goal's
/// points settled, with the straight distance to the goal as heuristic, which is also the goal's join cost, so the
/// first goal point settled ends the shortest such path. @return from `a` to `b`, empty if none.
std::vector<Point2> topoPathBetween(const PassageGraph &pg, int32_t area, Point2 a, const TopoLink &la, Point2 b,
                                    const TopoLink &lb, PlanWorkspace &ws) {
    std::vector<Point2> out;
    if (la.inSight.empty() || lb.inSight.empty()) {
        return out;
    }
    const TopoPointGraph &t = pg.topo;
    ensurePointBuffers(ws, t.points.size());
    const uint32_t ts = nextStamp(ws.ptarget, ws.ptargetStamp);
    for (const int32_t q : lb.inSight) {
        ws.ptarget[q] = ts;
    }
    std::vector<float> cost;
    cost.reserve(la.inSight.size());
    for (const int32_t q : la.inSight) {
        cost.push_back(fastDist(a, t.points[q]));
    }
    const int32_t hit = csrSearch(
        t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, la.inSight.data(),
        cost.data(), static_cast<int>(la.inSight.size()),
        [&](int32_t u) { return ws.ptarget[u] == ts || usableInArea(pg, area, t.label[u], pg.zone[u]); },
        [&](int32_t u) { return fastDist(t.points[u], b); }, [&](int32_t u) { return ws.ptarget[u] == ts; }, 1);
    if (hit < 0) {
        return out;
    }
    std::vector<int32_t> ids;
    tracePoints(ws, hit, ids);
    out.reserve(ids.size() + 2);
    out.push_back(a);
    for (const int32_t i : ids) {
        appendPoint(out, t.points[i]);
    }
    appendPoint(out, b);
    return out;
}

struct Endpoints {
    int32_t s = -1;  ///< start cell
    int32_t g = -1;  ///< goal cell
    int32_t s1 = -1; ///< start area cell (after joining)
    int32_t g1 = -1;
    std::vector<int32_t> prefix; ///< s .. s1
    std::vector<int32_t> suffix; ///< g .. g1 (reverse it to append)
};

PlanResult fallbackGrid(const PlanGrid &g, int32_t s, int32_t t, PlanWorkspace &ws, PlanResult r,
                        const std::string &why) {
    r.path = gridAStar(g, s, t, ws);
    r.found = !r.path.empty();
    r.fallback = true;
    r.note = why + "; fell back to grid A* on the whole grid";
    return r;
}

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
    // Same area: the direct path inside it. A route out through its passages and back can still be shorter
    // (an area bent around a wall with a gap), so unless the direct path is about straight, the Passage Graph is
    // searched as well and the shorter of the two taken.
    std::vector<Point2> direct;
    double directM = kInf;
    if (as == ag) {
        if (gridPath(
                g, ep.s1, ep.g1, ws, [&](int32_t u) { return usableInArea(pg, as, g.labels[u], pg.zone[u]); }, cells)) {
            appendCells(direct, g, cells);
            directM = polylineLengthPx(direct) * res;
            if (!worthRouteAround(pg, as, directM / res, cellCentre(g, ep.s1), cellCentre(g, ep.g1),
                                  params.straightSlack)) {
                return finish(std::move(direct));
            }
        }
    }
    auto areaSearch = [&](int32_t from, int32_t area) {
        searchTargets(g, ws, from, areaNodeCells(pg, area),
                      [&](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]); });
        return collectGridCosts(pg, area, ws, res, 0.0f);
    };
    const bool fields = !pg.fields.empty();
    const int w = g.meta.width;
    // With distance fields: the cost from a cell to every node of its area is one lookup each.
    auto fieldCosts = [&](int32_t cell, int32_t area) {
        std::vector<NodeCost> out;
        for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
            const int32_t n = pg.areaNodes[k];
            const float d = pg.fields[2 * static_cast<size_t>(n) + sideOf(pg.nodes[n], area)].at(cell % w, cell / w);
            if (d < kInf) {
                out.push_back({n, static_cast<float>(d * res)});
            }
        }
        return out;
    };
    // Steepest descent on a node's field from `cell` to the node (each step follows a Dijkstra tree edge).
    auto descend = [&](int32_t cell, int32_t node, int32_t area, std::vector<int32_t> &out) {
        return descendField(g, pg.fields[2 * static_cast<size_t>(node) + sideOf(pg.nodes[node], area)], cell, out);
    };
    const std::vector<NodeCost> fromStart = fields ? fieldCosts(ep.s1, as) : areaSearch(ep.s1, as);
    const std::vector<NodeCost> toGoal = fields ? fieldCosts(ep.g1, ag) : areaSearch(ep.g1, ag);
    float routeM = kInf;
    const std::vector<RouteStep> route = passageRoute(pg, fromStart, toGoal, cellCentre(g, ep.g1), ws, routeM);
    if (!direct.empty() && (route.empty() || routeM >= directM)) {
        return finish(std::move(direct));
    }
    if (route.empty()) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, "no route in the astar Passage Graph");
    }
    std::vector<Point2> mid;
    const PassageNode &first = pg.nodes[route.front().node];
    const PassageNode &last = pg.nodes[route.back().node];
    auto inArea = [&](int32_t area) {
        return [&, area](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]); };
    };
    if (fields ? !descend(ep.s1, route.front().node, as, cells)
               : !gridPath(g, ep.s1, first.cell, ws, inArea(as), cells)) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: start leg vanished");
    }
    appendCells(mid, g, cells);
    appendRoute(mid, pg, route);
    if (fields) {
        if (!descend(ep.g1, route.back().node, ag, cells)) {
            return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: goal leg vanished");
        }
        std::reverse(cells.begin(), cells.end());
    } else if (!gridPath(g, last.cell, ep.g1, ws, inArea(ag), cells)) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: goal leg vanished");
    }
    appendCells(mid, g, cells);
    // The route crosses each passage at its node; the grid path may cross it anywhere along the passage. Around
    // each node (PlanParams::astarCrossReplanM of path either side) one grid A* inside the passage's two areas, no
    // longer than the piece it replaces, finds where. Nodes whose pieces overlap (passages close together, where the
    // grid path may cut across the area between them) are re-planned as one piece inside all their areas.
    const auto reach = static_cast<size_t>(std::ceil(params.astarCrossReplanM / res));
    struct Window {
        size_t a = 0;
        size_t b = 0;
        std::vector<int32_t> areas;
    };
    std::vector<Window> windows;
    size_t from = 0;
    for (const RouteStep &step : route) {
        const PassageNode &n = pg.nodes[step.node];
        const auto at = std::find(mid.begin() + static_cast<std::ptrdiff_t>(from), mid.end(), n.p);
        if (at == mid.end()) {
            continue;
        }
        const auto k = static_cast<size_t>(at - mid.begin());
        from = k;
        const size_t a = k > reach ? k - reach : 0;
        const size_t b = std::min(mid.size() - 1, k + reach);
        if (windows.empty() || a > windows.back().b) {
            windows.push_back({a, b, {}});
        }
        Window &win = windows.back();
        win.b = std::max(win.b, b);
        for (const int32_t area : {n.areaA, n.areaB}) {
            if (std::find(win.areas.begin(), win.areas.end(), area) == win.areas.end()) {
                win.areas.push_back(area);
            }
        }
    }
    for (size_t wi = windows.size(); wi-- > 0;) {
        const Window &win = windows[wi];
        double pieceM = 0.0;
        for (size_t i = win.a + 1; i <= win.b; ++i) {
            pieceM += dist(mid[i - 1], mid[i]) * res;
        }
        const int32_t ca = cellOf(g, mid[win.a]);
        const int32_t cb = cellOf(g, mid[win.b]);
        auto inWindow = [&](int32_t u) {
            return std::find(win.areas.begin(), win.areas.end(), g.labels[u]) != win.areas.end();
        };
        if (ca < 0 || cb < 0 || !gridPath(g, ca, cb, ws, inWindow, cells, static_cast<float>(pieceM / res - 1e-3))) {
            continue;
        }
        std::vector<Point2> piece;
        appendCells(piece, g, cells);
        mid.erase(mid.begin() + static_cast<std::ptrdiff_t>(win.a),
                  mid.begin() + static_cast<std::ptrdiff_t>(win.b) + 1);
        mid.insert(mid.begin() + static_cast<std::ptrdiff_t>(win.a), piece.begin(), piece.end());
    }
    return finish(std::move(mid));
}

/// Joins both query ends to the Topology Graph inside their areas. @return false (with the reason) if one end
/// reaches no Topology point there.
bool linkEnds(const PlanGrid &g, const PassageGraph &pg, const Endpoints &ep, int candidates, PlanWorkspace &ws,
              TopoLink &ls, TopoLink &lg, std::string &why) {
    ls = linkToTopology(g, pg, ep.s1, g.labels[ep.s1], candidates, ws);
    lg = linkToTopology(g, pg, ep.g1, g.labels[ep.g1], candidates, ws);
    if (ls.point < 0 || lg.point < 0) {
        why = std::string("no Topology Graph point reachable in the ") + (ls.point < 0 ? "start" : "goal") + " area";
        return false;
    }
    return true;
}

/// Descends a port's Topology field from point `from` to the port (value 0), appending the points passed. Each
/// step goes to the unvisited neighbour with the lowest value not above the current one; a dead end (coincident
/// points, where a link is too short to show in float) is backed out of. @return false if the port is not reached.
bool descendTopoField(const TopoPointGraph &t, const std::vector<float> &f, int32_t from, PlanWorkspace &ws,
                      std::vector<Point2> &out) {
    ensurePointBuffers(ws, t.points.size());
    const uint32_t mark = nextStamp(ws.ptarget, ws.ptargetStamp);
    std::vector<int32_t> &stack = ws.stack;
    stack.assign(1, from);
    ws.ptarget[from] = mark;
    while (!stack.empty() && f[stack.back()] > 0.0f) {
        const int32_t v = stack.back();
        int32_t best = -1;
        float bestF = kInf;
        float bestVia = kInf;
        for (int32_t k = t.adjOffset[v]; k < t.adjOffset[v + 1]; ++k) {
            const int32_t u = t.adjTarget[k];
            const float via = f[u] + t.adjLengthPx[k];
            if (ws.ptarget[u] == mark || f[u] > f[v]) {
                continue;
            }
            if (f[u] < bestF || (f[u] == bestF && via < bestVia)) {
                bestF = f[u];
                bestVia = via;
                best = u;
            }
        }
        if (best < 0) {
            stack.pop_back();
            continue;
        }
        ws.ptarget[best] = mark;
        stack.push_back(best);
    }
    if (stack.empty()) {
        return false;
    }
    for (const int32_t v : stack) {
        appendPoint(out, t.points[v]);
    }
    return true;
}

// The voronoi planner's length guarantee (PlanParams::maxDetour, README method step 6): every piece of a path inside
// one area, between a query end or passage node and the next, is at most maxDetour times the grid distance between
// its ends inside that area. Passage Graph edges are checked when the graph is built (certifyEdges); a query checks
// the two legs of its route and a same-area path with refineByGrid. The straight distance is a lower bound of the
// grid distance, so a piece within maxDetour of its chord needs no search; a longer one gets one grid A* inside the
// area bounded by its length / maxDetour: finding nothing proves the bound, finding a way replaces the piece.

/// How the voronoi query joins one of its ends to one node of the end's area.
struct LegPlan {
    /// kUntested: no sight tree, test in leg(); kField: descend the node's grid field (PassageGraph::fields)
    enum Kind : uint8_t { kUntested, kSight, kStraight, kGrid, kField };
    int32_t node = -1;
    Kind kind = kSight;
    std::vector<int32_t> cells; ///< kGrid: from the end's cell to the node's cell
    /// Within the length guarantee: straight, a grid path, or its length (upperPx) within maxDetour of the straight
    /// distance or checked by refineByGrid. An unchecked leg costs its straight distance (a lower bound) until a
    /// route uses it; then it is checked and the route searched again.
    bool checked = true;
    float upperPx = 0.0f;                 ///< unchecked: the leg's length along the Topology Graph [px]
    const DistanceField *field = nullptr; ///< kField: the node side's field (the graph's or the workspace's)
};

// Shortening effort for the pieces a query shortens itself (its legs, a same-area Topology path; the graph's
// edges got the full effort when it was built): PlanParams::queryPasses, legPasses, queryCornerRounds,
// joinCornerRounds, and for a joined path up to shortPathM long shortPasses and shortCornerRounds.

/// A query end closer to obstacles than the clearance that sees no Topology point (boxed in by a speck of noise,
/// say) first moves up the clearance field, a cell at a time and at most PlanParams::climbSteps, until it has the
/// clearance or sees the graph; the cells go onto its end path (`cells`, as joinArea's) and the planner starts from
/// there. Without that its link would be a grid walk, and every leg a grid check.
void climbIfBlind(const PlanGrid &g, const PassageGraph &pg, int32_t &cell, std::vector<int32_t> &cells, float thr,
                  const PlanParams &params, PlanWorkspace &ws) {
    const int32_t area = g.labels[cell];
    if (g.clearancePx[cell] >= thr ||
        !linkToTopology(g, pg, cell, area, params.linkCandidates, ws, false).inSight.empty()) {
        return;
    }
    const int w = g.meta.width;
    std::vector<int32_t> climbed;
    int32_t c = cell;
    for (int step = 0; step < params.climbSteps && g.clearancePx[c] < thr; ++step) {
        const int cx = c % w;
        const int cy = c / w;
        int32_t best = -1;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (!canStep(g, cx, cy, dx, dy)) {
                    continue;
                }
                const int32_t u = g.index(cx + dx, cy + dy);
                if (g.labels[u] == area && g.clearancePx[u] > g.clearancePx[best < 0 ? c : best]) {
                    best = u;
                }
            }
        }
        if (best < 0) {
            break;
        }
        c = best;
        climbed.push_back(c);
        if (!linkToTopology(g, pg, c, area, params.linkCandidates, ws, false).inSight.empty()) {
            cells.insert(cells.end(), climbed.begin(), climbed.end());
            cell = c;
            return;
        }
    }
}

/// The voronoi query when its Passage Graph was built for shortened paths (PassageGraph::shortenedPx >= 0): the
/// edges are already shortened, so the query only joins its ends and pulls the string where the pieces meet.
/// Start and goal costs to the passages of their areas are sight-tree lookups (the straight distance where a
/// passage is in sight and its sight path is longer); the legs of the chosen route follow the same trees.
PlanResult planVoronoiShortened(const PlanGrid &g, const PassageGraph &pg, Endpoints &ep, const PlanParams &params,
                                PlanWorkspace &ws) {
    PlanResult r;
    r.planner = PlannerKind::kVoronoi;
    const double res = g.meta.resolutionM;
    const float thr = static_cast<float>(params.minClearanceM / res);
    climbIfBlind(g, pg, ep.s1, ep.prefix, thr, params, ws);
    climbIfBlind(g, pg, ep.g1, ep.suffix, thr, params, ws);
    const int32_t as = g.labels[ep.s1];
    const int32_t ag = g.labels[ep.g1];
    const Point2 sc = cellCentre(g, ep.s1);
    const Point2 gc = cellCentre(g, ep.g1);
    const EndRamp ends{sc, gc, g.clearancePx[ep.s1], g.clearancePx[ep.g1]};
    auto clearOf = [&](Point2 q) { return g.clearancePx[cellOf(g, q)]; };
    auto visible = [&](Point2 a, Point2 b) { return segmentOk(g, a, b, clearOf(a), clearOf(b), thr, ends); };
    // Grid paths stay on the area's cells (PassageGraph::zone is per Topology point here, not per cell).
    auto onArea = [&g](int32_t area) { return [&g, area](int32_t u) { return g.labels[u] == area; }; };
    // A grid path (cells) as a piece of the query's path from `from` to `to`, shortened as the query's pieces are.
    auto gridPiece = [&](const std::vector<int32_t> &cells, Point2 from, Point2 to) {
        std::vector<Point2> pts;
        appendCells(pts, g, cells);
        pts.front() = from;
        pts.back() = to;
        return shortenPathWith(g, pts, thr, params.queryPasses, params.queryCornerRounds, params.shortenStepPx);
    };
    std::vector<Point2> mid;
    // Where the pieces meet (the area cells of start and goal, the passages of the route) the joined path is
    // pulled tight once more; inside the pieces that is done already.
    std::vector<Point2> joins{sc, gc};
    // The length guarantee for one piece `pts` inside `area` from cell `from` to cell `to` (see the comment above
    // LegPlan): replaced by the grid path when that is shorter than its length / maxDetour. @return whether it was.
    auto refineByGrid = [&](std::vector<Point2> &pts, int32_t from, int32_t to, int32_t area) {
        const double len = polylineLengthPx(pts);
        if (len <= params.maxDetour * dist(pts.front(), pts.back()) || from < 0 || to < 0) {
            return false;
        }
        std::vector<int32_t> cells;
        if (!gridPath(g, from, to, ws, onArea(area), cells, static_cast<float>(len / params.maxDetour),
                      static_cast<int64_t>(params.refineCells))) {
            return false;
        }
        std::vector<Point2> viaGrid = gridPiece(cells, pts.front(), pts.back());
        if (polylineLengthPx(viaGrid) >= len) {
            return false;
        }
        pts = std::move(viaGrid);
        return true;
    };
    auto finish = [&](const std::vector<Point2> &pts) {
        appendCells(r.path, g, ep.prefix);
        appendPoints(r.path, pts);
        appendCells(r.path, g, ep.suffix, true);
        // A short path gets the full effort everywhere (its tests are short): there a few px of a corner
        // matter most, relatively.
        r.path =
            polylineLengthPx(r.path) * res <= params.shortPathM
                ? shortenPathWith(g, r.path, thr, params.shortPasses, params.shortCornerRounds, params.shortenStepPx)
                : shortenPathWith(g, r.path, thr, params.queryPasses, params.joinCornerRounds, params.shortenStepPx,
                                  &joins);
        r.found = true;
        return r;
    };
    if (as == ag && visible(sc, gc)) {
        return finish({sc, gc});
    }
    // An end whose area holds no Topology point it can reach (the graph was pruned there entirely) is joined to
    // its area's passages by grid paths inside the area instead (see costs()).
    const TopoLink ls = linkToTopology(g, pg, ep.s1, as, params.linkCandidates, ws);
    const TopoLink lg = linkToTopology(g, pg, ep.g1, ag, params.linkCandidates, ws);
    // Same area: the direct path inside it, unless a route out through its passages and back is shorter (see
    // worthRouteAround).
    std::vector<Point2> direct;
    double directPx = kInf;
    if (as == ag && (ls.point < 0 || lg.point < 0)) {
        std::vector<int32_t> cells;
        if (gridPath(g, ep.s1, ep.g1, ws, onArea(as), cells)) {
            direct = gridPiece(cells, sc, gc);
            directPx = polylineLengthPx(direct);
        }
    } else if (as == ag) {
        std::vector<Point2> topo = topoPathBetween(pg, as, sc, ls, gc, lg, ws);
        if (topo.empty()) {
            const std::vector<Point2> between = topoPath(pg, ls.point, lg.point, as, ws);
            if (!between.empty()) {
                appendPoints(topo, ls.path);
                appendPoints(topo, between);
                appendPoints(topo, lg.path, true);
            }
        }
        std::vector<int32_t> cells;
        if (!topo.empty()) {
            direct = shortenPathWith(g, topo, thr, params.queryPasses, params.queryCornerRounds, params.shortenStepPx);
            directPx = polylineLengthPx(direct);
            if (refineByGrid(direct, ep.s1, ep.g1, as)) {
                directPx = polylineLengthPx(direct);
            }
        } else if (gridPath(g, ep.s1, ep.g1, ws, onArea(as), cells, kInf, static_cast<int64_t>(params.refineCells))) {
            // The Topology Graph does not join the two inside the area: the grid path there (as refineByGrid's).
            direct = gridPiece(cells, sc, gc);
            directPx = polylineLengthPx(direct);
        }
        if (!direct.empty() && !worthRouteAround(pg, as, directPx, sc, gc, params.straightSlack)) {
            return finish(direct);
        }
    }
    const bool fields = !pg.topoFields.empty();
    const bool sight = !pg.sightNext.empty();
    // Where a query end joins a node's sight tree: the point in sight of it with the shortest way on to the node
    // (straight segment plus sight path). @return the point (-1 if none) and that length [px].
    auto sightEntry = [&](size_t slot, const TopoLink &link, Point2 end) {
        std::pair<int32_t, float> best{-1, kInf};
        for (const int32_t q : link.inSight) {
            const float l = fastDist(end, pg.topo.points[q]) + pg.sightLength[slot][static_cast<size_t>(q)];
            if (l < best.second) {
                best = {q, l};
            }
        }
        if (best.first < 0 && pg.sightLength[slot][static_cast<size_t>(link.point)] < kInf) {
            best = {link.point,
                    static_cast<float>(link.lengthPx) + pg.sightLength[slot][static_cast<size_t>(link.point)]};
        }
        return best;
    };
    // What costs() decided of each node's leg, for leg(): straight, along the sight tree, or a grid path (a
    // sight path about as long as the straight line is taken without a segment test).
    std::vector<LegPlan> knownS;
    std::vector<LegPlan> knownG;
    // The grid distance field of a node side inside `area`: the graph's, else the workspace's, computed here on
    // first use (as the build computes its own: the area's cells, its passages' cells as sinks) while the
    // workspace's fields stay within params.fieldCacheCells; null beyond that.
    auto sideField = [&](size_t slot, int32_t node, int32_t area) -> const DistanceField * {
        if (slot < pg.fields.size() && !pg.fields[slot].d.empty()) {
            return &pg.fields[slot];
        }
        if (ws.fieldCacheGraph != pg.buildId) {
            ws.fieldCache.assign(2 * pg.nodes.size(), {});
            ws.fieldCacheGraph = pg.buildId;
            ws.fieldCacheCells = 0;
        }
        DistanceField &f = ws.fieldCache[slot];
        if (!f.d.empty()) {
            return &f;
        }
        if (static_cast<size_t>(area) >= pg.areaBox.size() || pg.nodes[node].cell < 0) {
            return nullptr;
        }
        const std::array<int, 4> &b = pg.areaBox[static_cast<size_t>(area)];
        if (b[2] < b[0]) {
            return nullptr;
        }
        const size_t cells = static_cast<size_t>(b[2] - b[0] + 1) * static_cast<size_t>(b[3] - b[1] + 1);
        if (ws.fieldCacheCells + cells > static_cast<size_t>(params.fieldCacheCells)) {
            return nullptr;
        }
        ensureGridBuffers(ws, g.traversable.size());
        const uint32_t ts = markAreaNodeCells(pg, area, ws);
        boxDistanceField(
            g, pg.nodes[node].cell, b, [&](int32_t u) { return g.labels[u] == area; },
            [&](int32_t u) { return ws.target[u] == ts; }, f, ws.buckets);
        ws.fieldCacheCells += cells;
        return &f;
    };
    auto costs = [&](int32_t area, const TopoLink &link, int32_t endCell, std::vector<LegPlan> &known) {
        const Point2 end = cellCentre(g, endCell);
        std::vector<NodeCost> out;
        if (link.point < 0) {
            // Off the graph: one grid Dijkstra inside the area to all its nodes; every leg is a grid path.
            searchTargets(g, ws, endCell, areaNodeCells(pg, area), onArea(area));
            for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
                const int32_t n = pg.areaNodes[k];
                const int32_t cell = pg.nodes[n].cell;
                if (cell >= 0 && settledCell(ws, cell)) {
                    LegPlan plan;
                    plan.node = n;
                    plan.kind = LegPlan::kGrid;
                    traceCells(ws, cell, plan.cells);
                    out.push_back({n, static_cast<float>(ws.g[cell] * res)});
                    known.push_back(std::move(plan));
                }
            }
            return out;
        }
        for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
            const int32_t n = pg.areaNodes[k];
            const double euclid = dist(end, pg.nodes[n].p);
            float c = static_cast<float>(params.legEstimate * euclid * res);
            const size_t slot = 2 * static_cast<size_t>(n) + sideOf(pg.nodes[n], area);
            if (sight && !pg.sightLength[slot].empty()) {
                float along = sightEntry(slot, link, end).second;
                // A sight path about as long as the straight line is as good as it; only a longer one is worth
                // a segment test.
                LegPlan plan{n, LegPlan::kSight, {}};
                if (along > params.straightSlack * euclid && visible(end, pg.nodes[n].p)) {
                    plan.kind = LegPlan::kStraight;
                    along = static_cast<float>(euclid);
                } else if (along > params.maxDetour * euclid && pg.nodes[n].cell >= 0) {
                    // The length guarantee: against the node side's grid field where there is one (a lookup),
                    // else checked lazily (checkLeg).
                    const DistanceField *f = sideField(slot, n, area);
                    const float d = f != nullptr ? f->at(endCell % g.meta.width, endCell / g.meta.width) : kInf;
                    if (f == nullptr) {
                        plan.checked = false;
                        plan.upperPx = along;
                        along = static_cast<float>(euclid);
                    } else if (d < kInf && along > params.maxDetour * d) {
                        plan.kind = LegPlan::kField;
                        plan.field = f;
                        along = d;
                    }
                }
                known.push_back(std::move(plan));
                c = static_cast<float>(along * res);
            } else if (fields && !pg.topoFields[slot].empty()) {
                const float f = pg.topoFields[slot][static_cast<size_t>(link.point)];
                if (f == kInf) {
                    continue;
                }
                const double topo = f + pg.portLengthPx[slot] + link.lengthPx;
                LegPlan plan{n, LegPlan::kUntested, {}};
                if (visible(end, pg.nodes[n].p)) {
                    plan.kind = LegPlan::kStraight;
                } else if (topo > params.maxDetour * euclid && pg.nodes[n].cell >= 0) {
                    plan.checked = false;
                    plan.upperPx = static_cast<float>(topo);
                }
                c = static_cast<float>((plan.checked && plan.kind != LegPlan::kStraight ? topo : euclid) * res);
                known.push_back(std::move(plan));
            } else if (slot < pg.fields.size() && !pg.fields[slot].d.empty()) {
                // The node has no Topology point on this side: its grid field inside the area (built with the
                // graph) gives the leg's length; the leg itself is its descent, made only for the route's node.
                const float f = pg.fields[slot].at(endCell % g.meta.width, endCell / g.meta.width);
                if (f == kInf) {
                    continue;
                }
                c = static_cast<float>(f * res);
                LegPlan plan{n, LegPlan::kField, {}};
                plan.field = &pg.fields[slot];
                known.push_back(std::move(plan));
            } else {
                // The node has no Topology point on this side: a grid path inside the area, if there is one.
                LegPlan plan{n, LegPlan::kGrid, {}};
                if (pg.nodes[n].cell < 0 || !gridPath(g, endCell, pg.nodes[n].cell, ws, onArea(area), plan.cells)) {
                    continue;
                }
                c = static_cast<float>(ws.g[pg.nodes[n].cell] * res);
                known.push_back(std::move(plan));
            }
            out.push_back({n, c});
        }
        // Nodes reached neither way drop out (`known` is parallel to `out`).
        size_t keep = 0;
        for (size_t i = 0; i < out.size(); ++i) {
            if (out[i].cost < kInf) {
                if (keep != i) {
                    out[keep] = out[i];
                    known[keep] = std::move(known[i]);
                }
                ++keep;
            }
        }
        out.resize(keep);
        known.resize(keep);
        return out;
    };
    // A leg from a query end to a node of its area: straight if in sight, else along the node's sight tree, or
    // (without sight trees) along the Topology Graph, shortened. Runs from `end` to the node.
    auto leg = [&](Point2 end, const TopoLink &link, int32_t node, int32_t area, const std::vector<LegPlan> &known,
                   std::vector<Point2> &out) {
        out.clear();
        const PassageNode &n = pg.nodes[node];
        const auto it = std::find_if(known.begin(), known.end(), [&](const LegPlan &k) { return k.node == node; });
        if (it != known.end() && it->kind == LegPlan::kGrid) {
            out = gridPiece(it->cells, end, n.p);
            return true;
        }
        if (it != known.end() && it->kind == LegPlan::kField) {
            std::vector<int32_t> cells;
            if (!descendField(g, *it->field, cellOf(g, end), cells, onArea(area))) {
                return false;
            }
            out = gridPiece(cells, end, n.p);
            return true;
        }
        const bool straight =
            it == known.end() || it->kind == LegPlan::kUntested ? visible(end, n.p) : it->kind == LegPlan::kStraight;
        if (straight) {
            out = {end, n.p};
            return true;
        }
        const size_t slot = 2 * static_cast<size_t>(node) + sideOf(n, area);
        if (sight && !pg.sightNext[slot].empty()) {
            // Already shortened at build time: join the sight tree where it is best and follow it to the node.
            const std::vector<int32_t> &next = pg.sightNext[slot];
            int32_t v = sightEntry(slot, link, end).first;
            if (v < 0) {
                return false;
            }
            if (v == link.point && link.inSight.empty()) {
                appendPoints(out, link.path);
            } else {
                // As in Theta*: skip up the tree as far as the end sees (the entry point may lie behind it).
                for (size_t guard = next.size(); next[v] >= 0 && guard > 0; --guard) {
                    if (!visible(end, pg.topo.points[next[v]])) {
                        break;
                    }
                    v = next[v];
                }
                out = {end, pg.topo.points[v]};
            }
            for (size_t guard = next.size(); next[v] >= 0 && guard > 0; --guard) {
                v = next[v];
                appendPoint(out, pg.topo.points[v]);
            }
            if (next[v] == PassageGraph::kSightNode) {
                appendPoint(out, n.p);
            } else if (next[v] == PassageGraph::kSightPort) {
                appendPoints(out, pg.portPath[slot], true);
            } else {
                return false;
            }
            // The sight tree was shortened from the node; from this end it can still bend more than needed
            // (it is any-angle only towards its root), so a leg that is not about straight is pulled once more.
            if (out.size() > 2 && polylineLengthPx(out) > params.straightSlack * dist(end, n.p)) {
                out = shortenPathWith(g, out, thr, params.legPasses, params.queryCornerRounds, params.shortenStepPx);
            }
            return true;
        }
        // Along the Topology Graph; where it does not join the two (the node has no Topology point on this side,
        // or its field misses the end's point), a grid path inside the area.
        auto viaGrid = [&] {
            std::vector<int32_t> cells;
            if (n.cell < 0 || !gridPath(g, cellOf(g, end), n.cell, ws, onArea(area), cells)) {
                out.clear();
                return false;
            }
            out = gridPiece(cells, end, n.p);
            return true;
        };
        if (link.point < 0) {
            return viaGrid();
        }
        appendPoints(out, link.path);
        if (fields && !pg.topoFields[slot].empty()) {
            if (!descendTopoField(pg.topo, pg.topoFields[slot], link.point, ws, out)) {
                return viaGrid();
            }
        } else {
            const int32_t port = n.port[sideOf(n, area)];
            const std::vector<Point2> topo =
                port < 0 ? std::vector<Point2>{} : topoPath(pg, link.point, port, area, ws);
            if (topo.empty()) {
                return viaGrid();
            }
            appendPoints(out, topo);
        }
        appendPoints(out, pg.portPath[slot], true);
        out = shortenPathWith(g, out, thr, params.queryPasses, params.queryCornerRounds, params.shortenStepPx);
        return true;
    };
    // The route over the Passage Graph, its legs held to the length guarantee lazily: a route whose first or last
    // leg is unchecked gets that leg checked (refineByGrid's search, as a grid path if that is shorter than the leg
    // / maxDetour, else the leg's own length) and is searched again, until both legs of the route are checked.
    auto checkLeg = [&](std::vector<NodeCost> &cost, std::vector<LegPlan> &known, int32_t node, int32_t endCell,
                        int32_t area) {
        const auto it = std::find_if(known.begin(), known.end(), [&](const LegPlan &k) { return k.node == node; });
        if (it == known.end() || it->checked) {
            return false;
        }
        LegPlan &plan = *it;
        NodeCost &c = cost[static_cast<size_t>(it - known.begin())];
        plan.checked = true;
        c.cost = static_cast<float>(plan.upperPx * res);
        const int32_t cell = pg.nodes[node].cell;
        std::vector<int32_t> cells;
        if (gridPath(g, endCell, cell, ws, onArea(area), cells, static_cast<float>(plan.upperPx / params.maxDetour),
                     static_cast<int64_t>(params.refineCells))) {
            c.cost = static_cast<float>(ws.g[cell] * res);
            plan.kind = LegPlan::kGrid;
            plan.cells = std::move(cells);
        }
        return true;
    };
    std::vector<NodeCost> costS = costs(as, ls, ep.s1, knownS);
    std::vector<NodeCost> costG = costs(ag, lg, ep.g1, knownG);
    float routeM = kInf;
    std::vector<RouteStep> route;
    for (;;) {
        route = passageRoute(pg, costS, costG, gc, ws, routeM);
        if (route.empty()) {
            break;
        }
        const bool s = checkLeg(costS, knownS, route.front().node, ep.s1, as);
        const bool t = checkLeg(costG, knownG, route.back().node, ep.g1, ag);
        if (!s && !t) {
            break;
        }
    }
    if (!direct.empty() && (route.empty() || routeM >= directPx * res)) {
        return finish(direct);
    }
    if (route.empty()) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, "no route in the voronoi Passage Graph");
    }
    std::vector<Point2> legS;
    std::vector<Point2> legG;
    if (!leg(sc, ls, route.front().node, as, knownS, legS) || !leg(gc, lg, route.back().node, ag, knownG, legG)) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: a Topology leg vanished");
    }
    appendPoints(mid, legS);
    appendRoute(mid, pg, route);
    appendPoints(mid, legG, true);
    for (const RouteStep &st : route) {
        joins.push_back(pg.nodes[st.node].p);
    }
    joins.insert(joins.end(), legS.begin(), legS.end());
    joins.insert(joins.end(), legG.begin(), legG.end());
    return finish(mid);
}

PlanResult planVoronoi(const PlanGrid &g, const PassageGraph &pg, Endpoints &ep, const PlanParams &params,
                       PlanWorkspace &ws) {
    PlanResult r;
    r.planner = PlannerKind::kVoronoi;
    if (params.shorten && pg.shortenedPx >= 0.0) {
        return planVoronoiShortened(g, pg, ep, params, ws);
    }
    const int32_t as = g.labels[ep.s1];
    const int32_t ag = g.labels[ep.g1];
    const double res = g.meta.resolutionM;
    TopoLink ls;
    TopoLink lg;
    std::string why;
    if (!linkEnds(g, pg, ep, params.linkCandidates, ws, ls, lg, why)) {
        return fallbackGrid(g, ep.s, ep.g, ws, r, why);
    }
    // With shortening on, a straight segment that passes the shortcut test replaces a leg along the Topology
    // Graph already when the route is chosen, so route costs are close to the lengths after shortening.
    const bool straight = params.shorten;
    const Point2 sc = cellCentre(g, ep.s1);
    const Point2 gc = cellCentre(g, ep.g1);
    const float thr = static_cast<float>(params.minClearanceM / res);
    const EndRamp ends{sc, gc, g.clearancePx[ep.s1], g.clearancePx[ep.g1]};
    auto clearOf = [&](Point2 q) { return g.clearancePx[cellOf(g, q)]; };
    auto visible = [&](Point2 a, Point2 b) {
        return straight && segmentOk(g, a, b, clearOf(a), clearOf(b), thr, ends);
    };
    auto finishUnshortened = [&](const std::vector<Point2> &pts) {
        appendCells(r.path, g, ep.prefix);
        appendPoints(r.path, pts);
        appendCells(r.path, g, ep.suffix, true);
        r.found = true;
        if (params.shorten) {
            r.path = shortenPath(g, r.path, params.minClearanceM / res);
        }
        return r;
    };
    std::vector<Point2> mid;
    bool ok = false;
    if (as == ag) {
        if (visible(sc, gc)) {
            mid = {sc, gc};
            ok = true;
        } else {
            std::vector<Point2> direct = topoPath(pg, ls.point, lg.point, as, ws);
            if (!direct.empty()) {
                appendPoints(mid, ls.path);
                appendPoints(mid, direct);
                appendPoints(mid, lg.path, true);
                ok = true;
            }
        }
    }
    // A same-area direct path that is not about straight competes with a route out of the area and back.
    const double directPx = ok ? polylineLengthPx(mid) : kInf;
    if (!ok || worthRouteAround(pg, as, directPx, sc, gc, params.straightSlack)) {
        const TopoPointGraph &t = pg.topo;
        auto areaSearch = [&](int32_t from, int32_t area, double extraPx, Point2 end, std::vector<int32_t> &direct) {
            std::vector<NodeCost> costs;
            if (!pg.topoFields.empty()) {
                for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
                    const int32_t n = pg.areaNodes[k];
                    const size_t slot = 2 * static_cast<size_t>(n) + sideOf(pg.nodes[n], area);
                    const std::vector<float> &f = pg.topoFields[slot];
                    if (!f.empty() && f[static_cast<size_t>(from)] < kInf) {
                        costs.push_back(
                            {n, static_cast<float>((f[static_cast<size_t>(from)] + pg.portLengthPx[slot] + extraPx) *
                                                   res)});
                    }
                }
            } else {
                ensurePointBuffers(ws, t.points.size());
                const uint32_t ts = nextStamp(ws.ptarget, ws.ptargetStamp);
                int goals = 0;
                for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
                    const PassageNode &n = pg.nodes[pg.areaNodes[k]];
                    const int32_t tp = n.port[sideOf(n, area)];
                    if (tp >= 0 && ws.ptarget[tp] != ts) {
                        ws.ptarget[tp] = ts;
                        ++goals;
                    }
                }
                csrSearch(
                    t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, &from,
                    nullptr, 1,
                    [&](int32_t u) { return ws.ptarget[u] == ts || usableInArea(pg, area, t.label[u], pg.zone[u]); },
                    [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.ptarget[u] == ts; }, goals);
                costs = collectPointCosts(pg, area, ws, res, static_cast<float>(extraPx * res));
            }
            direct.clear();
            for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
                const int32_t n = pg.areaNodes[k];
                if (!visible(end, pg.nodes[n].p)) {
                    if (straight) {
                        // Shortening pulls a leg along the Topology Graph towards the straight line; estimate it
                        // as a detour over the straight distance, if that is less than the Topology length.
                        const auto est = static_cast<float>(params.legEstimate * dist(end, pg.nodes[n].p) * res);
                        for (NodeCost &x : costs) {
                            if (x.node == n) {
                                x.cost = std::min(x.cost, est);
                            }
                        }
                    }
                    continue;
                }
                direct.push_back(n);
                const auto c = static_cast<float>(dist(end, pg.nodes[n].p) * res);
                auto it = std::find_if(costs.begin(), costs.end(), [&](const NodeCost &x) { return x.node == n; });
                if (it == costs.end()) {
                    costs.push_back({n, c});
                } else {
                    it->cost = std::min(it->cost, c);
                }
            }
            return costs;
        };
        std::vector<int32_t> directS;
        std::vector<int32_t> directG;
        const std::vector<NodeCost> fromStart = areaSearch(ls.point, as, ls.lengthPx, sc, directS);
        const std::vector<NodeCost> toGoal = areaSearch(lg.point, ag, lg.lengthPx, gc, directG);
        float routeM = kInf;
        const std::vector<RouteStep> route = passageRoute(pg, fromStart, toGoal, gc, ws, routeM);
        if (ok && (route.empty() || routeM >= directPx * res)) {
            return finishUnshortened(mid);
        }
        if (route.empty()) {
            return fallbackGrid(g, ep.s, ep.g, ws, r, "no route in the voronoi Passage Graph");
        }
        const int32_t first = route.front().node;
        const int32_t last = route.back().node;
        auto isDirect = [](const std::vector<int32_t> &d, int32_t n) {
            return std::find(d.begin(), d.end(), n) != d.end();
        };
        std::vector<Point2> legS;
        std::vector<Point2> legG;
        if (isDirect(directS, first)) {
            legS = {sc, pg.nodes[first].p};
        } else {
            const int side = sideOf(pg.nodes[first], as);
            const std::vector<Point2> topo = topoPath(pg, ls.point, pg.nodes[first].port[side], as, ws);
            if (topo.empty()) {
                return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: a Topology leg vanished");
            }
            appendPoints(legS, ls.path);
            appendPoints(legS, topo);
            appendPoints(legS, pg.portPath[2 * static_cast<size_t>(first) + side], true);
        }
        if (isDirect(directG, last)) {
            legG = {pg.nodes[last].p, gc};
        } else {
            const int side = sideOf(pg.nodes[last], ag);
            const std::vector<Point2> topo = topoPath(pg, pg.nodes[last].port[side], lg.point, ag, ws);
            if (topo.empty()) {
                return fallbackGrid(g, ep.s, ep.g, ws, r, "internal: a Topology leg vanished");
            }
            appendPoints(legG, pg.portPath[2 * static_cast<size_t>(last) + side]);
            appendPoints(legG, topo);
            appendPoints(legG, lg.path, true);
        }
        std::vector<Point2> viaRoute;
        appendPoints(viaRoute, legS);
        appendRoute(viaRoute, pg, route);
        appendPoints(viaRoute, legG);
        if (!ok || polylineLengthPx(viaRoute) < directPx) {
            mid = std::move(viaRoute);
        }
    }
    return finishUnshortened(mid);
}

} // namespace

int32_t queryCell(const PlanGrid &grid, Point2 px, const std::string &what) {
    const MapMeta &m = grid.meta;
    // Formatted only for an error: a query must not pay for its message.
    auto where = [&] {
        char buf[160];
        const Point2 w = m.toWorld(px);
        std::snprintf(buf, sizeof buf, "pixel (%.2f, %.2f) = world (%.3f, %.3f) m", px.x, px.y, w.x, w.y);
        return std::string(buf);
    };
    if (!std::isfinite(px.x) || !std::isfinite(px.y) || px.x < 0.0 || px.y < 0.0 || px.x >= m.width ||
        px.y >= m.height) {
        char size[96];
        std::snprintf(size, sizeof size, "%d x %d px", m.width, m.height);
        throw QueryError("plan: " + what + " " + where() + " is outside the map (" + size + ")");
    }
    const int32_t cell = cellOf(grid, px);
    if (grid.traversable[cell] == 0) {
        if (grid.robotRadiusM > 0.0 && grid.clearancePx[cell] > 0.0f) {
            char rr[64];
            std::snprintf(rr, sizeof rr, "%.3f m", grid.robotRadiusM);
            throw QueryError("plan: " + what + " " + where() + " is closer to an obstacle than the robot radius " + rr);
        }
        throw QueryError("plan: " + what + " " + where() + " is in an obstacle or unknown space");
    }
    return cell;
}

std::vector<Point2> gridAStar(const PlanGrid &grid, int32_t startCell, int32_t goalCell, PlanWorkspace &ws) {
    std::vector<int32_t> cells;
    std::vector<Point2> out;
    if (gridPath(
            grid, startCell, goalCell, ws, [](int32_t) { return true; }, cells)) {
        appendCells(out, grid, cells);
    }
    return out;
}

namespace {

/// The planners work from cell centres; a path is to start and end at the query points themselves. Each end's
/// centre is replaced by the query point where the segment from there to the next point is traversable, else
/// the query point is put before it (a segment inside one traversable cell).
void attachQueryPoints(const PlanGrid &grid, std::vector<Point2> &path, Point2 startPx, Point2 goalPx) {
    if (path.size() < 2) {
        path = {startPx, goalPx}; // start and goal in one cell
        if (startPx == goalPx) {
            path.pop_back();
        }
        return;
    }
    if (path.front() != startPx) {
        if (segmentTraversable(grid, startPx, path[1])) {
            path.front() = startPx;
        } else {
            path.insert(path.begin(), startPx);
        }
    }
    if (path.back() != goalPx) {
        if (segmentTraversable(grid, path[path.size() - 2], goalPx)) {
            path.back() = goalPx;
        } else {
            path.push_back(goalPx);
        }
    }
}

} // namespace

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
    if (kind == PlannerKind::kGrid) {
        r.path = gridAStar(grid, s, t, ws);
        r.found = !r.path.empty();
        if (!r.found) {
            r.note = "goal unreachable from start";
        }
    } else if (grid.component[s] != grid.component[t]) {
        r.note = "goal unreachable from start (different connected components of free space)";
    } else {
        Endpoints ep;
        ep.s = s;
        ep.g = t;
        ep.s1 = joinArea(grid, s, ws, ep.prefix);
        ep.g1 = joinArea(grid, t, ws, ep.suffix);
        if (ep.s1 < 0 || ep.g1 < 0) {
            r = fallbackGrid(grid, s, t, ws, r,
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

namespace {

/// One greedy string-pulling pass (see shortenPath). `floor[k]` is the clearance the path is allowed to drop to
/// around point k (from the input path, never from the clearance a shortcut happened to reach, so repeated passes
/// cannot ratchet it down). On return `segFloor` holds the floor of each output segment.
/// Corner cutting after string pulling: a vertex v between u and w is replaced by the two points at fraction t
/// of the way towards u and w, for the largest t in {1/2, 1/4, 1/8} whose connecting segment passes the
/// shortcut test (or dropped if u-w itself passes). Repeated, this tightens the path around the obstacles it
/// wraps, which string pulling over the original vertices cannot do.
/// With `only` set, only its points (and the points cuts put in their place) are tried.
void cutCorners(const PlanGrid &g, std::vector<Point2> &p, std::vector<float> &segFloor, const EndRamp &ends,
                int rounds, std::vector<Point2> *only) {
    auto clearanceAt = [&](Point2 q) {
        const int32_t c = cellOf(g, q);
        return c >= 0 ? g.clearancePx[c] : 0.0f;
    };
    std::vector<Point2> np;
    std::vector<float> nf;
    // A vertex kept in one round, with the same neighbours and floor in the next, would fail the same tests
    // again: what it was tested with is kept along (parallel to p), so the next round skips it.
    struct Tried {
        bool failed = false;
        Point2 u;
        Point2 w;
        float thr = 0.0f;
    };
    std::vector<Tried> tried(p.size());
    std::vector<Tried> nt;
    for (int round = 0; round < rounds && p.size() > 2; ++round) {
        np.assign(1, p[0]);
        nf.clear();
        nt.assign(1, Tried{});
        bool changed = false;
        size_t k = 1;
        Point2 u = p[0];
        float uFloor = segFloor[0];
        while (k + 1 < p.size()) {
            const Point2 v = p[k];
            const Point2 w = p[k + 1];
            const float thr = std::min(uFloor, segFloor[k]);
            const Tried &was = tried[k];
            if ((only != nullptr && std::find(only->begin(), only->end(), v) == only->end()) ||
                (was.failed && was.u == u && was.w == w && was.thr == thr)) {
                np.push_back(v);
                nf.push_back(uFloor);
                nt.push_back(was);
                u = v;
                uFloor = segFloor[k];
                ++k;
                continue;
            }
            if (segmentOk(g, u, w, clearanceAt(u), clearanceAt(w), thr, ends)) {
                // v dropped: the segment u-w replaces u-v and v-w
                uFloor = thr;
                changed = true;
                ++k;
                continue;
            }
            bool cut = false;
            for (double t = 0.5; t > 0.1; t *= 0.5) {
                const Point2 a{v.x + t * (u.x - v.x), v.y + t * (u.y - v.y)};
                const Point2 b{v.x + t * (w.x - v.x), v.y + t * (w.y - v.y)};
                if (dist(a, b) < 0.5) {
                    break;
                }
                if (segmentOk(g, a, b, clearanceAt(a), clearanceAt(b), thr, ends)) {
                    if (only != nullptr) {
                        only->push_back(a);
                        only->push_back(b);
                    }
                    np.push_back(a);
                    nf.push_back(uFloor);
                    nt.push_back(Tried{});
                    np.push_back(b);
                    nf.push_back(thr);
                    nt.push_back(Tried{});
                    u = b;
                    uFloor = segFloor[k];
                    cut = true;
                    changed = true;
                    break;
                }
            }
            if (!cut) {
                np.push_back(v);
                nf.push_back(uFloor);
                nt.push_back(Tried{true, u, w, thr});
                u = v;
                uFloor = segFloor[k];
            }
            ++k;
        }
        np.push_back(p.back());
        nf.push_back(uFloor);
        nt.push_back(Tried{});
        p.swap(np);
        segFloor.swap(nf);
        tried.swap(nt);
        if (!changed) {
            break;
        }
    }
}

std::vector<Point2> pullString(const PlanGrid &g, const std::vector<Point2> &p, const std::vector<float> &floor,
                               const EndRamp &ends, std::vector<float> &segFloor, std::vector<float> &cl,
                               std::vector<float> &runMin) {
    const size_t n = p.size();
    cl.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const int32_t c = cellOf(g, p[i]);
        cl[i] = c >= 0 ? g.clearancePx[c] : 0.0f;
    }
    auto visible = [&](size_t i, size_t j, float thr) { return segmentOk(g, p[i], p[j], cl[i], cl[j], thr, ends); };
    std::vector<Point2> out;
    segFloor.clear();
    out.push_back(p[0]);
    size_t i = 0;
    while (i + 1 < n) {
        // runMin[k - i - 1] = least floor of p[i+1 .. k-1] (k = i + 1: none, i.e. +inf), computed lazily.
        runMin.clear();
        runMin.push_back(kInf);
        auto thrAt = [&](size_t j) {
            while (runMin.size() <= j - i - 1) {
                const size_t k = i + runMin.size();
                runMin.push_back(std::min(runMin.back(), floor[k]));
            }
            return runMin[j - i - 1];
        };
        size_t good = i + 1;
        size_t bad = n;
        size_t step = 2;
        while (good + 1 < n) {
            const size_t j = std::min(i + step, n - 1);
            if (visible(i, j, thrAt(j))) {
                good = j;
                step *= 2;
            } else {
                bad = j;
                break;
            }
        }
        while (bad < n && bad - good > 1) {
            const size_t mid = good + (bad - good) / 2;
            if (visible(i, mid, thrAt(mid))) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        segFloor.push_back(good == i + 1 ? std::min(floor[i], floor[good]) : thrAt(good));
        out.push_back(p[good]);
        i = good;
    }
    return out;
}

} // namespace

std::vector<Point2> shortenPath(const PlanGrid &grid, const std::vector<Point2> &path, double minClearancePx) {
    const PlanParams d;
    return plan_detail::shortenPathWith(grid, path, minClearancePx, d.shortPasses, d.shortCornerRounds,
                                        d.shortenStepPx);
}

std::vector<Point2> plan_detail::shortenPathWith(const PlanGrid &grid, const std::vector<Point2> &path,
                                                 double minClearancePx, int passes, int cornerRounds, double stepPx,
                                                 std::vector<Point2> *cornersOnly) {
    if (path.size() < 3) {
        return path;
    }
    std::vector<float> cl;
    std::vector<float> runMin;
    std::vector<float> segFloor;
    const auto thr = static_cast<float>(minClearancePx);
    auto clearanceAt = [&](Point2 q) {
        const int32_t c = cellOf(grid, q);
        return c >= 0 ? grid.clearancePx[c] : 0.0f;
    };
    const EndRamp ends{path.front(), path.back(), clearanceAt(path.front()), clearanceAt(path.back())};
    // Where the input path is closer to obstacles than asked (a narrow door) the shortcut may be too; closeness
    // that only comes from a path end touching a wall is covered by the end ramps instead.
    std::vector<float> floor(path.size());
    for (size_t i = 0; i < path.size(); ++i) {
        const float c = clearanceAt(path[i]);
        floor[i] = c >= std::min(thr, ends.at(path[i])) ? thr : std::min(thr, c);
    }
    std::vector<Point2> cur = pullString(grid, path, floor, ends, segFloor, cl, runMin);
    // Further passes over the pulled path, resampled, let corners slide off the original (Voronoi) vertices
    // towards the obstacles they wrap around.
    std::vector<Point2> dense;
    std::vector<float> denseFloor;
    std::vector<float> nextFloor;
    for (int pass = 0; pass < passes && cur.size() > 2; ++pass) {
        dense.assign(1, cur[0]);
        denseFloor.assign(1, segFloor[0]);
        for (size_t k = 1; k < cur.size(); ++k) {
            const double len = dist(cur[k - 1], cur[k]);
            const int pieces = std::max(1, static_cast<int>(len / stepPx));
            for (int q = 1; q <= pieces; ++q) {
                const double f = static_cast<double>(q) / pieces;
                dense.push_back(
                    {cur[k - 1].x + f * (cur[k].x - cur[k - 1].x), cur[k - 1].y + f * (cur[k].y - cur[k - 1].y)});
                // A vertex between two segments takes the lower floor of both.
                denseFloor.push_back(q == pieces && k < segFloor.size() ? std::min(segFloor[k - 1], segFloor[k])
                                                                        : segFloor[k - 1]);
            }
        }
        std::vector<Point2> next = pullString(grid, dense, denseFloor, ends, nextFloor, cl, runMin);
        if (polylineLengthPx(next) >= polylineLengthPx(cur) - 1e-9) {
            break;
        }
        cur.swap(next);
        segFloor.swap(nextFloor);
    }
    cutCorners(grid, cur, segFloor, ends, cornerRounds, cornersOnly);
    return cur;
}

} // namespace ag
