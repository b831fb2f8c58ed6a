#include "ag/export/rosmap.hpp"

#include "ag/errors.hpp"
#include "geom.hpp"

namespace ag {

uint8_t rosLabelValue(int32_t id) {
    // 0 marks "no area"; 255 is left out because map_server readers often treat it as unknown (-1).
    return id < 0 ? uint8_t{0} : static_cast<uint8_t>(id % 254 + 1);
}

std::string labelsPgm(const AreaGraph &g) {
    const int w = g.meta.width;
    const int h = g.meta.height;
    const size_t n = static_cast<size_t>(w) * static_cast<size_t>(h);
    if (!g.labels.empty() && g.labels.size() != n) {
        throw InternalError("export: labels.pgm: label grid has " + std::to_string(g.labels.size()) +
                            " cells, expected " + std::to_string(w) + " x " + std::to_string(h));
    }
    std::string out = "P5\n# areagraph labels: area k -> (k mod 254) + 1, no area -> 0\n" + std::to_string(w) + " " +
                      std::to_string(h) + "\n255\n";
    const size_t header = out.size();
    out.resize(header + n, '\0');
    for (size_t i = 0; i < g.labels.size(); ++i) {
        out[header + i] = static_cast<char>(rosLabelValue(g.labels[i]));
    }
    return out;
}

std::string labelsYaml(const MapMeta &meta, const std::string &imageName) {
    using exportdetail::numText;
    // occupied_thresh / free_thresh are required keys of the format; mode raw ignores them.
    return "# areagraph label map (ROS map_server, mode raw): area k -> (k mod 254) + 1, no area -> 0\n"
           "image: " +
           imageName + "\nresolution: " + numText(meta.resolutionM) + "\norigin: [" + numText(meta.originM.x) + ", " +
           numText(meta.originM.y) + ", " + numText(meta.originYawRad) +
           "]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: raw\n";
}

} // namespace ag
