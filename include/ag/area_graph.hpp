#pragma once
/// @file area_graph.hpp
/// Step 5: areas (merged edge polygons) and passages; the Area Graph.
#include "ag/params.hpp"
#include "ag/preprocess.hpp"
#include "ag/rooms.hpp"
#include "ag/voronoi.hpp"

#include <vector>

namespace ag {

/// What an area is. Rooms and corridors are numbered in figures; pockets, slivers and unknown areas keep their
/// cells in labels.png and their polygons in every export but are never numbered (see classifyAreas).
enum class AreaKind {
    kRoom,     ///< a room (or any open space that is not elongated)
    kCorridor, ///< elongated, joining at least two areas
    kPocket,   ///< no passage to any other area and smaller than a room (a free pocket inside a wall)
    kSliver,   ///< narrower than the narrowest door everywhere (laser-ray slivers, gaps along walls)
    kUnknown,  ///< mostly the map's unknown grey, made free by the map's thresholds
};

/// "room", "corridor", "pocket", "sliver" or "unknown" (areagraph.json, exports, legend, report).
const char *areaKindName(AreaKind k);

/// Rooms and corridors carry a number in figures; the other kinds are drawn but not numbered.
inline bool isNumberedKind(AreaKind k) {
    return k == AreaKind::kRoom || k == AreaKind::kCorridor;
}

struct Area {
    int32_t id = -1;
    AreaKind kind = AreaKind::kRoom;
    int32_t roomId = -1;           ///< alpha room it came from, -1 for non-room areas
    std::vector<Polygon> polygons; ///< outline(s) with holes [px]
    double areaM2 = 0.0;
    long cells = 0;                  ///< free cells labelled with this area
    std::vector<int32_t> neighbours; ///< areas sharing a passage (sorted, unique)
    std::vector<int32_t> passages;   ///< passage ids
    Point2 labelPoint;               ///< a point well inside the area (for labels) [px]
    bool operator==(const Area &) const = default;
};

struct Passage {
    int32_t id = -1;
    Segment line; ///< the passage line between the two nearest obstacle sites [px]
    int32_t areaA = -1;
    int32_t areaB = -1;
    Point2 center; ///< where the Topology Graph crosses the passage [px]
    double widthM = 0.0;
    bool operator==(const Passage &) const = default;
};

/// An edge polygon before the room merge (layer `areas-unmerged`).
struct EdgePolygon {
    int32_t topoEdge = -1;
    int32_t area = -1;
    std::vector<Polygon> polygons;
    bool operator==(const EdgePolygon &) const = default;
};

struct AreaGraph {
    MapMeta meta;
    std::vector<Area> areas;
    std::vector<Passage> passages;
    std::vector<int32_t> labels;       ///< per cell: area id or -1 (row-major, meta.width x meta.height)
    std::vector<EdgePolygon> unmerged; ///< polygons per Topology Graph edge before merging
    bool operator==(const AreaGraph &) const = default;
};

/// Splits the Topology Graph at passages, merges polygons by room id, labels the grid.
AreaGraph buildAreaGraph(const CleanGrid &clean, const VoronoiResult &vor, const RoomSet &rooms, const AreaParams &p);

} // namespace ag
