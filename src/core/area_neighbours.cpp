// Neighbouring areas for the area colouring of figures (include/ag/area_neighbours.hpp).
#include "ag/area_neighbours.hpp"

#include <algorithm>
#include <cmath>

namespace ag {

namespace {

void sortUnique(std::vector<std::vector<int32_t>> &lists) {
    for (std::vector<int32_t> &l : lists) {
        std::sort(l.begin(), l.end());
        l.erase(std::unique(l.begin(), l.end()), l.end());
    }
}

} // namespace

AreaNeighbours findAreaNeighbours(const AreaGraph &graph, double facingWallM) {
    const size_t n = graph.areas.size();
    AreaNeighbours out;
    out.joined.resize(n);
    out.facing.resize(n);
    auto link = [n](std::vector<std::vector<int32_t>> &adj, int32_t a, int32_t b) {
        if (a >= 0 && b >= 0 && a != b && static_cast<size_t>(a) < n && static_cast<size_t>(b) < n) {
            adj[static_cast<size_t>(a)].push_back(b);
            adj[static_cast<size_t>(b)].push_back(a);
        }
    };
    for (size_t i = 0; i < n; ++i) {
        for (int32_t nb : graph.areas[i].neighbours) {
            link(out.joined, static_cast<int32_t>(i), nb);
        }
    }
    for (const Passage &p : graph.passages) {
        link(out.joined, p.areaA, p.areaB);
    }
    const int w = graph.meta.width;
    const int h = graph.meta.height;
    if (w > 0 && h > 0 && graph.labels.size() == static_cast<size_t>(w) * static_cast<size_t>(h)) {
        const double res = graph.meta.resolutionM;
        const int gap = res > 0.0 ? std::max(2, static_cast<int>(std::lround(facingWallM / res))) : 2;
        // Along each row, then each column: the next labelled cell of another area within `gap` cells.
        auto scan = [&](int count, int length, auto at) {
            for (int k = 0; k < count; ++k) {
                int32_t last = -1;
                int lastPos = -gap - 1;
                for (int t = 0; t < length; ++t) {
                    const int32_t l = at(k, t);
                    if (l < 0) {
                        continue;
                    }
                    if (last >= 0 && l != last && t - lastPos <= gap) {
                        link(out.facing, last, l);
                    }
                    last = l;
                    lastPos = t;
                }
            }
        };
        const int32_t *labels = graph.labels.data();
        scan(h, w, [&](int y, int x) { return labels[static_cast<size_t>(y) * w + x]; });
        scan(w, h, [&](int x, int y) { return labels[static_cast<size_t>(y) * w + x]; });
    }
    sortUnique(out.joined);
    sortUnique(out.facing);
    return out;
}

} // namespace ag
