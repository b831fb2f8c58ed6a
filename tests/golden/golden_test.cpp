// Golden images: maps/office.yaml through the pipeline, rendered with styles/test.yaml (no text, fixed size),
// compared with tests/golden/*.png. Tolerance: at most 0.5 % of pixels may differ by more than 8 levels in any
// channel. AG_UPDATE_GOLDEN=1 rewrites the goldens; on failure the actual image and a diff image are kept in
// <build>/golden-out/.
#include "ag/errors.hpp"
#include "ag/eval.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "ag/render/figure.hpp"
#include "ag/result_json.hpp"

#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>
#include <pugixml.hpp>

namespace ag::render {
namespace {

namespace fs = std::filesystem;

constexpr int kLevelTolerance = 8;
constexpr double kMaxDifferingFraction = 0.005;

const PipelineResult &office() {
    static const PipelineResult r = [] {
        Params p;
        const OccupancyGrid grid = loadMap(AG_SOURCE_DIR "/maps/office.yaml", p.map);
        BuildContext ctx;
        return runPipeline(grid, p, ctx);
    }();
    return r;
}

struct Comparison {
    long differing = 0;
    long total = 0;
    RasterImage diff; ///< the actual image dimmed, differing pixels in magenta
};

Comparison compare(const RasterImage &want, const RasterImage &got) {
    Comparison c;
    c.total = static_cast<long>(got.width) * got.height;
    c.diff = got;
    for (size_t i = 0; i + 3 < got.rgba.size(); i += 4) {
        int worst = 0;
        for (size_t k = 0; k < 4; ++k) {
            worst = std::max(worst, std::abs(int(want.rgba[i + k]) - int(got.rgba[i + k])));
        }
        if (worst > kLevelTolerance) {
            ++c.differing;
            c.diff.rgba[i] = 255;
            c.diff.rgba[i + 1] = 0;
            c.diff.rgba[i + 2] = 255;
        } else {
            for (size_t k = 0; k < 3; ++k) {
                c.diff.rgba[i + k] = static_cast<uint8_t>(128 + got.rgba[i + k] / 2);
            }
        }
        c.diff.rgba[i + 3] = 255;
    }
    return c;
}

void checkGolden(const std::string &name, const std::string &png) {
    const std::string goldenPath = AG_SOURCE_DIR "/tests/golden/" + name + ".png";
    const char *update = std::getenv("AG_UPDATE_GOLDEN");
    if (update != nullptr && std::string(update) == "1") {
        writeFileAtomic(goldenPath, png);
        GTEST_SKIP() << "rewrote " << goldenPath;
    }
    ASSERT_TRUE(fs::is_regular_file(goldenPath)) << goldenPath << " is missing; run with AG_UPDATE_GOLDEN=1";
    const RasterImage want = decodePng(readFile(goldenPath), goldenPath);
    const RasterImage got = decodePng(png, name);
    const std::string outDir = AG_BINARY_DIR "/golden-out";
    ASSERT_EQ(got.width, want.width) << name;
    ASSERT_EQ(got.height, want.height) << name;
    const Comparison c = compare(want, got);
    const double fraction = static_cast<double>(c.differing) / static_cast<double>(std::max(1L, c.total));
    if (fraction > kMaxDifferingFraction) {
        ensureDir(outDir);
        writeFileAtomic(outDir + "/" + name + ".actual.png", png);
        writeFileAtomic(outDir + "/" + name + ".diff.png", encodePng(c.diff));
    }
    EXPECT_LE(fraction, kMaxDifferingFraction)
        << name << ": " << c.differing << " of " << c.total << " pixels differ by more than " << kLevelTolerance
        << " levels; see " << outDir << "/" << name << ".{actual,diff}.png (AG_UPDATE_GOLDEN=1 to accept)";
}

TEST(Golden, OfficeAllGeometryLayers) {
    FigureOptions o;
    o.style = loadStyle("test");
    checkGolden("office_test", renderFigure(Format::kPng, office(), PlanOverlay{}, o));
}

TEST(Golden, OfficeAreasAndPassagesCropped) {
    FigureOptions o;
    o.style = loadStyle("test");
    o.layers = {"map", "areas", "passages"};
    o.crop = true;
    checkGolden("office_areas_crop", renderFigure(Format::kPng, office(), PlanOverlay{}, o));
}

/// office's segmentation, damaged so that every error class shows (office itself is segmented without error),
/// against maps/office_gt.png: the `errors` layer's data. The areas of passage 0 are given one label (a merge),
/// the left half of the largest area another (a split), and every wall cell next to free space a third (cells
/// outside every room).
PlanOverlay officeErrors() {
    int w = 0;
    int h = 0;
    const std::vector<uint8_t> gt = loadGreyImage(AG_SOURCE_DIR "/maps/office_gt.png", w, h);
    const AreaGraph &g = office().areaGraph;
    std::vector<uint16_t> labels = labelsImage(g);
    const auto a = static_cast<uint16_t>(g.passages.at(0).areaA + 1);
    const auto b = static_cast<uint16_t>(g.passages.at(0).areaB + 1);
    size_t largest = 0;
    for (size_t i = 0; i < g.areas.size(); ++i) {
        largest = g.areas[i].cells > g.areas[largest].cells ? i : largest;
    }
    const auto big = static_cast<uint16_t>(largest + 1);
    const double mid = g.areas[largest].labelPoint.x;
    for (int y = 1; y + 1 < h; ++y) {
        for (int x = 1; x + 1 < w; ++x) {
            uint16_t &l = labels[static_cast<size_t>(y) * w + x];
            if (l == b) {
                l = a;
            } else if (l == big && x < mid) {
                l = 60000;
            } else if (l == 0 && labels[static_cast<size_t>(y) * w + x + 1] != 0 &&
                       labels[static_cast<size_t>(y) * w + x + 1] != 60001) {
                l = 60001;
            }
        }
    }
    PlanOverlay ov;
    ov.errors = classifyErrors(groundTruthFromGrey(gt, w, h), labels);
    return ov;
}

TEST(Golden, OfficeErrorsAgainstGroundTruth) {
    FigureOptions o;
    o.style = loadStyle("test");
    o.layers = {"map", "areas", "errors", "passages"};
    const PlanOverlay ov = officeErrors();
    ASSERT_FALSE(ov.errors.rooms.empty());
    EXPECT_EQ(ov.errors.mergedRooms, 2);
    EXPECT_GE(ov.errors.splitRooms, 1);
    EXPECT_GT(ov.errors.outsidePixels, 0);
    checkGolden("office_errors", renderFigure(Format::kPng, office(), ov, o));
}

TEST(Golden, OfficeAtThreePointFiveInches) {
    FigureOptions o;
    o.style = loadStyle("test");
    o.width = parseLength("3.5in", "--width");
    const std::string png = renderFigure(Format::kPng, office(), PlanOverlay{}, o);
    const RasterImage img = decodePng(png, "3.5in");
    EXPECT_EQ(img.width, 336) << "3.5 in at 96 dpi";
    checkGolden("office_3_5in", png);
}

/// A length attribute in SVG user units ("12.5"); -1 if absent.
double svgNumber(const pugi::xml_node &n, const char *attr) {
    const pugi::xml_attribute a = n.attribute(attr);
    return a ? std::stod(a.value()) : -1.0;
}

// A figure sized for a column with every layer of the paper style on (ids too, errors and a plan): no text under
// 6 pt and no line under 0.25 pt at its final size, read from the SVG itself.
TEST(Golden, ColumnFigureHasNoTinyTextOrHairlines) {
    FigureOptions o;
    o.style = loadStyle("paper");
    o.style.ids = true;
    o.layers = layerNames();
    o.width = parseLength("3.5in", "--width");
    PlanOverlay ov = officeErrors();
    const AreaGraph &g = office().areaGraph;
    ASSERT_GE(g.passages.size(), 2U);
    ov.paths = {{g.passages[0].center, g.passages[1].center}};
    ov.names = {"grid A*"};
    ov.passageVertices = {g.passages[0].center, g.passages[1].center};
    ov.passageEdges = {{g.passages[0].center, g.passages[1].center}};
    const std::string svg = renderFigure(Format::kSvg, office(), ov, o);
    pugi::xml_document doc;
    ASSERT_TRUE(doc.load_string(svg.c_str()));
    const pugi::xml_node root = doc.child("svg");
    // User units to points: the figure is width user units of 1/96 in (the viewBox matches the size).
    const double width = svgNumber(root, "width");
    EXPECT_NEAR(width * 72.0 / 96.0, 252.0, 0.75) << "3.5 in = 252 pt";
    const std::string viewBox = root.attribute("viewBox").value();
    EXPECT_EQ(viewBox, "0 0 " + std::string(root.attribute("width").value()) + " " +
                           std::string(root.attribute("height").value()));
    const double ptPerUnit = 72.0 / 96.0;
    int texts = 0;
    int strokes = 0;
    for (pugi::xpath_node x : doc.select_nodes("//*[@font-size]")) {
        ++texts;
        const double pt = svgNumber(x.node(), "font-size") * ptPerUnit;
        EXPECT_GE(pt, 6.0 - 1e-9) << x.node().child_value() << " in " << x.node().parent().attribute("id").value();
    }
    for (pugi::xpath_node x : doc.select_nodes("//*[@stroke-width]")) {
        ++strokes;
        const double pt = svgNumber(x.node(), "stroke-width") * ptPerUnit;
        EXPECT_GE(pt, 0.25 - 1e-9) << "line in " << x.node().parent().attribute("id").value();
    }
    EXPECT_GT(texts, 10) << "labels, ids, legend, scalebar";
    EXPECT_GT(strokes, 10);
}

TEST(Golden, ComparisonCatchesAChange) {
    // The check itself must be able to fail: a figure without the areas layer is not the golden.
    FigureOptions o;
    o.style = loadStyle("test");
    const RasterImage full = decodePng(renderFigure(Format::kPng, office(), PlanOverlay{}, o), "full");
    o.layers = {"map", "passages"};
    const RasterImage partial = decodePng(renderFigure(Format::kPng, office(), PlanOverlay{}, o), "partial");
    const Comparison c = compare(full, partial);
    EXPECT_GT(static_cast<double>(c.differing) / static_cast<double>(c.total), kMaxDifferingFraction);
}

} // namespace
} // namespace ag::render
