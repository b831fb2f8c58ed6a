// ag_floorgen: seeded synthetic floor plans with room ground truth (test data, not part of ag_core).
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace floorgen {

// The building families, in the round-robin order used when no family is forced.
const std::vector<std::string> &families();

struct GeneratedMap {
    std::string name; // gen_s<seed>_<index as 4 digits>_<family>
    std::string family;
    double resolution = 0.05;
    cv::Mat pgm;         // CV_8U: 0 occupied, 254 free, 205 unknown
    cv::Mat gt;          // CV_8U: 255 room space, 0 elsewhere
    nlohmann::json meta; // the NAME_gt.json document
    int rooms = 0;
};

// Map `index` of the set `seed`, a pure function of (seed, index, family, max_mp). An empty family means
// families()[index % 8]. Throws std::invalid_argument for an unknown family or max_mp <= 0.
GeneratedMap generate(std::uint64_t seed, int index, const std::string &family = "", double max_mp = 2.0);

// Writes NAME.pgm, NAME.yaml, NAME_gt.png and NAME_gt.json into dir (which must exist).
void write(const GeneratedMap &map, const std::filesystem::path &dir);

// The PGM file's bytes (P5 header and pixels) and the YAML text, as written by write().
std::string pgmBytes(const cv::Mat &pgm);
std::string yamlText(const GeneratedMap &map);

} // namespace floorgen
