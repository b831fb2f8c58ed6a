// The pipeline on a small generated subset (one map of each family, seed 1): the CI share of the benchmark
// set that `ag_floorgen --seed 1 --count 200` makes (README, "Segmentation quality"). Floors are kept a little
// below what the method measures on these eight maps, so a real regression fails.
#include "ag/eval.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "floorgen.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <gtest/gtest.h>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace ag {
namespace {

TEST(GeneratedSet, EightFamiliesSegmentWithDefaultParameters) {
    const fs::path dir = fs::path(AG_BINARY_DIR) / "genset_quality";
    fs::create_directories(dir);
    double f1 = 0;
    double precision = 0;
    double recall = 0;
    int n = 0;
    for (int i = 0; i < 8; ++i) {
        const floorgen::GeneratedMap gm = floorgen::generate(1, i);
        floorgen::write(gm, dir);
        SCOPED_TRACE(gm.name);
        const Params params;
        const OccupancyGrid g = loadMap((dir / (gm.name + ".yaml")).string(), params.map);
        BuildContext ctx;
        const PipelineResult r = runPipeline(g, params, ctx);
        // A gap narrower than the narrowest door is a wall, never a passage.
        for (const Passage &p : r.areaGraph.passages) {
            // A door is at least the narrowest door wide; a contact's width is its border length, at least a cell.
            if (p.kind == PassageKind::kDoor) {
                EXPECT_GE(p.widthM, params.rooms.doorMinWidthM - 1e-9) << "passage " << p.id;
            } else {
                EXPECT_GE(p.widthM, g.meta.resolutionM - 1e-9) << "contact " << p.id;
            }
        }
        std::vector<uint16_t> labels(r.areaGraph.labels.size(), 0);
        for (size_t k = 0; k < labels.size(); ++k) {
            labels[k] = r.areaGraph.labels[k] < 0 ? 0 : static_cast<uint16_t>(r.areaGraph.labels[k] + 1);
        }
        int w = 0;
        int h = 0;
        const auto gt = loadGreyImage((dir / (gm.name + "_gt.png")).string(), w, h);
        const SegmentationScore s = scoreSegmentation(gt, labels, w, h);
        std::printf("%s: pixel recall %.3f precision %.3f, room F1 %.3f\n", gm.name.c_str(), s.recallPixel,
                    s.precisionPixel, s.roomF1);
        f1 += s.roomF1;
        precision += s.precisionPixel;
        recall += s.recallPixel;
        ++n;
    }
    std::printf("generated subset: pixel recall %.3f precision %.3f, room F1 %.3f\n", recall / n, precision / n,
                f1 / n);
    // Measured 0.918 / 0.866 / 0.762 (per-neck alpha with wall gaps); a little slack for other platforms.
    EXPECT_GE(recall / n, 0.90);
    EXPECT_GE(precision / n, 0.85);
    EXPECT_GE(f1 / n, 0.74);
}

TEST(GeneratedSet, NoDoorRunsAtASlantAcrossTheCorridorOfAnAxisAlignedCubicleFloor) {
    // gen_s2_0006_cubicles: two rows of cubicles on a 1 m corridor, all walls along the axes, 0.025 m cells. The
    // front stubs of the two rows are offset, so a line from a stub's corner above to the corner of a stub below
    // runs through both corners for about a wall's thickness and passes the jamb tests; beyond that it leaves
    // each stub through a face. With rooms.wall_gap_leaves_through_end such lines are no doors: no door of this
    // floor runs at a slant (every door line is within 20 degrees of an axis). Without it several do, and the
    // corridor falls into pieces.
    const fs::path dir = fs::path(AG_BINARY_DIR) / "genset_slant";
    fs::create_directories(dir);
    const floorgen::GeneratedMap gm = floorgen::generate(2, 6);
    ASSERT_EQ(gm.name, "gen_s2_0006_cubicles");
    floorgen::write(gm, dir);
    auto slantedDoors = [&](const Params &params) {
        const OccupancyGrid g = loadMap((dir / (gm.name + ".yaml")).string(), params.map);
        BuildContext ctx;
        const PipelineResult r = runPipeline(g, params, ctx);
        int n = 0;
        for (const Passage &p : r.areaGraph.passages) {
            const double dx = std::abs(p.line.b.x - p.line.a.x);
            const double dy = std::abs(p.line.b.y - p.line.a.y);
            const double deg = std::atan2(std::min(dx, dy), std::max(dx, dy)) * 180.0 / M_PI;
            n += p.kind == PassageKind::kDoor && deg > 20.0;
        }
        return n;
    };
    EXPECT_EQ(slantedDoors(Params{}), 0);
    Params off;
    off.rooms.wallGapLeavesThroughEnd = false;
    EXPECT_GE(slantedDoors(off), 3);
}

} // namespace
} // namespace ag
