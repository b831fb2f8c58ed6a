// Passage Graph construction (step 6 of the method): one vertex per passage, one edge per pair of passages of an
// area, weighted by the length of a path between them inside that area. The `astar` variant finds those paths on
// the grid (one Dijkstra per passage covers all partners at once, instead of one A* per pair as in the paper); the
// `voronoi` variant follows the Topology Graph, which is orders of magnitude smaller than the grid.
#include "ag/passage_graph.hpp"

#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_internal.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <string>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tuple>
#include <utility>
#include <vector>

namespace ag {

using namespace plan_detail;

namespace {

/// Reports a long build's progress about once a second (issue 14: a build over 1 s shows progress).
class BuildProgress {
  public:
    explicit BuildProgress(const std::function<void(const std::string &)> &sink)
        : sink_(sink), start_(std::chrono::steady_clock::now()), last_(start_) {}
    /// `done` of `total` units of `what` finished.
    void tick(const char *what, size_t done, size_t total) {
        if (!sink_) {
            return;
        }
        const auto now = std::chrono::steady_clock::now();
        if (std::chrono::duration<double>(now - last_).count() < 1.0) {
            return;
        }
        last_ = now;
        char buf[160];
        std::snprintf(buf, sizeof buf, "%s %zu/%zu after %.1f s", what, done, total,
                      std::chrono::duration<double>(now - start_).count());
        sink_(buf);
    }

  private:
    const std::function<void(const std::string &)> &sink_;
    std::chrono::steady_clock::time_point start_;
    std::chrono::steady_clock::time_point last_;
};

struct Link {
    int32_t a;
    int32_t b;
    float len;
};

/// Per area, its main piece: the largest 4-connected set of traversable cells carrying its label (the piece its
/// searches join most of its passages in). mainCell[i] = 1 marks the cells of every area's main piece.
std::vector<uint8_t> mainPieceCells(const PlanGrid &g) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    const size_t n = g.labels.size();
    std::vector<int32_t> piece(n, -1);
    std::vector<int32_t> size;
    std::vector<int32_t> stack;
    std::vector<int32_t> best(static_cast<size_t>(std::max(g.areaCount, 0)), -1);
    for (size_t i = 0; i < n; ++i) {
        const int32_t lab = g.labels[i];
        if (lab < 0 || lab >= g.areaCount || g.traversable[i] == 0 || piece[i] >= 0) {
            continue;
        }
        const auto id = static_cast<int32_t>(size.size());
        size.push_back(0);
        piece[i] = id;
        stack.assign(1, static_cast<int32_t>(i));
        while (!stack.empty()) {
            const int32_t v = stack.back();
            stack.pop_back();
            ++size.back();
            const int r = v / w;
            const int c = v - r * w;
            auto visit = [&](int32_t u) {
                if (piece[u] < 0 && g.labels[u] == lab && g.traversable[u] != 0) {
                    piece[u] = id;
                    stack.push_back(u);
                }
            };
            if (c > 0) {
                visit(v - 1);
            }
            if (c + 1 < w) {
                visit(v + 1);
            }
            if (r > 0) {
                visit(v - w);
            }
            if (r + 1 < h) {
                visit(v + w);
            }
        }
        int32_t &b = best[static_cast<size_t>(lab)];
        if (b < 0 || size[static_cast<size_t>(id)] > size[static_cast<size_t>(b)]) {
            b = id;
        }
    }
    std::vector<uint8_t> mainCell(n, 0);
    for (size_t i = 0; i < n; ++i) {
        if (piece[i] >= 0 && best[static_cast<size_t>(g.labels[i])] == piece[i]) {
            mainCell[i] = 1;
        }
    }
    return mainCell;
}

/// Whether a node on `cell` joins the main pieces of both of the passage's areas (mainPieceCells): within `steps`
/// 4-connected steps through traversable cells of its two areas or of none (cells its port zone holds, which a
/// search in either area may use) lies a main-piece cell of each area. An area id outside [0, areaCount) needs
/// nothing.
bool joinsBothMainPieces(const PlanGrid &g, const Passage &p, int32_t cell, int steps,
                         const std::vector<uint8_t> &mainCell, std::vector<int32_t> &seen) {
    const int w = g.meta.width;
    const bool needA = p.areaA >= 0 && p.areaA < g.areaCount;
    const bool needB = p.areaB >= 0 && p.areaB < g.areaCount;
    bool gotA = !needA;
    bool gotB = !needB;
    auto take = [&](int32_t u) {
        if (mainCell[u] != 0) {
            gotA = gotA || g.labels[u] == p.areaA;
            gotB = gotB || g.labels[u] == p.areaB;
        }
    };
    seen.assign(1, cell);
    take(cell);
    size_t begin = 0;
    for (int step = 0; step < steps && !(gotA && gotB) && begin < seen.size(); ++step) {
        const size_t end = seen.size();
        for (size_t k = begin; k < end; ++k) {
            const int32_t v = seen[k];
            const int r = v / w;
            const int c = v - r * w;
            for (const auto &[dc, dr] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
                if (!g.meta.inside(c + dc, r + dr)) {
                    continue;
                }
                const int32_t u = v + dr * w + dc;
                const int32_t lab = g.labels[u];
                if (g.traversable[u] == 0 || !(lab < 0 || lab == p.areaA || lab == p.areaB) ||
                    std::find(seen.begin(), seen.end(), u) != seen.end()) {
                    continue;
                }
                seen.push_back(u);
                take(u);
            }
        }
        begin = end;
    }
    return gotA && gotB;
}

/// Node cell of a passage: the traversable cell nearest to its centre, preferring cells of its two areas; of
/// those, one that joins the main pieces of both areas (joinsBothMainPieces) where the window round the passage
/// holds one. Without that preference a node on a cell of a cut-off piece of an area (a crack in clutter, or a
/// wide door whose centre lies in one area away from the label border) is joined to none of that area's other
/// passages inside it. A passage with no such cell (both sides of it in pieces cut off from the rest of their
/// areas, e.g. a contact on a free-space island) keeps the nearest cell.
int32_t portCell(const PlanGrid &g, const Passage &p, int zoneSteps, const std::vector<uint8_t> &mainCell,
                 std::vector<int32_t> &seen) {
    const double halfWidthPx = 0.5 * dist(p.line.a, p.line.b);
    const int radius = static_cast<int>(std::ceil(std::max(3.0, halfWidthPx + 2.0)));
    const int cc = static_cast<int>(std::floor(p.center.x));
    const int cr = static_cast<int>(std::floor(p.center.y));
    int32_t best = -1;
    int32_t bestAny = -1;
    double bestD = 1e300;
    double bestAnyD = 1e300;
    std::vector<std::pair<double, int32_t>> own; // cells of the two areas, by distance then scan order
    for (int r = cr - radius; r <= cr + radius; ++r) {
        for (int c = cc - radius; c <= cc + radius; ++c) {
            if (!g.free(c, r)) {
                continue;
            }
            const int32_t idx = g.index(c, r);
            const double d = dist({c + 0.5, r + 0.5}, p.center);
            const int32_t lab = g.labels[idx];
            if (lab == p.areaA || lab == p.areaB) {
                own.emplace_back(d, idx);
                if (d < bestD) {
                    bestD = d;
                    best = idx;
                }
            }
            if (d < bestAnyD) {
                bestAnyD = d;
                bestAny = idx;
            }
        }
    }
    if (best < 0 || mainCell.empty() || joinsBothMainPieces(g, p, best, zoneSteps, mainCell, seen)) {
        return best >= 0 ? best : bestAny;
    }
    std::stable_sort(own.begin(), own.end(), [](const auto &x, const auto &y) { return x.first < y.first; });
    for (const auto &[d, idx] : own) {
        if (joinsBothMainPieces(g, p, idx, zoneSteps, mainCell, seen)) {
            return idx;
        }
    }
    return best;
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
void buildGridZones(PassageGraph &pg, const PlanGrid &g, int steps, std::vector<int32_t> &zone) {
    const int w = g.meta.width;
    zone.assign(g.traversable.size(), -1);
    std::vector<int32_t> frontier;
    std::vector<int32_t> next;
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        const PassageNode &n = pg.nodes[i];
        if (n.cell < 0) {
            continue;
        }
        auto ok = [&](int32_t u) {
            const int32_t lab = g.labels[u];
            return g.traversable[u] != 0 && zone[u] < 0 && (lab < 0 || lab == n.areaA || lab == n.areaB);
        };
        frontier.assign(1, n.cell);
        zone[n.cell] = static_cast<int32_t>(i);
        for (int step = 0; step < steps && !frontier.empty(); ++step) {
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
                            zone[u] = static_cast<int32_t>(i);
                            next.push_back(u);
                        }
                    }
                }
            }
            frontier.swap(next);
        }
    }
}

/// Bounding boxes of the cells each area's searches may use (its cells and its passages' port zones).
std::vector<std::array<int, 4>> areaBoxes(const PassageGraph &pg, const PlanGrid &g) {
    const int w = g.meta.width;
    std::vector<std::array<int, 4>> box(static_cast<size_t>(g.areaCount), {w, g.meta.height, -1, -1});
    auto grow = [&](int32_t area, int32_t cell) {
        auto &b = box[static_cast<size_t>(area)];
        const int r = cell / w;
        const int c = cell - r * w;
        b = {std::min(b[0], c), std::min(b[1], r), std::max(b[2], c), std::max(b[3], r)};
    };
    for (int32_t i = 0; i < static_cast<int32_t>(g.labels.size()); ++i) {
        if (g.labels[i] >= 0) {
            grow(g.labels[i], i);
        }
        if (!pg.zone.empty() && pg.zone[i] >= 0) {
            const PassageNode &n = pg.nodes[static_cast<size_t>(pg.zone[i])];
            for (const int32_t a : {n.areaA, n.areaB}) {
                if (a >= 0 && a < g.areaCount) {
                    grow(a, i);
                }
            }
        }
    }
    return box;
}

/// Distance from q to the segment a-b [px].
double segmentDistance(Point2 q, Point2 a, Point2 b) {
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    const double t = len2 > 0.0 ? std::clamp(((q.x - a.x) * dx + (q.y - a.y) * dy) / len2, 0.0, 1.0) : 0.0;
    return dist(q, Point2{a.x + t * dx, a.y + t * dy});
}

/// PassageGraph::areaLeaks: per area, whether a traversable cell of it touches (4-adjacent) a traversable cell of
/// another label farther than coverPx from every passage line between the two (coverPx < 0: every area leaks).
std::vector<uint8_t> leakingAreas(const PlanGrid &g, const AreaGraph &areaGraph, double coverPx) {
    std::vector<uint8_t> leaks(static_cast<size_t>(g.areaCount), coverPx < 0.0 ? 1 : 0);
    if (coverPx < 0.0) {
        return leaks;
    }
    // Passage lines per area, so a border cell is tested against its own area's passages only.
    std::vector<std::vector<int32_t>> byArea(static_cast<size_t>(g.areaCount));
    for (size_t i = 0; i < areaGraph.passages.size(); ++i) {
        const Passage &p = areaGraph.passages[i];
        for (const int32_t a : {p.areaA, p.areaB}) {
            if (a >= 0 && a < g.areaCount) {
                byArea[static_cast<size_t>(a)].push_back(static_cast<int32_t>(i));
            }
        }
    }
    auto covered = [&](int32_t area, int32_t other, Point2 q) {
        for (const int32_t i : byArea[static_cast<size_t>(area)]) {
            const Passage &p = areaGraph.passages[static_cast<size_t>(i)];
            if ((p.areaA == other || p.areaB == other) && segmentDistance(q, p.line.a, p.line.b) <= coverPx) {
                return true;
            }
        }
        return false;
    };
    const int w = g.meta.width;
    const int h = g.meta.height;
    auto contact = [&](int32_t u, int32_t v) {
        const int32_t lu = g.labels[u];
        const int32_t lv = g.labels[v];
        if (lu == lv || g.traversable[u] == 0 || g.traversable[v] == 0) {
            return;
        }
        const Point2 q{0.5 * (cellCentre(g, u).x + cellCentre(g, v).x),
                       0.5 * (cellCentre(g, u).y + cellCentre(g, v).y)};
        for (const auto &[area, other] : {std::pair{lu, lv}, std::pair{lv, lu}}) {
            if (area >= 0 && area < g.areaCount && leaks[static_cast<size_t>(area)] == 0 &&
                (other < 0 || !covered(area, other, q))) {
                leaks[static_cast<size_t>(area)] = 1;
            }
        }
    };
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const int32_t u = r * w + c;
            if (c + 1 < w) {
                contact(u, u + 1);
            }
            if (r + 1 < h) {
                contact(u, u + w);
            }
        }
    }
    return leaks;
}

void buildAStarEdges(PassageGraph &pg, const PlanGrid &g, size_t fieldBudgetCells, BuildProgress &progress) {
    PlanWorkspace ws;
    const double res = g.meta.resolutionM;
    const int w = g.meta.width;
    // Distance fields (one per node and side) make start/goal legs a lookup plus a descent; they are kept only
    // while their total size stays within a budget, else queries search the area instead.
    const std::vector<std::array<int, 4>> box = areaBoxes(pg, g);
    size_t fieldCells = 0;
    for (const PassageNode &n : pg.nodes) {
        for (const int32_t a : {n.areaA, n.areaB}) {
            if (n.cell >= 0 && a >= 0 && a < g.areaCount && box[a][2] >= box[a][0]) {
                fieldCells +=
                    static_cast<size_t>(box[a][2] - box[a][0] + 1) * static_cast<size_t>(box[a][3] - box[a][1] + 1);
            }
        }
    }
    const bool withFields = fieldCells <= fieldBudgetCells;
    if (withFields) {
        pg.fields.assign(2 * pg.nodes.size(), {});
    }
    for (int32_t area = 0; area < g.areaCount; ++area) {
        const int32_t *nb = pg.areaNodes.data() + pg.areaNodeOffset[area];
        const int32_t cnt = pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area];
        progress.tick("areas", static_cast<size_t>(area), static_cast<size_t>(g.areaCount));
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
            if (goals == 0 && !withFields) {
                continue;
            }
            const int32_t s = src.cell;
            gridSearch(
                g, ws, &s, nullptr, 1,
                [&](int32_t u) { return usableInArea(pg, area, g.labels[u], pg.zone[u]) || ws.target[u] == ts; },
                [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.target[u] == ts; },
                withFields ? std::numeric_limits<int>::max() : goals);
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
            if (withFields) {
                DistanceField &f = pg.fields[2 * static_cast<size_t>(nb[i]) + sideOf(src, area)];
                const auto &b = box[area];
                f.x0 = b[0];
                f.y0 = b[1];
                f.w = b[2] - b[0] + 1;
                f.h = b[3] - b[1] + 1;
                f.d.assign(static_cast<size_t>(f.w) * static_cast<size_t>(f.h), kInf);
                for (int r = 0; r < f.h; ++r) {
                    for (int c = 0; c < f.w; ++c) {
                        const int32_t idx = (r + f.y0) * w + (c + f.x0);
                        if (ws.seen[idx] == ws.stamp && ws.closed[idx] == ws.stamp) {
                            f.d[static_cast<size_t>(r) * f.w + c] = ws.g[idx];
                        }
                    }
                }
            }
        }
    }
}

/// True if the chord pl[i]-pl[j] is at most maxChordPx long, stays within simplifyPx of every point between them
/// and on traversable cells.
bool chordFits(const PlanGrid &g, const std::vector<Point2> &pl, size_t i, size_t j, double maxChordPx,
               double simplifyPx) {
    const Point2 a = pl[i];
    const Point2 b = pl[j];
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len = std::sqrt(dx * dx + dy * dy);
    if (len > maxChordPx) {
        return false;
    }
    for (size_t k = i + 1; k < j; ++k) {
        const double off = len > 0.0 ? std::abs((pl[k].x - a.x) * dy - (pl[k].y - a.y) * dx) / len : dist(pl[k], a);
        if (off > simplifyPx) {
            return false;
        }
    }
    return segmentTraversable(g, a, b);
}

TopoPointGraph buildPointGraph(const PlanGrid &g, const TopologyGraph &topo, double simplifyPx, double maxChordM) {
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
        // The polyline simplified: a point is kept only where the chord from the last kept point to the next one
        // would stray more than simplifyPx from the points in between, leave traversable space or grow longer
        // than maxChordM (query ends join the graph at its points, so they must not be far apart). Fewer points
        // make every search on this graph and every shortening of a path along it cheaper.
        int32_t prev = e.a;
        const std::vector<Point2> &pl = e.polyline;
        const size_t n = pl.size();
        size_t anchor = 0;
        for (size_t k = 1; k + 1 < n; ++k) {
            if (chordFits(g, pl, anchor, k + 1, maxChordM / g.meta.resolutionM, simplifyPx)) {
                continue;
            }
            const auto id = static_cast<int32_t>(t.points.size());
            t.points.push_back(pl[k]);
            links.push_back({prev, id, 0.0f});
            prev = id;
            anchor = k;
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
    // Buckets of linked area points.
    t.bucketsX = (g.meta.width + t.bucketPx - 1) / t.bucketPx;
    t.bucketsY = (g.meta.height + t.bucketPx - 1) / t.bucketPx;
    const size_t nb = static_cast<size_t>(t.bucketsX) * static_cast<size_t>(t.bucketsY);
    auto bucketOf = [&](size_t i) {
        const auto bx = static_cast<size_t>(static_cast<int>(t.points[i].x) / t.bucketPx);
        const auto by = static_cast<size_t>(static_cast<int>(t.points[i].y) / t.bucketPx);
        return by * static_cast<size_t>(t.bucketsX) + bx;
    };
    auto indexed = [&](size_t i) { return t.label[i] >= 0 && t.adjOffset[i + 1] != t.adjOffset[i]; };
    t.bucketOffset.assign(nb + 1, 0);
    for (size_t i = 0; i < np; ++i) {
        if (indexed(i)) {
            ++t.bucketOffset[bucketOf(i) + 1];
        }
    }
    for (size_t b = 0; b < nb; ++b) {
        t.bucketOffset[b + 1] += t.bucketOffset[b];
    }
    t.bucketPoints.assign(static_cast<size_t>(t.bucketOffset.back()), -1);
    std::vector<int32_t> bfill(t.bucketOffset.begin(), t.bucketOffset.end() - 1);
    for (size_t i = 0; i < np; ++i) {
        if (indexed(i)) {
            t.bucketPoints[static_cast<size_t>(bfill[bucketOf(i)]++)] = static_cast<int32_t>(i);
        }
    }
    return t;
}

/// The sight tree of one node side (see PassageGraph::sightNext) from the search tree in ws (just run from the
/// port over the area's points, values in topoFields[slot]): points in order of distance, each linked to its
/// parent's next point if it sees it under the shortcut test, else to its parent. One segment test per point.
void buildSightTree(PassageGraph &pg, const PlanGrid &g, const PlanWorkspace &ws, size_t slot, float thr) {
    const TopoPointGraph &t = pg.topo;
    const std::vector<float> &f = pg.topoFields[slot];
    const size_t np = t.points.size();
    const PassageNode &node = pg.nodes[slot / 2];
    std::vector<int32_t> &next = pg.sightNext[slot];
    std::vector<float> &len = pg.sightLength[slot];
    next.assign(np, PassageGraph::kSightNone);
    len.assign(np, kInf);
    // Tree order (every parent before its children): breadth first from the root over child lists.
    std::vector<int32_t> childOffset(np + 1, 0);
    std::vector<int32_t> order;
    for (size_t k = 0; k < np; ++k) {
        if (f[k] < kInf && ws.pparent[k] >= 0) {
            ++childOffset[static_cast<size_t>(ws.pparent[k]) + 1];
        } else if (f[k] < kInf) {
            order.push_back(static_cast<int32_t>(k));
        }
    }
    for (size_t k = 0; k < np; ++k) {
        childOffset[k + 1] += childOffset[k];
    }
    std::vector<int32_t> children(static_cast<size_t>(childOffset.back()));
    std::vector<int32_t> fill(childOffset.begin(), childOffset.end() - 1);
    for (size_t k = 0; k < np; ++k) {
        if (f[k] < kInf && ws.pparent[k] >= 0) {
            children[static_cast<size_t>(fill[ws.pparent[k]]++)] = static_cast<int32_t>(k);
        }
    }
    for (size_t head = 0; head < order.size(); ++head) {
        const int32_t v = order[head];
        for (int32_t k = childOffset[v]; k < childOffset[v + 1]; ++k) {
            order.push_back(children[static_cast<size_t>(k)]);
        }
    }
    const std::vector<Point2> &portPath = pg.portPath[slot];
    auto clearOf = [&](Point2 q) {
        const int32_t c = cellOf(g, q);
        return c >= 0 ? g.clearancePx[c] : 0.0f;
    };
    auto sees = [&](Point2 a, Point2 b) {
        const float ca = clearOf(a);
        const float cb = clearOf(b);
        return segmentOk(g, a, b, ca, cb, thr, EndRamp{a, b, ca, cb});
    };
    auto posOf = [&](int32_t id) { return id == PassageGraph::kSightNode ? node.p : t.points[id]; };
    for (const int32_t p : order) {
        const int32_t parent = ws.pparent[p];
        const Point2 pp = t.points[p];
        if (parent < 0) { // the port
            const bool straight = portPath.size() <= 2 || sees(pp, node.p);
            next[p] = straight ? PassageGraph::kSightNode : PassageGraph::kSightPort;
            len[p] = static_cast<float>(straight ? dist(pp, node.p) : pg.portLengthPx[slot]);
            continue;
        }
        const int32_t up = next[parent];
        if (up == PassageGraph::kSightNone) {
            continue;
        }
        const bool canSkip = up != PassageGraph::kSightPort && sees(pp, posOf(up));
        const int32_t to = canSkip ? up : parent;
        next[p] = to;
        len[p] = fastDist(pp, posOf(to)) + (to == PassageGraph::kSightNode ? 0.0f : len[to]);
    }
}

/// An edge's path from node a to node b along b's sight tree: a's port path, then from a's port up the tree of
/// b's side in the edge's area. Empty if there is no such tree or it does not reach a's port.
std::vector<Point2> sightPath(const PassageGraph &pg, const PassageEdge &e) {
    std::vector<Point2> out;
    auto appendPoint = [](std::vector<Point2> &o, Point2 p) {
        if (o.empty() || o.back() != p) {
            o.push_back(p);
        }
    };
    const size_t slotA = 2 * static_cast<size_t>(e.a) + sideOf(pg.nodes[e.a], e.area);
    const size_t slotB = 2 * static_cast<size_t>(e.b) + sideOf(pg.nodes[e.b], e.area);
    if (pg.sightNext.empty() || pg.sightNext[slotB].empty()) {
        return out;
    }
    const std::vector<int32_t> &next = pg.sightNext[slotB];
    int32_t v = pg.nodes[e.a].port[sideOf(pg.nodes[e.a], e.area)];
    if (v < 0 || next[static_cast<size_t>(v)] == PassageGraph::kSightNone) {
        return out;
    }
    for (const Point2 &p : pg.portPath[slotA]) {
        appendPoint(out, p);
    }
    appendPoint(out, pg.topo.points[static_cast<size_t>(v)]);
    for (size_t guard = next.size(); next[static_cast<size_t>(v)] >= 0 && guard > 0; --guard) {
        v = next[static_cast<size_t>(v)];
        appendPoint(out, pg.topo.points[static_cast<size_t>(v)]);
    }
    if (next[static_cast<size_t>(v)] == PassageGraph::kSightNode) {
        appendPoint(out, pg.nodes[e.b].p);
    } else if (next[static_cast<size_t>(v)] == PassageGraph::kSightPort) {
        const std::vector<Point2> &back = pg.portPath[slotB];
        for (auto it = back.rbegin(); it != back.rend(); ++it) {
            appendPoint(out, *it);
        }
    } else {
        out.clear();
    }
    if (out.size() < 2) {
        out.clear();
    } else {
        out.front() = pg.nodes[e.a].p;
        out.back() = pg.nodes[e.b].p;
    }
    return out;
}

/// Bounding boxes of each area's cells, its passages' node cells and port zones (the voronoi variant's grid fields).
std::vector<std::array<int, 4>> voronoiAreaBoxes(const PassageGraph &pg, const PlanGrid &g) {
    const int w = g.meta.width;
    std::vector<std::array<int, 4>> box(static_cast<size_t>(g.areaCount), {w, g.meta.height, -1, -1});
    auto grow = [&](int32_t area, int32_t cell) {
        auto &b = box[static_cast<size_t>(area)];
        const int r = cell / w;
        const int c = cell - r * w;
        b = {std::min(b[0], c), std::min(b[1], r), std::max(b[2], c), std::max(b[3], r)};
    };
    for (int32_t i = 0; i < static_cast<int32_t>(g.labels.size()); ++i) {
        if (g.labels[i] >= 0 && g.labels[i] < g.areaCount) {
            grow(g.labels[i], i);
        }
    }
    for (const PassageNode &n : pg.nodes) {
        for (const int32_t a : {n.areaA, n.areaB}) {
            if (n.cell >= 0 && a >= 0 && a < g.areaCount) {
                grow(a, n.cell);
            }
        }
    }
    for (int32_t i = 0; i < static_cast<int32_t>(pg.cellZone.size()); ++i) {
        if (pg.cellZone[i] >= 0) {
            const PassageNode &n = pg.nodes[static_cast<size_t>(pg.cellZone[i])];
            for (const int32_t a : {n.areaA, n.areaB}) {
                if (a >= 0 && a < g.areaCount) {
                    grow(a, i);
                }
            }
        }
    }
    return box;
}

void buildVoronoiEdges(PassageGraph &pg, const PlanGrid &g, double straightClearancePx, const PlanParams &params,
                       BuildProgress &progress) {
    const TopoPointGraph &t = pg.topo;
    PlanWorkspace ws;
    const double res = g.meta.resolutionM;
    pg.areaBox = voronoiAreaBoxes(pg, g);
    auto portOf = [&](int32_t node, int32_t area) { return pg.nodes[node].port[sideOf(pg.nodes[node], area)]; };
    auto portLen = [&](int32_t node, int32_t area) {
        return pg.portLengthPx[2 * static_cast<size_t>(node) + sideOf(pg.nodes[node], area)];
    };
    // Distances from every port over the Topology points of its area, so a query's start and goal costs are
    // lookups (kept while small: 2 x nodes x points floats within a budget).
    const size_t np = t.points.size();
    const bool withFields = 2 * pg.nodes.size() * np <= (size_t{32} << 20);
    if (withFields) {
        pg.topoFields.assign(2 * pg.nodes.size(), {});
        if (straightClearancePx >= 0.0) {
            pg.sightNext.assign(2 * pg.nodes.size(), {});
            pg.sightLength.assign(2 * pg.nodes.size(), {});
        }
    }
    struct Pair {
        int32_t a;
        int32_t b;
        int32_t area;
    };
    std::vector<Pair> gridPairs;
    for (int32_t area = 0; area < g.areaCount; ++area) {
        const int32_t *nb = pg.areaNodes.data() + pg.areaNodeOffset[area];
        const int32_t cnt = pg.areaNodeOffset[area + 1] - pg.areaNodeOffset[area];
        progress.tick("areas", static_cast<size_t>(area), static_cast<size_t>(g.areaCount));
        for (int32_t i = 0; i < cnt; ++i) {
            const int32_t s = portOf(nb[i], area);
            ensurePointBuffers(ws, t.points.size());
            const uint32_t ts = nextStamp(ws.ptarget, ws.ptargetStamp);
            int goals = 0;
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t tp = portOf(nb[j], area);
                if (tp >= 0 && ws.ptarget[tp] != ts) {
                    ws.ptarget[tp] = ts;
                    ++goals;
                }
            }
            if (s < 0 || (goals == 0 && !withFields)) {
                for (int32_t j = i + 1; s < 0 && j < cnt; ++j) {
                    gridPairs.push_back({nb[i], nb[j], area});
                }
                continue;
            }
            csrSearch(
                t.points.size(), t.adjOffset, t.adjTarget, [&](int32_t k) { return t.adjLengthPx[k]; }, ws, &s, nullptr,
                1, [&](int32_t u) { return usableInArea(pg, area, t.label[u], pg.zone[u]) || ws.ptarget[u] == ts; },
                [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.ptarget[u] == ts; },
                withFields ? std::numeric_limits<int>::max() : goals);
            if (withFields) {
                const size_t slot = 2 * static_cast<size_t>(nb[i]) + sideOf(pg.nodes[nb[i]], area);
                std::vector<float> &f = pg.topoFields[slot];
                f.assign(np, kInf);
                for (size_t k = 0; k < np; ++k) {
                    if (ws.pseen[k] == ws.pstamp && ws.pclosed[k] == ws.pstamp) {
                        f[k] = ws.pg[k];
                    }
                }
                if (straightClearancePx >= 0.0) {
                    buildSightTree(pg, g, ws, slot, static_cast<float>(straightClearancePx));
                }
            }
            for (int32_t j = i + 1; j < cnt; ++j) {
                const int32_t tp = portOf(nb[j], area);
                if (tp < 0 || ws.pseen[tp] != ws.pstamp || ws.pclosed[tp] != ws.pstamp) {
                    gridPairs.push_back({nb[i], nb[j], area});
                    continue;
                }
                PassageEdge e;
                e.a = nb[i];
                e.b = nb[j];
                e.area = area;
                e.lengthM = (portLen(nb[i], area) + ws.pg[tp] + portLen(nb[j], area)) * res;
                tracePoints(ws, tp, e.path);
                pg.edges.push_back(std::move(e));
            }
        }
    }
    // Passages in sight of each other (with the clearance shortened paths keep) get the straight segment
    // instead, and every other edge its Topology path shortened once here, so edge costs are the lengths queries
    // return and a query does not shorten the same corridor again.
    if (straightClearancePx >= 0.0) {
        const auto thr = static_cast<float>(straightClearancePx);
        for (PassageEdge &e : pg.edges) {
            progress.tick("edges shortened", static_cast<size_t>(&e - pg.edges.data()), pg.edges.size());
            const Point2 a = pg.nodes[e.a].p;
            const Point2 b = pg.nodes[e.b].p;
            const float ca = g.clearancePx[pg.nodes[e.a].cell];
            const float cb = g.clearancePx[pg.nodes[e.b].cell];
            if (segmentOk(g, a, b, ca, cb, thr, EndRamp{a, b, ca, cb})) {
                e.straight = true;
                e.path.clear();
                e.lengthM = dist(a, b) * res;
            } else {
                std::vector<Point2> sight = sightPath(pg, e);
                e.shortcut = sight.empty() ? shortenPath(g, edgePoints(pg, e), straightClearancePx)
                                           : shortenPathWith(g, sight, straightClearancePx, params.sightEdgePasses,
                                                             params.sightEdgeCornerRounds, params.shortenStepPx);
                e.lengthM = polylineLengthPx(e.shortcut) * res;
            }
        }
    }
    // Pairs the Topology Graph does not join inside their area (it was pruned where the area is narrower than
    // twice the Voronoi clearance) get a grid path inside the area instead, so the graph has the connections the
    // grid has. One exact distance field per node side (boxDistanceField over the area's box, the area's passage
    // cells as sinks) joins that node to all its such partners at once, instead of one grid A* per pair. The fields
    // of node sides without a Topology point are kept for queries (their legs are lookups and descents).
    const bool anyPortless = std::any_of(pg.nodes.begin(), pg.nodes.end(), [&](const PassageNode &n) {
        return n.cell >= 0 && (n.port[0] < 0 || n.port[1] < 0);
    });
    // The length guarantee (PlanParams::maxDetour): an edge along the Topology Graph longer than maxDetour times
    // its chord (the lower bound of the grid distance) is checked against the grid distance inside its area.
    std::vector<size_t> bent;
    if (straightClearancePx >= 0.0) {
        for (size_t i = 0; i < pg.edges.size(); ++i) {
            const PassageEdge &e = pg.edges[i];
            if (!e.straight && e.lengthM / res > params.maxDetour * dist(pg.nodes[e.a].p, pg.nodes[e.b].p)) {
                bent.push_back(i);
            }
        }
    }
    if (gridPairs.empty() && !anyPortless && bent.empty()) {
        return; // the Topology Graph joins everything: no grid work (and no per-cell buffers) at all
    }
    const std::vector<std::array<int, 4>> &box = pg.areaBox;
    std::vector<uint8_t> keep(2 * pg.nodes.size(), 0);
    size_t keptCells = 0;
    for (size_t i = 0; i < pg.nodes.size(); ++i) {
        const PassageNode &n = pg.nodes[i];
        for (int side = 0; side < 2; ++side) {
            const int32_t area = side == 0 ? n.areaA : n.areaB;
            if (n.cell >= 0 && n.port[side] < 0 && area >= 0 && area < g.areaCount && box[area][2] >= box[area][0]) {
                const size_t cells = static_cast<size_t>(box[area][2] - box[area][0] + 1) *
                                     static_cast<size_t>(box[area][3] - box[area][1] + 1);
                if (keptCells + cells <= static_cast<size_t>(params.voronoiFieldCells)) {
                    keep[2 * i + side] = 1;
                    keptCells += cells;
                }
            }
        }
    }
    pg.fields.assign(2 * pg.nodes.size(), {});
    // A field's scratch: Dial's buckets, and the cells of its area's Passage Graph nodes, sorted (the field's sinks,
    // entered but not searched from). A list, not marks in a grid, so that fields are grown on several threads.
    struct FieldScratch {
        std::array<std::vector<int32_t>, 3> buckets;
        std::vector<int32_t> sinks;
    };
    auto fieldOf = [&](int32_t node, int32_t area, DistanceField &scratch, FieldScratch &fs, float maxKey = kInf,
                       const std::array<int, 4> *within = nullptr) -> const DistanceField & {
        const size_t slot = 2 * static_cast<size_t>(node) + sideOf(pg.nodes[node], area);
        DistanceField &f = keep[slot] != 0 ? pg.fields[slot] : scratch;
        if (keep[slot] != 0 && !f.d.empty()) {
            return f;
        }
        fs.sinks.clear();
        for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
            const int32_t c = pg.nodes[pg.areaNodes[k]].cell;
            if (c >= 0) {
                fs.sinks.push_back(c);
            }
        }
        std::sort(fs.sinks.begin(), fs.sinks.end());
        // A bounded field reaches no farther than maxKey from its source in either axis.
        std::array<int, 4> b = box[area];
        if (maxKey < kInf) {
            const int reach = static_cast<int>(std::ceil(maxKey)) + 1;
            const int sc = pg.nodes[node].cell % g.meta.width;
            const int sr = pg.nodes[node].cell / g.meta.width;
            b = {std::max(b[0], sc - reach), std::max(b[1], sr - reach), std::min(b[2], sc + reach),
                 std::min(b[3], sr + reach)};
        }
        if (within != nullptr && keep[slot] == 0) {
            b = {std::max(b[0], (*within)[0]), std::max(b[1], (*within)[1]), std::min(b[2], (*within)[2]),
                 std::min(b[3], (*within)[3])};
        }
        boxDistanceField(
            g, pg.nodes[node].cell, b,
            [&](int32_t u) {
                return cellUsableInArea(pg, area, g.labels[u], pg.cellZone.empty() ? -1 : pg.cellZone[u]);
            },
            [&](int32_t u) { return std::binary_search(fs.sinks.begin(), fs.sinks.end(), u); }, f, fs.buckets,
            keep[slot] != 0 ? kInf : maxKey);
        return f;
    };
    // Bent edges, grouped by area and first node: one field from that node, bounded by the longest of its edges /
    // maxDetour, checks them all; an edge whose far node the field reaches closer than its length / maxDetour is
    // replaced by the field's descent, shortened.
    std::sort(bent.begin(), bent.end(), [&](size_t x, size_t y) {
        return std::tie(pg.edges[x].area, pg.edges[x].a) < std::tie(pg.edges[y].area, pg.edges[y].a);
    });
    struct Group {
        size_t begin;
        size_t end;
        float bound;
    };
    std::vector<Group> groups;
    for (size_t i = 0; i < bent.size();) {
        size_t j = i;
        float bound = 0.0f;
        while (j < bent.size() && pg.edges[bent[j]].area == pg.edges[bent[i]].area &&
               pg.edges[bent[j]].a == pg.edges[bent[i]].a) {
            bound = std::max(bound, static_cast<float>(pg.edges[bent[j]].lengthM / res / params.maxDetour));
            ++j;
        }
        groups.push_back({i, j, bound});
        i = j;
    }
    // The groups are checked on all cores at once (the largest share of the build): each reads only the grid and
    // the nodes, and writes only its own edges and its own node side's kept field, so the graph is the one a
    // single thread builds.
    struct CheckScratch {
        DistanceField field;
        FieldScratch fs;
        std::vector<int32_t> cells;
    };
    tbb::enumerable_thread_specific<CheckScratch> checkScratch;
    std::atomic<size_t> refined{0};
    std::mutex progressMutex;
    size_t checked = 0;
    auto checkGroup = [&](const Group &grp, CheckScratch &cs) {
        const int32_t area = pg.edges[bent[grp.begin]].area;
        const int32_t src = pg.edges[bent[grp.begin]].a;
        if (pg.nodes[src].cell < 0 || area < 0 || area >= g.areaCount || box[area][2] < box[area][0]) {
            return;
        }
        // What decides an edge's check and descent lies near the edge: for every cell u of a path of length at
        // most L between its nodes a and b, |u - a| + |u - b| <= L, so u is within L / 2 of their midpoint, and so
        // is every cell whose value the descent from b compares (each is one step beside such a path, and those
        // below the current cell's value have paths shorter than it). The field covers the box of these discs (L
        // = the edge's bound, 2 px more for a step and for float sums of equal lengths), not the square twice the
        // group's bound across, and has the same values there: the same edges are replaced by the same paths.
        const int w = g.meta.width;
        const int32_t sc = pg.nodes[src].cell;
        std::array<int, 4> within{sc % w, sc / w, sc % w, sc / w};
        for (size_t k = grp.begin; k < grp.end; ++k) {
            const PassageEdge &e = pg.edges[bent[k]];
            const int32_t tc = pg.nodes[e.b].cell;
            if (tc >= 0) {
                const int half = static_cast<int>(std::ceil((e.lengthM / res / params.maxDetour + 4.0) / 2.0)) + 2;
                const int mc = (sc % w + tc % w) / 2;
                const int mr = (sc / w + tc / w) / 2;
                within = {std::min(within[0], mc - half), std::min(within[1], mr - half),
                          std::max(within[2], mc + half), std::max(within[3], mr + half)};
            }
        }
        const DistanceField &f = fieldOf(src, area, cs.field, cs.fs, grp.bound + 2.0f, &within);
        for (size_t k = grp.begin; k < grp.end; ++k) {
            PassageEdge &e = pg.edges[bent[k]];
            const PassageNode &nb = pg.nodes[e.b];
            const double lenPx = e.lengthM / res;
            if (nb.cell < 0 || !(f.at(nb.cell % g.meta.width, nb.cell / g.meta.width) * params.maxDetour < lenPx) ||
                !descendField(g, f, nb.cell, cs.cells, [&](int32_t u) {
                    return cellUsableInArea(pg, area, g.labels[u], pg.cellZone.empty() ? -1 : pg.cellZone[u]);
                })) {
                continue;
            }
            std::reverse(cs.cells.begin(), cs.cells.end());
            std::vector<Point2> viaGrid;
            for (const int32_t c : cs.cells) {
                viaGrid.push_back(cellCentre(g, c));
            }
            viaGrid.front() = pg.nodes[e.a].p;
            viaGrid.back() = nb.p;
            viaGrid = shortenPath(g, viaGrid, straightClearancePx);
            const double viaGridPx = polylineLengthPx(viaGrid);
            if (viaGridPx < lenPx) {
                e.shortcut = std::move(viaGrid);
                e.lengthM = viaGridPx * res;
                ++refined;
            }
        }
    };
    tbb::parallel_for(tbb::blocked_range<size_t>(0, groups.size(), 1), [&](const tbb::blocked_range<size_t> &range) {
        CheckScratch &cs = checkScratch.local();
        for (size_t gi = range.begin(); gi < range.end(); ++gi) {
            checkGroup(groups[gi], cs);
            const std::lock_guard<std::mutex> lock(progressMutex);
            checked += groups[gi].end - groups[gi].begin;
            progress.tick("edges checked", checked, bent.size());
        }
    });
    pg.refinedEdges += refined.load();
    FieldScratch fs;
    for (size_t slot = 0; slot < keep.size(); ++slot) {
        if (keep[slot] != 0) {
            const int32_t node = static_cast<int32_t>(slot / 2);
            const PassageNode &n = pg.nodes[node];
            DistanceField unused;
            fieldOf(node, slot % 2 == 0 ? n.areaA : n.areaB, unused, fs);
        }
    }
    // Pairs grouped by the node whose field joins them: a node side with a kept field, else the first node.
    std::sort(gridPairs.begin(), gridPairs.end(),
              [](const Pair &x, const Pair &y) { return std::tie(x.area, x.a, x.b) < std::tie(y.area, y.a, y.b); });
    for (Pair &pair : gridPairs) {
        const size_t sa = 2 * static_cast<size_t>(pair.a) + sideOf(pg.nodes[pair.a], pair.area);
        const size_t sb = 2 * static_cast<size_t>(pair.b) + sideOf(pg.nodes[pair.b], pair.area);
        if (keep[sa] == 0 && keep[sb] != 0) {
            std::swap(pair.a, pair.b); // the source is pair.a from here on; the edge keeps a < b below
        }
    }
    std::stable_sort(gridPairs.begin(), gridPairs.end(),
                     [](const Pair &x, const Pair &y) { return std::tie(x.area, x.a) < std::tie(y.area, y.a); });
    DistanceField scratch;
    int32_t scratchNode = -1;
    int32_t scratchArea = -1;
    std::vector<int32_t> cells;
    for (const Pair &pair : gridPairs) {
        progress.tick("grid-joined pairs", static_cast<size_t>(&pair - gridPairs.data()), gridPairs.size());
        const int32_t area = pair.area;
        const PassageNode &src = pg.nodes[pair.a];
        const PassageNode &dst = pg.nodes[pair.b];
        if (src.cell < 0 || dst.cell < 0) {
            ++pg.missingPairs;
            continue;
        }
        const size_t slot = 2 * static_cast<size_t>(pair.a) + sideOf(src, area);
        if (keep[slot] == 0 && (scratchNode != pair.a || scratchArea != area)) {
            fieldOf(pair.a, area, scratch, fs);
            scratchNode = pair.a;
            scratchArea = area;
        }
        const DistanceField &f = keep[slot] != 0 ? pg.fields[slot] : scratch;
        // The descent runs from the partner to the field's source.
        if (!descendField(g, f, dst.cell, cells, [&](int32_t u) {
                return cellUsableInArea(pg, area, g.labels[u], pg.cellZone.empty() ? -1 : pg.cellZone[u]);
            })) {
            ++pg.missingPairs;
            continue;
        }
        PassageEdge e;
        e.a = std::min(pair.a, pair.b);
        e.b = std::max(pair.a, pair.b);
        e.area = area;
        if (e.a == pair.a) {
            std::reverse(cells.begin(), cells.end());
        }
        for (const int32_t c : cells) {
            e.shortcut.push_back(cellCentre(g, c));
        }
        e.shortcut.front() = pg.nodes[e.a].p;
        e.shortcut.back() = pg.nodes[e.b].p;
        if (straightClearancePx >= 0.0) {
            e.shortcut = shortenPath(g, e.shortcut, straightClearancePx);
        }
        e.lengthM = polylineLengthPx(e.shortcut) * res;
        pg.edges.push_back(std::move(e));
    }
}

} // namespace

PassageGraph buildPassageGraph(PlannerKind kind, const PlanGrid &grid, const AreaGraph &areaGraph,
                               const TopologyGraph &topo, double straightClearancePx,
                               const std::function<void(const std::string &)> &progressSink, const PlanParams &params) {
    if (kind == PlannerKind::kGrid) {
        throw InternalError("plan: the grid planner has no Passage Graph");
    }
    const auto t0 = std::chrono::steady_clock::now();
    BuildProgress progress(progressSink);
    PassageGraph pg;
    pg.kind = kind;
    pg.meta = grid.meta;
    if (kind == PlannerKind::kVoronoi) {
        pg.topo = buildPointGraph(grid, topo, params.topoSimplifyPx, params.topoMaxChordM);
    }
    // One node per Area Graph passage of either kind (doors and contacts), node id = passage id.
    const std::vector<Passage> &passages = areaGraph.passages;
    pg.nodes.resize(passages.size());
    const std::vector<uint8_t> mainCells = grid.areaCount > 0 ? mainPieceCells(grid) : std::vector<uint8_t>{};
    std::vector<int32_t> seen;
    for (size_t i = 0; i < passages.size(); ++i) {
        const Passage &p = passages[i];
        PassageNode &n = pg.nodes[i];
        n.passage = static_cast<int32_t>(i);
        n.areaA = p.areaA;
        n.areaB = p.areaB;
        n.p = p.center;
        n.cell = portCell(grid, p, params.portZoneSteps, mainCells, seen);
        if (n.cell >= 0) {
            n.p = cellCentre(grid, n.cell);
        }
    }
    if (kind == PlannerKind::kVoronoi) {
        // Each node is joined to the Topology Graph on both of its sides (usually a zero-length join: the graph
        // crosses the passage at its centre; a door the graph misses gets a short grid path).
        PlanWorkspace ws;
        pg.zone.assign(pg.topo.points.size(), -1);
        pg.portPath.assign(2 * pg.nodes.size(), {});
        pg.portLengthPx.assign(2 * pg.nodes.size(), 0.0);
        for (size_t i = 0; i < pg.nodes.size(); ++i) {
            PassageNode &n = pg.nodes[i];
            for (int side = 0; side < 2 && n.cell >= 0; ++side) {
                const int32_t area = side == 0 ? n.areaA : n.areaB;
                if (area < 0 || area >= grid.areaCount) {
                    continue;
                }
                TopoLink link = linkToTopology(grid, pg, n.cell, area, params.linkCandidates, ws);
                n.port[side] = link.point;
                pg.portPath[2 * i + side] = std::move(link.path);
                pg.portLengthPx[2 * i + side] = link.lengthPx;
            }
        }
    }
    buildAreaNodeIndex(pg, grid.areaCount);
    buildGridZones(pg, grid, params.portZoneSteps, kind == PlannerKind::kAStar ? pg.zone : pg.cellZone);
    if (kind == PlannerKind::kAStar) {
        buildAStarEdges(pg, grid, static_cast<size_t>(params.astarFieldCells), progress);
    } else {
        buildVoronoiEdges(pg, grid, straightClearancePx, params, progress);
        pg.shortenedPx = straightClearancePx < 0.0 ? -1.0 : straightClearancePx;
    }
    buildAdjacency(pg);
    pg.areaLeaks = leakingAreas(grid, areaGraph, params.leakCoverPx);
    static std::atomic<uint64_t> builds{0};
    pg.buildId = ++builds;
    pg.buildMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return pg;
}

std::vector<Point2> edgePoints(const PassageGraph &g, const PassageEdge &e) {
    std::vector<Point2> out;
    out.reserve(e.path.size() + 8);
    const int w = g.meta.width;
    if (g.kind == PlannerKind::kAStar) {
        for (const int32_t v : e.path) {
            out.push_back({v % w + 0.5, v / w + 0.5});
        }
        return out;
    }
    auto add = [&](Point2 p) {
        if (out.empty() || out.back() != p) {
            out.push_back(p);
        }
    };
    if (e.straight) {
        return {g.nodes[e.a].p, g.nodes[e.b].p};
    }
    if (!e.shortcut.empty()) {
        return e.shortcut;
    }
    for (const Point2 &p : g.portPath[2 * static_cast<size_t>(e.a) + sideOf(g.nodes[e.a], e.area)]) {
        add(p);
    }
    for (const int32_t v : e.path) {
        add(g.topo.points[v]);
    }
    const auto &back = g.portPath[2 * static_cast<size_t>(e.b) + sideOf(g.nodes[e.b], e.area)];
    for (auto it = back.rbegin(); it != back.rend(); ++it) {
        add(*it);
    }
    return out;
}

} // namespace ag
