#pragma once
/// @file passage_graph.hpp
/// Step 6 (build side): the planning grid (traversability, clearance, area labels, connected components) and the
/// Passage Graph in its two variants: `astar` (edges are grid A* paths inside one area) and `voronoi` (edges are
/// shortest paths along the Topology Graph inside one area). Both are built once per map and robot radius; queries
/// (plan.hpp) only read them.
#include "ag/area_graph.hpp"
#include "ag/params.hpp"
#include "ag/types.hpp"
#include "ag/voronoi.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace ag {

/// The three planners of issue 4.
enum class PlannerKind { kGrid, kAStar, kVoronoi };

/// "grid", "astar" or "voronoi".
const char *plannerName(PlannerKind k);

/// Parses "grid", "astar" or "voronoi". @throws UsageError naming the value.
PlannerKind parsePlannerKind(const std::string &name);

/// Everything the planners need per cell, as flat row-major arrays (meta.width x meta.height).
struct PlanGrid {
    MapMeta meta;
    double robotRadiusM = 0.0;        ///< inflation used for `traversable` [m]
    std::vector<uint8_t> traversable; ///< 1 = free and farther than the robot radius from every non-free cell
    std::vector<float> clearancePx;   ///< distance from the cell centre to the nearest non-free cell centre [px]
    std::vector<int32_t> labels;      ///< area id on traversable cells, -1 elsewhere
    std::vector<uint8_t> labelRunPx;  ///< distance [px] to the nearest cell on a border between two `labels`
                                      ///< values of traversable cells (capped at 255): a walk through
                                      ///< traversable cells may skip that far minus a margin
    std::vector<int32_t> component;   ///< connected component of traversable cells (moves without corner
                                      ///< cutting, i.e. 4-connectivity), -1 on blocked cells
    int32_t components = 0;
    int32_t areaCount = 0;

    [[nodiscard]] int32_t index(int c, int r) const { return r * meta.width + c; }
    [[nodiscard]] bool free(int c, int r) const { return meta.inside(c, r) && traversable[index(c, r)] != 0; }
};

/// Builds the planning grid. Cells that are not Cell::kFree are obstacles; with robotRadiusM > 0 a free cell is
/// traversable only if its distance to the nearest obstacle cell's edge is at least the radius.
/// @param[in] grid    the (denoised) occupancy grid
/// @param[in] labels  per cell area id or -1 (AreaGraph::labels); empty = no areas
/// @param[in] robotRadiusM obstacle inflation [m] [>= 0]
/// @throws InternalError if labels has the wrong size.
PlanGrid buildPlanGrid(const OccupancyGrid &grid, const std::vector<int32_t> &labels, int32_t areaCount,
                       double robotRadiusM);

/// A Passage Graph vertex: one passage of the Area Graph.
struct PassageNode {
    int32_t passage = -1; ///< passage id in the Area Graph
    int32_t areaA = -1;   ///< the two areas the passage joins
    int32_t areaB = -1;
    Point2 p;          ///< where paths cross the passage [px] (port cell centre or snapped Topology point)
    int32_t cell = -1; ///< cell index of p; -1 = the passage could not be placed (no edges)
    std::array<int32_t, 2> port{-1, -1}; ///< voronoi: Topology point joined to the node inside areaA / areaB
                                         ///< (-1 = none); PassageGraph::portPath holds the joining paths
    bool operator==(const PassageNode &) const = default;
};

/// A Passage Graph edge: a path between two passages of one area, inside that area.
struct PassageEdge {
    int32_t a = -1; ///< node ids
    int32_t b = -1;
    int32_t area = -1;            ///< the area it runs through
    double lengthM = 0.0;         ///< path length [m]
    bool straight = false;        ///< voronoi: the straight segment a-b (path empty), see buildPassageGraph
    std::vector<int32_t> path;    ///< from a to b: cell indices (astar) or Topology point indices (voronoi)
    std::vector<Point2> shortcut; ///< voronoi built for shortened paths (straightClearancePx >= 0), not straight:
                                  ///< the Topology path from a to b after shortening [px]; lengthM is its length
    bool operator==(const PassageEdge &) const = default;
};

/// The Topology Graph flattened into one point graph (every polyline point a vertex), for the voronoi planner.
/// Points on blocked cells and links that leave traversable space are dropped.
struct TopoPointGraph {
    std::vector<Point2> points;      ///< [px]
    std::vector<int32_t> cell;       ///< cell index of each point
    std::vector<int32_t> label;      ///< area id of the point's cell, -1 = none
    std::vector<int32_t> adjOffset;  ///< CSR offsets, size points + 1
    std::vector<int32_t> adjTarget;  ///< neighbour point ids
    std::vector<float> adjLengthPx;  ///< link lengths [px]
    std::vector<int32_t> areaOffset; ///< CSR offsets, size areaCount + 1: points per area
    std::vector<int32_t> areaPoints;
    /// Spatial index of the linked points that lie in an area: square buckets of bucketPx, row-major
    /// bucketsX x bucketsY, CSR (bucketOffset, bucketPoints), for nearest-point queries.
    int bucketPx = 16;
    int bucketsX = 0;
    int bucketsY = 0;
    std::vector<int32_t> bucketOffset;
    std::vector<int32_t> bucketPoints;
    bool operator==(const TopoPointGraph &) const = default;
};

/// Grid distances from one Passage Graph node inside one area, on the area's bounding box [px]; +inf = not
/// reachable inside the area. Following decreasing values leads to the node.
struct DistanceField {
    int x0 = 0;
    int y0 = 0;
    int w = 0;
    int h = 0;
    std::vector<float> d;
    [[nodiscard]] float at(int c, int r) const {
        c -= x0;
        r -= y0;
        return (c < 0 || r < 0 || c >= w || r >= h) ? std::numeric_limits<float>::infinity()
                                                    : d[static_cast<size_t>(r) * w + c];
    }
    bool operator==(const DistanceField &) const = default;
};

struct PassageGraph {
    PlannerKind kind = PlannerKind::kVoronoi; ///< kAStar or kVoronoi
    MapMeta meta;
    std::vector<PassageNode> nodes; ///< one per Area Graph passage, same order (node id = passage id)
    std::vector<PassageEdge> edges;
    std::vector<int32_t> adjOffset;      ///< CSR over nodes, size nodes + 1
    std::vector<int32_t> adjEdge;        ///< edge ids
    std::vector<int32_t> areaNodeOffset; ///< CSR over areas, size areaCount + 1: nodes of each area
    std::vector<int32_t> areaNodes;
    TopoPointGraph topo;                        ///< voronoi only
    std::vector<std::vector<Point2>> portPath;  ///< voronoi: per node and side (index 2 * node + side), the path
                                                ///< from the node to its port point [px]
    std::vector<double> portLengthPx;           ///< voronoi: lengths of portPath [px]
    std::vector<std::vector<float>> topoFields; ///< voronoi: per node and side, distance from its port to every
                                                ///< Topology point inside the area [px] (+inf: not reachable);
                                                ///< empty when too large
    /// voronoi built for shortened paths: per node and side, a shortest-path tree over the Topology points of
    /// the area towards the node whose links are shortcuts in sight (each point links to the farthest ancestor
    /// on the Topology tree it sees, as in Theta*): sightNext[slot][p] is the next point, kSightNode (the node
    /// itself, in sight), kSightPort (the port: follow portPath) or kSightNone (not reachable).
    std::vector<std::vector<int32_t>> sightNext;
    std::vector<std::vector<float>> sightLength; ///< length of the path from each point along sightNext [px]
    static constexpr int32_t kSightNone = -1;
    static constexpr int32_t kSightNode = -2;
    static constexpr int32_t kSightPort = -3;
    std::vector<DistanceField> fields; ///< per node and side (2 * node + side). astar: every side; empty when the
                                       ///< map is too large for them (queries then search the area). voronoi:
                                       ///< only sides without a Topology point (port -1), within a cell budget;
                                       ///< the others hold an empty field
    std::vector<int32_t> zone;         ///< per cell (astar) or per Topology point (voronoi): the node whose
                                       ///< port zone (the few cells/points around where paths cross the
                                       ///< passage, on both sides) contains it, -1 = none. Searches inside
                                       ///< an area may also use the zones of that area's passages.
    std::vector<int32_t> cellZone;     ///< voronoi: per cell, as `zone` is for astar (PlanParams::portZoneSteps):
                                       ///< the grid pieces of a voronoi path (grid paths, distance fields and
                                       ///< their descents inside an area) may use the port zones of the area's
                                       ///< passages as astar's searches do, so an area whose own cells do not
                                       ///< join a passage to the rest of it still reaches it (empty: none)
    double shortenedPx = -1.0; ///< voronoi: the straightClearancePx it was built with (< 0: edges not shortened)
    /// Per area: 1 if a path may leave it other than through one of its passages: a traversable cell of it
    /// 4-adjacent to a traversable cell of another area (or of none) farther than PlanParams::leakCoverPx from
    /// every passage line between the two. A same-area pair in an area that does not leak is held to its grid
    /// distance inside the area (a way out and back runs through passages, which the Passage Graph search
    /// compares), in one that leaks to its grid distance on the whole map.
    std::vector<uint8_t> areaLeaks;
    int32_t missingPairs = 0;                ///< passage pairs of one area not joined inside that area
    int32_t refinedEdges = 0;                ///< voronoi: edges replaced by a grid path by the length guarantee
    std::vector<std::array<int, 4>> areaBox; ///< voronoi: per area, the box [x0, y0, x1, y1] of its cells and its
                                             ///< passages' node cells (where its distance fields lie)
    uint64_t buildId = 0; ///< unique per build in this process (keys the query workspaces' field caches)
    double buildMs = 0.0; ///< wall time of buildPassageGraph [ms]
};

/// Builds the Passage Graph of the given kind (kAStar or kVoronoi) on a planning grid.
/// @param[in] topo the Topology Graph (used by kVoronoi only)
/// @param[in] straightClearancePx kVoronoi: passages of one area that see each other with at least this
///            clearance [px] are joined by the straight segment (what shortening makes of the Topology path);
///            < 0 = always follow the Topology Graph. Pass PlanParams::minClearanceM in pixels when paths are
///            shortened: then every other edge is shortened once here (PassageEdge::shortcut), so a query only
///            has to join the pieces.
/// @param[in] progress called about once a second while a build runs longer than a second (may be empty)
/// @param[in] params the build's tuning (PlanParams' Passage Graph fields) and, for kVoronoi with
///            straightClearancePx >= 0, the length guarantee its edges are held to: an edge is at most maxDetour
///            times the grid distance between its nodes inside its area, unless its check ran out of refineCells
/// @throws InternalError for kGrid.
PassageGraph buildPassageGraph(PlannerKind kind, const PlanGrid &grid, const AreaGraph &areaGraph,
                               const TopologyGraph &topo, double straightClearancePx = -1.0,
                               const std::function<void(const std::string &)> &progress = {},
                               const PlanParams &params = {});

/// True if a cell (astar) or Topology point (voronoi) with this label and zone entry may be used by a search
/// inside `area`.
inline bool usableInArea(const PassageGraph &g, int32_t area, int32_t label, int32_t zone) {
    if (label == area || (g.kind == PlannerKind::kVoronoi && label < 0)) {
        return true;
    }
    if (zone < 0) {
        return false;
    }
    const PassageNode &n = g.nodes[static_cast<size_t>(zone)];
    return n.areaA == area || n.areaB == area;
}

/// True if a grid cell with this label and port-zone entry (PassageGraph::zone of an astar graph, cellZone of a
/// voronoi graph; -1 = none) may be used by a grid search inside `area`: the area's own cells and the port zones
/// of its passages.
/// Whether a path between two cells of `area` may leave it other than through its passages (PassageGraph::areaLeaks;
/// true where unknown).
inline bool areaLeaks(const PassageGraph &g, int32_t area) {
    return area < 0 || static_cast<size_t>(area) >= g.areaLeaks.size() || g.areaLeaks[static_cast<size_t>(area)] != 0;
}

inline bool cellUsableInArea(const PassageGraph &g, int32_t area, int32_t label, int32_t zone) {
    if (label == area) {
        return true;
    }
    if (zone < 0) {
        return false;
    }
    const PassageNode &n = g.nodes[static_cast<size_t>(zone)];
    return n.areaA == area || n.areaB == area;
}

/// Side (0 = areaA, 1 = areaB) of a node on which `area` lies.
inline int sideOf(const PassageNode &n, int32_t area) {
    return n.areaA == area ? 0 : 1;
}

/// The points of an edge in the pixel frame, from node a to node b.
std::vector<Point2> edgePoints(const PassageGraph &g, const PassageEdge &e);

} // namespace ag
