// libFuzzer target: small image bytes through the whole pipeline (steps 1-5) and the JSON writer, so
// odd geometry (thin walls, single pixels, open maps) reaches CGAL, the room and the area stages.
#include "ag/map_io.hpp"
#include "ag/pipeline.hpp"
#include "ag/result_json.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    ag::Params params;
    params.map.maxMegapixels = 0.02; // at most ~140 x 140 cells: each run stays in milliseconds
    const std::string bytes(reinterpret_cast<const char *>(data), size);
    ag::fuzz::expectOnlyAgErrors([&] {
        const ag::OccupancyGrid g = ag::decodeMapImage(bytes, "fuzz.pgm", params.map, 0.05, false,
                                                       params.map.occupiedThresh, params.map.freeThresh);
        ag::BuildContext ctx;
        const ag::PipelineResult r = ag::runPipeline(g, params, ctx);
        const std::vector<uint16_t> labels = ag::labelsImage(r.areaGraph);
        (void)ag::dumpJson(ag::areaGraphJson(r, nullptr));
        for (const ag::Passage &ps : r.areaGraph.passages) {
            const int n = static_cast<int>(r.areaGraph.areas.size());
            if (ps.areaA < 0 || ps.areaB < 0 || ps.areaA >= n || ps.areaB >= n) {
                std::fprintf(stderr, "fuzz: passage %d joins invalid areas %d, %d\n", ps.id, ps.areaA, ps.areaB);
                std::abort();
            }
        }
        if (!labels.empty() && labels.size() != g.cells.size()) {
            std::fprintf(stderr, "fuzz: label image size %zu != grid %zu\n", labels.size(), g.cells.size());
            std::abort();
        }
    });
    return 0;
}
