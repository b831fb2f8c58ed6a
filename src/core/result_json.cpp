#include "ag/result_json.hpp"

#include "ag/errors.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace ag {

namespace {

using nlohmann::json;

// Rounding makes the document independent of the last bits of floating-point noise and keeps it small:
// 1e-4 px is far below anything a map can resolve, 1e-6 m is a micrometre.
constexpr double kPxScale = 1e4;
constexpr double kMScale = 1e6;

double roundTo(double v, double scale) {
    if (!std::isfinite(v)) {
        return v; // dumped as null by nlohmann::json
    }
    const double r = std::round(v * scale) / scale;
    return r == 0.0 ? 0.0 : r; // no "-0.0"
}

double px(double v) {
    return roundTo(v, kPxScale);
}
double m(double v) {
    return roundTo(v, kMScale);
}

json pointPx(Point2 p) {
    return json::array({px(p.x), px(p.y)});
}
json pointWorld(const MapMeta &meta, Point2 p) {
    const Point2 w = meta.toWorld(p);
    return json::array({m(w.x), m(w.y)});
}

json ringPx(const Ring &r) {
    json out = json::array();
    for (const Point2 &p : r) {
        out.push_back(pointPx(p));
    }
    return out;
}
json ringWorld(const MapMeta &meta, const Ring &r) {
    json out = json::array();
    for (const Point2 &p : r) {
        out.push_back(pointWorld(meta, p));
    }
    return out;
}

json polygonsPx(const std::vector<Polygon> &polys) {
    json out = json::array();
    for (const Polygon &poly : polys) {
        json holes = json::array();
        for (const Ring &h : poly.holes) {
            holes.push_back(ringPx(h));
        }
        out.push_back({{"outer", ringPx(poly.outer)}, {"holes", holes}});
    }
    return out;
}
json polygonsWorld(const MapMeta &meta, const std::vector<Polygon> &polys) {
    // World y points up, so a ring's orientation flips; the rings are kept in the same order so that
    // polygons_px[i] and polygons_world[i] describe the same outline point by point.
    json out = json::array();
    for (const Polygon &poly : polys) {
        json holes = json::array();
        for (const Ring &h : poly.holes) {
            holes.push_back(ringWorld(meta, h));
        }
        out.push_back({{"outer", ringWorld(meta, poly.outer)}, {"holes", holes}});
    }
    return out;
}

json mapJson(const MapMeta &meta) {
    return {{"name", meta.name},
            {"source", meta.sourcePath},
            {"width", meta.width},
            {"height", meta.height},
            {"resolution", meta.resolutionM},
            {"origin", json::array({meta.originM.x, meta.originM.y, meta.originYawRad})}};
}

json areasJson(const AreaGraph &g) {
    json out = json::array();
    for (const Area &a : g.areas) {
        out.push_back({{"id", a.id},
                       {"kind", areaKindName(a.kind)},
                       {"room_id", a.roomId},
                       {"polygons_px", polygonsPx(a.polygons)},
                       {"polygons_world", polygonsWorld(g.meta, a.polygons)},
                       {"area_m2", m(a.areaM2)},
                       {"cells", a.cells},
                       {"neighbours", a.neighbours},
                       {"passages", a.passages},
                       {"label_point_px", pointPx(a.labelPoint)},
                       {"label_point_world", pointWorld(g.meta, a.labelPoint)}});
    }
    return out;
}

json passagesJson(const AreaGraph &g) {
    json out = json::array();
    for (const Passage &p : g.passages) {
        out.push_back({{"id", p.id},
                       {"line_px", json::array({pointPx(p.line.a), pointPx(p.line.b)})},
                       {"line_world", json::array({pointWorld(g.meta, p.line.a), pointWorld(g.meta, p.line.b)})},
                       {"center_px", pointPx(p.center)},
                       {"center_world", pointWorld(g.meta, p.center)},
                       {"areas", json::array({p.areaA, p.areaB})},
                       {"kind", passageKindName(p.kind)},
                       {"width_m", m(p.widthM)}});
    }
    return out;
}

json topologyJson(const TopologyGraph &t, const MapMeta &meta) {
    json vertices = json::array();
    for (size_t i = 0; i < t.vertices.size(); ++i) {
        const TopoVertex &v = t.vertices[i];
        vertices.push_back({{"id", static_cast<int64_t>(i)},
                            {"p_px", pointPx(v.p)},
                            {"p_world", pointWorld(meta, v.p)},
                            {"clearance_px", px(v.clearancePx)},
                            {"clearance_m", m(meta.toMetres(v.clearancePx))}});
    }
    json edges = json::array();
    for (size_t i = 0; i < t.edges.size(); ++i) {
        const TopoEdge &e = t.edges[i];
        edges.push_back({{"id", static_cast<int64_t>(i)},
                         {"a", e.a},
                         {"b", e.b},
                         {"polyline_px", ringPx(e.polyline)},
                         {"polyline_world", ringWorld(meta, e.polyline)},
                         {"length_px", px(e.lengthPx)},
                         {"length_m", m(meta.toMetres(e.lengthPx))},
                         {"dead_end", e.deadEnd}});
    }
    return {{"vertices", vertices}, {"edges", edges}};
}

json paramsJson(const PipelineResult &r) {
    Params copy = r.params;
    json out = json::object();
    for (const ParamInfo &info : paramTable(copy)) {
        switch (info.type) {
        case ParamInfo::Type::kDouble:
            out[info.key] = *info.d;
            break;
        case ParamInfo::Type::kInt:
            out[info.key] = *info.i;
            break;
        case ParamInfo::Type::kBool:
            out[info.key] = *info.b;
            break;
        }
    }
    json necks = json::array();
    for (double c : r.rooms.neckClearancesPx) {
        necks.push_back(px(c));
    }
    const MapMeta &meta = r.grid.meta;
    out["alpha"] = {{"radius_px", px(r.rooms.radiusPx)}, {"radius_m", m(meta.toMetres(r.rooms.radiusPx))},
                    {"alpha_px2", px(r.rooms.alphaPx2)}, {"source", r.rooms.alphaSource},
                    {"reason", r.rooms.alphaReason},     {"per_neck", r.rooms.perNeck},
                    {"neck_clearances_px", necks}};
    return out;
}

json countsJson(const PipelineResult &r) {
    const VoronoiStats &s = r.voronoi.stats;
    std::map<AreaKind, int64_t> kinds;
    for (const Area &a : r.areaGraph.areas) {
        ++kinds[a.kind];
    }
    const auto contacts =
        static_cast<int64_t>(std::count_if(r.areaGraph.passages.begin(), r.areaGraph.passages.end(),
                                           [](const Passage &p) { return p.kind == PassageKind::kContact; }));
    return {{"voronoi_sites", s.sites},
            {"voronoi_raw_vertices", s.rawVertices},
            {"voronoi_raw_edges", s.rawEdges},
            {"voronoi_kept_vertices", s.keptVertices},
            {"voronoi_kept_edges", s.keptEdges},
            {"dead_ends_removed", s.deadEndsRemoved},
            {"vertices_merged", s.verticesMerged},
            {"topology_vertices", static_cast<int64_t>(r.voronoi.graph.vertices.size())},
            {"topology_edges", static_cast<int64_t>(r.voronoi.graph.edges.size())},
            {"specks_removed", r.clean.specksRemoved},
            {"cells_cleared", r.clean.cellsCleared},
            {"free_cells", r.clean.freeCells},
            {"obstacle_cells", r.clean.obstacleCells},
            {"rooms", static_cast<int64_t>(r.rooms.rooms.size())},
            {"areas", static_cast<int64_t>(r.areaGraph.areas.size())},
            {"room_areas", kinds[AreaKind::kRoom]},
            {"corridor_areas", kinds[AreaKind::kCorridor]},
            {"pocket_areas", kinds[AreaKind::kPocket]},
            {"sliver_areas", kinds[AreaKind::kSliver]},
            {"unknown_areas", kinds[AreaKind::kUnknown]},
            {"passages", static_cast<int64_t>(r.areaGraph.passages.size())},
            {"door_passages", static_cast<int64_t>(r.areaGraph.passages.size()) - contacts},
            {"contact_passages", contacts}};
}

json timingsJson(const std::vector<StageTiming> &timings) {
    json out = json::object();
    double total = 0.0;
    for (const StageTiming &t : timings) {
        const double prev = out.contains(t.stage) ? out[t.stage].get<double>() : 0.0;
        out[t.stage] = prev + t.ms;
        total += t.ms;
    }
    for (auto &[k, v] : out.items()) {
        v = roundTo(v.get<double>(), 1e3);
    }
    out["total"] = roundTo(total, 1e3);
    return out;
}

} // namespace

nlohmann::json scoreJson(const SegmentationScore &s) {
    return {{"recall_per_room", s.recallPerRoom},
            {"precision_per_room", s.precisionPerRoom},
            {"recall_pixel", s.recallPixel},
            {"precision_pixel", s.precisionPixel},
            {"gt_rooms", s.gtRooms},
            {"segments", s.segments},
            {"room_f1", s.roomF1},
            {"matched_rooms", s.matchedRooms}};
}

nlohmann::json roomErrorsJson(const SegmentationErrors &e) {
    auto round4 = [](double v) { return std::round(v * 1e4) / 1e4; };
    json rooms = json::array();
    for (const RoomErrorRow &r : e.rooms) {
        json split = json::array();
        for (uint16_t s : r.splitInto) {
            split.push_back(static_cast<int>(s) - 1);
        }
        rooms.push_back({{"room", r.room},
                         {"cells", r.pixels},
                         {"best_area", static_cast<int>(r.best) - 1},
                         {"recall", round4(r.recall)},
                         {"precision", round4(r.precision)},
                         {"iou", round4(r.iou)},
                         {"merged_with", r.mergedWith},
                         {"split_into", split},
                         {"label_point_px", {r.labelPoint.x, r.labelPoint.y}}});
    }
    return {{"merged_rooms", e.mergedRooms},
            {"split_rooms", e.splitRooms},
            {"outside_cells", e.outsidePixels},
            {"rooms", rooms}};
}

std::string scoreText(const SegmentationScore &s) {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "recall_per_room %.4f\nprecision_per_room %.4f\nrecall_pixel %.4f\nprecision_pixel %.4f\n"
                  "gt_rooms %d\nsegments %d\nroom_f1 %.4f\nmatched_rooms %d\n",
                  s.recallPerRoom, s.precisionPerRoom, s.recallPixel, s.precisionPixel, s.gtRooms, s.segments, s.roomF1,
                  s.matchedRooms);
    return buf;
}

nlohmann::json areaGraphJson(const PipelineResult &r, const SegmentationScore *score) {
    const MapMeta &meta = r.grid.meta;
    json doc = {{"format", "areagraph"},
                {"version", 1},
                {"minor_version", kAreaGraphJsonMinorVersion},
                {"map", mapJson(meta)},
                {"areas", areasJson(r.areaGraph)},
                {"passages", passagesJson(r.areaGraph)},
                {"topology", topologyJson(r.voronoi.graph, meta)},
                {"params", paramsJson(r)},
                {"counts", countsJson(r)},
                {"timings", timingsJson(r.timings)}};
    if (score != nullptr) {
        doc["scores"] = scoreJson(*score);
    }
    return doc;
}

std::vector<uint16_t> labelsImage(const AreaGraph &g) {
    const size_t n = static_cast<size_t>(std::max(g.meta.width, 0)) * static_cast<size_t>(std::max(g.meta.height, 0));
    std::vector<uint16_t> out(n, 0);
    if (g.labels.empty()) {
        return out; // an empty Area Graph labels nothing
    }
    if (g.labels.size() != n) {
        throw InternalError("labels: label grid has " + std::to_string(g.labels.size()) + " cells, map has " +
                            std::to_string(n));
    }
    constexpr int32_t kMaxId = std::numeric_limits<uint16_t>::max() - 1;
    for (size_t i = 0; i < n; ++i) {
        const int32_t id = g.labels[i];
        if (id < 0) {
            continue;
        }
        if (id > kMaxId) {
            throw InternalError("labels: area id " + std::to_string(id) + " does not fit a 16-bit label image");
        }
        out[i] = static_cast<uint16_t>(id + 1);
    }
    return out;
}

namespace {

bool isScalar(const json &j) {
    return !j.is_array() && !j.is_object();
}

/// Arrays of scalars, or of arrays of scalars (points, rings), are written on one line.
bool isFlat(const json &j) {
    if (!j.is_array()) {
        return false;
    }
    for (const json &e : j) {
        if (e.is_object() || (e.is_array() && !std::all_of(e.begin(), e.end(), isScalar))) {
            return false;
        }
    }
    return true;
}

void write(const json &j, int depth, std::string &out) {
    constexpr auto kReplace = json::error_handler_t::replace;
    if (isScalar(j)) {
        out += j.dump(-1, ' ', false, kReplace);
        return;
    }
    if (j.empty()) {
        out += j.is_array() ? "[]" : "{}";
        return;
    }
    if (isFlat(j)) {
        out += j.dump(-1, ' ', false, kReplace);
        return;
    }
    const std::string pad(static_cast<size_t>(depth + 1), ' ');
    out += j.is_array() ? "[\n" : "{\n";
    bool first = true;
    for (auto it = j.begin(); it != j.end(); ++it) {
        out += first ? "" : ",\n";
        first = false;
        out += pad;
        if (j.is_object()) {
            out += json(it.key()).dump(-1, ' ', false, kReplace);
            out += ": ";
        }
        write(*it, depth + 1, out);
    }
    // Appended piece by piece: `"\n" + std::string(...)` trips GCC 12's false -Wrestrict positive.
    out += '\n';
    out.append(static_cast<size_t>(depth), ' ');
    out += j.is_array() ? ']' : '}';
}

} // namespace

std::string dumpJson(const nlohmann::json &doc) {
    // Objects one key per line; points and rings on one line, so the file stays small and readable.
    std::string out;
    write(doc, 0, out);
    return out + "\n";
}

} // namespace ag
