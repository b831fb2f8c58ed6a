// runPipeline on the project's maps and, when present, on ../shared/maps (Bormann benchmark quality and
// the original authors' maps). Quality floors are what the method reaches with default parameters, kept a
// little below the measured means so that a real regression fails.
#include "ag/eval.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"

#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace ag {
namespace {

const std::string kSrc = AG_SOURCE_DIR;
const std::string kShared = kSrc + "/../shared/maps";

std::vector<uint16_t> labelsImage(const AreaGraph &ag) {
    std::vector<uint16_t> out(ag.labels.size(), 0);
    for (size_t i = 0; i < ag.labels.size(); ++i) {
        out[i] = ag.labels[i] < 0 ? 0 : static_cast<uint16_t>(ag.labels[i] + 1);
    }
    return out;
}

SegmentationScore scoreMap(const std::string &mapPath, const std::string &gtPath, PipelineResult *out = nullptr) {
    const Params params;
    const OccupancyGrid g = loadMap(mapPath, params.map);
    BuildContext ctx;
    PipelineResult r = runPipeline(g, params, ctx);
    int w = 0;
    int h = 0;
    const auto gt = loadGreyImage(gtPath, w, h);
    const auto score = scoreSegmentation(gt, labelsImage(r.areaGraph), w, h);
    if (out != nullptr) {
        *out = std::move(r);
    }
    return score;
}

void expectSane(const PipelineResult &r) {
    const AreaGraph &ag = r.areaGraph;
    ASSERT_FALSE(ag.areas.empty());
    for (const Passage &p : ag.passages) {
        EXPECT_NE(p.areaA, p.areaB);
        EXPECT_GE(p.areaA, 0);
        EXPECT_LT(p.areaB, static_cast<int32_t>(ag.areas.size()));
    }
    long labelled = 0;
    for (size_t i = 0; i < ag.labels.size(); ++i) {
        if (ag.labels[i] >= 0) {
            ++labelled;
            EXPECT_EQ(r.clean.grid.cells[i], Cell::kFree);
        }
    }
    EXPECT_GT(labelled, 0.9 * static_cast<double>(r.clean.freeCells) - 1);
}

TEST(PipelineE2E, OfficeMapMatchesItsGroundTruth) {
    PipelineResult r;
    const auto s = scoreMap(kSrc + "/maps/office.yaml", kSrc + "/maps/office_gt.png", &r);
    expectSane(r);
    EXPECT_GE(s.recallPerRoom, 0.95);
    EXPECT_GE(s.precisionPerRoom, 0.95);
}

TEST(PipelineE2E, ClutteredMapMatchesItsGroundTruth) {
    PipelineResult r;
    const auto s = scoreMap(kSrc + "/maps/cluttered.yaml", kSrc + "/maps/cluttered_gt.png", &r);
    expectSane(r);
    EXPECT_GE(s.recallPerRoom, 0.85);
    EXPECT_GE(s.precisionPerRoom, 0.85);
}

TEST(PipelineE2E, BormannBenchmarkQualityWithDefaultParameters) {
    const std::string dir = kShared + "/bormann";
    if (!fs::exists(dir)) {
        GTEST_SKIP() << "../shared/maps/bormann not present (only on the development machines): skipped";
    }
    double sum[2][2] = {{0, 0}, {0, 0}};
    double pixelPrecision[2] = {0, 0};
    double roomF1[2] = {0, 0};
    int n[2] = {0, 0};
    for (const auto &entry : fs::directory_iterator(dir)) {
        const std::string name = entry.path().stem().string();
        if (name.size() < 3 || name.substr(name.size() - 3) != "_gt") {
            continue;
        }
        const std::string base = name.substr(0, name.size() - 3);
        std::string furn = dir + "/" + base + "_furnitures.png";
        if (!fs::exists(furn)) {
            furn = dir + "/" + base.substr(0, base.rfind("_scan")) + "_furnitures.png";
        }
        const std::string variants[2] = {dir + "/" + base + ".png", furn};
        for (int k = 0; k < 2; ++k) {
            ASSERT_TRUE(fs::exists(variants[k])) << variants[k];
            const auto s = scoreMap(variants[k], entry.path().string());
            sum[k][0] += s.recallPerRoom;
            sum[k][1] += s.precisionPerRoom;
            pixelPrecision[k] += s.precisionPixel;
            roomF1[k] += s.roomF1;
            ++n[k];
            RecordProperty(fs::path(variants[k]).stem().string() + "_recall", std::to_string(s.recallPerRoom));
        }
    }
    ASSERT_EQ(n[0], 11);
    ASSERT_EQ(n[1], 11);
    const double plainR = sum[0][0] / n[0];
    const double plainP = sum[0][1] / n[0];
    const double furnR = sum[1][0] / n[1];
    const double furnP = sum[1][1] / n[1];
    std::printf("bormann plain: recall %.3f precision %.3f pixel precision %.3f room F1 %.3f; furnished: recall %.3f "
                "precision %.3f pixel precision %.3f room F1 %.3f\n",
                plainR, plainP, pixelPrecision[0] / n[0], roomF1[0] / n[0], furnR, furnP, pixelPrecision[1] / n[1],
                roomF1[1] / n[1]);
    // Per-neck alpha with wall gaps and strips (issue 13) measures per-room recall / precision 0.972 / 0.933 plain
    // and 0.927 / 0.931 furnished, pixel precision 0.910 / 0.902, room F1 0.886 / 0.831 (the global alpha before it:
    // pixel precision 0.798 / 0.791 and room F1 0.80 / 0.78, per-room recall 0.994 / 0.952). Floors a little below.
    EXPECT_GE(plainR, 0.95);
    EXPECT_GE(plainP, 0.92);
    EXPECT_GE(furnR, 0.91);
    EXPECT_GE(furnP, 0.92);
    EXPECT_GE(pixelPrecision[0] / n[0], 0.90);
    EXPECT_GE(pixelPrecision[1] / n[1], 0.89);
    EXPECT_GE(roomF1[0] / n[0], 0.875);
    EXPECT_GE(roomF1[1] / n[1], 0.82);
}

TEST(PipelineE2E, ARoomOpenFromAStubToAPartitionsEndIsNotPartOfTheCorridor) {
    // lab_c_scan: the room at cells x 222..280 below the corridor (y 290..322) opens over 2.1 m, from the end of a
    // 0.7 m stub of its front wall to the end of the partition on its right. That partition is 2 cells wide and
    // its end row 3: the line's end cell is the extra one, and the partition runs away from the line a cell beside
    // it. Taken as a wall's end, the opening is a wall gap and the room its own area.
    const std::string map = kShared + "/bormann/lab_c_scan.png";
    if (!fs::exists(map)) {
        GTEST_SKIP() << "../shared/maps/bormann not present (only on the development machines): skipped";
    }
    PipelineResult r;
    scoreMap(map, kShared + "/bormann/lab_c_scan_gt.png", &r);
    const int w = r.grid.meta.width;
    auto labelAt = [&](int x, int y) { return r.areaGraph.labels[static_cast<size_t>(y) * w + x]; };
    ASSERT_GE(labelAt(250, 305), 0);
    ASSERT_GE(labelAt(250, 360), 0);
    EXPECT_NE(labelAt(250, 360), labelAt(250, 305));
}

TEST(PipelineE2E, OriginalAuthorsMapsRunSanely) {
    const std::string dir = kShared + "/areagraph/input";
    if (!fs::exists(dir)) {
        GTEST_SKIP() << "../shared/maps/areagraph not present (only on the development machines): skipped";
    }
    int maps = 0;
    for (const auto &entry : fs::directory_iterator(dir)) {
        SCOPED_TRACE(entry.path().string());
        const Params params;
        const OccupancyGrid g = loadMap(entry.path().string(), params.map);
        BuildContext ctx;
        const PipelineResult r = runPipeline(g, params, ctx);
        expectSane(r);
        EXPECT_GE(r.areaGraph.areas.size(), 2u);
        ++maps;
    }
    EXPECT_EQ(maps, 16);
}

} // namespace
} // namespace ag

namespace ag {
namespace {

int32_t labelAt(const PipelineResult &r, int x, int y) {
    return r.areaGraph.labels[static_cast<size_t>(y) * r.areaGraph.meta.width + x];
}

// Public SLAM and simulation maps without ground truth (../shared/maps/ros): what is certain about them.
TEST(PipelineE2E, RosMapsHaveNoCrackPassagesAndKeepWardsOffTheCorridor) {
    const std::string dir = kShared + "/ros";
    if (!fs::exists(dir)) {
        GTEST_SKIP() << "../shared/maps/ros not present (only on the development machines): skipped";
    }
    for (const char *name : {"willow-full-0.05", "hospital", "depot", "warehouse_racks", "bookstore"}) {
        SCOPED_TRACE(name);
        const Params params;
        const OccupancyGrid g = loadMap(dir + "/" + name + ".yaml", params.map);
        BuildContext ctx;
        const PipelineResult r = runPipeline(g, params, ctx);
        expectSane(r);
        for (const Passage &p : r.areaGraph.passages) {
            // A door is at least the narrowest door wide; a contact's width is its border length, at least a cell.
            if (p.kind == PassageKind::kDoor) {
                EXPECT_GE(p.widthM, params.rooms.doorMinWidthM - 1e-9) << "passage " << p.id;
            } else {
                EXPECT_GE(p.widthM, g.meta.resolutionM - 1e-9) << "contact " << p.id;
            }
        }
        if (std::string(name) == "hospital") {
            // The corridor and six wards that open onto it through 1.5 m entrances: seven different areas.
            const int pts[7][2] = {{250, 200}, {60, 480}, {60, 780}, {440, 500}, {440, 750}, {300, 980}, {60, 980}};
            std::vector<int32_t> seen;
            for (const auto &pt : pts) {
                const int32_t l = labelAt(r, pt[0], pt[1]);
                EXPECT_GE(l, 0) << pt[0] << "," << pt[1];
                EXPECT_EQ(std::find(seen.begin(), seen.end(), l), seen.end()) << pt[0] << "," << pt[1];
                seen.push_back(l);
            }
        }
        if (std::string(name) == "warehouse_racks") {
            // Open racking: the aisles are one open floor, not a row of rooms.
            EXPECT_LE(r.areaGraph.areas.size(), 5u);
        }
    }
}

} // namespace
} // namespace ag
