// End-to-end tests of `areagraph run --export` (issue 7): the binary runs on the reference maps, every export is
// parsed back (nlohmann for GeoJSON, pugixml for osmAG and GraphML, a line parser for dot, map_io for the ROS
// label map) and compared with areagraph.json written by the same run.
#include "ag/export/osmag.hpp"
#include "ag/map_io.hpp"
#include "e2e/cli_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <gtest/gtest.h>
#include <map>
#include <pugixml.hpp>
#include <regex>
#include <set>
#include <string>
#include <vector>

namespace {

using ag::test::describe;
using ag::test::mapPath;
using ag::test::readAll;
using ag::test::readJson;
using ag::test::runCli;
using ag::test::TempDir;
using nlohmann::json;
namespace fs = std::filesystem;

const std::vector<std::string> kAllFiles = {
    "areagraph.geojson", "areagraph.osm",     "area_graph.graphml", "passage_graph.graphml",
    "area_graph.dot",    "passage_graph.dot", "labels.pgm",         "labels.yaml"};

const ag::OsmAgOptions kOrigin{31.17947, 121.59086};

struct Pt {
    double x;
    double y;
};

double d2(Pt a, Pt b) {
    return std::hypot(a.x - b.x, a.y - b.y);
}

std::vector<Pt> points(const json &ring) {
    std::vector<Pt> out;
    for (const json &p : ring) {
        out.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    return out;
}

/// Every point of `want` has a point of `have` within tol, and vice versa.
void expectSamePoints(const std::vector<Pt> &want, const std::vector<Pt> &have, double tol, const std::string &what) {
    auto covered = [tol](const std::vector<Pt> &a, const std::vector<Pt> &b) {
        size_t missing = 0;
        for (const Pt &p : a) {
            double best = 1e300;
            for (const Pt &q : b) {
                best = std::min(best, d2(p, q));
            }
            missing += best > tol ? 1 : 0;
        }
        return missing;
    };
    EXPECT_EQ(covered(want, have), 0u) << what << ": points of areagraph.json missing in the export";
    EXPECT_EQ(covered(have, want), 0u) << what << ": export has points not in areagraph.json";
}

double signedArea(const std::vector<Pt> &closed) {
    double s = 0.0;
    for (size_t i = 0; i + 1 < closed.size(); ++i) {
        s += closed[i].x * closed[i + 1].y - closed[i + 1].x * closed[i].y;
    }
    return 0.5 * s;
}

void checkGeoJson(const std::string &dir, const json &doc) {
    const json gj = readJson(dir + "/areagraph.geojson");
    ASSERT_EQ(gj["type"], "FeatureCollection");
    const json &areas = doc["areas"];
    const json &passages = doc["passages"];
    ASSERT_EQ(gj["features"].size(), areas.size() + passages.size());
    for (const json &f : gj["features"]) {
        const json &props = f["properties"];
        const size_t id = props["id"].get<size_t>();
        if (props["feature"] == "area") {
            ASSERT_LT(id, areas.size());
            const json &a = areas[id];
            EXPECT_EQ(props["kind"], a["kind"]);
            EXPECT_EQ(props["neighbours"], a["neighbours"]);
            EXPECT_NEAR(props["area_m2"].get<double>(), a["area_m2"].get<double>(), 1e-6);
            std::vector<json> polys;
            if (f["geometry"]["type"] == "Polygon") {
                polys.push_back(f["geometry"]["coordinates"]);
            } else {
                ASSERT_EQ(f["geometry"]["type"], "MultiPolygon");
                polys = f["geometry"]["coordinates"].get<std::vector<json>>();
            }
            ASSERT_EQ(polys.size(), a["polygons_world"].size()) << "area " << id;
            for (size_t i = 0; i < polys.size(); ++i) {
                const json &src = a["polygons_world"][i];
                ASSERT_EQ(polys[i].size(), 1 + src["holes"].size());
                for (size_t r = 0; r < polys[i].size(); ++r) {
                    std::vector<Pt> ring = points(polys[i][r]);
                    ASSERT_GE(ring.size(), 4u);
                    EXPECT_EQ(polys[i][r].front(), polys[i][r].back()) << "ring not closed";
                    if (r == 0) {
                        EXPECT_GT(signedArea(ring), 0.0) << "area " << id << ": outer ring not counter-clockwise";
                    } else {
                        EXPECT_LT(signedArea(ring), 0.0) << "area " << id << ": hole not clockwise";
                    }
                    ring.pop_back();
                    expectSamePoints(points(r == 0 ? src["outer"] : src["holes"][r - 1]), ring, 1e-6,
                                     "geojson area " + std::to_string(id));
                }
            }
        } else {
            ASSERT_EQ(props["feature"], "passage");
            ASSERT_LT(id, passages.size());
            EXPECT_EQ(props["areas"], passages[id]["areas"]);
            EXPECT_EQ(props["passage_kind"], passages[id]["kind"]);
            EXPECT_EQ(f["geometry"]["coordinates"], passages[id]["line_world"]);
        }
    }
}

void checkOsm(const std::string &dir, const json &doc) {
    pugi::xml_document xml;
    const pugi::xml_parse_result ok = xml.load_file((dir + "/areagraph.osm").c_str());
    ASSERT_TRUE(ok) << ok.description();
    const pugi::xml_node osm = xml.child("osm");
    EXPECT_STREQ(osm.attribute("version").value(), "0.6");
    EXPECT_STREQ(osm.attribute("generator").value(), "areagraph");
    std::map<long long, Pt> nodes;
    int roots = 0;
    for (pugi::xml_node n : osm.children("node")) {
        const long long id = n.attribute("id").as_llong();
        EXPECT_LT(id, 0);
        EXPECT_TRUE(nodes.find(id) == nodes.end()) << "duplicate node id " << id;
        const ag::Point2 w =
            ag::latLonToWorld({n.attribute("lat").as_double(), n.attribute("lon").as_double()}, kOrigin);
        nodes[id] = {w.x, w.y};
        if (n.find_child_by_attribute("tag", "v", "root")) {
            ++roots;
            EXPECT_NEAR(w.x, 0.0, 1e-6);
            EXPECT_NEAR(w.y, 0.0, 1e-6);
        }
    }
    EXPECT_EQ(roots, 1);
    auto tag = [](pugi::xml_node w, const char *k) {
        return std::string(w.find_child_by_attribute("tag", "k", k).attribute("v").value());
    };
    std::map<std::string, std::set<long long>> areaNodes; // all rings of an area
    std::map<std::string, std::vector<Pt>> areaPts;
    std::map<std::string, std::string> areaType;
    std::vector<pugi::xml_node> passageWays;
    for (pugi::xml_node w : osm.children("way")) {
        std::vector<long long> refs;
        for (pugi::xml_node nd : w.children("nd")) {
            refs.push_back(nd.attribute("ref").as_llong());
            ASSERT_TRUE(nodes.count(refs.back())) << "way refers to missing node " << refs.back();
        }
        const std::string type = tag(w, "osmAG:type");
        std::string owner;
        if (type == "area") {
            owner = tag(w, "name");
            EXPECT_FALSE(areaType.count(owner)) << "two area ways named " << owner;
            areaType[owner] = tag(w, "osmAG:areatype");
        } else if (type == "passage") {
            passageWays.push_back(w);
            EXPECT_EQ(refs.size(), 2u);
            continue;
        } else {
            owner = tag(w, "areagraph:area");
            ASSERT_FALSE(owner.empty()) << "untyped way";
        }
        ASSERT_GE(refs.size(), 4u);
        EXPECT_EQ(refs.front(), refs.back()) << owner << ": ring not closed";
        for (size_t i = 0; i + 1 < refs.size(); ++i) {
            areaNodes[owner].insert(refs[i]);
            areaPts[owner].push_back(nodes[refs[i]]);
        }
    }
    const json &areas = doc["areas"];
    ASSERT_EQ(areaType.size(), areas.size());
    for (const json &a : areas) {
        const std::string name = "area_" + std::to_string(a["id"].get<int>());
        ASSERT_TRUE(areaType.count(name)) << name;
        EXPECT_EQ(areaType[name], a["kind"].get<std::string>());
        // Every outline vertex of areagraph.json is a node of the area (the area also holds passage end nodes).
        std::vector<Pt> src;
        for (const json &poly : a["polygons_world"]) {
            for (const Pt &p : points(poly["outer"])) {
                src.push_back(p);
            }
            for (const json &h : poly["holes"]) {
                for (const Pt &p : points(h)) {
                    src.push_back(p);
                }
            }
        }
        for (const Pt &p : src) {
            double best = 1e300;
            for (const Pt &q : areaPts[name]) {
                best = std::min(best, d2(p, q));
            }
            EXPECT_LT(best, 1e-3) << name << ": vertex (" << p.x << ", " << p.y << ") has no node";
        }
    }
    ASSERT_EQ(passageWays.size(), doc["passages"].size());
    for (pugi::xml_node w : passageWays) {
        const size_t pid = std::stoul(tag(w, "areagraph:id"));
        ASSERT_LT(pid, doc["passages"].size());
        const json &p = doc["passages"][pid];
        EXPECT_EQ(tag(w, "areagraph:passage_kind"), p["kind"].get<std::string>()) << "passage " << pid;
        const std::string from = tag(w, "osmAG:from");
        const std::string to = tag(w, "osmAG:to");
        EXPECT_EQ(from, "area_" + std::to_string(p["areas"][0].get<int>()));
        EXPECT_EQ(to, "area_" + std::to_string(p["areas"][1].get<int>()));
        size_t k = 0;
        for (pugi::xml_node nd : w.children("nd")) {
            const long long ref = nd.attribute("ref").as_llong();
            EXPECT_TRUE(areaNodes[from].count(ref)) << "passage " << pid << ": node not shared with " << from;
            EXPECT_TRUE(areaNodes[to].count(ref)) << "passage " << pid << ": node not shared with " << to;
            EXPECT_LT(d2(nodes[ref], points(p["line_world"])[k]), 1e-3) << "passage " << pid << " end " << k;
            ++k;
        }
    }
}

/// GraphML vertices (id -> attr.name -> text) and edges (source, target, attrs).
struct GraphMl {
    std::map<std::string, std::string> graph;
    std::map<std::string, std::map<std::string, std::string>> nodes;
    std::vector<std::tuple<std::string, std::string, std::map<std::string, std::string>>> edges;
};

GraphMl readGraphMl(const std::string &path) {
    GraphMl g;
    pugi::xml_document xml;
    const pugi::xml_parse_result ok = xml.load_file(path.c_str());
    EXPECT_TRUE(ok) << path << ": " << ok.description();
    std::map<std::string, std::string> keyName;
    for (pugi::xml_node k : xml.child("graphml").children("key")) {
        keyName[k.attribute("id").value()] = k.attribute("attr.name").value();
    }
    auto data = [&](pugi::xml_node n) {
        std::map<std::string, std::string> d;
        for (pugi::xml_node x : n.children("data")) {
            EXPECT_TRUE(keyName.count(x.attribute("key").value())) << "undeclared key";
            d[keyName[x.attribute("key").value()]] = x.text().get();
        }
        return d;
    };
    const pugi::xml_node graph = xml.child("graphml").child("graph");
    g.graph = data(graph);
    for (pugi::xml_node n : graph.children("node")) {
        g.nodes[n.attribute("id").value()] = data(n);
    }
    for (pugi::xml_node e : graph.children("edge")) {
        g.edges.emplace_back(e.attribute("source").value(), e.attribute("target").value(), data(e));
        EXPECT_TRUE(g.nodes.count(std::get<0>(g.edges.back())) && g.nodes.count(std::get<1>(g.edges.back())));
    }
    return g;
}

void checkGraphs(const std::string &dir, const json &doc) {
    const json &areas = doc["areas"];
    const json &passages = doc["passages"];
    const GraphMl ag = readGraphMl(dir + "/area_graph.graphml");
    ASSERT_EQ(ag.nodes.size(), areas.size());
    ASSERT_EQ(ag.edges.size(), passages.size());
    for (const json &a : areas) {
        const std::string key = "a" + std::to_string(a["id"].get<int>());
        ASSERT_TRUE(ag.nodes.count(key)) << key;
        EXPECT_EQ(ag.nodes.at(key).at("kind"), a["kind"].get<std::string>());
        EXPECT_NEAR(std::stod(ag.nodes.at(key).at("area_m2")), a["area_m2"].get<double>(), 1e-6);
    }
    for (const auto &[s, t, d] : ag.edges) {
        const json &p = passages[std::stoul(d.at("passage"))];
        EXPECT_EQ(s, "a" + std::to_string(p["areas"][0].get<int>()));
        EXPECT_EQ(t, "a" + std::to_string(p["areas"][1].get<int>()));
        EXPECT_EQ(d.at("kind"), p["kind"].get<std::string>());
        EXPECT_GT(std::stod(d.at("weight")), 0.0);
    }
    // The planner's Passage Graph (issue 4): a vertex per passage of either kind with the passage's id ("passage"
    // for a door line, "contact" for a piece of border without one), edges only between vertices of one area,
    // never shorter than the straight line.
    const GraphMl pg = readGraphMl(dir + "/passage_graph.graphml");
    ASSERT_EQ(pg.graph.count("planner"), 1u);
    EXPECT_EQ(pg.graph.at("planner"), "voronoi");
    ASSERT_EQ(pg.nodes.size(), passages.size());
    std::map<int, size_t> perArea;
    for (const auto &[key, d] : pg.nodes) {
        ++perArea[std::stoi(d.at("area_a"))];
        ++perArea[std::stoi(d.at("area_b"))];
        const json &p = passages[std::stoul(d.at("id"))];
        EXPECT_EQ(key, "p" + d.at("id"));
        EXPECT_EQ(d.at("kind"), p["kind"] == "contact" ? "contact" : "passage") << key;
        EXPECT_EQ(std::stoi(d.at("area_a")), p["areas"][0].get<int>());
        EXPECT_EQ(std::stoi(d.at("area_b")), p["areas"][1].get<int>());
    }
    size_t pairs = 0;
    for (const auto &[area, n] : perArea) {
        pairs += n * (n - 1) / 2;
    }
    EXPECT_LE(pg.edges.size() + std::stoul(pg.graph.at("missing_pairs")), pairs);
    if (pairs > 0) {
        EXPECT_GT(pg.edges.size(), 0u);
    }
    for (const auto &[s, t, d] : pg.edges) {
        const auto &na = pg.nodes.at(s);
        const auto &nb = pg.nodes.at(t);
        const int area = std::stoi(d.at("area"));
        for (const auto *n : {&na, &nb}) {
            EXPECT_TRUE(std::stoi(n->at("area_a")) == area || std::stoi(n->at("area_b")) == area)
                << s << "-" << t << " runs through area " << area << " which a vertex does not touch";
        }
        const double euclid =
            d2({std::stod(na.at("x")), std::stod(na.at("y"))}, {std::stod(nb.at("x")), std::stod(nb.at("y"))});
        EXPECT_NEAR(std::stod(d.at("euclid_m")), euclid, 1e-5);
        EXPECT_GE(std::stod(d.at("weight")), euclid - 1e-5) << s << "-" << t;
    }

    // dot: the same vertices and edges.
    const std::regex edge(R"(^\s*(\w+) -- (\w+) \[)");
    const std::regex node(R"(^\s*([apc]\d+) \[)");
    for (const auto &[file, g] : {std::pair{"area_graph.dot", &ag}, std::pair{"passage_graph.dot", &pg}}) {
        std::istringstream in(readAll(dir + "/" + file));
        std::set<std::string> nodes;
        size_t edges = 0;
        for (std::string line; std::getline(in, line);) {
            std::smatch m;
            if (std::regex_search(line, m, edge)) {
                ++edges;
                EXPECT_TRUE(g->nodes.count(m[1]) && g->nodes.count(m[2])) << line;
            } else if (std::regex_search(line, m, node)) {
                nodes.insert(m[1]);
            }
        }
        EXPECT_EQ(nodes.size(), g->nodes.size()) << file;
        EXPECT_EQ(edges, g->edges.size()) << file;
    }
}

void checkRosMap(const std::string &dir, const std::string &sourceMap) {
    // labels.yaml + labels.pgm load as a map with the source's size, resolution and origin ...
    ag::MapParams mp;
    const ag::OccupancyGrid labels = ag::loadMap(dir + "/labels.yaml", mp);
    const ag::OccupancyGrid source = ag::loadMap(sourceMap, mp);
    EXPECT_EQ(labels.meta.width, source.meta.width);
    EXPECT_EQ(labels.meta.height, source.meta.height);
    EXPECT_DOUBLE_EQ(labels.meta.resolutionM, source.meta.resolutionM);
    EXPECT_NEAR(labels.meta.originM.x, source.meta.originM.x, 1e-9);
    EXPECT_NEAR(labels.meta.originM.y, source.meta.originM.y, 1e-9);
    EXPECT_DOUBLE_EQ(labels.meta.originYawRad, source.meta.originYawRad);
    // ... and the pixel values are labels.png's ids folded into 1..254.
    int w = 0;
    int h = 0;
    const std::vector<uint16_t> png = ag::loadLabelImage(dir + "/labels.png", w, h);
    const std::string pgm = readAll(dir + "/labels.pgm");
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    ASSERT_GE(pgm.size(), n);
    const std::string pixels = pgm.substr(pgm.size() - n);
    size_t wrong = 0;
    for (size_t i = 0; i < n; ++i) {
        const int want = png[i] == 0 ? 0 : (png[i] - 1) % 254 + 1;
        wrong += static_cast<uint8_t>(pixels[i]) != want ? 1 : 0;
    }
    EXPECT_EQ(wrong, 0u);
}

void runAndCheck(const std::string &map, const std::string &label) {
    TempDir tmp;
    const std::string out = tmp / "out";
    const auto r = runCli({"run", map, "-o", out, "--osm-origin", "31.17947,121.59086"});
    ASSERT_EQ(r.code, 0) << describe(r);
    for (const std::string &f : kAllFiles) {
        EXPECT_TRUE(fs::exists(out + "/" + f)) << label << ": " << f << " not written";
    }
    const json doc = readJson(out + "/areagraph.json");
    ASSERT_TRUE(doc.contains("areas") && doc.contains("passages"));
    EXPECT_FALSE(doc["areas"].empty()) << label << ": no areas; the round trip would be vacuous";
    {
        SCOPED_TRACE(label + " geojson");
        checkGeoJson(out, doc);
    }
    {
        SCOPED_TRACE(label + " osm");
        checkOsm(out, doc);
    }
    {
        SCOPED_TRACE(label + " graphs");
        checkGraphs(out, doc);
    }
    {
        SCOPED_TRACE(label + " rosmap");
        checkRosMap(out, map);
    }
}

TEST(ExportE2e, OfficeExportsRoundTrip) {
    runAndCheck(mapPath("office.yaml"), "office");
}

TEST(ExportE2e, ClutteredExportsRoundTrip) {
    runAndCheck(mapPath("cluttered.yaml"), "cluttered");
}

TEST(ExportE2e, SharedMapsExportsRoundTrip) {
    const fs::path dir = fs::path(AG_SOURCE_DIR) / ".." / "shared" / "maps" / "bormann";
    if (!fs::is_directory(dir)) {
        GTEST_SKIP() << "no " << dir << " (shared test maps not on this machine)";
    }
    std::vector<fs::path> maps;
    for (const auto &e : fs::directory_iterator(dir)) {
        if (e.path().extension() == ".png" && e.path().stem().string().find("_gt") == std::string::npos) {
            maps.push_back(e.path());
        }
    }
    std::sort(maps.begin(), maps.end());
    if (maps.size() > 2) {
        maps.resize(2); // two real floor plans keep the test short; the rest is covered by the pipeline e2e
    }
    ASSERT_FALSE(maps.empty());
    for (const fs::path &m : maps) {
        runAndCheck(m.string(), m.filename().string());
    }
}

TEST(ExportE2e, ExportsAreDeterministic) {
    TempDir tmp;
    for (const char *run : {"a", "b"}) {
        const auto r = runCli({"run", mapPath("cluttered.yaml"), "-o", tmp / run});
        ASSERT_EQ(r.code, 0) << describe(r);
    }
    for (const std::string &f : kAllFiles) {
        EXPECT_EQ(readAll(tmp / ("a/" + f)), readAll(tmp / ("b/" + f))) << f << " differs between two runs";
    }
}

TEST(ExportE2e, NoneWritesNoExports) {
    TempDir tmp;
    const auto r = runCli({"run", mapPath("office.yaml"), "-o", tmp / "out", "--export", "none"});
    ASSERT_EQ(r.code, 0) << describe(r);
    EXPECT_TRUE(fs::exists(tmp / "out/areagraph.json"));
    for (const std::string &f : kAllFiles) {
        EXPECT_FALSE(fs::exists(tmp / ("out/" + f))) << f;
    }
}

TEST(ExportE2e, ListSelectsFormats) {
    TempDir tmp;
    const auto r = runCli({"run", mapPath("office.yaml"), "-o", tmp / "out", "--export", "geojson,dot"});
    ASSERT_EQ(r.code, 0) << describe(r);
    for (const std::string &f : kAllFiles) {
        const bool want = f == "areagraph.geojson" || f.ends_with(".dot");
        EXPECT_EQ(fs::exists(tmp / ("out/" + f)), want) << f;
    }
}

TEST(ExportE2e, UnknownFormatIsAUsageErrorBeforeAnyWork) {
    TempDir tmp;
    const auto r = runCli({"run", mapPath("office.yaml"), "-o", tmp / "out", "--export", "geojson,kml"});
    EXPECT_EQ(r.code, 2) << describe(r);
    ASSERT_EQ(r.errLines().size(), 1u) << describe(r);
    EXPECT_NE(r.err.find("'kml'"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(tmp / "out")) << "nothing may be written on a usage error";
    const auto bad = runCli({"run", mapPath("office.yaml"), "-o", tmp / "out", "--osm-origin", "north"});
    EXPECT_EQ(bad.code, 2) << describe(bad);
    EXPECT_NE(bad.err.find("--osm-origin"), std::string::npos) << bad.err;
}

/// Graphviz and NetworkX read the files, when they are installed (Debian packages graphviz, python3-networkx).
TEST(ExportE2e, ExternalToolsReadTheGraphs) {
    const bool haveDot = std::system("command -v dot >/dev/null 2>&1") == 0;
    const bool haveNx = std::system("/usr/bin/python3 -c 'import networkx' >/dev/null 2>&1") == 0;
    if (!haveDot && !haveNx) {
        GTEST_SKIP() << "neither graphviz (dot) nor /usr/bin/python3 with networkx is installed";
    }
    TempDir tmp;
    const std::string out = tmp / "out";
    const auto r = runCli({"run", mapPath("office.yaml"), "-o", out, "--export", "graphml,dot"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(out + "/areagraph.json");
    for (const std::string g : {"area_graph", "passage_graph"}) {
        if (haveDot) {
            const std::string cmd = "dot -Tsvg " + ag::test::shellQuote(out + "/" + g + ".dot") + " -o " +
                                    ag::test::shellQuote(out + "/" + g + ".svg") + " 2>" +
                                    ag::test::shellQuote(out + "/" + g + ".log");
            EXPECT_EQ(std::system(cmd.c_str()), 0) << g << ".dot: " << readAll(out + "/" + g + ".log");
            EXPECT_EQ(readAll(out + "/" + g + ".log"), "") << "graphviz warnings";
        }
        if (haveNx) {
            const std::string py = "import networkx as nx, sys; g = nx.read_graphml(sys.argv[1]); "
                                   "print(g.number_of_nodes(), g.number_of_edges())";
            const std::string cmd = "/usr/bin/python3 -c " + ag::test::shellQuote(py) + " " +
                                    ag::test::shellQuote(out + "/" + g + ".graphml") + " >" +
                                    ag::test::shellQuote(out + "/" + g + ".nx");
            ASSERT_EQ(std::system(cmd.c_str()), 0) << g << ".graphml not read by networkx";
            const size_t nodes = g == "area_graph" ? doc["areas"].size() : doc["passages"].size();
            size_t edges = doc["passages"].size();
            if (g == "passage_graph") {
                edges = readGraphMl(out + "/passage_graph.graphml").edges.size();
            }
            EXPECT_EQ(readAll(out + "/" + g + ".nx"), std::to_string(nodes) + " " + std::to_string(edges) + "\n");
        }
    }
}

} // namespace

/// GDAL (Debian's gdal-bin) opens areagraph.geojson in the declared map frame: the extent it reports is the one of
/// the map metres in areagraph.json (not a place near longitude/latitude 0), and every area is valid to it.
TEST(ExportE2e, GdalReportsTheMapFrameAndTheIntendedExtent) {
    if (std::system("command -v ogrinfo >/dev/null 2>&1") != 0) {
        if (std::getenv("CI") != nullptr) {
            FAIL() << "ogrinfo (gdal-bin) is not installed, but CI is set (scripts/install-deps.sh installs it)";
        }
        GTEST_SKIP() << "ogrinfo (Debian package gdal-bin) is not installed: skipped";
    }
    TempDir tmp;
    // A map with a yawed origin, so the extent depends on the conversion being applied.
    const std::string yaw = tmp / "office_yaw.yaml";
    ag::test::writeAll(yaw, "image: " + mapPath("office.pgm") +
                                "\nresolution: 0.05\norigin: [12.5, -3.0, 0.5]\nnegate: 0\noccupied_thresh: "
                                "0.65\nfree_thresh: 0.196\n");
    const auto r = runCli({"run", yaw, "-o", tmp / "out", "--export", "geojson", "--format", "png"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(tmp / "out/areagraph.json");
    double x0 = 1e300;
    double y0 = 1e300;
    double x1 = -1e300;
    double y1 = -1e300;
    auto grow = [&](const json &p) {
        x0 = std::min(x0, p[0].get<double>());
        y0 = std::min(y0, p[1].get<double>());
        x1 = std::max(x1, p[0].get<double>());
        y1 = std::max(y1, p[1].get<double>());
    };
    for (const json &a : doc["areas"]) {
        for (const json &poly : a["polygons_world"]) {
            for (const json &p : poly["outer"]) {
                grow(p);
            }
        }
    }
    for (const json &p : doc["passages"]) {
        grow(p["line_world"][0]);
        grow(p["line_world"][1]);
    }
    const std::string info = tmp / "ogrinfo.txt";
    const std::string cmd = "ogrinfo -so -al " + ag::test::shellQuote(tmp / "out/areagraph.geojson") + " >" +
                            ag::test::shellQuote(info) + " 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << readAll(info);
    const std::string text = readAll(info);
    EXPECT_NE(text.find("ENGCRS[\"areagraph map frame\""), std::string::npos) << "GDAL did not take the map frame\n"
                                                                              << text;
    EXPECT_EQ(text.find("WGS 84"), std::string::npos) << text;
    std::smatch m;
    const std::regex ext(R"(Extent: \(([-0-9.e]+), ([-0-9.e]+)\) - \(([-0-9.e]+), ([-0-9.e]+)\))");
    ASSERT_TRUE(std::regex_search(text, m, ext)) << text;
    EXPECT_NEAR(std::stod(m[1]), x0, 1e-5) << text;
    EXPECT_NEAR(std::stod(m[2]), y0, 1e-5) << text;
    EXPECT_NEAR(std::stod(m[3]), x1, 1e-5) << text;
    EXPECT_NEAR(std::stod(m[4]), y1, 1e-5) << text;
    EXPECT_GT(x0, 12.5 - 0.05 * 500) << "the extent lies in the map frame around its origin";

    // GDAL's own validity check (the SQLite dialect's ST_IsValid, as GIS users run it).
    const std::string sql = tmp / "ogrsql.txt";
    const std::string q = "ogrinfo -ro -q -dialect SQLite -sql \"SELECT COUNT(*) AS n, SUM(ST_IsValid(geometry)) AS "
                          "valid FROM \\\"" +
                          doc["map"]["name"].get<std::string>() + "\\\" WHERE feature = 'area'\" " +
                          ag::test::shellQuote(tmp / "out/areagraph.geojson") + " >" + ag::test::shellQuote(sql) +
                          " 2>&1";
    ASSERT_EQ(std::system(q.c_str()), 0) << readAll(sql);
    const std::string counts = readAll(sql);
    std::smatch n;
    std::smatch v;
    ASSERT_TRUE(std::regex_search(counts, n, std::regex(R"(n \(Integer\) = (\d+))"))) << counts;
    ASSERT_TRUE(std::regex_search(counts, v, std::regex(R"(valid \(Integer\) = (\d+))"))) << counts;
    EXPECT_EQ(n[1], std::to_string(doc["areas"].size())) << counts;
    EXPECT_EQ(v[1], n[1]) << "GDAL finds invalid area polygons\n" << counts;
}
