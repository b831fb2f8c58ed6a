// Issue 16: every area polygon the tool writes (areagraph.json, areagraph.geojson, areagraph.osm) is a valid OGC
// simple feature, as GEOS (the engine of shapely, PostGIS and QGIS) judges it, read back from the written text. On
// the project's maps and on every map in ../shared/maps (skipped with a message when absent).
#include "ag/export/geojson.hpp"
#include "ag/export/osmag.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "ag/result_json.hpp"

#include <algorithm>
#include <filesystem>
#include <geos_c.h>
#include <gtest/gtest.h>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using nlohmann::json;

namespace ag {
namespace {

const std::string kSrc = AG_SOURCE_DIR;
const std::string kShared = kSrc + "/../shared/maps";

class GeosTest : public ::testing::Test {
  protected:
    void SetUp() override { ctx_ = GEOS_init_r(); }
    void TearDown() override { GEOS_finish_r(ctx_); }

    using Coords = std::vector<std::pair<double, double>>;

    GEOSGeometry *ring(const Coords &c) {
        GEOSCoordSequence *seq = GEOSCoordSeq_create_r(ctx_, static_cast<unsigned>(c.size()), 2);
        for (size_t i = 0; i < c.size(); ++i) {
            GEOSCoordSeq_setXY_r(ctx_, seq, static_cast<unsigned>(i), c[i].first, c[i].second);
        }
        return GEOSGeom_createLinearRing_r(ctx_, seq);
    }

    /// A MultiPolygon from polygons given as closed rings (shell first); null when GEOS refuses the rings.
    GEOSGeometry *multiPolygon(const std::vector<std::vector<Coords>> &polys) {
        std::vector<GEOSGeometry *> parts;
        for (const auto &rings : polys) {
            GEOSGeometry *shell = ring(rings.front());
            std::vector<GEOSGeometry *> holes;
            for (size_t i = 1; i < rings.size(); ++i) {
                holes.push_back(ring(rings[i]));
            }
            if (shell == nullptr || std::count(holes.begin(), holes.end(), nullptr) > 0) {
                return nullptr;
            }
            parts.push_back(GEOSGeom_createPolygon_r(ctx_, shell, holes.data(), static_cast<unsigned>(holes.size())));
        }
        return GEOSGeom_createCollection_r(ctx_, GEOS_MULTIPOLYGON, parts.data(), static_cast<unsigned>(parts.size()));
    }

    /// "" when valid, else GEOS's reason (and the geometry is freed).
    std::string invalidReason(GEOSGeometry *g) {
        if (g == nullptr) {
            return "GEOS refused the rings (a ring with fewer than 4 points or not closed)";
        }
        std::string reason;
        if (GEOSisValid_r(ctx_, g) != 1) {
            char *r = GEOSisValidReason_r(ctx_, g);
            reason = r != nullptr ? r : "invalid";
            GEOSFree_r(ctx_, r);
        }
        GEOSGeom_destroy_r(ctx_, g);
        return reason;
    }

    static Coords coords(const json &ringJson) {
        Coords c;
        for (const json &p : ringJson) {
            c.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
        }
        if (!c.empty() && c.front() != c.back()) {
            c.push_back(c.front()); // areagraph.json rings are open
        }
        return c;
    }

    /// areagraph.json: polygons_px and polygons_world of every area.
    void checkAreaGraphJson(const json &doc, int &polygons) {
        for (const json &a : doc.at("areas")) {
            for (const char *key : {"polygons_px", "polygons_world"}) {
                std::vector<std::vector<Coords>> polys;
                for (const json &p : a.at(key)) {
                    std::vector<Coords> rings{coords(p.at("outer"))};
                    for (const json &h : p.at("holes")) {
                        rings.push_back(coords(h));
                    }
                    polys.push_back(rings);
                }
                polygons += static_cast<int>(polys.size());
                EXPECT_EQ(invalidReason(multiPolygon(polys)), "") << "areagraph.json area " << a.at("id") << " " << key;
            }
        }
    }

    /// areagraph.geojson, each area's geometry read by GEOS's own GeoJSON reader.
    void checkGeoJson(const std::string &text, int &polygons) {
        const json gj = json::parse(text);
        GEOSGeoJSONReader *reader = GEOSGeoJSONReader_create_r(ctx_);
        for (const json &f : gj.at("features")) {
            if (f.at("properties").at("feature") != "area" || f.at("geometry").is_null()) {
                continue;
            }
            const std::string geom = f.at("geometry").dump();
            GEOSGeometry *g = GEOSGeoJSONReader_readGeometry_r(ctx_, reader, geom.c_str());
            ASSERT_NE(g, nullptr) << "GEOS cannot read " << f.at("id");
            polygons += GEOSGetNumGeometries_r(ctx_, g);
            EXPECT_EQ(invalidReason(g), "") << "areagraph.geojson " << f.at("id");
        }
        GEOSGeoJSONReader_destroy_r(ctx_, reader);
    }

    /// areagraph.osm: an area is its area way and part ways (shells) with its hole ways, in lon/lat.
    void checkOsmAg(const std::string &xml, int &polygons) {
        pugi::xml_document doc;
        ASSERT_TRUE(doc.load_string(xml.c_str()));
        std::map<std::string, std::pair<double, double>> nodes;
        for (pugi::xml_node n : doc.child("osm").children("node")) {
            nodes[n.attribute("id").value()] = {n.attribute("lon").as_double(), n.attribute("lat").as_double()};
        }
        std::map<std::string, std::vector<Coords>> shells;
        std::map<std::string, std::vector<Coords>> holes;
        for (pugi::xml_node w : doc.child("osm").children("way")) {
            std::map<std::string, std::string> tags;
            for (pugi::xml_node t : w.children("tag")) {
                tags[t.attribute("k").value()] = t.attribute("v").value();
            }
            Coords c;
            for (pugi::xml_node nd : w.children("nd")) {
                c.push_back(nodes.at(nd.attribute("ref").value()));
            }
            if (tags["osmAG:type"] == "area") {
                shells[tags["name"]].push_back(c);
            } else if (tags["areagraph:role"] == "part") {
                shells[tags["areagraph:area"]].push_back(c);
            } else if (tags["areagraph:role"] == "hole") {
                holes[tags["areagraph:area"]].push_back(c);
            }
        }
        for (const auto &[name, rings] : shells) {
            // Each hole goes to the shell that covers it.
            std::vector<std::vector<Coords>> polys;
            for (const Coords &s : rings) {
                polys.push_back({s});
            }
            for (const Coords &h : holes[name]) {
                // Each hole goes to the smallest shell that covers it (shells can lie in another shell's hole).
                size_t best = polys.size();
                double bestArea = 0.0;
                for (size_t i = 0; i < polys.size(); ++i) {
                    GEOSGeometry *sp = GEOSGeom_createPolygon_r(ctx_, ring(polys[i].front()), nullptr, 0);
                    GEOSGeometry *hp = GEOSGeom_createPolygon_r(ctx_, ring(h), nullptr, 0);
                    double area = 0.0;
                    GEOSArea_r(ctx_, sp, &area);
                    if (GEOSCovers_r(ctx_, sp, hp) == 1 && (best == polys.size() || area < bestArea)) {
                        best = i;
                        bestArea = area;
                    }
                    GEOSGeom_destroy_r(ctx_, sp);
                    GEOSGeom_destroy_r(ctx_, hp);
                }
                ASSERT_LT(best, polys.size()) << "areagraph.osm " << name << ": a hole outside every shell";
                polys[best].push_back(h);
            }
            polygons += static_cast<int>(polys.size());
            EXPECT_EQ(invalidReason(multiPolygon(polys)), "") << "areagraph.osm " << name;
        }
    }

    /// The pipeline on `map` and all three writers' area polygons checked; returns the polygon count.
    int checkMap(const std::string &map) {
        SCOPED_TRACE(map);
        const Params params;
        const OccupancyGrid g = loadMap(map, params.map);
        BuildContext ctx;
        const PipelineResult r = runPipeline(g, params, ctx);
        int polys[3] = {0, 0, 0};
        checkAreaGraphJson(json::parse(dumpJson(areaGraphJson(r, nullptr))), polys[0]);
        checkGeoJson(geoJsonText(r.areaGraph), polys[1]);
        OsmAgOptions o;
        o.refLatDeg = 31.17947;
        o.refLonDeg = 121.59086;
        checkOsmAg(osmAgXml(r.areaGraph, o), polys[2]);
        EXPECT_GE(polys[1], static_cast<int>(r.areaGraph.areas.size()) - 1) << "GeoJSON lost area polygons";
        EXPECT_EQ(polys[0], 2 * polys[1]) << "areagraph.json and GeoJSON disagree on the polygons";
        return polys[1];
    }

    GEOSContextHandle_t ctx_ = nullptr;
};

/// The map files of a shared folder: *.yaml, or images that are not ground truth.
std::vector<std::string> mapsIn(const std::string &dir, bool yamlOnly) {
    std::vector<std::string> out;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        const std::string ext = e.path().extension().string();
        if (yamlOnly ? ext == ".yaml" : (ext == ".png" || ext == ".pgm") && name.find("_gt") == std::string::npos) {
            out.push_back(e.path().string());
        }
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST_F(GeosTest, ProjectMapsWriteValidPolygons) {
    for (const char *m : {"office.yaml", "cluttered.yaml"}) {
        EXPECT_GT(checkMap(kSrc + "/maps/" + m), 0);
    }
}

class SharedMaps : public GeosTest, public ::testing::WithParamInterface<std::string> {};

TEST_P(SharedMaps, EveryMapWritesValidPolygons) {
    const std::string sub = GetParam();
    const std::string dir = kShared + "/" + sub;
    if (!fs::exists(dir)) {
        GTEST_SKIP() << dir << " not present (the shared maps are only on the development machines): skipped";
    }
    const std::vector<std::string> maps = mapsIn(dir, sub == "ros");
    ASSERT_FALSE(maps.empty()) << "no maps in " << dir;
    int polygons = 0;
    for (const std::string &m : maps) {
        polygons += checkMap(m);
    }
    EXPECT_GT(polygons, static_cast<int>(maps.size()));
}

INSTANTIATE_TEST_SUITE_P(Shared, SharedMaps, ::testing::Values("bormann", "areagraph/input", "ros"),
                         [](const ::testing::TestParamInfo<std::string> &tp) {
                             std::string n = tp.param;
                             std::replace(n.begin(), n.end(), '/', '_');
                             return n;
                         });

} // namespace
} // namespace ag
