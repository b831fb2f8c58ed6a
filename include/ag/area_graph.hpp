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
    std::vector<int32_t> neighbours; ///< areas sharing a passage of either kind (sorted, unique)
    std::vector<int32_t> passages;   ///< passage ids, doors then contacts
    Point2 labelPoint;               ///< a point well inside the area (for labels) [px]
    bool operator==(const Area &) const = default;
};

/// What a passage is (areagraph.json `kind`, every export). Both kinds are passages of the Area Graph with ids in
/// one list; doors come first.
enum class PassageKind {
    kDoor,    ///< a passage line between two obstacle sites where the Topology Graph is cut (a door, a neck)
    kContact, ///< a piece of border where two areas touch that no door line of the pair covers (planning crosses
              ///< there; figures draw no passage line): its line is the piece of border, not a door width
};

/// "door" or "contact".
const char *passageKindName(PassageKind k);

struct Passage {
    int32_t id = -1;
    Segment line; ///< door: the passage line between the two nearest obstacle sites; contact: the ends of its piece
                  ///< of border [px]
    int32_t areaA = -1;
    int32_t areaB = -1;
    Point2 center;       ///< door: where the Topology Graph crosses the passage; contact: its border cell nearest the
                         ///< piece's middle [px]
    double widthM = 0.0; ///< length of `line` [m]: a door's width, a contact's border length
    PassageKind kind = PassageKind::kDoor;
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

/// Appends the contact passages (PassageKind::kContact) of g after its passages, with the next ids, and adds them
/// to their areas' `passages` and `neighbours` (buildAreaGraph calls it last, after the area kinds). A border cell
/// is a labelled cell 4-adjacent to a cell of another area; it is covered when it lies within p.contactCoveredPx
/// of a door line of its pair and (p.contactNodePx > 0) within p.contactNodePx of that door's centre. Each
/// 8-connected stretch of uncovered border cells of one pair is split along the longer side of its box into pieces
/// of at most p.contactSpanPx; a piece of at least two cells is one contact passage: `center` is its cell nearest
/// the piece's mean, `line` joins the end points of its border edges farthest apart along x or y (whichever
/// spreads more), widthM is that line's length (at least one cell). Uses g.labels, g.meta and g.passages' doors.
void addContactPassages(AreaGraph &g, const AreaParams &p);

/// Splits the Topology Graph at passages, merges polygons by room id, labels the grid, then adds contact passages.
AreaGraph buildAreaGraph(const CleanGrid &clean, const VoronoiResult &vor, const RoomSet &rooms, const AreaParams &p);

} // namespace ag
