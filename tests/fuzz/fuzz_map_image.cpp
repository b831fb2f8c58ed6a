// libFuzzer target: raw image bytes (PGM, PNG, anything) through the map decoder.
// The first byte picks negate and the thresholds so the classification paths are covered too.
#include "ag/map_io.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (size < 1) {
        return 0;
    }
    ag::MapParams p;
    p.maxMegapixels = 4.0; // keeps runs fast; a header claiming more must be refused cleanly
    const bool negate = (data[0] & 1) != 0;
    const double occ = (data[0] & 2) != 0 ? 0.65 : 0.9;
    const double fr = (data[0] & 4) != 0 ? 0.196 : 0.05;
    const std::string bytes(reinterpret_cast<const char *>(data + 1), size - 1);
    ag::fuzz::expectOnlyAgErrors([&] {
        const ag::OccupancyGrid g = ag::decodeMapImage(bytes, "fuzz.png", p, 0.05, negate, occ, fr);
        const size_t n = static_cast<size_t>(g.meta.width) * static_cast<size_t>(g.meta.height);
        if (g.meta.width <= 0 || g.meta.height <= 0 || g.cells.size() != n || g.grey.size() != n) {
            std::fprintf(stderr, "fuzz: decoded grid is inconsistent (%d x %d, %zu cells, %zu grey)\n", g.meta.width,
                         g.meta.height, g.cells.size(), g.grey.size());
            std::abort();
        }
    });
    return 0;
}
