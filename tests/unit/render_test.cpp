// Rendering on a hand-built PipelineResult (two rooms and a door): canvas backends, layers, styles, files.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/pipeline.hpp"
#include "ag/render/colour_vision.hpp"
#include "ag/render/figure.hpp"
#include "ag/render/layers.hpp"
#include "ag/render/style.hpp"

#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <iostream>
#include <pugixml.hpp>
#include <set>
#include <thread>
#include <unistd.h>

namespace ag::render {
namespace {

namespace fs = std::filesystem;

Polygon rect(double x0, double y0, double x1, double y1) {
    return {{{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}, {}};
}

/// Two 29 x 38 rooms side by side, a wall at x = 30 with a door at y 15..25, 0.05 m per cell.
PipelineResult twoRooms() {
    PipelineResult r;
    MapMeta m;
    m.name = "two_rooms";
    m.width = 60;
    m.height = 40;
    m.resolutionM = 0.05;
    r.grid.meta = m;
    r.grid.cells.assign(60 * 40, Cell::kFree);
    for (int y = 0; y < 40; ++y) {
        for (int x = 0; x < 60; ++x) {
            const bool border = x == 0 || y == 0 || x == 59 || y == 39;
            const bool wall = x == 30 && (y < 15 || y >= 25);
            if (border || wall) {
                r.grid.cells[static_cast<size_t>(y) * 60 + x] = Cell::kOccupied;
            }
        }
    }
    r.grid.grey.assign(r.grid.cells.size(), 254);
    r.clean.grid = r.grid;
    r.cells = classifyCells(r.grid, {{{1, 1}, {59, 1}, {59, 39}, {1, 39}}}, MapParams{});
    r.voronoi.rawEdges = {{{15, 20}, {30, 20}}, {{30, 20}, {45, 20}}, {{15, 20}, {5, 5}}, {{45, 20}, {55, 35}}};
    r.voronoi.boundary = {{{1, 1}, {59, 1}, {59, 39}, {1, 39}}};
    TopologyGraph &g = r.voronoi.graph;
    g.meta = m;
    g.vertices = {{{15, 20}, 10}, {{45, 20}, 10}, {{5, 5}, 4}, {{15, 35}, 4}, {{45, 5}, 4}};
    TopoEdge main;
    main.a = 0;
    main.b = 1;
    main.polyline = {{15, 20}, {30, 20}, {45, 20}};
    TopoEdge d1{0, 2, {{15, 20}, {5, 5}}, {}, {}, 18, true};
    TopoEdge d2{0, 3, {{15, 20}, {15, 35}}, {}, {}, 15, true};
    TopoEdge d3{1, 4, {{45, 20}, {45, 5}}, {}, {}, 15, true};
    g.edges = {main, d1, d2, d3};
    AlphaRoom r0{0, {{{1, 1}, {30, 1}, {30, 39}, {1, 39}}}, 1100, 10};
    AlphaRoom r1{1, {{{31, 1}, {59, 1}, {59, 39}, {31, 39}}}, 1100, 10};
    r.rooms.rooms = {r0, r1};
    AreaGraph &ag = r.areaGraph;
    ag.meta = m;
    Area a0;
    a0.id = 0;
    a0.roomId = 0;
    a0.polygons = {rect(1, 1, 30, 39)};
    a0.polygons[0].holes = {{{10, 10}, {12, 10}, {12, 12}, {10, 12}}};
    a0.cells = 1100;
    a0.neighbours = {1};
    a0.passages = {0};
    a0.labelPoint = {15, 20};
    Area a1 = a0;
    a1.id = 1;
    a1.roomId = 1;
    a1.polygons = {rect(31, 1, 59, 39)};
    a1.neighbours = {0};
    a1.labelPoint = {45, 20};
    ag.areas = {a0, a1};
    ag.passages = {{0, {{30, 15}, {30, 25}}, 0, 1, {30, 20}, 0.5}};
    ag.unmerged = {{0, 0, {rect(1, 1, 30, 39)}}, {1, 0, {rect(1, 1, 10, 10)}}, {3, 1, {rect(31, 1, 59, 39)}}};
    return r;
}

PlanOverlay somePlan() {
    PlanOverlay p;
    p.paths = {{{10, 30}, {30, 20}, {50, 10}}};
    p.names = {"voronoi"};
    p.passageVertices = {{30, 20}, {10, 30}};
    p.passageEdges = {{{30, 20}, {10, 30}}};
    // Errors against a ground truth of the 60 x 40 map: the left room merged, one cell outside every room.
    p.errors.width = 60;
    p.errors.height = 40;
    p.errors.pixels.assign(60 * 40, 0);
    for (int y = 2; y < 38; ++y) {
        for (int x = 2; x < 29; ++x) {
            p.errors.pixels[static_cast<size_t>(y * 60 + x)] = static_cast<uint8_t>(SegmentationError::kMerged);
        }
    }
    p.errors.pixels[60 * 20 + 30] = static_cast<uint8_t>(SegmentationError::kOutside);
    p.errors.rooms.resize(1);
    p.errors.rooms[0].room = 1;
    p.errors.mergedRooms = 1;
    p.errors.outlines = {{{{2, 2}, {29, 2}, {29, 38}, {2, 38}}}};
    return p;
}

FigureOptions optionsFor(const std::string &style) {
    FigureOptions o;
    o.style = loadStyle(style);
    return o;
}

struct TempDir {
    fs::path path;
    TempDir() {
        path = fs::temp_directory_path() / ("ag_render_test_" + std::to_string(::getpid()) + "_" +
                                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(path);
        fs::create_directories(path);
    }
    ~TempDir() { fs::remove_all(path); }
};

long opaquePixels(const RasterImage &img) {
    long n = 0;
    for (size_t i = 3; i < img.rgba.size(); i += 4) {
        n += img.rgba[i] > 0 ? 1 : 0;
    }
    return n;
}

std::string expectUsageError(const std::function<void()> &f) {
    try {
        f();
    } catch (const UsageError &e) {
        return e.what();
    }
    ADD_FAILURE() << "no UsageError thrown";
    return "";
}

// ---- colours and styles ----

TEST(RenderText, RepeatedMeasurementsMatchAndEachFontMeasuresItsOwn) {
    // Measurements are kept by font and text (canvas.cpp): a repeat, also from another thread, must give the same
    // extent, and another size, weight or family of the same text its own.
    TextStyle s;
    const TextExtent first = measureText("Area 12", s);
    EXPECT_GT(first.width, 0.0);
    EXPECT_EQ(measureText("Area 12", s).width, first.width);
    double fromThread = 0.0;
    std::thread([&] { fromThread = measureText("Area 12", s).width; }).join();
    EXPECT_EQ(fromThread, first.width);
    TextStyle big = s;
    big.size = 2 * s.size;
    EXPECT_GT(measureText("Area 12", big).width, 1.5 * first.width);
    TextStyle bold = s;
    bold.bold = true;
    EXPECT_GT(measureText("Area 12", bold).width, first.width);
    TextStyle mono = s;
    mono.family = "DejaVu Sans Mono";
    EXPECT_NE(measureText("Area 12", mono).width, first.width);
    EXPECT_LT(measureText("Area 1", s).width, first.width);
}

TEST(RenderText, FontsPreloadedOnAnotherThreadChangeNoFigure) {
    // `run` loads the fonts on a thread of its own while the pipeline runs (preloadFonts); the figures rendered
    // after it, on other threads, must be the files they are without it.
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("paper");
    o.scale = 4.0;
    o.style.label.size = 12.25; // sizes no other test measures, so the first figure measures its texts itself
    o.style.legendText.size = 10.75;
    const std::string png = renderFigure(Format::kPng, r, PlanOverlay{}, o);
    const std::string svg = renderFigure(Format::kSvg, r, PlanOverlay{}, o);
    FigureOptions other = o;
    other.style.label.size = 12.75;
    other.style.label.family = "DejaVu Sans Mono";
    std::thread([&] { preloadFonts(other.style); }).join();
    std::thread([&] { preloadFonts(o.style); }).join();
    EXPECT_EQ(renderFigure(Format::kPng, r, PlanOverlay{}, o), png);
    EXPECT_EQ(renderFigure(Format::kSvg, r, PlanOverlay{}, o), svg);
    EXPECT_NE(renderFigure(Format::kSvg, r, PlanOverlay{}, other), svg) << "the other style's own texts";
}

TEST(RenderStyle, ParsesColours) {
    Color c;
    ASSERT_TRUE(parseColor("#ff8000", c));
    EXPECT_EQ(c, (Color{255, 128, 0, 255}));
    ASSERT_TRUE(parseColor("#0f0", c));
    EXPECT_EQ(c, (Color{0, 255, 0, 255}));
    ASSERT_TRUE(parseColor("#11223344", c));
    EXPECT_EQ(c, (Color{0x11, 0x22, 0x33, 0x44}));
    ASSERT_TRUE(parseColor("none", c));
    EXPECT_FALSE(c.visible());
    for (const char *bad : {"red", "#12", "#12345", "#gggggg", "", "ff0000"}) {
        EXPECT_FALSE(parseColor(bad, c)) << bad;
    }
}

TEST(RenderStyle, BuiltinStylesLoadAndDiffer) {
    const std::vector<std::string> names = builtinStyleNames();
    for (const char *n : {"paper", "debug", "slides", "test"}) {
        EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
        const Style s = loadStyle(n);
        EXPECT_EQ(s.name, n);
        EXPECT_FALSE(s.layers.empty());
        EXPECT_GE(s.palette.size(), 2U);
    }
    EXPECT_EQ(loadStyle("debug").layers, layerNames()) << "debug turns every layer on";
    EXPECT_TRUE(loadStyle("debug").ids);
    const Style slides = loadStyle("slides");
    const Style paper = loadStyle("paper");
    EXPECT_GT(slides.label.size, paper.label.size * 1.5);
    EXPECT_GT(slides.passage.line.width, paper.passage.line.width);
    EXPECT_LT(slides.background.r + slides.background.g + slides.background.b, 150) << "dark background";
    const Style test = loadStyle("test");
    EXPECT_GT(test.fitWidth, 0);
    for (const char *text : {"labels", "legend", "scalebar"}) {
        EXPECT_EQ(std::find(test.layers.begin(), test.layers.end(), text), test.layers.end()) << text;
    }
}

TEST(RenderStyle, ExtendsInheritsAndOverrides) {
    TempDir d;
    writeFileAtomic((d.path / "base.yaml").string(), "extends: paper\nscale: 3\nbackground: \"#102030\"\n");
    writeFileAtomic((d.path / "child.yaml").string(),
                    "extends: base\nscale: 2\npassages: {line: {width: 7}}\nlayers: [scalebar, map]\n");
    const Style s = loadStyle((d.path / "child.yaml").string());
    EXPECT_EQ(s.name, "child");
    EXPECT_DOUBLE_EQ(s.scale, 2.0);
    EXPECT_EQ(s.background, (Color{0x10, 0x20, 0x30, 255})) << "from base";
    EXPECT_DOUBLE_EQ(s.passage.line.width, 7.0);
    EXPECT_EQ(s.passage.line.color, loadStyle("paper").passage.line.color) << "unset keys keep the parent's value";
    EXPECT_EQ(s.layers, (std::vector<std::string>{"map", "scalebar"})) << "drawing order, not file order";
}

TEST(RenderStyle, ErrorsNameFileAndKey) {
    TempDir d;
    const std::string f = (d.path / "bad.yaml").string();
    writeFileAtomic(f, "extends: paper\nareas: {fil_opacity: 0.5}\n");
    std::string msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find(f), std::string::npos) << msg;
    EXPECT_NE(msg.find("areas.fil_opacity"), std::string::npos) << msg;

    writeFileAtomic(f, "voronoi: {color: \"#12345z\"}\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find("voronoi.color"), std::string::npos) << msg;
    EXPECT_NE(msg.find("bad colour"), std::string::npos) << msg;

    writeFileAtomic(f, "colour_scheme: 3\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find("'colour_scheme'"), std::string::npos) << msg;

    writeFileAtomic(f, "layers: [map, rooms]\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find("'rooms'"), std::string::npos) << msg;

    writeFileAtomic(f, "scale: -1\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find("'scale'"), std::string::npos) << msg;

    writeFileAtomic(f, "scale: [1\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find(f), std::string::npos) << msg;

    writeFileAtomic((d.path / "a.yaml").string(), "extends: b\n");
    writeFileAtomic((d.path / "b.yaml").string(), "extends: a\n");
    msg = expectUsageError([&] { loadStyle((d.path / "a.yaml").string()); });
    EXPECT_NE(msg.find("cycle"), std::string::npos) << msg;

    writeFileAtomic(f, "extends: nosuchstyle\n");
    msg = expectUsageError([&] { loadStyle(f); });
    EXPECT_NE(msg.find("nosuchstyle"), std::string::npos) << msg;

    msg = expectUsageError([] { loadStyle("nosuchstyle"); });
    EXPECT_NE(msg.find("nosuchstyle"), std::string::npos) << msg;
    msg = expectUsageError([&] { loadStyle((d.path / "missing.yaml").string()); });
    EXPECT_NE(msg.find("missing.yaml"), std::string::npos) << msg;
}

// ---- colouring ----

TEST(RenderColour, NeighboursNeverShareAColour) {
    // A wheel: hub 0 touching a ring of 7 (odd ring -> needs 3 colours + hub = 4).
    AreaGraph g;
    g.areas.resize(8);
    for (int i = 0; i < 8; ++i) {
        g.areas[static_cast<size_t>(i)].id = i;
    }
    auto link = [&](int a, int b) { g.areas[static_cast<size_t>(a)].neighbours.push_back(b); };
    for (int i = 1; i <= 7; ++i) {
        link(0, i);
        link(i, i % 7 + 1);
    }
    // A passage-only adjacency (not listed in neighbours) must count too.
    g.areas.push_back(Area{});
    g.areas.back().id = 8;
    g.passages.push_back({0, {}, 8, 1, {}, 1.0});
    for (size_t palette : {9U, 4U, 2U}) {
        std::vector<Color> colours = loadStyle("paper").palette;
        colours.resize(palette);
        const std::vector<int> col = colourAreas(g, colours);
        ASSERT_EQ(col.size(), g.areas.size());
        for (size_t a = 0; a < g.areas.size(); ++a) {
            for (int32_t b : g.areas[a].neighbours) {
                EXPECT_NE(col[a], col[static_cast<size_t>(b)]) << a << "-" << b << " palette " << palette;
                EXPECT_NE(paletteColor(loadStyle("paper"), col[a]),
                          paletteColor(loadStyle("paper"), col[static_cast<size_t>(b)]));
            }
        }
        EXPECT_NE(col[8], col[1]) << "passage adjacency";
    }
    // Beyond the palette, indices still give distinct colours.
    Style s = loadStyle("paper");
    s.palette.resize(2);
    std::set<std::tuple<int, int, int>> seen;
    for (int i = 0; i < 8; ++i) {
        const Color c = paletteColor(s, i);
        EXPECT_TRUE(seen.insert({c.r, c.g, c.b}).second) << i;
    }
}

TEST(RenderColour, AreasFacingAcrossAWallLookDifferent) {
    // Two rooms with no passage between them, side by side across the wall at x = 30.
    PipelineResult r = twoRooms();
    AreaGraph &g = r.areaGraph;
    g.passages.clear();
    for (Area &a : g.areas) {
        a.neighbours.clear();
    }
    g.labels.assign(60 * 40, -1);
    for (int y = 1; y < 39; ++y) {
        for (int x = 1; x < 59; ++x) {
            g.labels[static_cast<size_t>(y) * 60 + x] = x < 30 ? 0 : x > 30 ? 1 : -1;
        }
    }
    // Colours 0 and 1 are nearly the same blue; 2 is orange.
    const std::vector<Color> palette = {{0x77, 0xaa, 0xdd, 255}, {0x7a, 0xae, 0xe0, 255}, {0xee, 0x88, 0x66, 255}};
    const std::vector<int> col = colourAreas(g, palette);
    ASSERT_EQ(col.size(), 2U);
    EXPECT_NE(col[0], col[1]);
    EXPECT_TRUE((col[0] == 2) != (col[1] == 2)) << "one of them takes the far colour: " << col[0] << ", " << col[1];
    // The pipeline finds these neighbours once (PipelineResult::areaNeighbours); the colouring reads them.
    const AreaNeighbours nb = findAreaNeighbours(g);
    EXPECT_TRUE(nb.joined[0].empty() && nb.joined[1].empty());
    EXPECT_EQ(nb.facing[0], std::vector<int32_t>{1});
    EXPECT_EQ(nb.facing[1], std::vector<int32_t>{0});
    EXPECT_EQ(colourAreas(g, nb, palette), col);
    EXPECT_TRUE(findAreaNeighbours(g, 0.0).facing[0].size() == 1) << "at least 2 cells: a 1-cell wall faces";
    AreaNeighbours none = nb;
    none.facing = {{}, {}};
    const std::vector<int> blind = colourAreas(g, none, palette);
    EXPECT_NE(blind[0], blind[1]);
    EXPECT_FALSE(blind[0] == 2 || blind[1] == 2) << "not told they face: the least used colours, 0 and 1";
    g.passages.push_back(Passage{});
    g.passages.back().areaA = 0;
    g.passages.back().areaB = 1;
    EXPECT_EQ(findAreaNeighbours(g).joined[0], std::vector<int32_t>{1});
    g.passages.pop_back();
    // Without the label grid nothing says they face each other: any colours will do, but no crash.
    g.labels.clear();
    EXPECT_EQ(colourAreas(g, palette).size(), 2U);
}

// ---- layers on a RecordingCanvas ----

TEST(RenderLayers, EveryLayerDrawsIntoItsOwnGroup) {
    const PipelineResult r = twoRooms();
    const PlanOverlay plan = somePlan();
    FigureOptions o = optionsFor("debug");
    const View v = figureView(r, o);
    RecordingCanvas c(v);
    for (const std::string &l : layerNames()) {
        drawLayer(c, l, r, plan, layerNames(), o.style);
    }
    EXPECT_EQ(c.layers, layerNames());
    for (const std::string &l : layerNames()) {
        EXPECT_FALSE(c.opsIn(l).empty()) << l << " drew nothing";
    }
    EXPECT_TRUE(c.opsIn("").empty()) << "nothing is drawn outside a layer";
    const auto map = c.opsIn("map");
    ASSERT_EQ(map.size(), 1U) << "one raster, every cell class in it (no veil drawn over it)";
    EXPECT_EQ(map[0].kind, DrawOp::Kind::kImage);
    EXPECT_EQ(map[0].imageWidth, 60);
    EXPECT_EQ(map[0].imageHeight, 40);
}

/// 200 rooms of 1.5 m x 1.5 m (30 x 30 cells) in a 20 x 10 grid: at 3.5 in wide each is 17 figure units across,
/// narrower than an 8 pt three-digit number.
PipelineResult manySmallRooms() {
    PipelineResult r;
    MapMeta m;
    m.name = "many_rooms";
    m.width = 600;
    m.height = 300;
    m.resolutionM = 0.05;
    r.grid.meta = m;
    r.grid.cells.assign(static_cast<size_t>(m.width) * m.height, Cell::kFree);
    r.grid.grey.assign(r.grid.cells.size(), 254);
    r.voronoi.boundary = {{{0, 0}, {600, 0}, {600, 300}, {0, 300}}};
    r.areaGraph.meta = m;
    for (int j = 0; j < 10; ++j) {
        for (int i = 0; i < 20; ++i) {
            Area a;
            a.id = j * 20 + i;
            a.kind = AreaKind::kRoom;
            a.polygons = {rect(30.0 * i, 30.0 * j, 30.0 * i + 30, 30.0 * j + 30)};
            a.cells = 900 - a.id; // distinct sizes: a fixed priority order
            a.labelPoint = {30.0 * i + 15, 30.0 * j + 15};
            r.areaGraph.areas.push_back(a);
        }
    }
    return r;
}

TEST(RenderLayers, CrowdedAreaNumbersNeverOverlapAndStayPrintable) {
    const PipelineResult r = manySmallRooms();
    FigureOptions o = optionsFor("paper");
    o.width = parseLength("3.5in", "--width");
    const View v = figureView(r, o);
    RecordingCanvas c(v);
    drawLayer(c, "labels", r, PlanOverlay{}, {"areas", "labels"}, o.style);
    struct Placed {
        double x0, y0, x1, y1;
        std::string text;
    };
    std::vector<Placed> boxes;
    for (const DrawOp &op : c.opsIn("labels")) {
        if (op.kind != DrawOp::Kind::kText) {
            continue;
        }
        EXPECT_GE(op.textStyle.size * 72.0 / 96.0, 6.0 - 1e-9) << op.text << ": under 6 pt";
        const TextExtent e = measureText(op.text, op.textStyle);
        const Point2 f = v.toFigure(op.points.at(0));
        boxes.push_back({f.x - e.width / 2, f.y - e.height / 2, f.x + e.width / 2, f.y + e.height / 2, op.text});
        EXPECT_GE(boxes.back().y0, -1e-9);
        EXPECT_LE(boxes.back().y1, v.mapFrameBottom() + 1e-9) << "numbers stay on the map";
    }
    for (size_t a = 0; a < boxes.size(); ++a) {
        for (size_t b = a + 1; b < boxes.size(); ++b) {
            const bool overlap = boxes[a].x0 < boxes[b].x1 && boxes[b].x0 < boxes[a].x1 && boxes[a].y0 < boxes[b].y1 &&
                                 boxes[b].y0 < boxes[a].y1;
            EXPECT_FALSE(overlap) << boxes[a].text << " and " << boxes[b].text;
        }
    }
    // Crowded, not emptied: a good share is numbered, some at the fallback size, the largest rooms first.
    EXPECT_GE(boxes.size(), 60U);
    EXPECT_LT(boxes.size(), 200U);
    EXPECT_TRUE(std::any_of(boxes.begin(), boxes.end(), [](const Placed &p) { return p.text == "0"; }));
    const auto ops = c.opsIn("labels");
    EXPECT_TRUE(std::any_of(ops.begin(), ops.end(), [&](const DrawOp &op) {
        return op.kind == DrawOp::Kind::kText && op.textStyle.size < o.style.label.size;
    })) << "some numbers fall back to 6 pt";
    // With room to spare (no --width: 1 unit per cell) every number is drawn at full size.
    FigureOptions wide = optionsFor("paper");
    RecordingCanvas all(figureView(r, wide));
    drawLayer(all, "labels", r, PlanOverlay{}, {"areas", "labels"}, wide.style);
    size_t texts = 0;
    for (const DrawOp &op : all.opsIn("labels")) {
        if (op.kind == DrawOp::Kind::kText) {
            ++texts;
            EXPECT_EQ(op.textStyle.size, wide.style.label.size);
        }
    }
    EXPECT_EQ(texts, 200U);
}

TEST(RenderLayers, TheLegendSaysHowManyCrowdedNumbersAreLeftOut) {
    const PipelineResult r = manySmallRooms();
    FigureOptions o = optionsFor("paper");
    o.width = parseLength("3.5in", "--width");
    o.layers = {"areas", "labels", "legend"};
    const View v = figureView(r, o);
    RecordingCanvas c(v);
    const size_t dropped = drawLabels(c, r.areaGraph, o.style);
    size_t texts = 0;
    for (const DrawOp &op : c.ops) {
        texts += op.kind == DrawOp::Kind::kText ? 1 : 0;
    }
    EXPECT_GT(dropped, 0U);
    EXPECT_EQ(dropped + texts, 200U) << "every number is drawn or counted as left out";
    EXPECT_EQ(labelsOmitted(v, r.areaGraph, o.style), dropped);
    // The figure's legend gives the count of its own frame (its row can change the frame: settled in rounds).
    const std::string svg = renderFigure(Format::kSvg, r, PlanOverlay{}, o);
    const size_t at = svg.find(" area numbers omitted (crowded)");
    ASSERT_NE(at, std::string::npos) << "the legend says numbers are left out";
    const size_t start = svg.rfind('>', at) + 1;
    const long said = std::stol(svg.substr(start, at - start));
    EXPECT_GT(said, 0);
    EXPECT_LE(said, 200);
    PlanOverlay told;
    told.labelsOmitted = static_cast<size_t>(said);
    EXPECT_EQ(labelsOmitted(figureView(r, o, told), r.areaGraph, o.style), static_cast<size_t>(said))
        << "the count is the one of the frame the figure is drawn in";
    // Room to spare: nothing left out, no such entry; nor without the labels layer.
    FigureOptions wide = optionsFor("paper");
    wide.layers = o.layers;
    EXPECT_EQ(renderFigure(Format::kSvg, r, PlanOverlay{}, wide).find("omitted"), std::string::npos);
    o.layers = {"areas", "legend"};
    EXPECT_EQ(renderFigure(Format::kSvg, r, PlanOverlay{}, o).find("omitted"), std::string::npos);
}

TEST(RenderLayers, TheLegendWrapsAtANarrowFixedWidthInsteadOfBeingCut) {
    const PipelineResult r = manySmallRooms();
    for (const char *position : {"below", "top-right"}) {
        SCOPED_TRACE(position);
        FigureOptions o = optionsFor("paper");
        o.width = parseLength("1.2in", "--width");
        o.layers = {"areas", "labels", "legend", "scalebar"};
        o.style.legendPosition = position;
        const View v = figureView(r, o);
        RecordingCanvas c(v);
        drawLegend(c, r, PlanOverlay{}, o.layers, o.style);
        int texts = 0;
        bool wrapped = false;
        for (const DrawOp &op : c.ops) {
            if (op.kind != DrawOp::Kind::kText) {
                continue;
            }
            ++texts;
            const double x = v.toFigure(op.points.at(0)).x;
            EXPECT_GE(x, 0.0) << op.text;
            EXPECT_LE(x + measureText(op.text, op.textStyle).width, v.width + 0.5) << "cut: " << op.text;
            wrapped = wrapped || (op.text.rfind("areas (", 0) == 0 && op.text.find(')') == std::string::npos);
        }
        EXPECT_GT(texts, 1);
        EXPECT_TRUE(wrapped) << "the areas entry is wider than 1.2 in and wraps";
    }
}

TEST(RenderLayers, TopologyTellsDeadEndsFromJunctionEdges) {
    const PipelineResult r = twoRooms();
    const Style s = loadStyle("paper");
    RecordingCanvas c(figureView(r, optionsFor("paper")));
    drawTopology(c, r.voronoi.graph, s);
    int junction = 0;
    int deadEnd = 0;
    int hollow = 0;
    int solid = 0;
    for (const DrawOp &op : c.ops) {
        if (op.kind == DrawOp::Kind::kPolyline) {
            junction += op.stroke == s.topoJunction ? 1 : 0;
            deadEnd += op.stroke == s.topoDeadEnd ? 1 : 0;
        } else if (op.kind == DrawOp::Kind::kCircle) {
            (op.stroke.visible() ? hollow : solid) += 1;
        }
    }
    EXPECT_EQ(junction, 1);
    EXPECT_EQ(deadEnd, 3);
    EXPECT_FALSE(s.topoJunction == s.topoDeadEnd);
    EXPECT_EQ(hollow, 3) << "dead-end vertices";
    EXPECT_EQ(solid, 1) << "vertex 0 has degree 3; vertex 1 degree 2 is not marked";
}

TEST(RenderLayers, AreasGetDistinctColoursAndHoles) {
    const PipelineResult r = twoRooms();
    const Style s = loadStyle("paper");
    RecordingCanvas c(figureView(r, optionsFor("paper")));
    drawAreas(c, r.areaGraph, s);
    ASSERT_EQ(c.ops.size(), 2U);
    EXPECT_EQ(c.ops[0].holes, 1U);
    EXPECT_FALSE(c.ops[0].fill.color == c.ops[1].fill.color);
}

TEST(RenderLayers, LabelsSitAtLabelPointsAndNeverOverlap) {
    PipelineResult r = twoRooms();
    const Style s = loadStyle("paper");
    const View v = figureView(r, optionsFor("paper"));
    {
        RecordingCanvas c(v);
        drawLabels(c, r.areaGraph, s);
        ASSERT_EQ(c.ops.size(), 2U);
        for (const DrawOp &op : c.ops) {
            const Area &a = r.areaGraph.areas[static_cast<size_t>(std::stoi(op.text))];
            EXPECT_EQ(op.points[0], a.labelPoint);
        }
    }
    // Twelve areas whose label points crowd into one spot.
    r.areaGraph.areas.clear();
    for (int i = 0; i < 12; ++i) {
        Area a;
        a.id = 100 + i;
        a.cells = 1000 - i;
        a.labelPoint = {28.0 + (i % 4), 18.0 + (i / 4)};
        r.areaGraph.areas.push_back(a);
    }
    FigureOptions o = optionsFor("paper");
    o.scale = 8.0;
    RecordingCanvas c(figureView(r, o));
    drawLabels(c, r.areaGraph, s);
    struct B {
        double x0, y0, x1, y1;
    };
    std::vector<B> boxes;
    for (const DrawOp &op : c.ops) {
        if (op.kind != DrawOp::Kind::kText) {
            continue;
        }
        const TextExtent e = measureText(op.text, op.textStyle);
        const Point2 f = c.view().toFigure(op.points[0]);
        boxes.push_back({f.x - e.width / 2, f.y - e.height / 2, f.x + e.width / 2, f.y + e.height / 2});
    }
    ASSERT_EQ(boxes.size(), 12U);
    ASSERT_LT(c.view().mapFrameBottom(), c.view().height) << "paper puts a legend strip under the map";
    for (const B &b : boxes) {
        EXPECT_LE(b.y1, c.view().mapFrameBottom()) << "a label in the legend strip";
    }
    for (size_t i = 0; i < boxes.size(); ++i) {
        for (size_t j = i + 1; j < boxes.size(); ++j) {
            const bool overlap = boxes[i].x0 < boxes[j].x1 && boxes[j].x0 < boxes[i].x1 && boxes[i].y0 < boxes[j].y1 &&
                                 boxes[j].y0 < boxes[i].y1;
            EXPECT_FALSE(overlap) << i << " and " << j;
        }
    }
}

TEST(RenderLayers, PlanLayersAreEmptyWithoutAPlan) {
    const PipelineResult r = twoRooms();
    const Style s = loadStyle("debug");
    RecordingCanvas c(figureView(r, optionsFor("debug")));
    drawPaths(c, PlanOverlay{}, s);
    drawPassageGraph(c, PlanOverlay{}, s);
    for (const DrawOp &op : c.ops) {
        EXPECT_TRUE(op.points.empty()) << "an empty overlay draws nothing visible";
    }
    EXPECT_FALSE(layerHasContent("paths", r, PlanOverlay{}));
    EXPECT_TRUE(layerHasContent("paths", r, somePlan()));
    RecordingCanvas c2(figureView(r, optionsFor("debug")));
    drawPaths(c2, somePlan(), s);
    EXPECT_FALSE(c2.ops.empty());
}

TEST(RenderLayers, ScalebarUsesARoundLengthInMetres) {
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("paper");
    o.scale = 10.0; // 600 units wide, 0.05 m a cell -> 200 units per metre; 20 % = 0.6 m -> 50 cm
    RecordingCanvas c(figureView(r, o));
    drawScalebar(c, r.grid.meta, r, PlanOverlay{}, {"scalebar"}, o.style);
    std::vector<std::string> texts;
    for (const DrawOp &op : c.ops) {
        if (op.kind == DrawOp::Kind::kText) {
            texts.push_back(op.text);
        }
    }
    ASSERT_EQ(texts.size(), 1U);
    EXPECT_EQ(texts[0], "50 cm");
}

// ---- frames ----

TEST(RenderFigure, FrameFollowsScaleDpiCropAndFixedSize) {
    PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("paper");
    o.layers = {"map", "areas"};
    View v = figureView(r, o);
    EXPECT_EQ(v.width, 60);
    EXPECT_EQ(v.height, 40);
    // Legend and scalebar go into a strip under the map: taller figure, same map frame.
    o.layers = {"map", "areas", "legend", "scalebar"};
    const View withStrip = figureView(r, o);
    EXPECT_GT(withStrip.height, 40 + 10);
    EXPECT_EQ(withStrip.mapFrameBottom(), 40);
    EXPECT_DOUBLE_EQ(withStrip.scale, v.scale);
    // The legend is never cut: a 60-unit map gets a frame as wide as its widest entry, the map centred in it.
    const double need = legendMinWidth(r, PlanOverlay{}, o.layers, o.style);
    EXPECT_GT(need, 60.0);
    EXPECT_EQ(withStrip.width, static_cast<int>(std::ceil(need)));
    EXPECT_NEAR(withStrip.toFigure({30, 20}).x, withStrip.width / 2.0, 0.5);
    EXPECT_EQ(withStrip.originPx.y, v.originPx.y);
    o.layers = {"map", "areas"};
    o.scale = 2.5;
    o.dpi = 192;
    v = figureView(r, o);
    EXPECT_EQ(v.width, 150);
    EXPECT_EQ(v.rasterWidth(), 300);
    o = optionsFor("test");
    v = figureView(r, o);
    EXPECT_EQ(v.width, 640);
    EXPECT_EQ(v.height, 400);
    // Crop: the mapped region is x 20..40, y 10..30 plus a 0.25 m (5 cell) margin.
    r.voronoi.boundary = {{{20, 10}, {40, 10}, {40, 30}, {20, 30}}};
    o = optionsFor("paper");
    o.layers = {"map"};
    o.style.cropMarginM = 0.25;
    o.crop = true;
    v = figureView(r, o);
    EXPECT_EQ(v.width, 30);
    EXPECT_EQ(v.height, 30);
    EXPECT_EQ(v.originPx, (Point2{15, 5}));
    o.scale = 5000;
    EXPECT_NE(expectUsageError([&] { figureView(r, o); }).find("--scale"), std::string::npos);
}

TEST(RenderFigure, UnknownLayerAndFormatNamesAreUsageErrors) {
    FigureOptions o = optionsFor("paper");
    o.layers = splitList("map, areas,rooms,,labels,walls");
    o.formats = splitList("png,jpeg");
    const std::string msg = expectUsageError([&] { validateFigureOptions(o); });
    EXPECT_NE(msg.find("'rooms'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'walls'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'jpeg'"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("'map'"), std::string::npos) << msg;
}

// ---- backends ----

TEST(RenderFigure, SvgHasEveryLayerAsAnInkscapeLayer) {
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("debug");
    const std::string svg = renderFigure(Format::kSvg, r, somePlan(), o);
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(svg.c_str())) << svg.substr(0, 400);
    pugi::xml_node root = doc.child("svg");
    ASSERT_TRUE(root);
    EXPECT_STREQ(root.attribute("xmlns:inkscape").value(), "http://www.inkscape.org/namespaces/inkscape");
    std::vector<std::string> found;
    for (pugi::xml_node g : root.children("g")) {
        EXPECT_STREQ(g.attribute("inkscape:groupmode").value(), "layer");
        EXPECT_STREQ(g.attribute("inkscape:label").value(), g.attribute("id").value());
        found.emplace_back(g.attribute("id").value());
    }
    EXPECT_EQ(found, layerNames());
    // Only the map and the per-cell error classes are rasters; everything else is vector.
    int images = 0;
    for (pugi::xpath_node n : doc.select_nodes("//image")) {
        ++images;
        const std::string parent = n.node().parent().attribute("id").value();
        EXPECT_TRUE(parent == "map" || parent == "errors") << parent;
        EXPECT_EQ(std::string(n.node().attribute("xlink:href").value()).rfind("data:image/png;base64,", 0), 0U);
    }
    EXPECT_EQ(images, 2);
    EXPECT_EQ(doc.select_nodes("//g[@id='errors']/path").size(), 1U) << "the ground-truth room outline";
    EXPECT_GE(doc.select_nodes("//g[@id='areas']/path").size(), 2U);
    EXPECT_GE(doc.select_nodes("//g[@id='labels']/text").size(), 2U);
    EXPECT_GE(doc.select_nodes("//g[@id='topology']/path").size(), 4U);
}

TEST(RenderFigure, PdfIsAPdf) {
    const PipelineResult r = twoRooms();
    const std::string pdf = renderFigure(Format::kPdf, r, somePlan(), optionsFor("paper"));
    ASSERT_GT(pdf.size(), 500U);
    EXPECT_EQ(pdf.rfind("%PDF-", 0), 0U);
    const std::string tail = pdf.substr(pdf.size() - 16);
    EXPECT_NE(tail.find("%%EOF"), std::string::npos);
    EXPECT_NE(pdf.find("/Font"), std::string::npos) << "labels are real text with an embedded font";
}

TEST(RenderFigure, IndexedRasterDrawsAsItsRgbaForm) {
    // The map and errors layers hand the canvas one palette index a cell; each backend shows the same pixels as
    // the RGBA form (index past the palette: transparent).
    RasterImage indexed;
    indexed.width = 6;
    indexed.height = 4;
    indexed.palette = {Color{250, 10, 10, 255}, Color{10, 10, 250, 128}};
    RasterImage rgba = indexed;
    rgba.palette.clear();
    for (int i = 0; i < 24; ++i) {
        const auto k = static_cast<uint8_t>(i % 3);
        indexed.index.push_back(k);
        const Color c = k < 2 ? indexed.palette[k] : Color{0, 0, 0, 0};
        rgba.rgba.insert(rgba.rgba.end(), {c.r, c.g, c.b, c.a});
    }
    const RasterImage viaPng = decodePng(encodePng(indexed), "indexed");
    EXPECT_EQ(viaPng.rgba, rgba.rgba);
    View v;
    v.width = 6;
    v.height = 4;
    for (Format f : {Format::kPng, Format::kSvg}) {
        auto a = makeCanvas(f, v, Color{0, 0, 0, 0});
        auto b = makeCanvas(f, v, Color{0, 0, 0, 0});
        a->image(indexed, {0.0, 0.0}, 1.0);
        b->image(rgba, {0.0, 0.0}, 1.0);
        const std::string ia = a->finish();
        const std::string ib = b->finish();
        if (f == Format::kPng) {
            EXPECT_EQ(decodePng(ia, "a").rgba, decodePng(ib, "b").rgba);
        } else {
            EXPECT_NE(ia.find("data:image/png;base64,"), std::string::npos);
        }
    }
}

TEST(RenderFigure, PngMatchesTheFrameAndLayersStack) {
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("paper");
    o.scale = 4.0;
    const View v = figureView(r, o, somePlan());
    const RasterImage fig = decodePng(renderFigure(Format::kPng, r, somePlan(), o), "figure");
    EXPECT_EQ(fig.width, v.rasterWidth());
    EXPECT_EQ(fig.height, v.rasterHeight());
    EXPECT_EQ(opaquePixels(fig), long(fig.width) * fig.height) << "opaque background";
    const RasterImage map = decodePng(renderLayerPng("map", r, somePlan(), o), "map");
    EXPECT_EQ(map.width, fig.width);
    EXPECT_EQ(opaquePixels(map), long(60 * 4) * (40 * 4)) << "the map covers its frame, not the legend strip";
    // A wall pixel is dark, a free one white.
    auto px = [&](const RasterImage &img, int x, int y) {
        return img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
    };
    EXPECT_LT(px(map, 4 * 30 + 2, 4 * 5 + 2), 60) << "a wall inside the mapped region stays dark";
    EXPECT_LT(px(map, 1, 1), 60) << "the outer wall is within the wall band of free space: a wall";
    EXPECT_GT(px(map, 4 * 20 + 2, 4 * 5 + 2), 250);
    // Each class in its one colour: cells the pipeline calls outside, whatever the map has there.
    PipelineResult outside = r;
    const Color want = mapClassColor(o.style, CellClass::kOutside);
    for (int y = 0; y < 40; ++y) {
        outside.cells.cells[static_cast<size_t>(y) * 60] = CellClass::kOutside;
        outside.cells.cells[static_cast<size_t>(y) * 60 + 10] = CellClass::kOutside;
    }
    const RasterImage veiled = decodePng(renderLayerPng("map", outside, somePlan(), o), "map");
    for (int x : {1, 4 * 10 + 1}) {
        const size_t i = (static_cast<size_t>(4 * 20 + 1) * veiled.width + x) * 4;
        EXPECT_EQ(veiled.rgba[i], want.r) << "x " << x << ": an occupied and a free cell called outside look alike";
        EXPECT_EQ(veiled.rgba[i + 1], want.g);
        EXPECT_EQ(veiled.rgba[i + 2], want.b);
    }
    EXPECT_NE(want, o.style.mapOccupied);
    EXPECT_NE(want, o.style.mapUnknown);
    EXPECT_NE(want, o.style.mapFree);
    const RasterImage passages = decodePng(renderLayerPng("passages", r, somePlan(), o), "passages");
    EXPECT_GT(opaquePixels(passages), 0);
    EXPECT_LT(opaquePixels(passages), long(fig.width) * fig.height / 4) << "transparent background";
    const RasterImage none = decodePng(renderLayerPng("paths", r, PlanOverlay{}, o), "paths");
    EXPECT_EQ(opaquePixels(none), 0);
}

TEST(RenderFigure, WriteFiguresWritesEveryFileAtomically) {
    TempDir d;
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("debug");
    const std::vector<std::string> written = writeFigures(r, PlanOverlay{}, o, d.path.string());
    for (const char *f : {"figure.png", "figure.svg", "figure.pdf"}) {
        EXPECT_TRUE(fs::is_regular_file(d.path / f)) << f;
        EXPECT_NE(std::find(written.begin(), written.end(), f), written.end());
    }
    for (const std::string &l : layerNames()) {
        // A layer PNG is written exactly when the layer draws something (the report offers no empty toggle).
        const fs::path p = d.path / "layers" / (l + ".png");
        const bool content = layerHasContent(l, r, PlanOverlay{});
        ASSERT_EQ(fs::is_regular_file(p), content) << p;
        if (content) {
            const RasterImage img = decodePng(readFile(p.string()), p.string());
            EXPECT_GT(opaquePixels(img), 0) << l;
        }
    }
    for (const auto &e : fs::recursive_directory_iterator(d.path)) {
        EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos) << e.path();
    }
    EXPECT_EQ(writeOverview(r, optionsFor("paper"), d.path.string()), "overview.png");
    EXPECT_TRUE(fs::is_regular_file(d.path / "overview.png"));
    // Only the chosen formats.
    TempDir d2;
    o.formats = {"svg"};
    EXPECT_EQ(writeFigures(r, PlanOverlay{}, o, d2.path.string()), std::vector<std::string>{"figure.svg"});
    EXPECT_FALSE(fs::exists(d2.path / "layers"));
}

TEST(RenderFigure, OverviewTakenFromFigurePngIsTheSameFile) {
    const PipelineResult r = twoRooms();
    FigureOptions o = optionsFor("paper");
    o.scale = 10.0; // the map wider than the legend: figure.png's frame is the overview's, with a strip below
    o.overview = true;
    ASSERT_TRUE(overviewFromFigurePng(r, PlanOverlay{}, o));
    TempDir d;
    const std::vector<std::string> written = writeFigures(r, PlanOverlay{}, o, d.path.string());
    ASSERT_FALSE(written.empty());
    EXPECT_EQ(written.front(), "overview.png");
    const std::string own = renderOverviewPng(r, o);
    EXPECT_EQ(readFile((d.path / "overview.png").string()), own) << "the same pixels, so the same bytes";
    EXPECT_LT(decodePng(own, "overview").height, decodePng(readFile((d.path / "figure.png").string()), "f").height);
    // Where the frames differ (the legend is wider than a small map) or the layers do not start alike, the
    // overview is drawn on its own: the same file too.
    FigureOptions small = o;
    small.scale = 1.0;
    FigureOptions errorsBetween = o;
    errorsBetween.layers = {"map", "areas", "errors", "passages", "legend"};
    FigureOptions noPng = o;
    noPng.formats = {"svg"};
    for (const FigureOptions *other : {&small, &errorsBetween, &noPng}) {
        EXPECT_FALSE(overviewFromFigurePng(r, PlanOverlay{}, *other));
        TempDir d2;
        const std::vector<std::string> names = writeFigures(r, PlanOverlay{}, *other, d2.path.string());
        EXPECT_NE(std::find(names.begin(), names.end(), "overview.png"), names.end());
        EXPECT_EQ(readFile((d2.path / "overview.png").string()), renderOverviewPng(r, *other));
    }
}

TEST(RenderFigure, RenderingLeavesTheResultUntouched) {
    const PipelineResult r = twoRooms();
    const PipelineResult copy = r;
    for (const char *style : {"paper", "debug", "slides", "test"}) {
        for (Format f : {Format::kPng, Format::kSvg, Format::kPdf}) {
            EXPECT_FALSE(renderFigure(f, r, somePlan(), optionsFor(style)).empty());
        }
    }
    EXPECT_EQ(r.areaGraph, copy.areaGraph);
    EXPECT_EQ(r.voronoi.graph, copy.voronoi.graph);
    EXPECT_EQ(r.grid, copy.grid);
}

TEST(RenderFigure, EmptyResultRendersWithoutCrashing) {
    PipelineResult r;
    r.grid.meta.width = 1;
    r.grid.meta.height = 1;
    r.grid.cells = {Cell::kOccupied};
    for (Format f : {Format::kPng, Format::kSvg, Format::kPdf}) {
        EXPECT_FALSE(renderFigure(f, r, PlanOverlay{}, optionsFor("debug")).empty());
    }
}

} // namespace
} // namespace ag::render

namespace ag::render {
namespace {

// ---- colour vision (issue 15) ----

namespace cvd {

constexpr double kMinLineDeltaE = 20.0; ///< CIE76, worst of normal / deuteranopia / protanopia / tritanopia
constexpr double kMinFillDeltaE = 15.0;

struct LineRole {
    std::string name;
    Stroke stroke;
};

bool on(const std::vector<std::string> &layers, const std::string &l) {
    return std::find(layers.begin(), layers.end(), l) != layers.end();
}

/// The coloured lines that can be seen together in one figure of `layers`.
std::vector<LineRole> lineRoles(const Style &s, const std::vector<std::string> &layers) {
    std::vector<LineRole> out;
    if (on(layers, "voronoi")) {
        out.push_back({"voronoi", s.voronoi});
    }
    if (on(layers, "topology")) {
        out.push_back({"topology junction", s.topoJunction});
        out.push_back({"topology dead end", s.topoDeadEnd});
    }
    if (on(layers, "boundary")) {
        out.push_back({"boundary", s.boundary});
    }
    if (on(layers, "alpha-rooms")) {
        out.push_back({"alpha-room outline", s.roomOutline});
    }
    if (on(layers, "errors")) {
        out.push_back({"ground-truth outline", s.gtOutline});
    }
    if (on(layers, "passages")) {
        out.push_back({"passages", s.passage.line});
    }
    if (on(layers, "passage-graph")) {
        out.push_back({"passage graph", s.passageGraphEdge});
    }
    if (on(layers, "paths")) {
        for (size_t i = 0; i < s.pathPalette.size(); ++i) {
            Stroke st = s.path.line;
            st.color = s.pathPalette[i];
            out.push_back({"path " + std::to_string(i + 1), st});
        }
    }
    return out;
}

/// A 6 x 6 grid of areas, each joined to its 4-neighbours by a passage, for the colouring to fill.
AreaGraph gridGraph() {
    AreaGraph g;
    const int n = 6;
    g.areas.resize(static_cast<size_t>(n * n));
    for (int i = 0; i < n * n; ++i) {
        g.areas[static_cast<size_t>(i)].id = i;
    }
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const int i = y * n + x;
            if (x + 1 < n) {
                g.passages.push_back({static_cast<int32_t>(g.passages.size()), {}, i, i + 1, {}, 1.0});
            }
            if (y + 1 < n) {
                g.passages.push_back({static_cast<int32_t>(g.passages.size()), {}, i, i + n, {}, 1.0});
            }
        }
    }
    return g;
}

} // namespace cvd

TEST(RenderColourVision, SimulationKeepsGreysAndMovesRedAndGreenTogether) {
    for (Vision v : allVisions()) {
        for (uint8_t k : {0, 128, 255}) {
            const Color grey = simulateVision(Color{k, k, k, 255}, v);
            EXPECT_NEAR(grey.r, k, 2) << visionName(v);
            EXPECT_NEAR(grey.g, k, 2) << visionName(v);
            EXPECT_NEAR(grey.b, k, 2) << visionName(v);
        }
    }
    const Color red{204, 51, 17, 255};
    const Color green{17, 136, 51, 255};
    EXPECT_GT(deltaE(red, green), 60.0);
    // Red and green move towards each other for red-green deficiencies, not for tritanopia.
    for (Vision v : {Vision::kDeuteranopia, Vision::kProtanopia}) {
        EXPECT_LT(deltaE(simulateVision(red, v), simulateVision(green, v)), deltaE(red, green) * 0.6) << visionName(v);
    }
    EXPECT_GT(deltaE(simulateVision(red, Vision::kTritanopia), simulateVision(green, Vision::kTritanopia)), 40.0);
    EXPECT_NEAR(deltaE(Color{0, 0, 0, 255}, Color{255, 255, 255, 255}), 100.0, 0.1);
}

// Every shipped style, as `run` (its layers + errors, no paths) and `plan` (its layers + paths + passage graph, no
// errors) draw it:
// lines that share a figure and the same kind of pattern (both solid or both dashed) differ by ΔE >= 20 under
// normal vision, deuteranopia, protanopia and tritanopia; the fills the colouring gives to neighbouring areas
// differ by ΔE >= 15; the three error classes differ by ΔE >= 20.
TEST(RenderColourVision, ShippedStylesStayDistinctUnderColourBlindness) {
    for (const std::string &name : builtinStyleNames()) {
        const Style s = loadStyle(name);
        // `run` draws no paths, `plan` no errors.
        std::vector<std::string> runLayers;
        std::vector<std::string> planLayers;
        for (const std::string &l : s.layers) {
            if (l != "paths") {
                runLayers.push_back(l);
            }
            if (l != "errors") {
                planLayers.push_back(l);
            }
        }
        runLayers.push_back("errors");
        planLayers.push_back("paths");
        planLayers.push_back("passage-graph");
        for (const auto &layers : {runLayers, planLayers}) {
            const std::vector<cvd::LineRole> roles = cvd::lineRoles(s, layers);
            for (size_t i = 0; i < roles.size(); ++i) {
                for (size_t j = i + 1; j < roles.size(); ++j) {
                    const cvd::LineRole &a = roles[i];
                    const cvd::LineRole &b = roles[j];
                    if (!a.stroke.visible() || !b.stroke.visible() || a.stroke.dash.empty() != b.stroke.dash.empty()) {
                        continue;
                    }
                    for (Vision v : allVisions()) {
                        const double d = deltaE(simulateVision(over(a.stroke.color, s.mapFree), v),
                                                simulateVision(over(b.stroke.color, s.mapFree), v));
                        EXPECT_GE(d, cvd::kMinLineDeltaE)
                            << name << ": " << a.name << " " << toHex(a.stroke.color) << " vs " << b.name << " "
                            << toHex(b.stroke.color) << " under " << visionName(v);
                    }
                }
            }
        }
        const std::vector<Color> fills = shownFills(s);
        const AreaGraph g = cvd::gridGraph();
        const std::vector<int> col = colourAreas(g, fills);
        auto fill = [&](int area) {
            const int c = col[static_cast<size_t>(area)];
            return c < static_cast<int>(fills.size()) ? fills[static_cast<size_t>(c)]
                                                      : over(paletteColor(s, c), s.mapFree);
        };
        double weakest = 1e9;
        for (const Passage &p : g.passages) {
            for (Vision v : allVisions()) {
                const double d = deltaE(simulateVision(fill(p.areaA), v), simulateVision(fill(p.areaB), v));
                weakest = std::min(weakest, d);
                EXPECT_GE(d, cvd::kMinFillDeltaE)
                    << name << ": areas " << p.areaA << " and " << p.areaB << " under " << visionName(v);
            }
        }
        const Color white{255, 255, 255, 255};
        const std::vector<Color> errors = {over(s.errorMerged, white), over(s.errorSplit, white),
                                           over(s.errorOutside, white)};
        for (size_t i = 0; i < errors.size(); ++i) {
            for (size_t j = i + 1; j < errors.size(); ++j) {
                EXPECT_GE(worstDeltaE(errors[i], errors[j]), cvd::kMinLineDeltaE) << name << ": error classes";
            }
        }
        std::cout << name << ": weakest neighbouring fills dE " << weakest << "\n";
    }
}

} // namespace
} // namespace ag::render
