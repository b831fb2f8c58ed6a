// Golden images: maps/office.yaml through the pipeline, rendered with styles/test.yaml (no text, fixed size),
// compared with tests/golden/*.png. Tolerance: at most 0.5 % of pixels may differ by more than 8 levels in any
// channel. AG_UPDATE_GOLDEN=1 rewrites the goldens; on failure the actual image and a diff image are kept in
// <build>/golden-out/.
#include "ag/errors.hpp"
#include "ag/fs_util.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "ag/render/figure.hpp"

#include <cstdlib>
#include <filesystem>
#include <gtest/gtest.h>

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
