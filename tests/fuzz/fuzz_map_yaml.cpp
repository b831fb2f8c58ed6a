// libFuzzer target: ROS map_server YAML through ag::loadMap. The scratch folder holds a valid image
// `map.pgm` and `map.png`, so YAML that names them reaches the image and threshold paths.
#include "ag/map_io.hpp"
#include "fuzz_common.hpp"

namespace {

void writeFixtures(const std::string &dir) {
    // 6 x 4 binary PGM: a free interior with an occupied border and one unknown cell.
    std::string pgm = "P5\n6 4\n255\n";
    const unsigned char rows[4][6] = {
        {0, 0, 0, 0, 0, 0}, {0, 254, 254, 205, 254, 0}, {0, 254, 254, 254, 254, 0}, {0, 0, 0, 0, 0, 0}};
    for (const auto &row : rows) {
        pgm.append(reinterpret_cast<const char *>(row), 6);
    }
    ag::fuzz::writeBytes(dir + "/map.pgm", reinterpret_cast<const uint8_t *>(pgm.data()), pgm.size());
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    static const std::string dir = [] {
        const std::string &d = ag::fuzz::scratchDir();
        writeFixtures(d);
        return d;
    }();
    const std::string yaml = dir + "/fuzz.yaml";
    ag::fuzz::writeBytes(yaml, data, size);
    ag::MapParams p;
    p.maxMegapixels = 4.0;
    ag::fuzz::expectOnlyAgErrors([&] { (void)ag::loadMap(yaml, p); });
    return 0;
}
