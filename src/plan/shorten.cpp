// Path shortening (string pulling and corner cutting), for the voronoi planner's pieces and shortenPath.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag {

using namespace plan_detail;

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
