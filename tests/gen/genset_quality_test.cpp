// The pipeline on a small generated subset (one map of each family, seed 1): the CI share of the benchmark
// set that `ag_floorgen --seed 1 --count 200` makes (README, "Segmentation quality"). Floors are kept a little
// below what the method measures on these eight maps, so a real regression fails.
#include "ag/eval.hpp"
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "floorgen.hpp"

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

} // namespace
} // namespace ag
