// Planning grid: traversability (with robot-radius inflation), clearance and connected components.
#include "ag/errors.hpp"
#include "ag/grid_ops.hpp"
#include "ag/passage_graph.hpp"
#include "plan_internal.hpp"

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace ag {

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
    pg.clearancePx = distanceToBlocked(blocked, w, h);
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
        const std::vector<float> d = distanceToBlocked(border, w, h);
        pg.labelRunPx.resize(n);
        for (size_t i = 0; i < n; ++i) {
            pg.labelRunPx[i] = static_cast<uint8_t>(std::min(255.0f, d[i]));
        }
    }
    // Without corner cutting a diagonal move needs both side cells, so 8-moves connect exactly the 4-components.
    Components comps = components4(pg.traversable, w, h);
    pg.component = std::move(comps.id);
    pg.components = comps.count;
    return pg;
}

} // namespace ag
