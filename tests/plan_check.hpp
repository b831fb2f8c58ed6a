#pragma once
// Shared by the planning tests: an independent collision check of a path on the planning grid.
#include "ag/passage_graph.hpp"

#include <cmath>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace ag::test {

using ag::Point2;

/// Independent collision check: samples every segment densely and requires every sampled cell to be
/// traversable. Where consecutive samples change row and column at once, the step is bisected to find the side
/// cell the segment really crosses; a step through an exact cell corner needs both side cells (no corner cutting).
inline bool collisionFree(const ag::PlanGrid &g, const std::vector<Point2> &path, std::string &why) {
    auto ok = [&](int c, int r) { return g.meta.inside(c, r) && g.traversable[g.index(c, r)] != 0; };
    auto cellAt = [](Point2 q) {
        return std::pair<int, int>{static_cast<int>(std::floor(q.x)), static_cast<int>(std::floor(q.y))};
    };
    // p in cell (c0, r0), q in the diagonal neighbour: which cells lie between?
    std::function<bool(Point2, Point2, int)> diagonal = [&](Point2 p, Point2 q, int depth) {
        const auto [c0, r0] = cellAt(p);
        const auto [c1, r1] = cellAt(q);
        if (c0 == c1 || r0 == r1) {
            return ok(c1, r1);
        }
        if (depth > 40) {
            return ok(c0, r1) && ok(c1, r0);
        }
        const Point2 m{0.5 * (p.x + q.x), 0.5 * (p.y + q.y)};
        const auto [cm, rm] = cellAt(m);
        if (!ok(cm, rm)) {
            return false;
        }
        return diagonal(p, m, depth + 1) && diagonal(m, q, depth + 1);
    };
    for (size_t i = 0; i + 1 < path.size(); ++i) {
        const Point2 a = path[i];
        const Point2 b = path[i + 1];
        const int n = std::max(2, static_cast<int>(ag::dist(a, b) / 0.01));
        Point2 prev = a;
        if (!ok(cellAt(a).first, cellAt(a).second)) {
            why = "point " + std::to_string(i) + " is on a blocked cell";
            return false;
        }
        for (int k = 1; k <= n; ++k) {
            const double f = static_cast<double>(k) / n;
            const Point2 q{a.x + f * (b.x - a.x), a.y + f * (b.y - a.y)};
            const auto [c, r] = cellAt(q);
            const auto [pc, pr] = cellAt(prev);
            const bool good = (c != pc && r != pr) ? diagonal(prev, q, 0) : ok(c, r);
            if (!good) {
                why = "segment " + std::to_string(i) + " touches a blocked cell near (" + std::to_string(c) + ", " +
                      std::to_string(r) + ")";
                return false;
            }
            prev = q;
        }
    }
    return true;
}

} // namespace ag::test
