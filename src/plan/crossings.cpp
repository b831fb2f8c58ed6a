// Passage crossings (issue 14): a route over the Passage Graph crosses each passage at its node, while the grid path
// may cross it anywhere along the passage (a wide door, a long contact) or cut past its corner. One routine for
// both planners re-plans the path around the crossings by grid A* inside the passages' areas.
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <vector>

namespace ag::plan_detail {

namespace {

/// Path positions: the index of each point (byPoint) or the arc length up to it [px].
void positions(const std::vector<Point2> &mid, bool byPoint, std::vector<double> &pos, std::vector<double> &arc) {
    arc.assign(mid.size(), 0.0);
    for (size_t i = 1; i < mid.size(); ++i) {
        arc[i] = arc[i - 1] + dist(mid[i - 1], mid[i]);
    }
    if (byPoint) {
        pos.resize(mid.size());
        for (size_t i = 0; i < mid.size(); ++i) {
            pos[i] = static_cast<double>(i);
        }
    } else {
        pos = arc;
    }
}

} // namespace

std::vector<CrossingWindow> crossingWindows(const PassageGraph &pg, const std::vector<RouteStep> &route,
                                            const std::vector<Point2> &mid, const std::vector<double> &pos,
                                            double reach, double maxSpan) {
    std::vector<CrossingWindow> windows;
    size_t from = 0;
    for (const RouteStep &step : route) {
        const PassageNode &n = pg.nodes[step.node];
        const auto it = std::find(mid.begin() + static_cast<std::ptrdiff_t>(from), mid.end(), n.p);
        if (it == mid.end()) {
            continue;
        }
        from = static_cast<size_t>(it - mid.begin());
        const double at = pos[from];
        double a = std::max(0.0, at - reach);
        const double b = std::min(pos.back(), at + reach);
        bool split = false;
        if (!windows.empty() && a <= windows.back().b && maxSpan > 0.0 && b - windows.back().a > maxSpan &&
            at > windows.back().last) {
            // Merging would make the window too long: it ends halfway to this crossing, where the next one begins.
            const double half = 0.5 * (windows.back().last + at);
            windows.back().b = std::min(windows.back().b, half);
            a = std::max(a, half);
            split = true;
        }
        if (windows.empty() || a > windows.back().b || split) {
            windows.push_back({a, b, {}, at});
        }
        CrossingWindow &win = windows.back();
        win.b = std::max(win.b, b);
        win.last = std::max(win.last, at);
        for (const int32_t area : {n.areaA, n.areaB}) {
            if (area >= 0 && std::find(win.areas.begin(), win.areas.end(), area) == win.areas.end()) {
                win.areas.push_back(area);
            }
        }
    }
    return windows;
}

void repairCrossings(const PlanGrid &g, const PassageGraph &pg, const std::vector<RouteStep> &route,
                     const CrossingRepair &how, PlanWorkspace &ws, std::vector<Point2> &mid, const CrossingPiece &piece,
                     std::vector<Point2> *searchedEnds) {
    if (how.reach <= 0.0 || mid.size() < 3) {
        return;
    }
    std::vector<double> pos;
    std::vector<double> arc;
    positions(mid, how.byPoint, pos, arc);
    const std::vector<CrossingWindow> windows = crossingWindows(pg, route, mid, pos, how.reach, how.maxSpan);
    // The point at position s, the index k of the segment it lies on (mid[k] .. mid[k + 1]) and its arc length.
    auto pointAt = [&](double s, size_t &k, double &along) {
        k = static_cast<size_t>(std::upper_bound(pos.begin(), pos.end(), s) - pos.begin());
        k = k == 0 ? 0 : std::min(k - 1, mid.size() - 2);
        const double span = pos[k + 1] - pos[k];
        const double t = span > 0.0 ? std::clamp((s - pos[k]) / span, 0.0, 1.0) : 0.0;
        along = arc[k] + t * (arc[k + 1] - arc[k]);
        return Point2{mid[k].x + t * (mid[k + 1].x - mid[k].x), mid[k].y + t * (mid[k + 1].y - mid[k].y)};
    };
    std::vector<int32_t> cells;
    for (size_t wi = windows.size(); wi-- > 0;) { // from the end, so earlier positions stay valid
        const CrossingWindow &win = windows[wi];
        size_t ka = 0;
        size_t kb = 0;
        double sa = 0.0;
        double sb = 0.0;
        const Point2 pa = pointAt(win.a, ka, sa);
        const Point2 pb = pointAt(win.b, kb, sb);
        const double pieceLen = sb - sa;
        const double chord = dist(pa, pb);
        if (pieceLen <= how.maxDetour * chord || pieceLen - chord < how.minGainPx) {
            continue; // within the bound of its chord already, or nothing worth a search to gain
        }
        auto replace = [&](const std::vector<Point2> &repl) {
            std::vector<Point2> out(mid.begin(), mid.begin() + static_cast<std::ptrdiff_t>(ka) + 1);
            appendPoints(out, repl);
            for (size_t i = kb + 1; i < mid.size(); ++i) {
                appendPoint(out, mid[i]);
            }
            mid = std::move(out);
            positions(mid, how.byPoint, pos, arc);
        };
        if (how.straight && how.straight(pa, pb)) {
            // The chord itself is free: nothing on the grid is shorter, and it costs one segment test.
            if (searchedEnds != nullptr) {
                searchedEnds->push_back(pa);
                searchedEnds->push_back(pb);
            }
            replace({pa, pb});
            continue;
        }
        const int32_t ca = cellOf(g, pa);
        const int32_t cb = cellOf(g, pb);
        if (ca < 0 || cb < 0 || g.traversable[ca] == 0 || g.traversable[cb] == 0) {
            continue;
        }
        auto inWindow = [&](int32_t u) {
            return std::find(win.areas.begin(), win.areas.end(), g.labels[u]) != win.areas.end();
        };
        int64_t budget = how.maxCells;
        if (how.cellsPerPx > 0.0) {
            budget = std::min<int64_t>(budget, static_cast<int64_t>(how.cellsPerPx * pieceLen));
        }
        const auto bound = static_cast<float>(pieceLen / how.maxDetour - how.boundMarginPx);
        if (!gridPath(g, ca, cb, ws, inWindow, cells, bound, budget, how.heurWeight)) {
            continue;
        }
        if (searchedEnds != nullptr) {
            searchedEnds->push_back(pa);
            searchedEnds->push_back(pb);
        }
        const std::vector<Point2> repl = piece(cells, pa, pb);
        if (polylineLengthPx(repl) >= pieceLen) {
            continue;
        }
        replace(repl);
    }
}

} // namespace ag::plan_detail
