#pragma once
/// @file plan.hpp
/// Step 6 (query side): path queries with the `grid`, `astar` and `voronoi` planners, path shortening, and the
/// helpers tests and the command line use (collision walk, areas crossed).
#include "ag/params.hpp"
#include "ag/passage_graph.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ag {

/// One planned path.
struct PlanResult {
    PlannerKind planner = PlannerKind::kGrid;
    bool found = false;
    std::vector<Point2> path;   ///< [px], from the start cell centre to the goal cell centre
    double lengthM = 0.0;       ///< polyline length [m]
    double timeMs = 0.0;        ///< wall time of the query [ms]
    std::vector<int32_t> areas; ///< areas crossed, each once, in the order the path first enters them
    bool fallback = false;      ///< the Passage Graph had no route; `note` says what was used instead
    std::string note;           ///< empty, or how the path was found / why none exists
};

/// Reusable scratch buffers for queries (one per thread). Contents are private to plan.cpp.
struct PlanWorkspace {
    // grid search
    std::vector<float> g;
    std::vector<int32_t> parent;
    std::vector<uint32_t> seen;   ///< == stamp: g/parent valid
    std::vector<uint32_t> closed; ///< == stamp: settled
    std::vector<uint32_t> target; ///< == targetStamp: cell is a search target
    uint32_t stamp = 0;
    uint32_t targetStamp = 0;
    uint64_t gridSettled = 0; ///< grid cells settled by all grid searches on this workspace (a work count, for tests)
    // point-graph / passage-graph search
    std::vector<float> pg;
    std::vector<int32_t> pparent;
    std::vector<uint32_t> pseen;
    std::vector<uint32_t> pclosed;
    std::vector<uint32_t> ptarget;
    uint32_t pstamp = 0;
    uint32_t ptargetStamp = 0;
    struct HeapItem {
        float f;
        int32_t v;
    };
    std::vector<HeapItem> heap;
    std::vector<int32_t> scratch;
    std::vector<int32_t> stack;
    // voronoi: grid distance fields of passage sides computed on demand, per node and side, for the graph with
    // PassageGraph::buildId == fieldCacheGraph (PlanParams::fieldCacheCells bounds their cells)
    std::vector<DistanceField> fieldCache;
    uint64_t fieldCacheGraph = 0;
    size_t fieldCacheCells = 0;
    std::array<std::vector<int32_t>, 3> buckets;
};

/// The cell of a pixel-frame point, checked for a query. @throws QueryError (naming `what`, e.g. "start") if the
/// point is outside the map, in an obstacle, or closer to an obstacle than the robot radius.
int32_t queryCell(const PlanGrid &grid, Point2 px, const std::string &what);

/// Plans from startPx to goalPx (pixel frame). kGrid ignores `graph` (may be null); kAStar and kVoronoi need the
/// Passage Graph of their kind. Unreachable goal: found = false (not an exception).
/// @throws QueryError for a bad start or goal (see queryCell); InternalError if graph is missing or of the wrong kind.
PlanResult planPath(PlannerKind kind, const PlanGrid &grid, const PassageGraph *graph, Point2 startPx, Point2 goalPx,
                    const PlanParams &params, PlanWorkspace &ws);

/// Grid A* (8-connected, octile heuristic, no corner cutting) between two traversable cells, as cell centres.
/// @return empty if unreachable.
std::vector<Point2> gridAStar(const PlanGrid &grid, int32_t startCell, int32_t goalCell, PlanWorkspace &ws);

/// Shortens a collision-free polyline by string pulling: vertices are dropped while the straight segment stays on
/// traversable cells with clearance >= min(minClearancePx, the least clearance the original path had in between);
/// near the segment's ends the required clearance ramps up from the end points' own clearance.
std::vector<Point2> shortenPath(const PlanGrid &grid, const std::vector<Point2> &path, double minClearancePx);

/// True if the segment a-b only touches traversable cells (every cell it passes through, both side cells where it
/// crosses a cell corner exactly).
bool segmentTraversable(const PlanGrid &grid, Point2 a, Point2 b);

/// Areas a polyline passes through, each once, in order of first entry (cells without area skipped).
std::vector<int32_t> areasAlong(const PlanGrid &grid, const std::vector<Point2> &path);

/// Polyline length [px].
double polylineLengthPx(const std::vector<Point2> &path);

} // namespace ag
