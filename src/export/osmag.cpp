#include "ag/export/osmag.hpp"

#include "ag/errors.hpp"
#include "ag/parse_number.hpp"
#include "geom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <pugixml.hpp>
#include <sstream>

namespace ag {

namespace {

using exportdetail::fixedText;
using exportdetail::numText;
using exportdetail::roundM;
using exportdetail::signedArea;

// WGS84 ellipsoid.
constexpr double kSemiMajorM = 6378137.0;
constexpr double kFlattening = 1.0 / 298.257223563;
constexpr double kE2 = kFlattening * (2.0 - kFlattening);
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

/// Meridional and prime-vertical radii of curvature at the reference latitude [m].
void radii(double latDeg, double &meridionalM, double &primeVerticalM) {
    const double s = std::sin(latDeg / kDegPerRad);
    const double w = 1.0 - kE2 * s * s;
    meridionalM = kSemiMajorM * (1.0 - kE2) / (w * std::sqrt(w));
    primeVerticalM = kSemiMajorM / std::sqrt(w);
}

/// Vertices closer than this (in pixels) are one OSM node; far below the resolution of any map.
constexpr double kSnapPx = 1e-6;

struct NodeKey {
    int64_t x;
    int64_t y;
    auto operator<=>(const NodeKey &) const = default;
};

NodeKey keyOf(Point2 p) {
    return {static_cast<int64_t>(std::llround(p.x / kSnapPx)), static_cast<int64_t>(std::llround(p.y / kSnapPx))};
}

/// Where an outline ring sits in the output.
enum class RingRole { kArea, kPart, kHole };

struct AreaRing {
    Ring pts; // pixel frame
    RingRole role = RingRole::kArea;
};

double pointSegmentDistance(Point2 p, Point2 a, Point2 b) {
    const double dx = b.x - a.x;
    const double dy = b.y - a.y;
    const double len2 = dx * dx + dy * dy;
    double t = len2 > 0.0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return dist(p, {a.x + t * dx, a.y + t * dy});
}

/// Segments ab and cd meet (cross, touch or overlap).
bool segmentsMeet(Point2 a, Point2 b, Point2 c, Point2 d) {
    auto orient = [](Point2 p, Point2 q, Point2 r) {
        const double v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        return (v > 0.0) - (v < 0.0);
    };
    auto within = [](Point2 p, Point2 q, Point2 r) { // r on the line pq: is it inside the segment's box?
        return std::min(p.x, q.x) <= r.x && r.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= r.y &&
               r.y <= std::max(p.y, q.y);
    };
    const int o1 = orient(a, b, c);
    const int o2 = orient(a, b, d);
    const int o3 = orient(c, d, a);
    const int o4 = orient(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0) {
        return true;
    }
    return (o1 == 0 && within(a, b, c)) || (o2 == 0 && within(a, b, d)) || (o3 == 0 && within(c, d, a)) ||
           (o4 == 0 && within(c, d, b));
}

struct Box {
    double x0 = std::numeric_limits<double>::infinity();
    double y0 = std::numeric_limits<double>::infinity();
    double x1 = -std::numeric_limits<double>::infinity();
    double y1 = -std::numeric_limits<double>::infinity();
    void add(Point2 p) {
        x0 = std::min(x0, p.x);
        y0 = std::min(y0, p.y);
        x1 = std::max(x1, p.x);
        y1 = std::max(y1, p.y);
    }
    [[nodiscard]] bool overlaps(const Box &o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
};

Box boxOf(const Ring &r) {
    Box b;
    for (const Point2 &p : r) {
        b.add(p);
    }
    return b;
}

/// True if replacing edge (i, i+1) of ring r by i -> p -> i+1 keeps the area's rings apart: the two new edges meet
/// no other edge, except where they share an end point with it.
bool spikeIsClean(const std::vector<AreaRing> &rings, const std::vector<Box> &boxes, size_t r, size_t i, Point2 p) {
    const Ring &ring = rings[r].pts;
    const Point2 a = ring[i];
    const Point2 b = ring[(i + 1) % ring.size()];
    Box spike;
    spike.add(a);
    spike.add(b);
    spike.add(p);
    for (size_t k = 0; k < rings.size(); ++k) {
        if (!boxes[k].overlaps(spike)) {
            continue;
        }
        const Ring &other = rings[k].pts;
        for (size_t j = 0; j < other.size(); ++j) {
            if (k == r && j == i) {
                continue;
            }
            const Point2 c = other[j];
            const Point2 d = other[(j + 1) % other.size()];
            const bool sharesA = c == a || d == a;
            const bool sharesB = c == b || d == b;
            if ((!sharesA && segmentsMeet(a, p, c, d)) || (!sharesB && segmentsMeet(p, b, c, d))) {
                return false;
            }
        }
    }
    return true;
}

/// Makes `p` a vertex of one of `rings`: snaps a vertex within kSnapPx onto it, or inserts it into the nearest ring
/// edge whose replacement by the two edges through `p` meets no other edge (the nearest edge if every candidate
/// would), so the shared passage node does not make the area's outline self-intersect.
void insertSharedVertex(std::vector<AreaRing> &rings, std::vector<Box> &boxes, Point2 p) {
    struct Candidate {
        double d;
        size_t ring;
        size_t edge;
        bool operator<(const Candidate &o) const {
            return d < o.d || (d == o.d && (ring < o.ring || (ring == o.ring && edge < o.edge)));
        }
    };
    std::vector<Candidate> candidates;
    for (size_t r = 0; r < rings.size(); ++r) {
        Ring &ring = rings[r].pts;
        for (size_t i = 0; i < ring.size(); ++i) {
            if (dist(ring[i], p) <= kSnapPx) {
                ring[i] = p;
                boxes[r] = boxOf(ring);
                return;
            }
        }
        for (size_t i = 0; i < ring.size(); ++i) {
            candidates.push_back({pointSegmentDistance(p, ring[i], ring[(i + 1) % ring.size()]), r, i});
        }
    }
    if (candidates.empty()) {
        return;
    }
    // A few nearest edges are enough: beyond them the new edges would be long and distort the outline anyway.
    constexpr size_t kTried = 16;
    const size_t tried = std::min(kTried, candidates.size());
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(tried), candidates.end());
    Candidate chosen = candidates.front();
    for (size_t k = 0; k < tried; ++k) {
        if (spikeIsClean(rings, boxes, candidates[k].ring, candidates[k].edge, p)) {
            chosen = candidates[k];
            break;
        }
    }
    Ring &ring = rings[chosen.ring].pts;
    ring.insert(ring.begin() + static_cast<std::ptrdiff_t>(chosen.edge) + 1, p);
    boxes[chosen.ring].add(p);
}

std::string areaName(int32_t id) {
    return "area_" + std::to_string(id);
}

void addTag(pugi::xml_node parent, const char *k, const std::string &v) {
    pugi::xml_node t = parent.append_child("tag");
    t.append_attribute("k") = k;
    t.append_attribute("v") = v.c_str();
}

} // namespace

LatLon worldToLatLon(Point2 worldM, const OsmAgOptions &o) {
    double rm = 0.0;
    double rn = 0.0;
    radii(o.refLatDeg, rm, rn);
    const double cosLat = std::cos(o.refLatDeg / kDegPerRad);
    return {o.refLatDeg + worldM.y / rm * kDegPerRad, o.refLonDeg + worldM.x / (rn * cosLat) * kDegPerRad};
}

Point2 latLonToWorld(LatLon ll, const OsmAgOptions &o) {
    double rm = 0.0;
    double rn = 0.0;
    radii(o.refLatDeg, rm, rn);
    const double cosLat = std::cos(o.refLatDeg / kDegPerRad);
    return {(ll.lonDeg - o.refLonDeg) / kDegPerRad * rn * cosLat, (ll.latDeg - o.refLatDeg) / kDegPerRad * rm};
}

void validateOsmAgOptions(const OsmAgOptions &o) {
    if (!std::isfinite(o.refLatDeg) || o.refLatDeg < -85.0 || o.refLatDeg > 85.0) {
        throw UsageError("--osm-origin: latitude " + numText(o.refLatDeg) + " must be in [-85, 85]");
    }
    if (!std::isfinite(o.refLonDeg) || o.refLonDeg < -180.0 || o.refLonDeg > 180.0) {
        throw UsageError("--osm-origin: longitude " + numText(o.refLonDeg) + " must be in [-180, 180]");
    }
}

OsmAgOptions parseOsmOrigin(const std::string &text) {
    const size_t comma = text.find(',');
    auto number = [&](const std::string &part, const char *what) {
        double v = 0.0;
        if (!parseNumber(part, v)) {
            throw UsageError("--osm-origin '" + text + "': " + what + " is not a number (expected LAT,LON in degrees)");
        }
        return v;
    };
    if (comma == std::string::npos || text.find(',', comma + 1) != std::string::npos) {
        throw UsageError("--osm-origin '" + text + "': expected LAT,LON in degrees, e.g. 31.17947,121.59086");
    }
    OsmAgOptions o;
    o.refLatDeg = number(text.substr(0, comma), "latitude");
    o.refLonDeg = number(text.substr(comma + 1), "longitude");
    validateOsmAgOptions(o);
    return o;
}

std::string osmAgXml(const AreaGraph &g, const OsmAgOptions &o) {
    validateOsmAgOptions(o);
    const MapMeta &meta = g.meta;

    // 1. Rings per area: the largest outline's outer ring is the area way, the rest are parts and holes.
    std::map<int32_t, std::vector<AreaRing>> ringsOf;
    for (const Area &a : g.areas) {
        std::vector<AreaRing> &rings = ringsOf[a.id];
        size_t largest = 0;
        double largestArea = -1.0;
        for (size_t i = 0; i < a.polygons.size(); ++i) {
            const double ar = std::abs(signedArea(a.polygons[i].outer));
            if (a.polygons[i].outer.size() >= 3 && ar > largestArea) {
                largestArea = ar;
                largest = i;
            }
        }
        for (size_t k = 0; k < a.polygons.size(); ++k) {
            // The largest outline first, so that its ring is the area way.
            const size_t i = k == 0 ? largest : (k <= largest ? k - 1 : k);
            const Polygon &poly = a.polygons[i];
            if (poly.outer.size() >= 3) {
                rings.push_back({poly.outer, k == 0 ? RingRole::kArea : RingRole::kPart});
            }
            for (const Ring &h : poly.holes) {
                if (h.size() >= 3) {
                    rings.push_back({h, RingRole::kHole});
                }
            }
        }
    }

    // 2. Passage end points become vertices of both areas' rings, so the passage way's nodes are shared.
    std::map<int32_t, std::vector<Box>> boxesOf;
    for (const auto &[id, rings] : ringsOf) {
        std::vector<Box> &boxes = boxesOf[id];
        for (const AreaRing &r : rings) {
            boxes.push_back(boxOf(r.pts));
        }
    }
    for (const Passage &p : g.passages) {
        for (int32_t areaId : {p.areaA, p.areaB}) {
            const auto it = ringsOf.find(areaId);
            if (it == ringsOf.end()) {
                throw InternalError("export: passage " + std::to_string(p.id) + " refers to a missing area " +
                                    std::to_string(areaId));
            }
            insertSharedVertex(it->second, boxesOf[areaId], p.line.a);
            insertSharedVertex(it->second, boxesOf[areaId], p.line.b);
        }
    }

    // 3. Nodes: one per distinct vertex; ids count down from -2 (-1 is the root), ways continue the count.
    pugi::xml_document doc;
    pugi::xml_node decl = doc.append_child(pugi::node_declaration);
    decl.append_attribute("version") = "1.0";
    decl.append_attribute("encoding") = "UTF-8";
    pugi::xml_node osm = doc.append_child("osm");
    osm.append_attribute("version") = "0.6";
    osm.append_attribute("generator") = "areagraph";
    osm.append_attribute("upload") = "never";
    pugi::xml_node bounds = osm.append_child("bounds");

    int64_t nextId = -1;
    std::map<NodeKey, int64_t> nodeIds;
    double minLat = std::numeric_limits<double>::infinity();
    double maxLat = -minLat;
    double minLon = minLat;
    double maxLon = -minLat;
    auto addNode = [&](Point2 worldM) -> pugi::xml_node {
        const LatLon ll = worldToLatLon(worldM, o);
        minLat = std::min(minLat, ll.latDeg);
        maxLat = std::max(maxLat, ll.latDeg);
        minLon = std::min(minLon, ll.lonDeg);
        maxLon = std::max(maxLon, ll.lonDeg);
        pugi::xml_node n = osm.append_child("node");
        n.append_attribute("id") = std::to_string(nextId--).c_str();
        n.append_attribute("visible") = "true";
        n.append_attribute("lat") = fixedText(ll.latDeg, 9).c_str();
        n.append_attribute("lon") = fixedText(ll.lonDeg, 9).c_str();
        return n;
    };
    auto nodeFor = [&](Point2 px) -> int64_t {
        const NodeKey k = keyOf(px);
        const auto it = nodeIds.find(k);
        if (it != nodeIds.end()) {
            return it->second;
        }
        const int64_t id = nextId;
        addNode(meta.toWorld(px));
        nodeIds.emplace(k, id);
        return id;
    };

    pugi::xml_node root = addNode({0.0, 0.0});
    addTag(root, "name", "root");
    addTag(root, "osmAG:type", "root");
    addTag(root, "areagraph:map", meta.name);
    addTag(root, "areagraph:resolution_m", numText(meta.resolutionM));

    struct WayNodes {
        std::vector<int64_t> nodes;
    };
    std::map<int32_t, std::vector<WayNodes>> wayNodesOf;
    for (const Area &a : g.areas) {
        for (const AreaRing &ring : ringsOf[a.id]) {
            // Outer rings counter-clockwise and holes clockwise in the world frame, as in GeoJSON.
            Ring world;
            for (const Point2 &p : ring.pts) {
                world.push_back(meta.toWorld(p));
            }
            const bool wantCcw = ring.role != RingRole::kHole;
            const bool reverse = (signedArea(world) > 0.0) != wantCcw;
            WayNodes w;
            for (size_t k = 0; k < ring.pts.size(); ++k) {
                const size_t i = reverse ? ring.pts.size() - 1 - k : k;
                const int64_t id = nodeFor(ring.pts[i]);
                if (w.nodes.empty() || w.nodes.back() != id) {
                    w.nodes.push_back(id);
                }
            }
            while (w.nodes.size() > 1 && w.nodes.front() == w.nodes.back()) {
                w.nodes.pop_back();
            }
            wayNodesOf[a.id].push_back(w);
        }
    }
    std::map<int32_t, std::pair<int64_t, int64_t>> passageNodes;
    for (const Passage &p : g.passages) {
        passageNodes[p.id] = {nodeFor(p.line.a), nodeFor(p.line.b)};
    }

    // 4. Ways: areas (with their parts and holes), then passages.
    auto addWay = [&](const std::vector<int64_t> &nodes, bool closed) {
        pugi::xml_node w = osm.append_child("way");
        w.append_attribute("id") = std::to_string(nextId--).c_str();
        w.append_attribute("visible") = "true";
        for (int64_t id : nodes) {
            w.append_child("nd").append_attribute("ref") = std::to_string(id).c_str();
        }
        if (closed && !nodes.empty()) {
            w.append_child("nd").append_attribute("ref") = std::to_string(nodes.front()).c_str();
        }
        return w;
    };
    for (const Area &a : g.areas) {
        const std::vector<AreaRing> &rings = ringsOf[a.id];
        const std::vector<WayNodes> &ways = wayNodesOf[a.id];
        const std::string kind = areaKindName(a.kind);
        for (size_t i = 0; i < rings.size(); ++i) {
            if (ways[i].nodes.size() < 3) {
                continue; // collapsed by node snapping; not a polygon any more
            }
            pugi::xml_node w = addWay(ways[i].nodes, true);
            if (rings[i].role == RingRole::kArea) {
                addTag(w, "osmAG:type", "area");
                addTag(w, "osmAG:areatype", kind);
                addTag(w, "indoor", kind);
                addTag(w, "name", areaName(a.id));
                addTag(w, "level", "0");
                addTag(w, "areagraph:id", std::to_string(a.id));
                addTag(w, "areagraph:area_m2", numText(roundM(a.areaM2)));
            } else {
                addTag(w, "areagraph:role", rings[i].role == RingRole::kHole ? "hole" : "part");
                addTag(w, "areagraph:area", areaName(a.id));
            }
        }
    }
    for (const Passage &p : g.passages) {
        const auto [na, nb] = passageNodes[p.id];
        pugi::xml_node w = addWay({na, nb}, false);
        addTag(w, "osmAG:type", "passage");
        addTag(w, "osmAG:from", areaName(p.areaA));
        addTag(w, "osmAG:to", areaName(p.areaB));
        addTag(w, "name", "passage_" + std::to_string(p.id));
        addTag(w, "level", "0");
        addTag(w, "areagraph:id", std::to_string(p.id));
        addTag(w, "areagraph:width_m", numText(roundM(p.widthM)));
        addTag(w, "areagraph:passage_kind", passageKindName(p.kind));
    }

    bounds.append_attribute("minlat") = fixedText(minLat, 9).c_str();
    bounds.append_attribute("minlon") = fixedText(minLon, 9).c_str();
    bounds.append_attribute("maxlat") = fixedText(maxLat, 9).c_str();
    bounds.append_attribute("maxlon") = fixedText(maxLon, 9).c_str();

    std::ostringstream os;
    doc.save(os, "  ", pugi::format_default | pugi::format_no_declaration, pugi::encoding_utf8);
    return os.str();
}

} // namespace ag
