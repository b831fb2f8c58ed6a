// The query ends (issue 14): a query point's cell checked, an end outside every area joined to the nearest area,
// an end joined to the Topology Graph (also a passage node's port, at build time), a blind end's climb up the
// clearance field, and the path's ends put back onto the query points.
#include "ag/errors.hpp"
#include "ag/plan.hpp"
#include "plan_parts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace ag::plan_detail {

/// A cell outside every area is joined to the nearest area cell it can reach (grid Dijkstra over free space).
/// @return the area cell, or -1 if none is reachable; `cells` runs from `cell` to it.
int32_t joinArea(const PlanGrid &g, int32_t cell, PlanWorkspace &ws, std::vector<int32_t> &cells) {
    if (g.labels[cell] >= 0) {
        cells.assign(1, cell);
        return cell;
    }
    const int32_t hit = gridSearch(
        g, ws, &cell, nullptr, 1, [](int32_t) { return true; }, [](int32_t) { return 0.0f; },
        [&](int32_t u) { return g.labels[u] >= 0; }, 1);
    if (hit < 0) {
        cells.clear();
        return -1;
    }
    traceCells(ws, hit, cells);
    return hit;
}

TopoLink linkToTopology(const PlanGrid &g, const PassageGraph &pg, int32_t cell, int32_t area, int candidates,
                        PlanWorkspace &ws, bool walk) {
    const TopoPointGraph &t = pg.topo;
    TopoLink link;
    const Point2 c = cellCentre(g, cell);
    const int32_t *ids = t.areaPoints.data() + t.areaOffset[area];
    const int32_t cnt = t.areaOffset[area + 1] - t.areaOffset[area];
    const int kCandidates = std::clamp(candidates, 1, kMaxLinkCandidates);
    std::pair<double, int32_t> best[kMaxLinkCandidates];
    int nb = 0;
    auto consider = [&](int32_t i) {
        const double d = (t.points[i].x - c.x) * (t.points[i].x - c.x) + (t.points[i].y - c.y) * (t.points[i].y - c.y);
        if (nb < kCandidates) {
            best[nb++] = {d, i};
            std::push_heap(best, best + nb);
        } else if (d < best[0].first) {
            std::pop_heap(best, best + nb);
            best[nb - 1] = {d, i};
            std::push_heap(best, best + nb);
        }
    };
    // Rings of buckets around the cell until the kCandidates nearest points of the area are certain: a
    // ring k buckets out holds no point closer than (k - 1) bucket widths.
    const int bx = static_cast<int>(c.x) / t.bucketPx;
    const int by = static_cast<int>(c.y) / t.bucketPx;
    const int maxRing = std::max(t.bucketsX, t.bucketsY);
    for (int ring = 0; ring <= maxRing; ++ring) {
        if (nb == kCandidates) {
            const double reach = static_cast<double>(ring - 1) * t.bucketPx;
            if (reach > 0.0 && reach * reach > best[0].first) {
                break;
            }
        }
        for (int y = by - ring; y <= by + ring; ++y) {
            if (y < 0 || y >= t.bucketsY) {
                continue;
            }
            const bool edgeRow = y == by - ring || y == by + ring;
            for (int x = bx - ring; x <= bx + ring; x += (edgeRow || ring == 0) ? 1 : 2 * ring) {
                if (x < 0 || x >= t.bucketsX) {
                    continue;
                }
                const size_t b = static_cast<size_t>(y) * static_cast<size_t>(t.bucketsX) + static_cast<size_t>(x);
                for (int32_t k = t.bucketOffset[b]; k < t.bucketOffset[b + 1]; ++k) {
                    const int32_t i = t.bucketPoints[static_cast<size_t>(k)];
                    if (t.label[i] == area) {
                        consider(i);
                    }
                }
            }
        }
    }
    std::sort_heap(best, best + nb);
    for (int k = 0; k < nb; ++k) {
        const int32_t i = best[k].second;
        if (segmentTraversable(g, c, t.points[i])) {
            if (link.point < 0) {
                link.point = i;
                link.path = {c, t.points[i]};
                link.lengthPx = std::sqrt(best[k].first);
            }
            link.inSight.push_back(i);
        }
    }
    if (link.point >= 0 || nb == 0 || !walk) {
        return link;
    }
    // No point in sight: walk the grid inside the area to the nearest cell that holds a point of the area.
    ensureGridBuffers(ws, g.traversable.size());
    const uint32_t ts = nextStamp(ws.target, ws.targetStamp);
    for (int32_t k = 0; k < cnt; ++k) {
        const int32_t i = ids[k];
        if (t.adjOffset[i + 1] != t.adjOffset[i]) {
            ws.target[t.cell[i]] = ts;
        }
    }
    const int32_t hit = gridSearch(
        g, ws, &cell, nullptr, 1, [&](int32_t u) { return g.labels[u] == area || ws.target[u] == ts; },
        [](int32_t) { return 0.0f; }, [&](int32_t u) { return ws.target[u] == ts; }, 1);
    if (hit < 0) {
        return link;
    }
    std::vector<int32_t> cells;
    traceCells(ws, hit, cells);
    for (int32_t k = 0; k < cnt; ++k) {
        const int32_t i = ids[k];
        if (t.cell[i] == hit && t.adjOffset[i + 1] != t.adjOffset[i]) {
            link.point = i;
            break;
        }
    }
    for (const int32_t v : cells) {
        link.path.push_back(cellCentre(g, v));
    }
    if (link.path.back() != t.points[link.point]) {
        link.path.push_back(t.points[link.point]);
    }
    link.lengthPx = polylineLengthPx(link.path);
    return link;
}

/// Joins both query ends to the Topology Graph inside their areas. @return false (with the reason) if one end
/// reaches no Topology point there.
bool linkEnds(const PlanGrid &g, const PassageGraph &pg, const Endpoints &ep, int candidates, PlanWorkspace &ws,
              TopoLink &ls, TopoLink &lg, std::string &why) {
    ls = linkToTopology(g, pg, ep.s1, g.labels[ep.s1], candidates, ws);
    lg = linkToTopology(g, pg, ep.g1, g.labels[ep.g1], candidates, ws);
    if (ls.point < 0 || lg.point < 0) {
        why = std::string("no Topology Graph point reachable in the ") + (ls.point < 0 ? "start" : "goal") + " area";
        return false;
    }
    return true;
}

/// A query end closer to obstacles than the clearance that sees no Topology point (boxed in by a speck of noise,
/// say) first moves up the clearance field, a cell at a time and at most PlanParams::climbSteps, until it has the
/// clearance or sees the graph; the cells go onto its end path (`cells`, as joinArea's) and the planner starts from
/// there. Without that its link would be a grid walk, and every leg a grid check.
void climbIfBlind(const PlanGrid &g, const PassageGraph &pg, int32_t &cell, std::vector<int32_t> &cells, float thr,
                  const PlanParams &params, PlanWorkspace &ws) {
    const int32_t area = g.labels[cell];
    if (g.clearancePx[cell] >= thr ||
        !linkToTopology(g, pg, cell, area, params.linkCandidates, ws, false).inSight.empty()) {
        return;
    }
    const int w = g.meta.width;
    std::vector<int32_t> climbed;
    int32_t c = cell;
    for (int step = 0; step < params.climbSteps && g.clearancePx[c] < thr; ++step) {
        const int cx = c % w;
        const int cy = c / w;
        int32_t best = -1;
        for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
                if (!canStep(g, cx, cy, dx, dy)) {
                    continue;
                }
                const int32_t u = g.index(cx + dx, cy + dy);
                if (g.labels[u] == area && g.clearancePx[u] > g.clearancePx[best < 0 ? c : best]) {
                    best = u;
                }
            }
        }
        if (best < 0) {
            break;
        }
        c = best;
        climbed.push_back(c);
        if (!linkToTopology(g, pg, c, area, params.linkCandidates, ws, false).inSight.empty()) {
            cells.insert(cells.end(), climbed.begin(), climbed.end());
            cell = c;
            return;
        }
    }
}

/// The planners work from cell centres; a path is to start and end at the query points themselves. Each end's
/// centre is replaced by the query point where the segment from there to the next point is traversable, else
/// the query point is put before it (a segment inside one traversable cell).
void attachQueryPoints(const PlanGrid &grid, std::vector<Point2> &path, Point2 startPx, Point2 goalPx) {
    if (path.size() < 2) {
        path = {startPx, goalPx}; // start and goal in one cell
        if (startPx == goalPx) {
            path.pop_back();
        }
        return;
    }
    if (path.front() != startPx) {
        if (segmentTraversable(grid, startPx, path[1])) {
            path.front() = startPx;
        } else {
            path.insert(path.begin(), startPx);
        }
    }
    if (path.back() != goalPx) {
        if (segmentTraversable(grid, path[path.size() - 2], goalPx)) {
            path.back() = goalPx;
        } else {
            path.push_back(goalPx);
        }
    }
}

} // namespace ag::plan_detail

namespace ag {

using namespace plan_detail;

int32_t queryCell(const PlanGrid &grid, Point2 px, const std::string &what) {
    const MapMeta &m = grid.meta;
    // Formatted only for an error: a query must not pay for its message.
    auto where = [&] {
        char buf[160];
        const Point2 w = m.toWorld(px);
        std::snprintf(buf, sizeof buf, "pixel (%.2f, %.2f) = world (%.3f, %.3f) m", px.x, px.y, w.x, w.y);
        return std::string(buf);
    };
    if (!std::isfinite(px.x) || !std::isfinite(px.y) || px.x < 0.0 || px.y < 0.0 || px.x >= m.width ||
        px.y >= m.height) {
        char size[96];
        std::snprintf(size, sizeof size, "%d x %d px", m.width, m.height);
        throw QueryError("plan: " + what + " " + where() + " is outside the map (" + size + ")");
    }
    const int32_t cell = cellOf(grid, px);
    if (grid.traversable[cell] == 0) {
        if (grid.robotRadiusM > 0.0 && grid.clearancePx[cell] > 0.0f) {
            char rr[64];
            std::snprintf(rr, sizeof rr, "%.3f m", grid.robotRadiusM);
            throw QueryError("plan: " + what + " " + where() + " is closer to an obstacle than the robot radius " + rr);
        }
        throw QueryError("plan: " + what + " " + where() + " is in an obstacle or unknown space");
    }
    return cell;
}

} // namespace ag
