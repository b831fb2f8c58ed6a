#include "ag/export/geojson.hpp"

#include "ag/export/graph_export.hpp"
#include "geom.hpp"

#include <string>

namespace ag {

namespace {

using exportdetail::roundM;
using exportdetail::signedArea;
using nlohmann::json;

json position(const MapMeta &meta, Point2 px) {
    const Point2 w = meta.toWorld(px);
    return json::array({roundM(w.x), roundM(w.y)});
}

/// RFC 7946 section 3.1.6: rings are closed, exterior rings counter-clockwise, holes clockwise.
json linearRing(const MapMeta &meta, const Ring &ringPx, bool counterClockwise) {
    Ring world;
    world.reserve(ringPx.size());
    for (const Point2 &p : ringPx) {
        world.push_back(meta.toWorld(p));
    }
    const bool isCcw = signedArea(world) > 0.0;
    json out = json::array();
    const size_t n = ringPx.size();
    for (size_t k = 0; k < n; ++k) {
        const size_t i = isCcw == counterClockwise ? k : n - 1 - k;
        out.push_back(position(meta, ringPx[i]));
    }
    out.push_back(out.front());
    return out;
}

json polygonCoordinates(const MapMeta &meta, const Polygon &poly) {
    json rings = json::array();
    rings.push_back(linearRing(meta, poly.outer, true));
    for (const Ring &h : poly.holes) {
        if (h.size() >= 3) {
            rings.push_back(linearRing(meta, h, false));
        }
    }
    return rings;
}

json areaGeometry(const MapMeta &meta, const Area &a) {
    json polys = json::array();
    for (const Polygon &poly : a.polygons) {
        if (poly.outer.size() >= 3) {
            polys.push_back(polygonCoordinates(meta, poly));
        }
    }
    if (polys.empty()) {
        return nullptr; // RFC 7946 3.2: an unlocated feature has a null geometry
    }
    if (polys.size() == 1) {
        return {{"type", "Polygon"}, {"coordinates", polys[0]}};
    }
    return {{"type", "MultiPolygon"}, {"coordinates", polys}};
}

} // namespace

nlohmann::json areaGraphGeoJson(const AreaGraph &g) {
    const MapMeta &meta = g.meta;
    json features = json::array();
    for (const Area &a : g.areas) {
        json props = {{"feature", "area"},
                      {"id", a.id},
                      {"kind", areaKindName(a.kind)},
                      {"area_m2", roundM(a.areaM2)},
                      {"cells", a.cells},
                      {"neighbours", a.neighbours},
                      {"passages", a.passages},
                      {"centroid", position(meta, areaCentroidPx(a))}};
        features.push_back({{"type", "Feature"},
                            {"id", "area/" + std::to_string(a.id)},
                            {"geometry", areaGeometry(meta, a)},
                            {"properties", props}});
    }
    for (const Passage &p : g.passages) {
        json props = {{"feature", "passage"},
                      {"id", p.id},
                      {"kind", "passage"},
                      {"passage_kind", passageKindName(p.kind)},
                      {"areas", json::array({p.areaA, p.areaB})},
                      {"neighbours", json::array({p.areaA, p.areaB})},
                      {"width_m", roundM(p.widthM)},
                      {"center", position(meta, p.center)}};
        json geom = {{"type", "LineString"},
                     {"coordinates", json::array({position(meta, p.line.a), position(meta, p.line.b)})}};
        features.push_back({{"type", "Feature"},
                            {"id", "passage/" + std::to_string(p.id)},
                            {"geometry", geom},
                            {"properties", props}});
    }
    return {{"type", "FeatureCollection"}, {"name", meta.name}, {"crs", geoJsonCrs()}, {"features", features}};
}

nlohmann::json geoJsonCrs() {
    // The 2008 GeoJSON "crs" member (a named CRS, here as WKT2), which GDAL, and so QGIS, honour: the map frame is
    // a local Cartesian frame in metres, not WGS 84 longitude and latitude.
    return {{"type", "name"}, {"properties", {{"name", kGeoJsonCrsWkt}}}};
}

std::string geoJsonText(const AreaGraph &g) {
    return areaGraphGeoJson(g).dump(2) + "\n";
}

} // namespace ag
