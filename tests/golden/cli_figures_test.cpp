// `areagraph run` figure outputs end to end on maps/office.yaml: every file, every SVG layer group, a valid PDF,
// non-empty layer PNGs, the figure options and their usage errors.
#include "ag/fs_util.hpp"
#include "ag/render/canvas.hpp"
#include "ag/render/style.hpp"
#include "e2e/cli_runner.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>
#include <set>

namespace ag::render {
namespace {

using test::describe;
using test::mapPath;
using test::runCli;
using test::TempDir;

long opaquePixels(const RasterImage &img) {
    long n = 0;
    for (size_t i = 3; i < img.rgba.size(); i += 4) {
        n += img.rgba[i] > 0 ? 1 : 0;
    }
    return n;
}

RasterImage readPng(const std::string &path) {
    return decodePng(readFile(path), path);
}

TEST(RunFigures, DebugStyleWritesEveryLayerInEveryFormat) {
    TempDir d;
    const auto r = runCli({"run", mapPath("office.yaml"), "-o", d / "out", "--style", "debug"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const std::string out = d / "out";
    for (const char *f : {"figure.png", "figure.svg", "figure.pdf", "overview.png"}) {
        EXPECT_TRUE(test::fs::is_regular_file(out + "/" + f)) << f;
    }
    // SVG: one Inkscape layer per layer name, in drawing order; only `map` holds a raster.
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_file((out + "/figure.svg").c_str()));
    std::vector<std::string> groups;
    for (pugi::xml_node g : doc.child("svg").children("g")) {
        EXPECT_STREQ(g.attribute("inkscape:groupmode").value(), "layer");
        EXPECT_STREQ(g.attribute("inkscape:label").value(), g.attribute("id").value());
        groups.emplace_back(g.attribute("id").value());
    }
    EXPECT_EQ(groups, layerNames());
    EXPECT_EQ(doc.select_nodes("//image").size(), 1U);
    EXPECT_EQ(doc.select_nodes("//g[@id='map']/image").size(), 1U);
    // PDF: header and trailer.
    const std::string pdf = readFile(out + "/figure.pdf");
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0U);
    EXPECT_NE(pdf.find("%%EOF", pdf.size() > 32 ? pdf.size() - 32 : 0), std::string::npos);
    if (test::fs::exists("/usr/bin/pdfinfo")) { // optional: poppler's own parser, where installed
        const std::string cmd = "/usr/bin/pdfinfo " + test::shellQuote(out + "/figure.pdf") + " > " +
                                test::shellQuote(d / "pdfinfo.txt") + " 2>&1";
        EXPECT_EQ(std::system(cmd.c_str()), 0) << readFile(d / "pdfinfo.txt");
        const std::string info = readFile(d / "pdfinfo.txt");
        const size_t at = info.find("Pages:");
        ASSERT_NE(at, std::string::npos) << info;
        EXPECT_EQ(std::stoi(info.substr(at + 6)), 1) << info;
    }
    // Layer PNGs: same size as the figure, non-empty where the pipeline produced that layer's data.
    const RasterImage fig = readPng(out + "/figure.png");
    for (const std::string &l : layerNames()) {
        const std::string p = out + "/layers/" + l + ".png";
        if (l == "paths" || l == "errors") { // need a plan / a ground truth: empty, so not written
            EXPECT_FALSE(test::fs::exists(p)) << p;
            continue;
        }
        ASSERT_TRUE(test::fs::is_regular_file(p)) << p;
        const RasterImage img = readPng(p);
        EXPECT_EQ(img.width, fig.width) << l;
        EXPECT_EQ(img.height, fig.height) << l;
        EXPECT_GT(opaquePixels(img), 0) << l << " is empty";
    }
    EXPECT_LT(opaquePixels(readPng(out + "/layers/passages.png")), long(fig.width) * fig.height / 5)
        << "a single layer has a transparent background";
}

TEST(RunFigures, OptionsPickLayersFormatsScaleAndCrop) {
    TempDir d;
    auto r = runCli({"run", mapPath("office.yaml"), "-o", d / "a", "--layers", "areas,map", "--format", "png,svg",
                     "--scale", "2", "--crop"});
    ASSERT_EQ(r.code, 0) << describe(r);
    EXPECT_TRUE(test::fs::is_regular_file(d / "a/figure.png"));
    EXPECT_TRUE(test::fs::is_regular_file(d / "a/figure.svg"));
    EXPECT_FALSE(test::fs::exists(d / "a/figure.pdf"));
    std::vector<std::string> layers;
    for (const auto &e : test::fs::directory_iterator(d / "a/layers")) {
        layers.push_back(e.path().filename().string());
    }
    std::sort(layers.begin(), layers.end());
    EXPECT_EQ(layers, (std::vector<std::string>{"areas.png", "map.png"}));
    const RasterImage scaled = readPng(d / "a/figure.png");
    EXPECT_LE(scaled.width, 2 * 800);
    EXPECT_GT(scaled.width, 2 * 700) << "office's mapped region fills most of the map";

    r = runCli({"run", mapPath("office.yaml"), "-o", d / "b", "--layers", "map", "--format", "png", "--dpi", "192",
                "--no-crop"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const RasterImage dense = readPng(d / "b/figure.png");
    EXPECT_EQ(dense.width, 2 * 800);
    EXPECT_EQ(dense.height, 2 * 500);
}

TEST(RunFigures, StylesNeverChangeThePipelineOutput) {
    TempDir d;
    for (const char *style : {"paper", "slides"}) {
        const auto r = runCli({"run", mapPath("office.yaml"), "-o", d / style, "--style", style, "--format", "svg"});
        ASSERT_EQ(r.code, 0) << describe(r);
    }
    EXPECT_EQ(readFile(d / "paper/labels.png"), readFile(d / "slides/labels.png"));
    const auto a = nlohmann::json::parse(readFile(d / "paper/areagraph.json"));
    const auto b = nlohmann::json::parse(readFile(d / "slides/areagraph.json"));
    for (const char *key : {"areas", "passages"}) {
        ASSERT_TRUE(a.contains(key)) << key;
        EXPECT_EQ(a[key], b[key]) << key;
    }
    EXPECT_NE(readFile(d / "paper/figure.svg"), readFile(d / "slides/figure.svg")) << "but the figures differ";
}

TEST(RunFigures, BadFigureOptionsAreUsageErrorsNamingTheValue) {
    TempDir d;
    writeFileAtomic(d / "bad.yaml", "extends: paper\npassages: {line: {colour: \"#ff0000\"}}\n");
    writeFileAtomic(d / "badcolour.yaml", "background: \"#ff00zz\"\n");
    const std::vector<std::pair<std::vector<std::string>, std::vector<std::string>>> cases = {
        {{"--layers", "map,rooms,walls"}, {"'rooms'", "'walls'"}},
        {{"--format", "png,gif"}, {"'gif'"}},
        {{"--style", "nosuchstyle"}, {"nosuchstyle"}},
        {{"--style", d / "missing.yaml"}, {"missing.yaml"}},
        {{"--style", d / "bad.yaml"}, {"bad.yaml", "passages.line.colour"}},
        {{"--style", d / "badcolour.yaml"}, {"badcolour.yaml", "background", "ff00zz"}},
        {{"--scale", "-1"}, {"--scale"}},
        {{"--dpi", "0"}, {"--dpi"}},
        {{"--width", "3.5"}, {"--width", "'3.5'", "3.5in"}},
        {{"--width", "-2in"}, {"--width", "'-2in'"}},
        {{"--height", "tallmm"}, {"--height", "'tallmm'"}},
        {{"--crop", "--no-crop"}, {"--crop", "--no-crop"}},
    };
    for (const auto &[args, needles] : cases) {
        std::vector<std::string> argv = {"run", mapPath("office.yaml"), "-o", d / "out"};
        argv.insert(argv.end(), args.begin(), args.end());
        const auto r = runCli(argv);
        EXPECT_EQ(r.code, 2) << args[0] << " " << args[1] << "\n" << describe(r);
        ASSERT_EQ(r.errLines().size(), 1U) << describe(r);
        for (const std::string &n : needles) {
            EXPECT_NE(r.err.find(n), std::string::npos) << n << " not in: " << r.err;
        }
        EXPECT_FALSE(test::fs::exists(d / "out/areagraph.json")) << "no pipeline run on a usage error";
    }
}

// Every area of a real map, slivers and pockets included, has a polygon in areagraph.json, a path `area-N` in the
// SVG's areas layer and a non-null geometry in GeoJSON; only rooms and corridors carry a number.
TEST(RunFigures, EveryAreaHasAPolygonInEveryOutput) {
    const std::string map = "/work/shared/maps/bormann/lab_ipa.png";
    if (!test::fs::is_regular_file(map)) {
        GTEST_SKIP() << map << " is absent (the shared maps are not on this machine)";
    }
    TempDir d;
    const auto r = runCli({"run", map, "-o", d / "ipa", "--format", "svg", "--export", "geojson"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const auto doc = nlohmann::json::parse(readFile(d / "ipa/areagraph.json"));
    pugi::xml_document svg;
    ASSERT_TRUE(svg.load_string(readFile(d / "ipa/figure.svg").c_str()));
    const auto geo = nlohmann::json::parse(readFile(d / "ipa/areagraph.geojson"));
    std::set<std::string> labels;
    for (pugi::xpath_node t : svg.select_nodes("//g[@id='labels']/text")) {
        labels.insert(t.node().child_value());
    }
    int unnumbered = 0;
    for (const auto &a : doc["areas"]) {
        const std::string id = std::to_string(a["id"].get<int>());
        ASSERT_GT(a["cells"].get<int>(), 0);
        EXPECT_FALSE(a["polygons_px"].empty()) << "area " << id;
        EXPECT_TRUE(svg.select_node(("//g[@id='areas']/path[@id='area-" + id + "']").c_str())) << "area " << id;
        const std::string kind = a["kind"].get<std::string>();
        const bool numbered = kind == "room" || kind == "corridor";
        unnumbered += numbered ? 0 : 1;
        EXPECT_EQ(labels.count(id), numbered ? 1U : 0U) << "area " << id << " (" << kind << ")";
    }
    EXPECT_GT(unnumbered, 0) << "lab_ipa has slivers";
    for (const auto &f : geo["features"]) {
        EXPECT_FALSE(f["geometry"].is_null()) << f.dump().substr(0, 200);
    }
}

// `plan` writes a paper figure like `run`: figure.* with the style's layers plus paths (no Passage Graph in the
// paper style), the planners under the paper's names with length and time, one start and one goal marker,
// overlapping paths told apart by dash patterns; --width sizes it.
TEST(PlanFigures, FigureHasPathsNamedAsInThePaper) {
    TempDir d;
    const auto r = runCli({"plan", mapPath("office.yaml"), "-o", d / "p", "--units", "px", "--from", "60,60", "--to",
                           "740,440", "--format", "svg,png", "--width", "3.5in"});
    ASSERT_EQ(r.code, 0) << describe(r);
    for (const char *f : {"figure.svg", "figure.png", "plan.png", "layers/paths.png", "plan.json"}) {
        EXPECT_TRUE(test::fs::is_regular_file(d / (std::string("p/") + f))) << f;
    }
    EXPECT_FALSE(test::fs::exists(d / "p/figure.pdf")) << "only the formats asked for";
    EXPECT_EQ(readPng(d / "p/figure.png").width, 336);
    pugi::xml_document svg;
    ASSERT_TRUE(svg.load_string(readFile(d / "p/figure.svg").c_str()));
    EXPECT_FALSE(svg.select_node("//g[@id='passage-graph']")) << "off by default in the paper style";
    const auto paths = svg.select_nodes("//g[@id='paths']/path[@fill='none']");
    ASSERT_GE(paths.size(), 6U) << "a casing and a line per planner";
    std::set<std::string> dashes;
    for (pugi::xpath_node p : paths) {
        dashes.insert(p.node().attribute("stroke-dasharray").value());
    }
    EXPECT_GE(dashes.size(), 3U) << "solid, dashed, dotted";
    EXPECT_EQ(svg.select_nodes("//g[@id='paths']/circle").size(), 1U) << "one start";
    EXPECT_EQ(svg.select_nodes("//g[@id='paths']/path[not(@fill='none')]").size(), 1U) << "one goal";
    std::string legend;
    for (pugi::xpath_node t : svg.select_nodes("//g[@id='legend']/text")) {
        legend += std::string(t.node().child_value()) + "|";
    }
    for (const char *want :
         {"grid A* (grid): ", "A*-P (astar): ", "Voro-P (voronoi): ", " m, ", " ms", "start|", "goal|"}) {
        EXPECT_NE(legend.find(want), std::string::npos) << want << " in " << legend;
    }
}

} // namespace
} // namespace ag::render
