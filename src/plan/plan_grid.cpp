// Planning grid: traversability (with robot-radius inflation), clearance and connected components.
#include "ag/errors.hpp"
#include "ag/passage_graph.hpp"
#include "plan_internal.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ag {

namespace {

/// 1-D squared distance transform of a sampled function (Felzenszwalb & Huttenlocher's lower envelope of
/// parabolas); f holds 0 at sites and a large value elsewhere. v, z are scratch of size n and n + 1.
void edt1d(const double *f, int n, double *d, int *v, double *z) {
    const double inf = std::numeric_limits<double>::infinity();
    int k = 0;
    v[0] = 0;
    z[0] = -inf;
    z[1] = inf;
    for (int q = 1; q < n; ++q) {
        const double fq = f[q] + static_cast<double>(q) * q;
        double s = (fq - (f[v[k]] + static_cast<double>(v[k]) * v[k])) / (2.0 * (q - v[k]));
        while (s <= z[k]) {
            --k;
            s = (fq - (f[v[k]] + static_cast<double>(v[k]) * v[k])) / (2.0 * (q - v[k]));
        }
        ++k;
        v[k] = q;
        z[k] = s;
        z[k + 1] = inf;
    }
    k = 0;
    for (int q = 0; q < n; ++q) {
        while (z[k + 1] < q) {
            ++k;
        }
        const double dq = q - v[k];
        d[q] = dq * dq + f[v[k]];
    }
}

/// Euclidean distance from every cell centre to the nearest blocked cell centre [px]; huge if there is none.
std::vector<float> distanceTransform(const std::vector<uint8_t> &blocked, int w, int h) {
    const double big = 1e20;
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    std::vector<double> d2(n);
    for (size_t i = 0; i < n; ++i) {
        d2[i] = blocked[i] != 0 ? 0.0 : big;
    }
    const size_t m = static_cast<size_t>(std::max(w, h));
    std::vector<double> f(m), d(m), z(m + 1);
    std::vector<int> v(m);
    for (int c = 0; c < w; ++c) {
        for (int r = 0; r < h; ++r) {
            f[r] = d2[static_cast<size_t>(r) * w + c];
        }
        edt1d(f.data(), h, d.data(), v.data(), z.data());
        for (int r = 0; r < h; ++r) {
            d2[static_cast<size_t>(r) * w + c] = d[r];
        }
    }
    std::vector<float> out(n);
    for (int r = 0; r < h; ++r) {
        const double *row = d2.data() + static_cast<size_t>(r) * w;
        std::copy(row, row + w, f.begin());
        edt1d(f.data(), w, d.data(), v.data(), z.data());
        float *orow = out.data() + static_cast<size_t>(r) * w;
        for (int c = 0; c < w; ++c) {
            orow[c] = d[c] >= big * 0.5 ? 1e10f : static_cast<float>(std::sqrt(d[c]));
        }
    }
    return out;
}

} // namespace

const char *plannerName(PlannerKind k) {
    switch (k) {
    case PlannerKind::kGrid:
        return "grid";
    case PlannerKind::kAStar:
        return "astar";
    case PlannerKind::kVoronoi:
        return "voronoi";
    }
    return "?";
}

PlannerKind parsePlannerKind(const std::string &name) {
    if (name == "grid") {
        return PlannerKind::kGrid;
    }
    if (name == "astar") {
        return PlannerKind::kAStar;
    }
    if (name == "voronoi") {
        return PlannerKind::kVoronoi;
    }
    throw UsageError("--planner: unknown planner '" + name + "' (expected grid, astar, voronoi or all)");
}

PlanGrid buildPlanGrid(const OccupancyGrid &grid, const std::vector<int32_t> &labels, int32_t areaCount,
                       double robotRadiusM) {
    PlanGrid pg;
    pg.meta = grid.meta;
    pg.robotRadiusM = robotRadiusM;
    pg.areaCount = areaCount;
    const int w = grid.meta.width;
    const int h = grid.meta.height;
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    if (grid.cells.size() != n) {
        throw InternalError("plan: occupancy grid has " + std::to_string(grid.cells.size()) + " cells, expected " +
                            std::to_string(n));
    }
    if (!labels.empty() && labels.size() != n) {
        throw InternalError("plan: label grid has " + std::to_string(labels.size()) + " cells, expected " +
                            std::to_string(n));
    }
    std::vector<uint8_t> blocked(n);
    for (size_t i = 0; i < n; ++i) {
        blocked[i] = grid.cells[i] != Cell::kFree ? 1 : 0;
    }
    pg.clearancePx = distanceTransform(blocked, w, h);
    // A cell centre at distance d from an obstacle cell centre is about d - 0.5 px from that cell's edge.
    const double radiusPx = robotRadiusM / grid.meta.resolutionM;
    pg.traversable.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
        if (blocked[i] == 0 && (robotRadiusM <= 0.0 || pg.clearancePx[i] - 0.5 >= radiusPx)) {
            pg.traversable[i] = 1;
        }
    }
    pg.labels.assign(n, -1);
    if (!labels.empty()) {
        for (size_t i = 0; i < n; ++i) {
            if (pg.traversable[i] != 0 && labels[i] >= 0 && labels[i] < areaCount) {
                pg.labels[i] = labels[i];
            }
        }
    }
    // Cells on a border between two label values (area ids or -1) of traversable cells, and each cell's distance
    // to the nearest one. A border with a blocked cell is none: no path passes it, and walls would otherwise
    // make every run near them short.
    std::vector<uint8_t> border(n, 0);
    auto pair = [&](size_t i, size_t j) {
        if (pg.labels[i] != pg.labels[j] && pg.traversable[i] != 0 && pg.traversable[j] != 0) {
            border[i] = 1;
            border[j] = 1;
        }
    };
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const size_t i = static_cast<size_t>(r) * w + c;
            if (c + 1 < w) {
                pair(i, i + 1);
            }
            if (r + 1 < h) {
                pair(i, i + w);
            }
        }
    }
    {
        const std::vector<float> d = distanceTransform(border, w, h);
        pg.labelRunPx.resize(n);
        for (size_t i = 0; i < n; ++i) {
            pg.labelRunPx[i] = static_cast<uint8_t>(std::min(255.0f, d[i]));
        }
    }
    // Without corner cutting a diagonal move needs both side cells, so 8-moves connect exactly the 4-components.
    pg.component.assign(n, -1);
    std::vector<int32_t> stack;
    int32_t comp = 0;
    for (size_t s = 0; s < n; ++s) {
        if (pg.traversable[s] == 0 || pg.component[s] >= 0) {
            continue;
        }
        stack.clear();
        stack.push_back(static_cast<int32_t>(s));
        pg.component[s] = comp;
        while (!stack.empty()) {
            const int32_t v = stack.back();
            stack.pop_back();
            const int r = v / w;
            const int c = v - r * w;
            auto push = [&](int32_t u) {
                if (pg.traversable[u] != 0 && pg.component[u] < 0) {
                    pg.component[u] = comp;
                    stack.push_back(u);
                }
            };
            if (c > 0) {
                push(v - 1);
            }
            if (c + 1 < w) {
                push(v + 1);
            }
            if (r > 0) {
                push(v - w);
            }
            if (r + 1 < h) {
                push(v + w);
            }
        }
        ++comp;
    }
    pg.components = comp;
    return pg;
}

} // namespace ag
