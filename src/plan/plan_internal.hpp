#pragma once
// Private helpers shared by the planning sources: the segment cell walk and the generic grid search.
#include "ag/plan.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <tuple>
#include <utility>
#include <vector>

namespace ag::plan_detail {

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kSqrt2 = 1.41421356237f;

/// Calls visit(c, r) for every cell the segment a-b passes through (supercover; at an exact corner crossing both
/// side cells are visited too). Stops and returns false as soon as visit returns false.
template <class Visit> bool walkSegment(Point2 a, Point2 b, Visit &&visit) {
    int cx = static_cast<int>(std::floor(a.x));
    int cy = static_cast<int>(std::floor(a.y));
    const int ex = static_cast<int>(std::floor(b.x));
    const int ey = static_cast<int>(std::floor(b.y));
    if (!visit(cx, cy)) {
        return false;
    }
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
    const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    const double inf = std::numeric_limits<double>::infinity();
    double tMaxX = sx != 0 ? ((sx > 0 ? cx + 1.0 : static_cast<double>(cx)) - a.x) / dx : inf;
    double tMaxY = sy != 0 ? ((sy > 0 ? cy + 1.0 : static_cast<double>(cy)) - a.y) / dy : inf;
    const double tDeltaX = sx != 0 ? 1.0 / std::abs(dx) : inf;
    const double tDeltaY = sy != 0 ? 1.0 / std::abs(dy) : inf;
    int guard = std::abs(ex - cx) + std::abs(ey - cy) + 2;
    constexpr double kEps = 1e-9;
    while ((cx != ex || cy != ey) && guard-- > 0) {
        if (std::abs(tMaxX - tMaxY) < kEps) {
            if (tMaxX > 1.0 + kEps) {
                break;
            }
            if (!visit(cx + sx, cy) || !visit(cx, cy + sy)) {
                return false;
            }
            cx += sx;
            cy += sy;
            tMaxX += tDeltaX;
            tMaxY += tDeltaY;
        } else if (tMaxX < tMaxY) {
            if (tMaxX > 1.0 + kEps) {
                break;
            }
            cx += sx;
            tMaxX += tDeltaX;
        } else {
            if (tMaxY > 1.0 + kEps) {
                break;
            }
            cy += sy;
            tMaxY += tDeltaY;
        }
        if (!visit(cx, cy)) {
            return false;
        }
    }
    return true;
}

/// Whether the grid searches' move from cell (c, r) by (dc, dr), one of the 8 neighbours, is allowed: onto a
/// traversable cell, and diagonally only with both side cells traversable (no corner cutting).
inline bool canStep(const PlanGrid &g, int c, int r, int dc, int dr) {
    return (dc != 0 || dr != 0) && g.free(c + dc, r + dr) &&
           (dc == 0 || dr == 0 || (g.free(c + dc, r) && g.free(c, r + dr)));
}

inline Point2 cellCentre(const PlanGrid &g, int32_t idx) {
    const int w = g.meta.width;
    return {idx % w + 0.5, idx / w + 0.5};
}

inline int32_t cellOf(const PlanGrid &g, Point2 p) {
    const int c = static_cast<int>(std::floor(p.x));
    const int r = static_cast<int>(std::floor(p.y));
    if (!g.meta.inside(c, r)) {
        return -1;
    }
    return g.index(c, r);
}

inline void ensureGridBuffers(PlanWorkspace &ws, size_t n) {
    if (ws.g.size() != n) {
        ws.g.assign(n, 0.0f);
        ws.parent.assign(n, -1);
        ws.seen.assign(n, 0);
        ws.closed.assign(n, 0);
        ws.target.assign(n, 0);
        ws.stamp = 0;
        ws.targetStamp = 0;
    }
}

inline uint32_t nextStamp(std::vector<uint32_t> &marks, uint32_t &stamp) {
    if (++stamp == 0) {
        std::fill(marks.begin(), marks.end(), 0u);
        stamp = 1;
    }
    return stamp;
}

/// Marks the cells of every Passage Graph node of `area` in ws.target with a fresh stamp and returns it (the
/// targets of a field grown inside that area).
inline uint32_t markAreaNodeCells(const PassageGraph &pg, int32_t area, PlanWorkspace &ws) {
    const uint32_t ts = nextStamp(ws.target, ws.targetStamp);
    for (int32_t k = pg.areaNodeOffset[area]; k < pg.areaNodeOffset[area + 1]; ++k) {
        const int32_t c = pg.nodes[pg.areaNodes[k]].cell;
        if (c >= 0) {
            ws.target[c] = ts;
        }
    }
    return ts;
}

inline void heapPush(std::vector<PlanWorkspace::HeapItem> &h, float f, int32_t v) {
    h.push_back({f, v});
    std::push_heap(h.begin(), h.end(), [](const auto &x, const auto &y) { return x.f > y.f; });
}

inline PlanWorkspace::HeapItem heapPop(std::vector<PlanWorkspace::HeapItem> &h) {
    std::pop_heap(h.begin(), h.end(), [](const auto &x, const auto &y) { return x.f > y.f; });
    const auto top = h.back();
    h.pop_back();
    return top;
}

/// The state one best-first search reads and writes: per vertex its cost g, its parent, and the stamps that
/// say "g / parent valid" (seen == stamp) and "settled" (closed == stamp).
struct SearchArrays {
    float *g;
    int32_t *parent;
    uint32_t *seen;
    uint32_t *closed;
    uint32_t stamp;
};

/// The one best-first search of src/plan (A* with a consistent heuristic; Dijkstra with heur = 0), on any graph:
/// `seed(push)` calls push(vertex, cost) for every source; `expand(v, gv, relax)` calls relax(u, gu) for every
/// neighbour u of a settled vertex v with its cost through v (relax returns true if that improved u);
/// `allowed(u)` says whether u may be entered (sources are always in); `heur(u)` is the estimate; `isGoal(v)` is
/// tested when v is settled, and the search stops once `goalsNeeded` goals are settled, when the next key exceeds
/// `maxKey` or once `maxSettled` vertices are settled. @return the last goal settled, or -1.
template <class Seed, class Expand, class Allowed, class Heur, class IsGoal>
int32_t bestFirstSearch(SearchArrays a, std::vector<PlanWorkspace::HeapItem> &heap, Seed &&seed, Expand &&expand,
                        Allowed &&allowed, Heur &&heur, IsGoal &&isGoal, int goalsNeeded, float maxKey = kInf,
                        int64_t maxSettled = std::numeric_limits<int64_t>::max()) {
    const uint32_t st = a.stamp;
    heap.clear();
    seed([&](int32_t s, float c0) {
        if (a.seen[s] == st && a.g[s] <= c0) {
            return;
        }
        a.seen[s] = st;
        a.g[s] = c0;
        a.parent[s] = -1;
        heapPush(heap, c0 + heur(s), s);
    });
    int32_t v = -1;
    auto relax = [&](int32_t u, float gu) {
        if (a.closed[u] == st || !allowed(u)) {
            return false;
        }
        if (a.seen[u] != st || gu < a.g[u]) {
            a.seen[u] = st;
            a.g[u] = gu;
            a.parent[u] = v;
            heapPush(heap, gu + heur(u), u);
            return true;
        }
        return false;
    };
    int found = 0;
    int32_t last = -1;
    while (!heap.empty()) {
        const auto top = heapPop(heap);
        v = top.v;
        if (top.f > maxKey) {
            break; // keys only grow (consistent heuristic): nothing within the bound is left
        }
        if (a.closed[v] == st) {
            continue;
        }
        if (maxSettled-- <= 0) {
            break; // out of budget: what is settled so far stays valid
        }
        a.closed[v] = st;
        if (isGoal(v)) {
            last = v;
            if (++found >= goalsNeeded) {
                break;
            }
        }
        expand(v, a.g[v], relax);
    }
    return last;
}

/// Best-first search on the grid (8-connected, no corner cutting, step costs 1 / sqrt 2 px) by bestFirstSearch.
/// `allowed(idx)` says whether a traversable cell may be entered (sources are always in); `heur(idx)` is an
/// admissible estimate (return 0 for Dijkstra); `isGoal(idx)` is tested when a cell is settled and the search stops
/// once `goalsNeeded` goals are settled, or when the next key exceeds `maxKey` or `maxSettled` cells are settled.
/// Afterwards ws.g / ws.parent hold the search tree for cells with ws.seen == ws.stamp. @return the last goal settled,
/// or -1.
template <class Allowed, class Heur, class IsGoal>
int32_t gridSearch(const PlanGrid &grid, PlanWorkspace &ws, const int32_t *sources, const float *sourceCost,
                   int nSources, Allowed &&allowed, Heur &&heur, IsGoal &&isGoal, int goalsNeeded, float maxKey = kInf,
                   int64_t maxSettled = std::numeric_limits<int64_t>::max()) {
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    ensureGridBuffers(ws, static_cast<size_t>(w) * static_cast<size_t>(h));
    const uint32_t st = nextStamp(ws.seen, ws.stamp);
    if (st == 1) {
        std::fill(ws.closed.begin(), ws.closed.end(), 0u);
    }
    const uint8_t *trav = grid.traversable.data();
    auto seed = [&](auto &&push) {
        for (int i = 0; i < nSources; ++i) {
            push(sources[i], sourceCost != nullptr ? sourceCost[i] : 0.0f);
        }
    };
    auto expand = [&](int32_t v, float gv, auto &&relax) {
        const int r = v / w;
        const int c = v - r * w;
        const bool left = c > 0 && trav[v - 1] != 0;
        const bool right = c + 1 < w && trav[v + 1] != 0;
        const bool up = r > 0 && trav[v - w] != 0;
        const bool down = r + 1 < h && trav[v + w] != 0;
        if (left) {
            relax(v - 1, gv + 1.0f);
        }
        if (right) {
            relax(v + 1, gv + 1.0f);
        }
        if (up) {
            relax(v - w, gv + 1.0f);
            if (left && trav[v - w - 1] != 0) {
                relax(v - w - 1, gv + kSqrt2);
            }
            if (right && trav[v - w + 1] != 0) {
                relax(v - w + 1, gv + kSqrt2);
            }
        }
        if (down) {
            relax(v + w, gv + 1.0f);
            if (left && trav[v + w - 1] != 0) {
                relax(v + w - 1, gv + kSqrt2);
            }
            if (right && trav[v + w + 1] != 0) {
                relax(v + w + 1, gv + kSqrt2);
            }
        }
    };
    // isGoal is asked once per settled cell: that is where PlanWorkspace::gridSettled counts them.
    uint64_t &settled = ws.gridSettled;
    auto counted = [&](int32_t v) {
        ++settled;
        return isGoal(v);
    };
    return bestFirstSearch(SearchArrays{ws.g.data(), ws.parent.data(), ws.seen.data(), ws.closed.data(), st}, ws.heap,
                           seed, expand, allowed, heur, counted, goalsNeeded, maxKey, maxSettled);
}

/// Cells from the search root to `cell` (following ws.parent), as cell indices.
inline void traceCells(const PlanWorkspace &ws, int32_t cell, std::vector<int32_t> &out) {
    out.clear();
    for (int32_t v = cell; v >= 0; v = ws.parent[v]) {
        out.push_back(v);
    }
    std::reverse(out.begin(), out.end());
}

/// Exact grid distances (8-connected, no corner cutting, steps 1 / sqrt 2 px, as gridSearch) from `source` over the
/// cells of a box [x0, y0, x1, y1], into `f` (+inf where not reached). Cells with expand(idx) are entered and
/// searched on; cells with only sink(idx) get a distance but are not searched from (the source always is). Each
/// step costs at least 1 px, so a bucket queue of 1 px wide buckets settles every cell of a bucket exactly, in
/// any order (Dial's algorithm): linear in the cells reached, no heap. `bucket` is scratch. With maxKey the search
/// stops at that distance [px]: cells farther away read +inf.
template <class Expand, class Sink>
void boxDistanceField(const PlanGrid &g, int32_t source, const std::array<int, 4> &box, Expand &&expand, Sink &&sink,
                      DistanceField &f, std::array<std::vector<int32_t>, 3> &bucket, float maxKey = kInf) {
    const int w = g.meta.width;
    f.x0 = box[0];
    f.y0 = box[1];
    f.w = box[2] - box[0] + 1;
    f.h = box[3] - box[1] + 1;
    f.d.assign(static_cast<size_t>(f.w) * static_cast<size_t>(f.h), kInf);
    auto local = [&](int32_t idx) {
        const int r = idx / w;
        return static_cast<size_t>(r - f.y0) * static_cast<size_t>(f.w) + static_cast<size_t>(idx - r * w - f.x0);
    };
    for (auto &b : bucket) {
        b.clear();
    }
    const int sr = source / w;
    const int sc = source - sr * w;
    if (sc < f.x0 || sr < f.y0 || sc >= f.x0 + f.w || sr >= f.y0 + f.h) {
        return;
    }
    f.d[local(source)] = 0.0f;
    bucket[0].push_back(source);
    size_t pending = 1;
    const uint8_t *trav = g.traversable.data();
    const auto fw = static_cast<size_t>(f.w);
    for (int k = 0; pending > 0; ++k) {
        std::vector<int32_t> &cur = bucket[static_cast<size_t>(k % 3)];
        if (static_cast<float>(k) > maxKey) {
            // Bounded: the cells not settled yet read as unreached (+inf).
            for (auto &b : bucket) {
                for (const int32_t v : b) {
                    if (f.d[local(v)] >= static_cast<float>(k)) {
                        f.d[local(v)] = kInf;
                    }
                }
                b.clear();
            }
            break;
        }
        // A cell of this bucket (value in [k, k + 1)) relaxes others to k + 1 or more, so the bucket does not
        // grow while it is processed and its values are final. Each cell's row and column are found once; its
        // neighbours' field indices are offsets from its own (one division per cell, not one per neighbour).
        for (size_t i = 0; i < cur.size(); ++i) {
            const int32_t v = cur[i];
            --pending;
            const int r = v / w;
            const int c = v - r * w;
            const size_t lv = static_cast<size_t>(r - f.y0) * fw + static_cast<size_t>(c - f.x0);
            const float dv = f.d[lv];
            if (static_cast<int>(dv) != k) {
                continue; // stale: improved into an earlier bucket
            }
            if (v != source && !expand(v)) {
                continue; // a sink
            }
            const bool left = c > f.x0 && trav[v - 1] != 0;
            const bool right = c + 1 < f.x0 + f.w && trav[v + 1] != 0;
            const bool up = r > f.y0 && trav[v - w] != 0;
            const bool down = r + 1 < f.y0 + f.h && trav[v + w] != 0;
            auto relax = [&](int32_t u, size_t lu, float step) {
                if (!expand(u) && !sink(u)) {
                    return;
                }
                const float du = dv + step;
                float &cur_d = f.d[lu];
                if (du < cur_d) {
                    cur_d = du;
                    bucket[static_cast<size_t>(static_cast<int>(du) % 3)].push_back(u);
                    ++pending;
                }
            };
            if (left) {
                relax(v - 1, lv - 1, 1.0f);
            }
            if (right) {
                relax(v + 1, lv + 1, 1.0f);
            }
            if (up) {
                relax(v - w, lv - fw, 1.0f);
                if (left && trav[v - w - 1] != 0) {
                    relax(v - w - 1, lv - fw - 1, kSqrt2);
                }
                if (right && trav[v - w + 1] != 0) {
                    relax(v - w + 1, lv - fw + 1, kSqrt2);
                }
            }
            if (down) {
                relax(v + w, lv + fw, 1.0f);
                if (left && trav[v + w - 1] != 0) {
                    relax(v + w - 1, lv + fw - 1, kSqrt2);
                }
                if (right && trav[v + w + 1] != 0) {
                    relax(v + w + 1, lv + fw + 1, kSqrt2);
                }
            }
        }
        cur.clear();
    }
}

/// Steepest descent on a distance field from `cell` to its source (value 0): each step goes to the 8-neighbour
/// (no corner cutting) with the lowest value plus step, among those below the current value that the field was
/// searched from (`through`, e.g. boxDistanceField's `expand`; the source always counts). Fills `out` with the
/// cells from `cell` to the source. @return false if the source is not reached.
template <class Through>
bool descendField(const PlanGrid &g, const DistanceField &f, int32_t cell, std::vector<int32_t> &out,
                  Through &&through) {
    const int w = g.meta.width;
    out.assign(1, cell);
    int c = cell % w;
    int rr = cell / w;
    float d = f.at(c, rr);
    if (d == kInf) {
        return false;
    }
    for (size_t guard = f.d.size(); d > 0.0f && guard > 0; --guard) {
        float best = kInf;
        int bc = -1;
        int br = -1;
        for (int dr = -1; dr <= 1; ++dr) {
            for (int dc = -1; dc <= 1; ++dc) {
                if (!canStep(g, c, rr, dc, dr)) {
                    continue;
                }
                const float v = f.at(c + dc, rr + dr);
                const float via = v + ((dr != 0 && dc != 0) ? kSqrt2 : 1.0f);
                if (v < d && via < best && (v == 0.0f || through((rr + dr) * w + c + dc))) {
                    best = via;
                    bc = c + dc;
                    br = rr + dr;
                }
            }
        }
        if (bc < 0) {
            return false;
        }
        c = bc;
        rr = br;
        d = f.at(c, rr);
        out.push_back(rr * w + c);
    }
    return d == 0.0f;
}

/// descendField on a field searched from every cell it reached (no sinks).
inline bool descendField(const PlanGrid &g, const DistanceField &f, int32_t cell, std::vector<int32_t> &out) {
    return descendField(g, f, cell, out, [](int32_t) { return true; });
}

inline float octile(int32_t a, int32_t b, int w) {
    const int ar = a / w;
    const int br = b / w;
    const float dx = static_cast<float>(std::abs((a - ar * w) - (b - br * w)));
    const float dy = static_cast<float>(std::abs(ar - br));
    return std::max(dx, dy) + (kSqrt2 - 1.0f) * std::min(dx, dy);
}

inline void ensurePointBuffers(PlanWorkspace &ws, size_t n) {
    if (ws.pg.size() < n) {
        ws.pg.assign(n, 0.0f);
        ws.pparent.assign(n, -1);
        ws.pseen.assign(n, 0);
        ws.pclosed.assign(n, 0);
        ws.ptarget.assign(n, 0);
        ws.pstamp = 0;
        ws.ptargetStamp = 0;
    }
}

/// Best-first search on a CSR graph (the Topology point graph or the Passage Graph) by bestFirstSearch, same
/// contract as gridSearch but on ws.pg / ws.pparent / ws.pseen. `weight(k)` is the length of adjacency slot k.
template <class Allowed, class Heur, class IsGoal, class Weight>
int32_t csrSearch(size_t nVertices, const std::vector<int32_t> &adjOffset, const std::vector<int32_t> &adjTarget,
                  Weight &&weight, PlanWorkspace &ws, const int32_t *sources, const float *sourceCost, int nSources,
                  Allowed &&allowed, Heur &&heur, IsGoal &&isGoal, int goalsNeeded) {
    ensurePointBuffers(ws, nVertices);
    const uint32_t st = nextStamp(ws.pseen, ws.pstamp);
    if (st == 1) {
        std::fill(ws.pclosed.begin(), ws.pclosed.end(), 0u);
    }
    auto seed = [&](auto &&push) {
        for (int i = 0; i < nSources; ++i) {
            push(sources[i], sourceCost != nullptr ? sourceCost[i] : 0.0f);
        }
    };
    auto expand = [&](int32_t v, float gv, auto &&relax) {
        for (int32_t k = adjOffset[v]; k < adjOffset[v + 1]; ++k) {
            relax(adjTarget[k], gv + weight(k));
        }
    };
    return bestFirstSearch(SearchArrays{ws.pg.data(), ws.pparent.data(), ws.pseen.data(), ws.pclosed.data(), st},
                           ws.heap, seed, expand, allowed, heur, isGoal, goalsNeeded);
}

inline void tracePoints(const PlanWorkspace &ws, int32_t v0, std::vector<int32_t> &out) {
    out.clear();
    for (int32_t v = v0; v >= 0; v = ws.pparent[v]) {
        out.push_back(v);
    }
    std::reverse(out.begin(), out.end());
}

/// Grid A* restricted by `allowed`; fills `cells` (start..goal). @return false if unreachable, or (with
/// maxLengthPx / maxSettled) reachable only by a longer path / not found within that many settled cells.
/// heurWeight > 1 scales the octile heuristic: on an open 8-connected grid many cells tie on f = g + h (every
/// cell of the parallelogram of shortest paths), and a weight just above 1 breaks those ties towards the goal, so
/// the search follows one shortest path instead of settling all of them; the path found is then at most
/// heurWeight x the shortest (and the bound prunes on the weighted f).
template <class Allowed>
bool gridPath(const PlanGrid &g, int32_t s, int32_t t, PlanWorkspace &ws, Allowed &&allowed,
              std::vector<int32_t> &cells, float maxLengthPx = kInf,
              int64_t maxSettled = std::numeric_limits<int64_t>::max(), float heurWeight = 1.0f) {
    const int w = g.meta.width;
    const int32_t hit = gridSearch(
        g, ws, &s, nullptr, 1, [&](int32_t u) { return u == t || allowed(u); },
        [&](int32_t u) { return heurWeight * octile(u, t, w); }, [&](int32_t u) { return u == t; }, 1, maxLengthPx,
        maxSettled);
    if (hit != t) {
        cells.clear();
        return false;
    }
    traceCells(ws, t, cells);
    return true;
}

/// Clearance the path may drop to at `q` because one of its two ends lies that close to a wall: the end's own
/// clearance plus half the distance from it (clearance grows at most 1 px per px away from a wall).
/// Euclidean distance without std::hypot's overflow care (hot in the segment tests).
inline float fastDist(Point2 a, Point2 b) {
    const double dx = a.x - b.x;
    const double dy = a.y - b.y;
    return static_cast<float>(std::sqrt(dx * dx + dy * dy));
}

struct EndRamp {
    Point2 s;
    Point2 g;
    float cs;
    float cg;
    [[nodiscard]] float at(Point2 q) const { return std::min(cs + 0.5f * fastDist(q, s), cg + 0.5f * fastDist(q, g)); }
};

/// Like walkSegment, but the visitor may skip ahead: visit(c, r) returns < 0 to stop (the walk fails), 0 to go on
/// cell by cell, or d > 0 to resume the walk d px past the point where the segment entered cell (c, r) (the cells
/// in between are not visited).
template <class Visit> bool walkSegmentSkipping(Point2 a, Point2 b, Visit &&visit) {
    // One cell walk (as walkSegment) over the parameter t in [0, 1] of a-b. A skip moves t on from where the
    // segment entered the cell (from the landing point, for a cell landed in) and goes on in the cell there,
    // without setting the walk up again. Cells only ever move towards b's, so the steps are bounded as there.
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len = std::sqrt(dx * dx + dy * dy);
    const double inf = std::numeric_limits<double>::infinity();
    const double perPx = len > 0.0 ? 1.0 / len : inf; // t per px along the segment
    const int sx = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
    const int sy = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
    const double invX = sx != 0 ? 1.0 / dx : 0.0;
    const double invY = sy != 0 ? 1.0 / dy : 0.0;
    const double tDeltaX = sx != 0 ? std::abs(invX) : inf;
    const double tDeltaY = sy != 0 ? std::abs(invY) : inf;
    const int ex = static_cast<int>(std::floor(b.x));
    const int ey = static_cast<int>(std::floor(b.y));
    int cx = static_cast<int>(std::floor(a.x));
    int cy = static_cast<int>(std::floor(a.y));
    auto boundaries = [&] {
        return std::pair{sx != 0 ? ((sx > 0 ? cx + 1.0 : static_cast<double>(cx)) - a.x) * invX : inf,
                         sy != 0 ? ((sy > 0 ? cy + 1.0 : static_cast<double>(cy)) - a.y) * invY : inf};
    };
    double tMaxX = 0.0;
    double tMaxY = 0.0;
    std::tie(tMaxX, tMaxY) = boundaries();
    double tEnter = 0.0;
    // Moves to d px past parameter `from`: @return false when that is past b.
    auto jump = [&](double from, double d) {
        tEnter = from + d * perPx;
        if (tEnter >= 1.0) {
            return false;
        }
        cx = static_cast<int>(std::floor(a.x + tEnter * dx));
        cy = static_cast<int>(std::floor(a.y + tEnter * dy));
        std::tie(tMaxX, tMaxY) = boundaries();
        return true;
    };
    constexpr double kEps = 1e-9;
    int guard = std::abs(ex - cx) + std::abs(ey - cy) + 2;
    for (;;) {
        const double d = visit(cx, cy);
        if (d < 0.0) {
            return false;
        }
        if (d > 0.0) {
            if (!jump(tEnter, d)) {
                return true;
            }
            continue;
        }
        if ((cx == ex && cy == ey) || guard-- <= 0) {
            return true;
        }
        if (std::abs(tMaxX - tMaxY) < kEps) {
            if (tMaxX > 1.0 + kEps) {
                return true;
            }
            // An exact corner crossing: both side cells too.
            const double tc = tMaxX;
            const double d1 = visit(cx + sx, cy);
            const double d2 = d1 < 0.0 ? -1.0 : visit(cx, cy + sy);
            if (d1 < 0.0 || d2 < 0.0) {
                return false;
            }
            if (d1 > 0.0 || d2 > 0.0) {
                if (!jump(tc, std::max(d1, d2))) {
                    return true;
                }
                continue;
            }
            cx += sx;
            cy += sy;
            tEnter = tc;
            tMaxX += tDeltaX;
            tMaxY += tDeltaY;
        } else if (tMaxX < tMaxY) {
            if (tMaxX > 1.0 + kEps) {
                return true;
            }
            tEnter = tMaxX;
            cx += sx;
            tMaxX += tDeltaX;
        } else {
            if (tMaxY > 1.0 + kEps) {
                return true;
            }
            tEnter = tMaxY;
            cy += sy;
            tMaxY += tDeltaY;
        }
    }
}

/// True if both segment ends lie on the map (then every cell the segment passes does).
inline bool endsInside(const MapMeta &m, Point2 a, Point2 b) {
    return m.inside(static_cast<int>(std::floor(a.x)), static_cast<int>(std::floor(a.y))) &&
           m.inside(static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y)));
}

/// Least clearance of a traversable cell (buildPlanGrid: free, and with a robot radius at least radius + 0.5 px
/// from every blocked cell centre) [px].
inline double leastTraversableClearancePx(const PlanGrid &g) {
    return g.robotRadiusM > 0.0 ? g.robotRadiusM / g.meta.resolutionM + 0.5 : 1.0;
}

/// How far a segment walk may jump from a cell of clearance `have` when every cell it passes needs `sure`: the
/// clearance field is 1-Lipschitz over cell centres, so cells within have - sure - kCellSpan px of the segment
/// point in this cell have at least `sure` (kCellSpan > twice the distance from a cell centre to a point of the
/// cell; kRounding covers float clearances). 0 (go cell by cell) when the jump would be short.
inline double clearanceSkip(float have, double sure) {
    constexpr double kCellSpan = 1.5;
    constexpr double kRounding = 0.01;
    constexpr double kMinJump = 2.0;
    const double spare = have - sure - kRounding - kCellSpan;
    return spare >= kMinJump ? spare : 0.0;
}

/// The shortcut test: every cell the segment a-b passes is traversable and has clearance >= thr, relaxed near
/// a and b (their own clearance ca / cb plus half the distance) and near the path ends.
/// Clearance is a distance field (1-Lipschitz over cell centres), so where a cell has clearance c well above what
/// any cell needs, the next c - need - 1.5 px of the segment cannot fail and are skipped: the answer is the same
/// as visiting every cell, at a fraction of the reads in open space.
inline bool segmentOk(const PlanGrid &g, Point2 a, Point2 b, float ca, float cb, float thr, const EndRamp &ends) {
    if (!endsInside(g.meta, a, b)) {
        return false;
    }
    const double sure = std::max(static_cast<double>(thr), leastTraversableClearancePx(g));
    // A cell with clearance >= thr is traversable when thr itself is enough for the robot (traversable means
    // clearance - 0.5 px >= the radius, and blocked cells have clearance 0): then most cells need one read.
    const bool clearImpliesFree = thr > 0.0f && thr - 0.5 >= g.robotRadiusM / g.meta.resolutionM;
    return walkSegmentSkipping(a, b, [&](int c, int r) -> double {
        const int32_t idx = g.index(c, r);
        const float have = g.clearancePx[idx];
        if (clearImpliesFree && have >= thr) {
            return clearanceSkip(have, sure);
        }
        if (g.traversable[idx] == 0) {
            return -1.0;
        }
        if (have >= thr) {
            return clearanceSkip(have, sure);
        }
        const Point2 cc{c + 0.5, r + 0.5};
        const float need = std::min({thr, ca + 0.5f * fastDist(cc, a), cb + 0.5f * fastDist(cc, b), ends.at(cc)});
        return have >= need ? 0.0 : -1.0;
    });
}

/// shortenPath with its effort chosen: `passes` string-pulling passes over the path resampled every `stepPx`
/// after the first, and `cornerRounds` rounds of corner cutting (shortenPath: PlanParams' shortPasses,
/// shortCornerRounds and shortenStepPx). With `cornersOnly`, corners are cut only at those points (the list grows
/// by the points that replace them).
std::vector<Point2> shortenPathWith(const PlanGrid &grid, const std::vector<Point2> &path, double minClearancePx,
                                    int passes, int cornerRounds, double stepPx,
                                    std::vector<Point2> *cornersOnly = nullptr);

/// Result of joining a cell to the Topology point graph inside its area.
struct TopoLink {
    int32_t point = -1;
    std::vector<Point2> path; ///< from the cell centre to the point
    double lengthPx = 0.0;
    std::vector<int32_t> inSight; ///< of the nearest points of the area, those joined by a straight segment
                                  ///< (nearest first; `point` is the first when there is one)
};

/// The largest PlanParams::linkCandidates (the candidates live in a fixed array).
constexpr int kMaxLinkCandidates = 64;

/// Joins a cell to the Topology Graph inside `area`: a straight segment to one of the `candidates` (at most
/// kMaxLinkCandidates) nearest points of the area if one is visible, else (with `walk`) a grid path inside the area
/// to the first point reached. point = -1 if none.
TopoLink linkToTopology(const PlanGrid &g, const PassageGraph &pg, int32_t cell, int32_t area, int candidates,
                        PlanWorkspace &ws, bool walk = true);

} // namespace ag::plan_detail
