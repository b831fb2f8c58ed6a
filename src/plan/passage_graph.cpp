// Passage Graph construction (step 6 of the method): one vertex per passage, one edge per pair of passages of an
// area, weighted by the length of a path between them inside that area. The `astar` variant finds those paths on
// the grid (one Dijkstra per passage covers all partners at once, instead of one A* per pair as in the paper); the
// `voronoi` variant follows the Topology Graph, which is orders of magnitude smaller than the grid.
#include "ag/passage_graph.hpp"

#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_internal.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace ag {

using namespace plan_detail;

namespace {

struct Link {
    int32_t a;
    int32_t b;
    float len;
};

/// Port cell of a passage: the traversable cell nearest to its centre, preferring cells of its two areas.
int32_t portCell(const PlanGrid &g, const Passage &p) {
    const double halfWidthPx = 0.5 * dist(p.line.a, p.line.b);
    const int radius = static_cast<int>(std::ceil(std::max(3.0, halfWidthPx + 2.0)));
    const int cc = static_cast<int>(std::floor(p.center.x));
    const int cr = static_cast<int>(std::floor(p.center.y));
    int32_t best = -1;
    int32_t bestAny = -1;
    double bestD = 1e300;
    double bestAnyD = 1e300;
    for (int r = cr - radius; r <= cr + radius; ++r) {
        for (int c = cc - radius; c <= cc + radius; ++c) {
            if (!g.free(c, r)) {
                continue;
            }
            const int32_t idx = g.index(c, r);
            const double d = dist({c + 0.5, r + 0.5}, p.center);
            const int32_t lab = g.labels[idx];
            if ((lab == p.areaA || lab == p.areaB) && d < bestD) {
                bestD = d;
                best = idx;
            }
            if (d < bestAnyD) {
                bestAnyD = d;
                bestAny = idx;
            }
        }
    }
    return best >= 0 ? best : bestAny;
}

void buildAreaNodeIndex(PassageGraph &pg, int32_t areaCount) {
    std::vector<int32_t> count(static_cast<size_t>(areaCount) + 1, 0);
    auto forAreas = [&](const PassageNode &n, auto &&fn) {
        if (n.cell < 0) {
            return;
        }
        if (n.areaA >= 0 && n.areaA < areaCount) {
            fn(n.areaA);
        }
        if (n.areaB >= 0 && n.areaB < areaCount && n.areaB != n.areaA) {
            fn(n.areaB);
        }
    };
    for (const PassageNode &n : pg.nodes) {
        forAreas(n, [&](int32_t a) { ++count[static_cast<size_t>(a) + 1]; });
    }
    for (int32_t a = 0; a < areaCount; ++a) {
        count[static_cast<size_t>(a) + 1] += count[static_cast<size_t>(a)];
    }
    pg.areaNodeOffset = count;
    pg.areaNodes.assign(static_cast<size_t>(count.back()), -1);
    std::vector<int32_t> fill(count.begin(), count.end() - 1);
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        forAreas(pg.nodes[i],
                 [&](int32_t a) { pg.areaNodes[static_cast<size_t>(fill[a]++)] = static_cast<int32_t>(i); });
    }
}

void buildAdjacency(PassageGraph &pg) {
    const size_t n = pg.nodes.size();
    pg.adjOffset.assign(n + 1, 0);
    for (const PassageEdge &e : pg.edges) {
        ++pg.adjOffset[static_cast<size_t>(e.a) + 1];
        ++pg.adjOffset[static_cast<size_t>(e.b) + 1];
    }
    for (size_t i = 0; i < n; ++i) {
        pg.adjOffset[i + 1] += pg.adjOffset[i];
    }
    pg.adjEdge.assign(static_cast<size_t>(pg.adjOffset.back()), -1);
    std::vector<int32_t> fill(pg.adjOffset.begin(), pg.adjOffset.end() - 1);
    for (size_t k = 0; k < pg.edges.size(); ++k) {
        const PassageEdge &e = pg.edges[k];
        pg.adjEdge[static_cast<size_t>(fill[e.a]++)] = static_cast<int32_t>(k);
        pg.adjEdge[static_cast<size_t>(fill[e.b]++)] = static_cast<int32_t>(k);
    }
}

/// Port zones on the grid: cells within a few steps of each port cell that belong to the passage's areas or to
/// no area, so that a search in either area can leave the port even if it sits on the other side of the line.
void buildGridZones(PassageGraph &pg, const PlanGrid &g) {
    const int w = g.meta.width;
    pg.zone.assign(g.traversable.size(), -1);
    constexpr int kRadius = 4;
    std::vector<int32_t> frontier;
    std::vector<int32_t> next;
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        const PassageNode &n = pg.nodes[i];
        if (n.cell < 0) {
            continue;
        }
        auto ok = [&](int32_t u) {
            const int32_t lab = g.labels[u];
            return g.traversable[u] != 0 && pg.zone[u] < 0 && (lab < 0 || lab == n.areaA || lab == n.areaB);
        };
        frontier.assign(1, n.cell);
        pg.zone[n.cell] = static_cast<int32_t>(i);
        for (int step = 0; step < kRadius && !frontier.empty(); ++step) {
            next.clear();
            for (const int32_t v : frontier) {
                const int r = v / w;
                const int c = v - r * w;
                for (int dr = -1; dr <= 1; ++dr) {
                    for (int dc = -1; dc <= 1; ++dc) {
                        if ((dr == 0 && dc == 0) || !g.meta.inside(c + dc, r + dr)) {
                            continue;
                        }
                        const int32_t u = v + dr * w + dc;
                        if (ok(u)) {
                            pg.zone[u] = static_cast<int32_t>(i);
                            next.push_back(u);
                        }
                    }
                }
            }
            frontier.swap(next);
        }
    }
}

/// Port zones on the Topology point graph: points reachable from the snapped point within a short distance
/// along the graph through the passage's two areas (or no area).
void buildTopoZones(PassageGraph &pg, const AreaGraph &ag) {
    const TopoPointGraph &t = pg.topo;
    pg.zone.assign(t.points.size(), -1);
    PlanWorkspace ws;
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        const PassageNode &n = pg.nodes[i];
        if (n.topoPoint < 0) {
            continue;
        }
        const Passage &p = ag.passages[i];
        const float radius = static_cast<float>(std::max(5.0, 0.5 * dist(p.line.a, p.line.b)) + 5.0);
        const int32_t s = n.topoPoint;
        csrSearch(
            t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, &s, nullptr, 1,
            [&](int32_t u) {
                const int32_t lab = t.label[u];
                return lab < 0 || lab == n.areaA || lab == n.areaB;
            },
            [](int32_t) { return 0.0f; },
            [&](int32_t u) {
                // Dijkstra settles by distance: the first point beyond the radius ends the zone.
                if (pg.zone[u] < 0) {
                    pg.zone[u] = static_cast<int32_t>(i);
                }
                return ws.pg[u] > radius;
            },
            1);
    }
}

void buildAStarEdges(PassageGraph &pg, const PlanGrid &g) {
    PlanWorkspace ws;
    std::vector<int32_t> targets;
    std::vector<int32_t> cells;
    const double res = g.meta.resolutionM;
    for (int32_t area = 0; area < g.areaCount; ++area) {
        const int32_t *nb = pg.areaNodes.data() + pg.areaNodeOffset[area];
        const int32_t cnt = pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area];
        for (int32_t i = 0; i < cnt; ++i) {
            const PassageNode &src = pg.nodes[nb[i]];
            ensureGridBuffers(ws, g.traversable.size());
            const uint32_t ts = nextStamp(ws.target, ws.targetStamp);
            int goals = 0;
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t c = pg.nodes[nb[j]].cell;
                if (ws.target[c] != ts) {
                    ws.target[c] = ts;
                    ++goals;
                }
            }
            if (goals == 0) {
                continue;
            }
            const int32_t s = src.cell;
            gridSearch(
                g, ws, &s, nullptr, 1,
                [&](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]) || ws.target[u] == ts; },
                [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.target[u] == ts; }, goals);
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t c = pg.nodes[nb[j]].cell;
                if (ws.seen[c] != ws.stamp || ws.closed[c] != ws.stamp) {
                    ++pg.missingPairs;
                    continue;
                }
                PassageEdge e;
                e.a = nb[i];
                e.b = nb[j];
                e.area = area;
                e.lengthM = ws.g[c] * res;
                traceCells(ws, c, e.path);
                pg.edges.push_back(std::move(e));
            }
        }
    }
}

TopoPointGraph buildPointGraph(const PlanGrid &g, const TopologyGraph &topo) {
    TopoPointGraph t;
    for (const TopoVertex &v : topo.vertices) {
        t.points.push_back(v.p);
    }
    std::vector<Link> links;
    for (const TopoEdge &e : topo.edges) {
        if (e.a < 0 || e.b < 0 || e.a >= static_cast<int32_t>(topo.vertices.size()) ||
            e.b >= static_cast<int32_t>(topo.vertices.size())) {
            continue;
        }
        int32_t prev = e.a;
        const size_t n = e.polyline.size();
        for (size_t k = 1; k + 1 < n; ++k) {
            const auto id = static_cast<int32_t>(t.points.size());
            t.points.push_back(e.polyline[k]);
            links.push_back({prev, id, 0.0f});
            prev = id;
        }
        links.push_back({prev, e.b, 0.0f});
    }
    const size_t np = t.points.size();
    t.cell.assign(np, -1);
    t.label.assign(np, -1);
    for (size_t i = 0; i < np; ++i) {
        const int32_t c = cellOf(g, t.points[i]);
        if (c >= 0 && g.traversable[c] != 0) {
            t.cell[i] = c;
            t.label[i] = g.labels[c];
        }
    }
    // Keep links whose both ends are placed and whose straight segment stays on traversable cells.
    std::vector<Link> kept;
    kept.reserve(links.size());
    for (Link l : links) {
        if (l.a == l.b || t.cell[l.a] < 0 || t.cell[l.b] < 0) {
            continue;
        }
        if (!segmentTraversable(g, t.points[l.a], t.points[l.b])) {
            continue;
        }
        l.len = static_cast<float>(dist(t.points[l.a], t.points[l.b]));
        kept.push_back(l);
    }
    t.adjOffset.assign(np + 1, 0);
    for (const Link &l : kept) {
        ++t.adjOffset[static_cast<size_t>(l.a) + 1];
        ++t.adjOffset[static_cast<size_t>(l.b) + 1];
    }
    for (size_t i = 0; i < np; ++i) {
        t.adjOffset[i + 1] += t.adjOffset[i];
    }
    t.adjTarget.assign(static_cast<size_t>(t.adjOffset.back()), -1);
    t.adjLengthPx.assign(static_cast<size_t>(t.adjOffset.back()), 0.0f);
    std::vector<int32_t> fill(t.adjOffset.begin(), t.adjOffset.end() - 1);
    for (const Link &l : kept) {
        t.adjTarget[static_cast<size_t>(fill[l.a])] = l.b;
        t.adjLengthPx[static_cast<size_t>(fill[l.a]++)] = l.len;
        t.adjTarget[static_cast<size_t>(fill[l.b])] = l.a;
        t.adjLengthPx[static_cast<size_t>(fill[l.b]++)] = l.len;
    }
    // Points per area (only points that are linked to something, or isolated vertices, all count).
    t.areaOffset.assign(static_cast<size_t>(g.areaCount) + 1, 0);
    for (size_t i = 0; i < np; ++i) {
        if (t.label[i] >= 0) {
            ++t.areaOffset[static_cast<size_t>(t.label[i]) + 1];
        }
    }
    for (int32_t a = 0; a < g.areaCount; ++a) {
        t.areaOffset[static_cast<size_t>(a) + 1] += t.areaOffset[static_cast<size_t>(a)];
    }
    t.areaPoints.assign(static_cast<size_t>(t.areaOffset.back()), -1);
    std::vector<int32_t> afill(t.areaOffset.begin(), t.areaOffset.end() - 1);
    for (size_t i = 0; i < np; ++i) {
        if (t.label[i] >= 0) {
            t.areaPoints[static_cast<size_t>(afill[t.label[i]]++)] = static_cast<int32_t>(i);
        }
    }
    return t;
}

/// The Topology point nearest to a passage centre: first among linked points of its two areas, then among
/// linked points without area, then any placed point.
int32_t snapToTopology(const TopoPointGraph &t, const Passage &p) {
    int32_t best = -1;
    double bestD = 1e300;
    auto scan = [&](const int32_t *ids, size_t n) {
        for (size_t k = 0; k < n; ++k) {
            const int32_t i = ids[k];
            if (t.adjOffset[i + 1] == t.adjOffset[i]) {
                continue;
            }
            const double d = dist(t.points[i], p.center);
            if (d < bestD) {
                bestD = d;
                best = i;
            }
        }
    };
    const auto areaCount = static_cast<int32_t>(t.areaOffset.size()) - 1;
    for (const int32_t a : {p.areaA, p.areaB}) {
        if (a >= 0 && a < areaCount) {
            scan(t.areaPoints.data() + t.areaOffset[a], static_cast<size_t>(t.areaOffset[a + 1] - t.areaOffset[a]));
        }
    }
    if (best >= 0) {
        return best;
    }
    for (size_t i = 0; i < t.points.size(); ++i) {
        if (t.cell[i] < 0 || t.adjOffset[i + 1] == t.adjOffset[i]) {
            continue;
        }
        const double d = dist(t.points[i], p.center) + (t.label[i] >= 0 ? 1e6 : 0.0);
        if (d < bestD) {
            bestD = d;
            best = static_cast<int32_t>(i);
        }
    }
    return best;
}

void buildVoronoiEdges(PassageGraph &pg, const PlanGrid &g) {
    const TopoPointGraph &t = pg.topo;
    PlanWorkspace ws;
    const double res = g.meta.resolutionM;
    for (int32_t area = 0; area < g.areaCount; ++area) {
        const int32_t *nb = pg.areaNodes.data() + pg.areaNodeOffset[area];
        const int32_t cnt = pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area];
        for (int32_t i = 0; i < cnt; ++i) {
            const PassageNode &src = pg.nodes[nb[i]];
            ensurePointBuffers(ws, t.points.size());
            const uint32_t ts = nextStamp(ws.ptarget, ws.ptargetStamp);
            int goals = 0;
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t tp = pg.nodes[nb[j]].topoPoint;
                if (ws.ptarget[tp] != ts) {
                    ws.ptarget[tp] = ts;
                    ++goals;
                }
            }
            if (goals == 0) {
                continue;
            }
            const int32_t s = src.topoPoint;
            csrSearch(
                t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, &s, nullptr,
                1, [&](int32_t u) { return usableInArea(pg, area, t.label[u], pg.zone[u]) || ws.ptarget[u] == ts; },
                [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.ptarget[u] == ts; }, goals);
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t tp = pg.nodes[nb[j]].topoPoint;
                if (ws.pseen[tp] != ws.pstamp || ws.pclosed[tp] != ws.pstamp) {
                    ++pg.missingPairs;
                    continue;
                }
                PassageEdge e;
                e.a = nb[i];
                e.b = nb[j];
                e.area = area;
                e.lengthM = ws.pg[tp] * res;
                tracePoints(ws, tp, e.path);
                pg.edges.push_back(std::move(e));
            }
        }
    }
}

} // namespace

PassageGraph buildPassageGraph(PlannerKind kind, const PlanGrid &grid, const AreaGraph &areaGraph,
                               const TopologyGraph &topo) {
    if (kind == PlannerKind::kGrid) {
        throw InternalError("plan: the grid planner has no Passage Graph");
    }
    const auto t0 = std::chrono::steady_clock::now();
    PassageGraph pg;
    pg.kind = kind;
    pg.meta = grid.meta;
    if (kind == PlannerKind::kVoronoi) {
        pg.topo = buildPointGraph(grid, topo);
    }
    pg.nodes.resize(areaGraph.passages.size());
    for (size_t i = 0; i < areaGraph.passages.size(); ++i) {
        const Passage &p = areaGraph.passages[i];
        PassageNode &n = pg.nodes[i];
        n.passage = static_cast<int32_t>(i);
        n.areaA = p.areaA;
        n.areaB = p.areaB;
        n.p = p.center;
        if (kind == PlannerKind::kAStar) {
            n.cell = portCell(grid, p);
            if (n.cell >= 0) {
                n.p = cellCentre(grid, n.cell);
            }
        } else {
            n.topoPoint = snapToTopology(pg.topo, p);
            if (n.topoPoint >= 0) {
                n.p = pg.topo.points[n.topoPoint];
                n.cell = pg.topo.cell[n.topoPoint];
            }
        }
    }
    buildAreaNodeIndex(pg, grid.areaCount);
    if (kind == PlannerKind::kAStar) {
        buildGridZones(pg, grid);
    } else {
        buildTopoZones(pg, areaGraph);
    }
    if (kind == PlannerKind::kAStar) {
        buildAStarEdges(pg, grid);
    } else {
        buildVoronoiEdges(pg, grid);
    }
    buildAdjacency(pg);
    pg.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return pg;
}

std::vector<Point2> edgePoints(const PassageGraph &g, const PassageEdge &e) {
    std::vector<Point2> out;
    out.reserve(e.path.size());
    const int w = g.meta.width;
    for (const int32_t v : e.path) {
        if (g.kind == PlannerKind::kAStar) {
            out.push_back({v % w + 0.5, v / w + 0.5});
        } else {
            out.push_back(g.topo.points[v]);
        }
    }
    return out;
}

} // namespace ag
