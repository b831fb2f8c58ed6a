// Unit tests of the exports (issue 7) on a hand-built Area Graph: every file is parsed back (nlohmann for
// GeoJSON, pugixml for osmAG and GraphML, a line parser for dot) and checked against the input and
// against the areagraph.json document of the same result.
#include "ag/errors.hpp"
#include "ag/export/export.hpp"
#include "ag/export/geojson.hpp"
#include "ag/export/graph_export.hpp"
#include "ag/export/osmag.hpp"
#include "ag/export/rosmap.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "ag/result_json.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <map>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <unistd.h>

namespace ag {
namespace {

using nlohmann::json;

Ring box(double x0, double y0, double x1, double y1) {
    return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
}

/// Three areas on a 60 x 20 map (0.05 m/px, origin (-1, -0.5)):
///   area 0 room     [1,19]^2 with a hole (an obstacle) [5,8]^2
///   area 1 corridor [21,39] x [1,19]
///   area 2 room     two outlines [41,59] x [1,9] and [41,59] x [11,19]
///   passage 0 between 0 and 1 at x = 20, passage 1 between 1 and 2 at x = 40.
PipelineResult buildResult() {
    PipelineResult r;
    MapMeta meta;
    meta.name = "three";
    meta.width = 60;
    meta.height = 20;
    meta.resolutionM = 0.05;
    meta.originM = {-1.0, -0.5};
    meta.originYawRad = 0.0;
    r.grid.meta = meta;
    AreaGraph &g = r.areaGraph;
    g.meta = meta;

    Area a0;
    a0.id = 0;
    a0.kind = AreaKind::kRoom;
    a0.polygons = {Polygon{box(1, 1, 19, 19), {box(5, 5, 8, 8)}}};
    a0.neighbours = {1};
    a0.passages = {0};
    a0.labelPoint = {12, 12};
    Area a1;
    a1.id = 1;
    a1.kind = AreaKind::kCorridor;
    a1.polygons = {Polygon{box(21, 1, 39, 19), {}}};
    a1.neighbours = {0, 2};
    a1.passages = {0, 1};
    a1.labelPoint = {30, 10};
    Area a2;
    a2.id = 2;
    a2.kind = AreaKind::kRoom;
    a2.polygons = {Polygon{box(41, 1, 59, 9), {}}, Polygon{box(41, 11, 59, 19), {}}};
    a2.neighbours = {1};
    a2.passages = {1};
    a2.labelPoint = {50, 5};

    g.labels.assign(static_cast<size_t>(meta.width) * static_cast<size_t>(meta.height), -1);
    auto fill = [&](Area &a, int x0, int y0, int x1, int y1) {
        for (int y = y0; y < y1; ++y) {
            for (int x = x0; x < x1; ++x) {
                if (a.id == 0 && x >= 5 && x < 8 && y >= 5 && y < 8) {
                    continue;
                }
                g.labels[static_cast<size_t>(y) * 60 + static_cast<size_t>(x)] = a.id;
                ++a.cells;
            }
        }
    };
    fill(a0, 1, 1, 19, 19);
    fill(a1, 21, 1, 39, 19);
    fill(a2, 41, 1, 59, 9);
    fill(a2, 41, 11, 59, 19);
    for (Area *a : {&a0, &a1, &a2}) {
        a->areaM2 = static_cast<double>(a->cells) * meta.resolutionM * meta.resolutionM;
    }
    g.areas = {a0, a1, a2};

    Passage p0;
    p0.id = 0;
    p0.line = {{20, 8}, {20, 12}};
    p0.areaA = 0;
    p0.areaB = 1;
    p0.center = {20, 10};
    p0.widthM = 0.2;
    Passage p1;
    p1.id = 1;
    p1.line = {{40, 4}, {40, 6}};
    p1.areaA = 1;
    p1.areaB = 2;
    p1.center = {40, 5};
    p1.widthM = 0.1;
    g.passages = {p0, p1};
    return r;
}

double ringSignedArea(const json &ring) {
    double s = 0.0;
    for (size_t i = 0; i + 1 < ring.size(); ++i) {
        s += ring[i][0].get<double>() * ring[i + 1][1].get<double>() -
             ring[i + 1][0].get<double>() * ring[i][1].get<double>();
    }
    return 0.5 * s;
}

/// The points of a ring as a sorted list (orientation and start point do not matter), closing point dropped.
std::vector<std::pair<double, double>> pointSet(const json &ring, bool closed) {
    std::vector<std::pair<double, double>> out;
    for (size_t i = 0; i < ring.size() - (closed ? 1 : 0); ++i) {
        out.emplace_back(ring[i][0].get<double>(), ring[i][1].get<double>());
    }
    std::sort(out.begin(), out.end());
    return out;
}

/// pugixml is lenient; a second declaration or text before the root would still break stricter readers.
void expectOneDeclaration(const std::string &text) {
    EXPECT_EQ(text.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n", 0), 0u);
    EXPECT_EQ(text.find("<?xml", 1), std::string::npos) << "more than one XML declaration";
}

// ---------------------------------------------------------------- GeoJSON

TEST(ExportGeoJson, RoundTripMatchesAreaGraphJson) {
    const PipelineResult r = buildResult();
    const json doc = areaGraphJson(r, nullptr);
    const json gj = json::parse(geoJsonText(r.areaGraph));

    ASSERT_EQ(gj["type"], "FeatureCollection");
    const json &features = gj["features"];
    ASSERT_EQ(features.size(), doc["areas"].size() + doc["passages"].size());

    size_t areas = 0;
    size_t passages = 0;
    for (const json &f : features) {
        ASSERT_EQ(f["type"], "Feature");
        const json &props = f["properties"];
        const int id = props["id"].get<int>();
        if (props["feature"] == "area") {
            ++areas;
            const json &ja = doc["areas"][static_cast<size_t>(id)];
            ASSERT_EQ(ja["id"].get<int>(), id);
            EXPECT_EQ(f["id"], "area/" + std::to_string(id));
            EXPECT_EQ(props["kind"], ja["kind"]);
            EXPECT_NEAR(props["area_m2"].get<double>(), ja["area_m2"].get<double>(), 1e-9);
            EXPECT_EQ(props["neighbours"], ja["neighbours"]);
            const json &polys = ja["polygons_world"];
            std::vector<json> rings; // Polygon coordinates of each outline
            if (polys.size() == 1) {
                ASSERT_EQ(f["geometry"]["type"], "Polygon");
                rings.push_back(f["geometry"]["coordinates"]);
            } else {
                ASSERT_EQ(f["geometry"]["type"], "MultiPolygon");
                for (const json &p : f["geometry"]["coordinates"]) {
                    rings.push_back(p);
                }
            }
            ASSERT_EQ(rings.size(), polys.size());
            for (size_t i = 0; i < polys.size(); ++i) {
                const json &outer = rings[i][0];
                EXPECT_EQ(outer.front(), outer.back()) << "ring not closed";
                EXPECT_GT(ringSignedArea(outer), 0.0) << "outer ring must be counter-clockwise";
                EXPECT_EQ(pointSet(outer, true), pointSet(polys[i]["outer"], false));
                ASSERT_EQ(rings[i].size(), 1 + polys[i]["holes"].size());
                for (size_t h = 0; h < polys[i]["holes"].size(); ++h) {
                    const json &hole = rings[i][1 + h];
                    EXPECT_EQ(hole.front(), hole.back());
                    EXPECT_LT(ringSignedArea(hole), 0.0) << "holes must be clockwise";
                    EXPECT_EQ(pointSet(hole, true), pointSet(polys[i]["holes"][h], false));
                }
            }
        } else {
            ASSERT_EQ(props["feature"], "passage");
            ++passages;
            const json &jp = doc["passages"][static_cast<size_t>(id)];
            EXPECT_EQ(f["id"], "passage/" + std::to_string(id));
            EXPECT_EQ(f["geometry"]["type"], "LineString");
            EXPECT_EQ(f["geometry"]["coordinates"], jp["line_world"]);
            EXPECT_EQ(props["areas"], jp["areas"]);
            EXPECT_EQ(props["neighbours"], jp["areas"]);
            EXPECT_EQ(props["center"], jp["center_world"]);
        }
    }
    EXPECT_EQ(areas, 3u);
    EXPECT_EQ(passages, 2u);
}

TEST(ExportGeoJson, WorldCoordinatesFollowMapOrigin) {
    const PipelineResult r = buildResult();
    const json gj = areaGraphGeoJson(r.areaGraph);
    // Passage 0 runs from pixel (20, 8) to (20, 12): x = -1 + 20 * 0.05 = 0, y = -0.5 + (20 - 8) * 0.05 = 0.1.
    const json &line = gj["features"][3]["geometry"]["coordinates"];
    EXPECT_NEAR(line[0][0].get<double>(), 0.0, 1e-9);
    EXPECT_NEAR(line[0][1].get<double>(), 0.1, 1e-9);
    EXPECT_NEAR(line[1][1].get<double>(), -0.1, 1e-9);
}

TEST(ExportGeoJson, EmptyGraphIsAnEmptyCollection) {
    AreaGraph g;
    const json gj = json::parse(geoJsonText(g));
    EXPECT_EQ(gj["type"], "FeatureCollection");
    EXPECT_TRUE(gj["features"].empty());
}

// ---------------------------------------------------------------- osmAG

TEST(ExportOsmAg, LatLonConversionIsInvertibleAndScaledLikeWgs84) {
    const OsmAgOptions o{31.17947, 121.59086};
    for (const Point2 w : {Point2{0, 0}, Point2{123.4, -56.7}, Point2{-1000, 2000}}) {
        const Point2 back = latLonToWorld(worldToLatLon(w, o), o);
        EXPECT_NEAR(back.x, w.x, 1e-9);
        EXPECT_NEAR(back.y, w.y, 1e-9);
    }
    // At the equator one degree of longitude is 2 pi a / 360 = 111319.49 m; of latitude 110574.3 m.
    const OsmAgOptions eq{0.0, 0.0};
    EXPECT_NEAR(worldToLatLon({111319.49, 0}, eq).lonDeg, 1.0, 1e-6);
    EXPECT_NEAR(worldToLatLon({0, 110574.3}, eq).latDeg, 1.0, 2e-3);
    const LatLon root = worldToLatLon({0, 0}, o);
    EXPECT_DOUBLE_EQ(root.latDeg, 31.17947);
    EXPECT_DOUBLE_EQ(root.lonDeg, 121.59086);
}

TEST(ExportOsmAg, BadReferenceIsAUsageError) {
    EXPECT_THROW(validateOsmAgOptions({91.0, 0.0}), UsageError);
    EXPECT_THROW(validateOsmAgOptions({0.0, 181.0}), UsageError);
    EXPECT_THROW(validateOsmAgOptions({std::nan(""), 0.0}), UsageError);
    EXPECT_NO_THROW(validateOsmAgOptions({-33.9, 151.2}));
}

TEST(ExportOsmAg, ParseOrigin) {
    const OsmAgOptions o = parseOsmOrigin("31.17947, 121.59086");
    EXPECT_DOUBLE_EQ(o.refLatDeg, 31.17947);
    EXPECT_DOUBLE_EQ(o.refLonDeg, 121.59086);
    EXPECT_DOUBLE_EQ(parseOsmOrigin("-33.9,151.2").refLonDeg, 151.2);
    for (const char *bad : {"", "31.1", "31.1,", "a,b", "1,2,3", "95,0", "0,200", "1x,2", "nan,0"}) {
        EXPECT_THROW(parseOsmOrigin(bad), UsageError) << bad;
    }
}

struct OsmFile {
    std::map<int64_t, LatLon> nodes;
    std::map<int64_t, pugi::xml_node> ways;
    std::map<int64_t, std::map<std::string, std::string>> tags;
    std::map<int64_t, std::vector<int64_t>> wayNodes;
};

OsmFile readOsm(const pugi::xml_document &doc) {
    OsmFile f;
    std::set<int64_t> ids;
    for (pugi::xml_node n : doc.child("osm").children("node")) {
        const int64_t id = n.attribute("id").as_llong();
        EXPECT_LT(id, 0) << "new objects need negative ids";
        EXPECT_TRUE(ids.insert(id).second) << "duplicate id " << id;
        EXPECT_STREQ(n.attribute("visible").value(), "true");
        f.nodes[id] = {n.attribute("lat").as_double(), n.attribute("lon").as_double()};
        for (pugi::xml_node t : n.children("tag")) {
            f.tags[id][t.attribute("k").value()] = t.attribute("v").value();
        }
    }
    for (pugi::xml_node w : doc.child("osm").children("way")) {
        const int64_t id = w.attribute("id").as_llong();
        EXPECT_LT(id, 0);
        EXPECT_TRUE(ids.insert(id).second) << "duplicate id " << id;
        EXPECT_STREQ(w.attribute("visible").value(), "true");
        f.ways[id] = w;
        for (pugi::xml_node nd : w.children("nd")) {
            const int64_t ref = nd.attribute("ref").as_llong();
            EXPECT_TRUE(f.nodes.count(ref)) << "way " << id << " refers to missing node " << ref;
            f.wayNodes[id].push_back(ref);
        }
        for (pugi::xml_node t : w.children("tag")) {
            f.tags[id][t.attribute("k").value()] = t.attribute("v").value();
        }
    }
    return f;
}

TEST(ExportOsmAg, RoundTripAreasPassagesAndSharedNodes) {
    const PipelineResult r = buildResult();
    const json doc = areaGraphJson(r, nullptr);
    const OsmAgOptions o{47.5, 8.5};
    const std::string text = osmAgXml(r.areaGraph, o);
    expectOneDeclaration(text);
    pugi::xml_document xml;
    ASSERT_TRUE(xml.load_string(text.c_str()));
    const pugi::xml_node osm = xml.child("osm");
    EXPECT_STREQ(osm.attribute("version").value(), "0.6");
    EXPECT_STREQ(osm.attribute("generator").value(), "areagraph");
    const OsmFile f = readOsm(xml);

    // The root node sits at the reference.
    int roots = 0;
    for (const auto &[id, ll] : f.nodes) {
        if (f.tags.count(id) && f.tags.at(id).count("name") && f.tags.at(id).at("name") == "root") {
            ++roots;
            EXPECT_NEAR(ll.latDeg, 47.5, 1e-9);
            EXPECT_NEAR(ll.lonDeg, 8.5, 1e-9);
        }
    }
    EXPECT_EQ(roots, 1);

    // Area ways: one per area, closed, tagged; the nodes of all of an area's ways, for the passage check.
    std::map<std::string, std::set<int64_t>> nodesOfArea;
    std::map<std::string, int64_t> areaWay;
    for (const auto &[id, tags] : f.tags) {
        if (!f.ways.count(id)) {
            continue;
        }
        const std::vector<int64_t> &nodes = f.wayNodes.at(id);
        std::string owner;
        if (tags.count("osmAG:type") && tags.at("osmAG:type") == "area") {
            owner = tags.at("name");
            EXPECT_FALSE(areaWay.count(owner)) << "two area ways named " << owner;
            areaWay[owner] = id;
        } else if (tags.count("areagraph:area")) {
            owner = tags.at("areagraph:area");
        } else {
            continue;
        }
        ASSERT_GE(nodes.size(), 4u);
        EXPECT_EQ(nodes.front(), nodes.back()) << "area ways are closed";
        nodesOfArea[owner].insert(nodes.begin(), nodes.end());
    }
    ASSERT_EQ(areaWay.size(), doc["areas"].size());
    for (const json &ja : doc["areas"]) {
        const std::string name = "area_" + std::to_string(ja["id"].get<int>());
        ASSERT_TRUE(areaWay.count(name)) << name;
        const auto &tags = f.tags.at(areaWay[name]);
        EXPECT_EQ(tags.at("osmAG:areatype"), ja["kind"].get<std::string>());
        EXPECT_EQ(tags.at("areagraph:id"), std::to_string(ja["id"].get<int>()));
        // Every outline vertex of areagraph.json is a node of this area, at the same place.
        std::vector<Point2> nodePts;
        for (int64_t n : nodesOfArea[name]) {
            nodePts.push_back(latLonToWorld(f.nodes.at(n), o));
        }
        for (const json &poly : ja["polygons_world"]) {
            std::vector<json> rings = {poly["outer"]};
            for (const json &h : poly["holes"]) {
                rings.push_back(h);
            }
            for (const json &ring : rings) {
                for (const json &pt : ring) {
                    const Point2 w{pt[0].get<double>(), pt[1].get<double>()};
                    double best = 1e9;
                    for (const Point2 &q : nodePts) {
                        best = std::min(best, dist(q, w));
                    }
                    EXPECT_LT(best, 1e-3) << name << " vertex " << w.x << "," << w.y;
                }
            }
        }
    }

    // Passage ways: over two nodes shared by both areas' ways, at the passage line's end points.
    int passages = 0;
    for (const auto &[id, tags] : f.tags) {
        if (!f.ways.count(id) || !tags.count("osmAG:type") || tags.at("osmAG:type") != "passage") {
            continue;
        }
        ++passages;
        const int pid = std::stoi(tags.at("areagraph:id"));
        const json &jp = doc["passages"][static_cast<size_t>(pid)];
        EXPECT_EQ(tags.at("osmAG:from"), "area_" + std::to_string(jp["areas"][0].get<int>()));
        EXPECT_EQ(tags.at("osmAG:to"), "area_" + std::to_string(jp["areas"][1].get<int>()));
        const std::vector<int64_t> &nodes = f.wayNodes.at(id);
        ASSERT_EQ(nodes.size(), 2u);
        for (size_t k = 0; k < 2; ++k) {
            EXPECT_TRUE(nodesOfArea[tags.at("osmAG:from")].count(nodes[k])) << "passage node not in from-area";
            EXPECT_TRUE(nodesOfArea[tags.at("osmAG:to")].count(nodes[k])) << "passage node not in to-area";
            const Point2 w = latLonToWorld(f.nodes.at(nodes[k]), o);
            EXPECT_NEAR(w.x, jp["line_world"][k][0].get<double>(), 1e-3);
            EXPECT_NEAR(w.y, jp["line_world"][k][1].get<double>(), 1e-3);
        }
    }
    EXPECT_EQ(passages, 2);
}

TEST(ExportOsmAg, HolesAndPartsAreSeparateWaysOfTheirArea) {
    const PipelineResult r = buildResult();
    pugi::xml_document xml;
    ASSERT_TRUE(xml.load_string(osmAgXml(r.areaGraph, {}).c_str()));
    const OsmFile f = readOsm(xml);
    int holes = 0;
    int parts = 0;
    for (const auto &[id, tags] : f.tags) {
        if (tags.count("areagraph:role")) {
            EXPECT_FALSE(tags.count("osmAG:type")) << "extra rings must not look like areas to osmAG tools";
            if (tags.at("areagraph:role") == "hole") {
                ++holes;
                EXPECT_EQ(tags.at("areagraph:area"), "area_0");
            } else {
                ++parts;
                EXPECT_EQ(tags.at("areagraph:area"), "area_2");
            }
        }
    }
    EXPECT_EQ(holes, 1);
    EXPECT_EQ(parts, 1);
}

/// Proper crossings between the edges of all closed ways that belong to one area (area way, holes, parts).
int crossingsOfArea(const OsmFile &f, const std::string &name) {
    std::vector<std::pair<Point2, Point2>> edges;
    for (const auto &[id, tags] : f.tags) {
        const bool mine = (tags.count("name") && tags.at("name") == name && tags.count("osmAG:type") &&
                           tags.at("osmAG:type") == "area") ||
                          (tags.count("areagraph:area") && tags.at("areagraph:area") == name);
        if (!mine || !f.wayNodes.count(id)) {
            continue;
        }
        const std::vector<int64_t> &n = f.wayNodes.at(id);
        for (size_t i = 0; i + 1 < n.size(); ++i) {
            const LatLon a = f.nodes.at(n[i]);
            const LatLon b = f.nodes.at(n[i + 1]);
            edges.emplace_back(Point2{a.lonDeg, a.latDeg}, Point2{b.lonDeg, b.latDeg});
        }
    }
    auto orient = [](Point2 p, Point2 q, Point2 r) {
        const double v = (q.x - p.x) * (r.y - p.y) - (q.y - p.y) * (r.x - p.x);
        return (v > 0.0) - (v < 0.0);
    };
    int crossings = 0;
    for (size_t i = 0; i < edges.size(); ++i) {
        for (size_t j = i + 1; j < edges.size(); ++j) {
            const auto [a, b] = edges[i];
            const auto [c, d] = edges[j];
            crossings += orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0 ? 1 : 0;
        }
    }
    return crossings;
}

TEST(ExportOsmAg, SharedPassageNodeDoesNotMakeOutlinesCross) {
    // The end point (5, 0.5) is nearest to the top edge (0,0)-(20,0), but the new edge from it to (20,0) would
    // cut through the hole [8,9] x [0.3,5]; the next edge that gives a clean outline is used instead.
    AreaGraph g;
    g.meta.width = 40;
    g.meta.height = 20;
    g.meta.resolutionM = 1.0;
    Area a;
    a.id = 0;
    a.polygons = {Polygon{box(0, 0, 20, 20), {box(8, 0.3, 9, 5)}}};
    a.passages = {0};
    a.neighbours = {1};
    Area b;
    b.id = 1;
    b.polygons = {Polygon{box(21, 0, 39, 20), {}}};
    b.passages = {0};
    b.neighbours = {0};
    g.areas = {a, b};
    Passage p;
    p.id = 0;
    p.areaA = 0;
    p.areaB = 1;
    p.line = {{5, 0.5}, {20.5, 10}};
    p.center = {12, 5};
    g.passages = {p};
    const OsmAgOptions o{10.0, 20.0};
    pugi::xml_document xml;
    ASSERT_TRUE(xml.load_string(osmAgXml(g, o).c_str()));
    const OsmFile f = readOsm(xml);
    EXPECT_EQ(crossingsOfArea(f, "area_0"), 0);
    EXPECT_EQ(crossingsOfArea(f, "area_1"), 0);
}

TEST(ExportOsmAg, TouchingAreasShareNodes) {
    // Two boxes sharing the edge x = 10: its two corners must be single nodes used by both ways.
    AreaGraph g;
    g.meta.width = 20;
    g.meta.height = 10;
    Area a;
    a.id = 0;
    a.polygons = {Polygon{box(0, 0, 10, 10), {}}};
    Area b = a;
    b.id = 1;
    b.polygons = {Polygon{box(10, 0, 20, 10), {}}};
    g.areas = {a, b};
    pugi::xml_document xml;
    ASSERT_TRUE(xml.load_string(osmAgXml(g, {}).c_str()));
    const OsmFile f = readOsm(xml);
    EXPECT_EQ(f.nodes.size(), 1u + 6u); // root + 6 distinct corners
}

// ---------------------------------------------------------------- GraphML

struct GraphMlFile {
    std::map<std::string, std::string> keyName; // key id -> attr.name
    std::map<std::string, std::string> graph;   // graph-level data
    std::map<std::string, std::map<std::string, std::string>> nodes;
    std::vector<std::pair<std::pair<std::string, std::string>, std::map<std::string, std::string>>> edges;
};

GraphMlFile readGraphMl(const std::string &text) {
    expectOneDeclaration(text);
    GraphMlFile out;
    pugi::xml_document doc;
    const pugi::xml_parse_result ok = doc.load_string(text.c_str());
    EXPECT_TRUE(ok) << ok.description();
    const pugi::xml_node root = doc.child("graphml");
    EXPECT_STREQ(root.attribute("xmlns").value(), "http://graphml.graphdrawing.org/xmlns");
    std::map<std::string, std::string> keyFor;
    for (pugi::xml_node k : root.children("key")) {
        out.keyName[k.attribute("id").value()] = k.attribute("attr.name").value();
        keyFor[k.attribute("id").value()] = k.attribute("for").value();
        const std::string type = k.attribute("attr.type").value();
        EXPECT_TRUE(type == "long" || type == "double" || type == "string") << type;
    }
    const pugi::xml_node graph = root.child("graph");
    EXPECT_STREQ(graph.attribute("edgedefault").value(), "undirected");
    auto data = [&](pugi::xml_node n, const char *domain) {
        std::map<std::string, std::string> d;
        for (pugi::xml_node x : n.children("data")) {
            const std::string key = x.attribute("key").value();
            EXPECT_TRUE(out.keyName.count(key)) << "undeclared key " << key;
            EXPECT_EQ(keyFor[key], domain);
            d[out.keyName[key]] = x.text().get();
        }
        return d;
    };
    out.graph = data(graph, "graph");
    for (pugi::xml_node n : graph.children("node")) {
        out.nodes[n.attribute("id").value()] = data(n, "node");
    }
    for (pugi::xml_node e : graph.children("edge")) {
        const std::string s = e.attribute("source").value();
        const std::string t = e.attribute("target").value();
        EXPECT_TRUE(out.nodes.count(s) && out.nodes.count(t)) << "edge to a missing node";
        out.edges.push_back({{s, t}, data(e, "edge")});
    }
    return out;
}

TEST(ExportGraphMl, AreaGraphRoundTrip) {
    const PipelineResult r = buildResult();
    const json doc = areaGraphJson(r, nullptr);
    const GraphMlFile f = readGraphMl(graphMlText(areaGraphExport(r.areaGraph)));
    ASSERT_EQ(f.nodes.size(), doc["areas"].size());
    ASSERT_EQ(f.edges.size(), doc["passages"].size());
    for (const json &ja : doc["areas"]) {
        const std::string key = "a" + std::to_string(ja["id"].get<int>());
        ASSERT_TRUE(f.nodes.count(key));
        const auto &d = f.nodes.at(key);
        EXPECT_EQ(std::stoi(d.at("id")), ja["id"].get<int>());
        EXPECT_EQ(d.at("kind"), ja["kind"].get<std::string>());
        EXPECT_NEAR(std::stod(d.at("area_m2")), ja["area_m2"].get<double>(), 1e-9);
    }
    // Area 1 is the box [21,39] x [1,19]: centroid pixel (30, 10) -> world (0.5, 0.0).
    EXPECT_NEAR(std::stod(f.nodes.at("a1").at("x")), 0.5, 1e-9);
    EXPECT_NEAR(std::stod(f.nodes.at("a1").at("y")), 0.0, 1e-9);
    for (const auto &[ends, d] : f.edges) {
        const json &jp = doc["passages"][static_cast<size_t>(std::stoi(d.at("passage")))];
        EXPECT_EQ(ends.first, "a" + std::to_string(jp["areas"][0].get<int>()));
        EXPECT_EQ(ends.second, "a" + std::to_string(jp["areas"][1].get<int>()));
        EXPECT_GT(std::stod(d.at("weight")), 0.0);
        EXPECT_FALSE(d.count("id")) << "NetworkX overwrites an edge attribute named id with the edge's XML id";
    }
    // Passage 0: centroid of area 0 (with its hole) -> centre (20,10) -> centroid (30,10), in metres.
    const Point2 c0 = areaCentroidPx(r.areaGraph.areas[0]);
    const double expected = (dist(c0, {20, 10}) + 10.0) * 0.05;
    EXPECT_NEAR(std::stod(f.edges[0].second.at("weight")), expected, 1e-6);
}

TEST(ExportGraphMl, PassageGraphJoinsPassagesOfOneArea) {
    const PipelineResult r = buildResult();
    const GraphMlFile f = readGraphMl(graphMlText(passageGraphExport(r.areaGraph)));
    ASSERT_EQ(f.nodes.size(), 2u);
    ASSERT_EQ(f.edges.size(), 1u); // only the corridor has two passages
    EXPECT_EQ(f.graph.at("planner"), "euclidean");
    const auto &[ends, d] = f.edges[0];
    EXPECT_EQ(ends.first, "p0");
    EXPECT_EQ(ends.second, "p1");
    EXPECT_EQ(d.at("area"), "1");
    // Centres (20,10) and (40,5) px: |(20,-5)| * 0.05 m.
    EXPECT_NEAR(std::stod(d.at("weight")), std::hypot(20.0, 5.0) * 0.05, 1e-6);
    EXPECT_NEAR(std::stod(f.nodes.at("p1").at("x")), 1.0, 1e-9);
    EXPECT_NEAR(std::stod(f.nodes.at("p1").at("y")), 0.25, 1e-9);
}

TEST(ExportGraphMl, PlannerPassageGraphKeepsPathLengths) {
    const PipelineResult r = buildResult();
    PassageGraph pg;
    pg.kind = PlannerKind::kVoronoi;
    auto node = [](int32_t passage, int32_t a, int32_t b, Point2 p, int32_t cell) {
        PassageNode n;
        n.passage = passage;
        n.areaA = a;
        n.areaB = b;
        n.p = p;
        n.cell = cell;
        return n;
    };
    pg.nodes = {node(0, 0, 1, {20, 10}, 5), node(1, 1, 2, {40, 5}, -1)};
    PassageEdge e;
    e.a = 0;
    e.b = 1;
    e.area = 1;
    e.lengthM = 1.5;
    pg.edges = {e};
    pg.missingPairs = 0;
    const std::string text = graphMlText(passageGraphExport(r.areaGraph, pg));
    const GraphMlFile f = readGraphMl(text);
    ASSERT_EQ(f.nodes.size(), 2u);
    ASSERT_EQ(f.edges.size(), 1u);
    EXPECT_EQ(f.edges[0].second.at("weight"), "1.5");
    EXPECT_NEAR(std::stod(f.edges[0].second.at("euclid_m")), std::hypot(20.0, 5.0) * 0.05, 1e-6);
    EXPECT_EQ(f.nodes.at("p0").at("placed"), "1");
    EXPECT_EQ(f.nodes.at("p1").at("placed"), "0"); // unplaced: drawn at the passage centre
    EXPECT_NEAR(std::stod(f.nodes.at("p1").at("x")), 1.0, 1e-9);
    EXPECT_EQ(f.graph.at("planner"), "voronoi");
    EXPECT_EQ(f.graph.at("missing_pairs"), "0");
    EXPECT_NE(dotText(passageGraphExport(r.areaGraph, pg)).find("planner=\"voronoi\""), std::string::npos);

    pg.nodes.pop_back();
    EXPECT_THROW(passageGraphExport(r.areaGraph, pg), InternalError);
}

TEST(ExportGraphMl, CentroidSubtractsHoles) {
    Area a;
    a.polygons = {Polygon{box(0, 0, 4, 2), {box(0, 0, 2, 2)}}};
    const Point2 c = areaCentroidPx(a);
    EXPECT_NEAR(c.x, 3.0, 1e-12);
    EXPECT_NEAR(c.y, 1.0, 1e-12);
    Area empty;
    empty.labelPoint = {7, 8};
    EXPECT_EQ(areaCentroidPx(empty), (Point2{7, 8}));
}

TEST(ExportGraphMl, MixedAttributeTypesAreRejected) {
    ExportGraph g;
    g.name = "g";
    g.vertices = {{"a", {{"w", int64_t{1}}}}, {"b", {{"w", 1.5}}}};
    EXPECT_THROW(graphMlText(g), InternalError);
}

// ---------------------------------------------------------------- dot

struct DotFile {
    std::map<std::string, std::map<std::string, std::string>> nodes;
    std::vector<std::pair<std::string, std::string>> edges;
    std::string name;
};

/// Enough of the dot language for our own files: one statement per line.
DotFile readDot(const std::string &text) {
    DotFile f;
    const std::regex head(R"(^graph (\w+) \{$)");
    const std::regex edge(R"(^\s*(\w+) -- (\w+) \[(.*)\];$)");
    const std::regex node(R"(^\s*(\w+) \[(.*)\];$)");
    const std::regex attr(R"re((\w+)="((?:[^"\\]|\\.)*)")re");
    std::istringstream in(text);
    std::string line;
    int depth = 0;
    while (std::getline(in, line)) {
        std::smatch m;
        if (std::regex_match(line, m, head)) {
            f.name = m[1];
            ++depth;
        } else if (line == "}") {
            --depth;
        } else if (std::regex_match(line, m, edge)) {
            f.edges.emplace_back(m[1], m[2]);
        } else if (std::regex_match(line, m, node)) {
            if (m[1] == "graph" || m[1] == "node" || m[1] == "edge") {
                continue;
            }
            std::map<std::string, std::string> attrs;
            const std::string body = m[2];
            for (auto it = std::sregex_iterator(body.begin(), body.end(), attr); it != std::sregex_iterator(); ++it) {
                attrs[(*it)[1]] = (*it)[2];
            }
            f.nodes[m[1]] = attrs;
        } else {
            ADD_FAILURE() << "unparsed dot line: " << line;
        }
    }
    EXPECT_EQ(depth, 0);
    return f;
}

TEST(ExportDot, AreaAndPassageGraphsRoundTrip) {
    const PipelineResult r = buildResult();
    const DotFile a = readDot(dotText(areaGraphExport(r.areaGraph)));
    EXPECT_EQ(a.name, "area_graph");
    ASSERT_EQ(a.nodes.size(), 3u);
    EXPECT_EQ(a.nodes.at("a1").at("kind"), "corridor");
    EXPECT_EQ(a.nodes.at("a1").at("pos"), "36,0!"); // (0.5 m, 0 m) * 72 pt/m
    EXPECT_EQ(a.edges, (std::vector<std::pair<std::string, std::string>>{{"a0", "a1"}, {"a1", "a2"}}));
    const DotFile p = readDot(dotText(passageGraphExport(r.areaGraph)));
    EXPECT_EQ(p.name, "passage_graph");
    EXPECT_EQ(p.nodes.size(), 2u);
    EXPECT_EQ(p.edges.size(), 1u);
}

TEST(ExportDot, StringsAreQuoted) {
    ExportGraph g;
    g.name = "g";
    g.vertices = {{"v0", {{"kind", std::string("say \"hi\"")}}}};
    const std::string text = dotText(g);
    EXPECT_NE(text.find(R"(kind="say \"hi\"")"), std::string::npos) << text;
}

// ---------------------------------------------------------------- ROS map

TEST(ExportRosMap, ValueMapping) {
    EXPECT_EQ(rosLabelValue(-1), 0);
    EXPECT_EQ(rosLabelValue(0), 1);
    EXPECT_EQ(rosLabelValue(253), 254);
    EXPECT_EQ(rosLabelValue(254), 1);
}

TEST(ExportRosMap, PgmMatchesLabelsAndYamlMatchesMap) {
    const PipelineResult r = buildResult();
    const std::string pgm = labelsPgm(r.areaGraph);
    std::istringstream in(pgm);
    std::string magic;
    std::string comment;
    int w = 0;
    int h = 0;
    int maxval = 0;
    in >> magic;
    in.get();
    std::getline(in, comment);
    in >> w >> h >> maxval;
    in.get();
    ASSERT_EQ(magic, "P5");
    EXPECT_EQ(comment[0], '#');
    ASSERT_EQ(w, 60);
    ASSERT_EQ(h, 20);
    ASSERT_EQ(maxval, 255);
    const std::string pixels = pgm.substr(static_cast<size_t>(in.tellg()));
    ASSERT_EQ(pixels.size(), 1200u);
    const std::vector<uint16_t> png = labelsImage(r.areaGraph); // what labels.png holds: id + 1
    for (size_t i = 0; i < pixels.size(); ++i) {
        ASSERT_EQ(static_cast<uint8_t>(pixels[i]), png[i]) << "cell " << i; // ids < 254: same values
    }
    EXPECT_EQ(static_cast<uint8_t>(pixels[10 * 60 + 30]), 2); // corridor, id 1
    EXPECT_EQ(static_cast<uint8_t>(pixels[6 * 60 + 6]), 0);   // the hole of area 0

    const std::string yaml = labelsYaml(r.areaGraph.meta, "labels.pgm");
    EXPECT_NE(yaml.find("image: labels.pgm\n"), std::string::npos);
    EXPECT_NE(yaml.find("resolution: 0.05\n"), std::string::npos);
    EXPECT_NE(yaml.find("origin: [-1, -0.5, 0]\n"), std::string::npos);
    EXPECT_NE(yaml.find("mode: raw\n"), std::string::npos);
    EXPECT_NE(yaml.find("negate: 0\n"), std::string::npos);
}

TEST(ExportRosMap, LabelMapLoadsBackWithTheSourceOriginYawAndResolution) {
    // labels.yaml + labels.pgm read by the same loader as any map_server map: same size, resolution and origin
    // pose (yaw included), so the labels lie on the source map in the world frame; the pixels are the labels.
    PipelineResult r = buildResult();
    r.areaGraph.meta.originM = {12.25, -3.5};
    r.areaGraph.meta.originYawRad = 0.785;
    r.areaGraph.meta.resolutionM = 0.025;
    const std::string dir =
        std::filesystem::temp_directory_path().string() + "/ag_export_rosmap_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    ensureDir(dir);
    writeFileAtomic(dir + "/labels.pgm", labelsPgm(r.areaGraph));
    writeFileAtomic(dir + "/labels.yaml", labelsYaml(r.areaGraph.meta, "labels.pgm"));
    const OccupancyGrid back = loadMap(dir + "/labels.yaml", MapParams{});
    std::filesystem::remove_all(dir);
    EXPECT_EQ(back.meta.width, 60);
    EXPECT_EQ(back.meta.height, 20);
    EXPECT_DOUBLE_EQ(back.meta.resolutionM, 0.025);
    EXPECT_DOUBLE_EQ(back.meta.originM.x, 12.25);
    EXPECT_DOUBLE_EQ(back.meta.originM.y, -3.5);
    EXPECT_DOUBLE_EQ(back.meta.originYawRad, 0.785);
    const Point2 a = back.meta.toWorld({30, 10});
    const Point2 b = r.areaGraph.meta.toWorld({30, 10});
    EXPECT_DOUBLE_EQ(a.x, b.x);
    EXPECT_DOUBLE_EQ(a.y, b.y);
    const std::vector<uint16_t> png = labelsImage(r.areaGraph);
    ASSERT_EQ(back.grey.size(), png.size());
    for (size_t i = 0; i < png.size(); ++i) {
        ASSERT_EQ(back.grey[i], png[i]) << "cell " << i; // ids < 254: the label value itself
    }
}

TEST(ExportRosMap, WrongLabelSizeIsInternalError) {
    AreaGraph g;
    g.meta.width = 3;
    g.meta.height = 3;
    g.labels = {0, 1};
    EXPECT_THROW(labelsPgm(g), InternalError);
    g.labels.clear();
    EXPECT_EQ(labelsPgm(g).substr(labelsPgm(g).size() - 9), std::string(9, '\0'));
}

// ---------------------------------------------------------------- format list and writing

TEST(ExportFormats, ParseListsAllAndNone) {
    EXPECT_EQ(parseExportFormats("all"), allExportFormats());
    EXPECT_TRUE(parseExportFormats("none").empty());
    EXPECT_EQ(parseExportFormats(" GeoJSON , dot,geojson"),
              (std::vector<ExportFormat>{ExportFormat::kGeoJson, ExportFormat::kDot}));
    EXPECT_EQ(parseExportFormats("geojson,osmag,graphml,dot,rosmap"), allExportFormats());
}

TEST(ExportFormats, UnknownNameIsAUsageErrorNamingIt) {
    try {
        parseExportFormats("geojson,shapefile");
        FAIL() << "no error";
    } catch (const UsageError &e) {
        EXPECT_NE(std::string(e.what()).find("'shapefile'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("--export"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parseExportFormats(""), UsageError);
    EXPECT_THROW(parseExportFormats("dot,,geojson"), UsageError);
    EXPECT_THROW(parseExportFormats("none,dot"), UsageError);
}

TEST(ExportWrite, WritesEveryFileAtomically) {
    const std::string dir =
        std::filesystem::temp_directory_path().string() + "/ag_export_test_" + std::to_string(::getpid());
    std::filesystem::remove_all(dir);
    ensureDir(dir);
    const PipelineResult r = buildResult();
    ExportOptions opt;
    opt.formats = allExportFormats();
    const std::vector<std::string> written = writeExports(r, dir, opt);
    std::vector<std::string> expected;
    for (ExportFormat f : opt.formats) {
        for (const std::string &n : exportFileNames(f)) {
            expected.push_back(n);
        }
    }
    EXPECT_EQ(written, expected);
    size_t files = 0;
    for (const auto &e : std::filesystem::directory_iterator(dir)) {
        EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left-over " << e.path();
        ++files;
    }
    EXPECT_EQ(files, expected.size());
    EXPECT_EQ(readFile(dir + "/areagraph.geojson"), geoJsonText(r.areaGraph));
    EXPECT_EQ(readFile(dir + "/labels.pgm"), labelsPgm(r.areaGraph));
    std::filesystem::remove_all(dir);
}

TEST(ExportWrite, MissingFolderIsAnOutputError) {
    ExportOptions opt;
    opt.formats = {ExportFormat::kGeoJson};
    EXPECT_THROW(writeExports(buildResult(), "/nonexistent_ag_dir/sub", opt), OutputError);
}

TEST(ExportWrite, EmptyGraphTakesTheGridSize) {
    PipelineResult r;
    r.grid.meta.width = 4;
    r.grid.meta.height = 2;
    const std::string dir =
        std::filesystem::temp_directory_path().string() + "/ag_export_empty_" + std::to_string(::getpid());
    ensureDir(dir);
    ExportOptions opt;
    opt.formats = allExportFormats();
    EXPECT_EQ(writeExports(r, dir, opt).size(), 8u);
    EXPECT_NE(readFile(dir + "/labels.pgm").find("\n4 2\n255\n"), std::string::npos);
    std::filesystem::remove_all(dir);
}

} // namespace
} // namespace ag
