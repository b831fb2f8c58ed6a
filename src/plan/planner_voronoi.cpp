// The voronoi planner (issue 4, length guarantee issue 14): the query ends joined to the Topology Graph, their
// legs to the passages of their areas, A* over the voronoi Passage Graph, and the pieces joined and shortened.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag::plan_detail {

namespace {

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
    // Grid pieces stay on the area's cells and its passages' port zones (PassageGraph::cellZone), as astar's do.
    auto onArea = [&g, &pg](int32_t area) {
        return [&g, &pg, area](int32_t u) {
            return cellUsableInArea(pg, area, g.labels[u], pg.cellZone.empty() ? -1 : pg.cellZone[u]);
        };
    };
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
    // area < 0: on the whole map (a same-area pair, whose shortest way may leave its area where the Area Graph has
    // no passage).
    // capPx: a length the replacing grid path must also beat (a same-area pair's route out and back) [px].
    auto refineByGrid = [&](std::vector<Point2> &pts, int32_t from, int32_t to, int32_t area, double capPx = kInf) {
        const double len = polylineLengthPx(pts);
        const double chord = dist(pts.front(), pts.back());
        if (len <= params.maxDetour * chord || std::min(len, capPx) <= params.maxDetour * chord || from < 0 || to < 0) {
            return false;
        }
        std::vector<int32_t> cells;
        const auto bound = static_cast<float>(std::min(len, capPx) / params.maxDetour);
        auto budget = static_cast<int64_t>(params.refineCells);
        if (area < 0 && params.sameAreaCellsPerPx > 0.0) {
            budget = std::min(budget, static_cast<int64_t>(params.sameAreaCellsPerPx * len));
        }
        if (!(area < 0 ? gridPath(
                             g, from, to, ws, [](int32_t) { return true; }, cells, bound, budget)
                       : gridPath(g, from, to, ws, onArea(area), cells, bound, budget))) {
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
        } else if (gridPath(g, ep.s1, ep.g1, ws, onArea(as), cells, kInf, static_cast<int64_t>(params.refineCells))) {
            // The Topology Graph does not join the two inside the area: the grid path there (as refineByGrid's).
            direct = gridPiece(cells, sc, gc);
            directPx = polylineLengthPx(direct);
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
            g, pg.nodes[node].cell, b, onArea(area), [&](int32_t u) { return ws.target[u] == ts; }, f, ws.buckets);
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
    std::vector<NodeCost> costS;
    std::vector<NodeCost> costG;
    float routeM = kInf;
    std::vector<RouteStep> route;
    bool routed = false;
    auto findRoute = [&] {
        costS = costs(as, ls, ep.s1, knownS);
        costG = costs(ag, lg, ep.g1, knownG);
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
        routed = true;
    };
    if (!direct.empty()) {
        // A same-area pair is held to the bound against its grid distance inside the area, and in an area that leaks
        // (PassageGraph::areaLeaks: grid A* may leave it where it touches another without a passage, a crack between
        // clutter) on the whole map. A way out of an area that does not leak runs through its passages, which the
        // Passage Graph search below compares. A direct path that needs that check first finds the route out and
        // back (PlanParams::sameAreaRouteBound): the check stops at the shorter of the two lengths / maxDetour (a
        // grid path longer than the route loses to it anyway), and the shorter of direct and route still ends
        // within maxDetour of the grid distance.
        double capPx = kInf;
        if (params.sameAreaRouteBound && directPx > params.maxDetour * dist(sc, gc) &&
            worthRouteAround(pg, as, directPx, sc, gc, params.straightSlack)) {
            findRoute();
            if (!route.empty()) {
                capPx = routeM / res * (1.0 + 1e-5);
            }
        }
        if (refineByGrid(direct, ep.s1, ep.g1, areaLeaks(pg, as) ? -1 : as, capPx)) {
            directPx = polylineLengthPx(direct);
        }
        if (!worthRouteAround(pg, as, directPx, sc, gc, params.straightSlack)) {
            return finish(direct);
        }
    }
    if (!routed) {
        findRoute();
    }
    if (!direct.empty() && (route.empty() || routeM >= directPx * res)) {
        return finish(direct);
    }
    if (route.empty()) {
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, "no route in the voronoi Passage Graph");
    }
    std::vector<Point2> legS;
    std::vector<Point2> legG;
    if (!leg(sc, ls, route.front().node, as, knownS, legS) || !leg(gc, lg, route.back().node, ag, knownG, legG)) {
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: a Topology leg vanished");
    }
    appendPoints(mid, legS);
    appendRoute(mid, pg, route);
    appendPoints(mid, legG, true);
    for (const RouteStep &st : route) {
        joins.push_back(pg.nodes[st.node].p);
    }
    joins.insert(joins.end(), legS.begin(), legS.end());
    joins.insert(joins.end(), legG.begin(), legG.end());
    // Around each passage crossing, PlanParams::voronoiCrossReplanM of path either side by length, a piece bent
    // more than maxDetour over its chord is searched within min(refineCells, crossCellsPerPx x its length) cells
    // (repairCrossings). Only ever shortens, so the length guarantee still holds.
    CrossingRepair how;
    how.reach = params.voronoiCrossReplanM / res;
    how.maxSpan = params.crossWindowMaxM / res;
    how.maxDetour = params.maxDetour;
    how.cellsPerPx = params.voronoiCrossCellsPerPx;
    how.maxCells = params.refineCells;
    how.straight = visible;
    how.minGainPx = params.voronoiCrossMinGain * polylineLengthPx(mid);
    repairCrossings(
        g, pg, route, how, ws, mid,
        [&](const std::vector<int32_t> &cells, Point2 a, Point2 b) { return gridPiece(cells, a, b); }, &joins);
    return finish(mid);
}

} // namespace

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
        return fallbackGrid(g, ep.s, ep.g, ws, params, r, why);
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
                costs = areaNodeCosts(pg, area, [&](int32_t n, int side) {
                    const size_t slot = 2 * static_cast<size_t>(n) + side;
                    const std::vector<float> &f = pg.topoFields[slot];
                    if (f.empty() || f[static_cast<size_t>(from)] == kInf) {
                        return kInf;
                    }
                    return static_cast<float>((f[static_cast<size_t>(from)] + pg.portLengthPx[slot] + extraPx) * res);
                });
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
            return fallbackGrid(g, ep.s, ep.g, ws, params, r, "no route in the voronoi Passage Graph");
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
                return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: a Topology leg vanished");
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
                return fallbackGrid(g, ep.s, ep.g, ws, params, r, "internal: a Topology leg vanished");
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

} // namespace ag::plan_detail
