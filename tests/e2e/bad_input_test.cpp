// Robustness of the `areagraph` binary (issue 6): a catalogue of bad inputs, each with its exit code and one
// stderr line naming the file or key; degenerate but valid maps; atomic outputs; determinism.
// Every bad file is created in a temporary folder at test time.
#include "ag/map_io.hpp"
#include "e2e/cli_runner.hpp"

#include <cstdlib>
#include <functional>
#include <gtest/gtest.h>
#include <map>
#include <random>
#include <string>
#include <sys/statvfs.h>
#include <unistd.h>
#include <vector>

namespace {

using ag::test::CliResult;
using ag::test::describe;
using ag::test::mapPath;
using ag::test::readAll;
using ag::test::readJson;
using ag::test::runCli;
using ag::test::TempDir;
using ag::test::writeAll;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr int kOk = 0;
constexpr int kUsage = 2;
constexpr int kInput = 3;
constexpr int kOutput = 4;
constexpr int kBadQuery = 6;
constexpr int kTooLarge = 7;

/// A binary PGM from a per-cell function (0 occupied, 254 free, 205 unknown).
std::string pgm(int w, int h, const std::function<uint8_t(int, int)> &cell) {
    std::string s = "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            s += static_cast<char>(cell(c, r));
        }
    }
    return s;
}

/// Two rooms of 5 x 4 m joined by a 1 m door (0.05 m cells), walls 3 cells thick.
uint8_t twoRooms(int c, int r) {
    const int w = 206;
    const int h = 86;
    const bool outer = c < 3 || r < 3 || c >= w - 3 || r >= h - 3;
    const bool wall = c >= 101 && c < 104 && !(r >= 33 && r < 53);
    return outer || wall ? 0 : 254;
}

std::string yaml(const std::string &image, const std::string &extra = "", const std::string &res = "0.05") {
    return "image: " + image + "\nresolution: " + res + "\norigin: [0.0, 0.0, 0.0]\n" + extra;
}

struct BadCase {
    std::string name;
    /// Creates the files in `dir` and returns the command line (without the binary).
    std::function<std::vector<std::string>(const TempDir &dir)> setup;
    int code;
    /// The stderr line must contain this (a file or key name); "$DIR" is replaced by the temp folder.
    std::string mustName;
};

std::vector<std::string> runMap(const TempDir &d, const std::string &map) {
    return {"run", map, "-o", d / "out"};
}

std::string genset(const std::string &file) {
    return std::string(AG_SOURCE_DIR) + "/tests/data/good/genset/" + file;
}

/// An empty label image of the generated-set fixture's size (160 x 100), written into `d`.
std::string floorLabels(const TempDir &d) {
    writeAll(d / "floor_labels.png", ag::encodeLabelPng(std::vector<uint16_t>(160 * 100, 0), 160, 100));
    return d / "floor_labels.png";
}

/// eval on the fixture with a kind score from `kinds` and `areas`.
std::vector<std::string> evalKinds(const TempDir &d, const std::string &kinds, const std::string &areas) {
    return {"eval", genset("floor_a_gt.png"), floorLabels(d), "--gt-kinds", kinds, "--areas", areas};
}

std::vector<BadCase> catalogue() {
    const std::string office = mapPath("office.yaml");
    return {
        {"MissingFile", [](const TempDir &d) { return runMap(d, d / "nothere.yaml"); }, kInput, "nothere.yaml"},
        {"MapIsADirectory",
         [](const TempDir &d) {
             fs::create_directories(d / "adir.yaml");
             return runMap(d, d / "adir.yaml");
         },
         kInput, "adir.yaml"},
        {"EmptyPgm",
         [](const TempDir &d) {
             writeAll(d / "empty.pgm", "");
             return runMap(d, d / "empty.pgm");
         },
         kInput, "empty.pgm"},
        {"EmptyYaml",
         [](const TempDir &d) {
             writeAll(d / "empty.yaml", "");
             return runMap(d, d / "empty.yaml");
         },
         kInput, "empty.yaml"},
        {"RandomBytesPng",
         [](const TempDir &d) {
             std::mt19937 rng(42);
             std::string bytes(4096, '\0');
             for (char &c : bytes) {
                 c = static_cast<char>(rng() & 0xFF);
             }
             writeAll(d / "random.png", bytes);
             return runMap(d, d / "random.png");
         },
         kInput, "random.png"},
        {"TruncatedPng",
         [](const TempDir &d) {
             std::vector<uint16_t> px(64 * 48, 1);
             const std::string png = ag::encodeLabelPng(px, 64, 48);
             writeAll(d / "trunc.png", png.substr(0, png.size() / 2));
             return runMap(d, d / "trunc.png");
         },
         kInput, "trunc.png"},
        {"TruncatedPgm",
         [](const TempDir &d) {
             const std::string p = pgm(206, 86, twoRooms);
             writeAll(d / "trunc.pgm", p.substr(0, p.size() - 500));
             return runMap(d, d / "trunc.pgm");
         },
         kInput, "trunc.pgm"},
        {"TextFileNamedPng",
         [](const TempDir &d) {
             writeAll(d / "notes.png", "these are my notes, not an image\n");
             return runMap(d, d / "notes.png");
         },
         kInput, "notes.png"},
        {"HeaderClaims100000x100000",
         [](const TempDir &d) {
             writeAll(d / "huge.pgm", "P5\n100000 100000\n255\n" + std::string(1000, '\xfe'));
             return runMap(d, d / "huge.pgm");
         },
         kTooLarge, "huge.pgm"},
        {"Real10000x10000MapOverMemoryLimit",
         [](const TempDir &d) {
             // A complete 100 MP image: refused from its header by the memory estimate, before decoding.
             const std::string head = "P5\n10000 10000\n255\n";
             std::string bytes(head.size() + 10000ULL * 10000ULL, '\xfe');
             bytes.replace(0, head.size(), head);
             writeAll(d / "big.pgm", bytes);
             return runMap(d, d / "big.pgm");
         },
         kTooLarge, "big.pgm"},
        {"MegapixelLimitLowered",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "map.max_megapixels=0.1"};
         },
         kTooLarge, "map.max_megapixels"},
        {"MemoryLimitLowered",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "map.max_memory_gib=0.01"};
         },
         kTooLarge, "map.max_memory_gib"},
        {"YamlWithoutImage",
         [](const TempDir &d) {
             writeAll(d / "noimage.yaml", "resolution: 0.05\norigin: [0, 0, 0]\n");
             return runMap(d, d / "noimage.yaml");
         },
         kInput, "image"},
        {"YamlImageMissing",
         [](const TempDir &d) {
             writeAll(d / "gone.yaml", yaml("gone.pgm"));
             return runMap(d, d / "gone.yaml");
         },
         kInput, "gone.pgm"},
        {"YamlImageIsDirectory",
         [](const TempDir &d) {
             fs::create_directories(d / "imgdir.pgm");
             writeAll(d / "imgdir.yaml", yaml("imgdir.pgm"));
             return runMap(d, d / "imgdir.yaml");
         },
         kInput, "imgdir.pgm"},
        {"YamlNegativeResolution",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "neg.yaml", yaml("m.pgm", "", "-0.05"));
             return runMap(d, d / "neg.yaml");
         },
         kInput, "resolution"},
        {"YamlZeroResolution",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "zero.yaml", yaml("m.pgm", "", "0"));
             return runMap(d, d / "zero.yaml");
         },
         kInput, "resolution"},
        {"YamlNanResolution",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "nan.yaml", yaml("m.pgm", "", ".nan"));
             return runMap(d, d / "nan.yaml");
         },
         kInput, "resolution"},
        {"YamlUnknownMode",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "mode.yaml", yaml("m.pgm", "mode: fancy\n"));
             return runMap(d, d / "mode.yaml");
         },
         kInput, "mode"},
        {"YamlThresholdAboveOne",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "thr.yaml", yaml("m.pgm", "occupied_thresh: 1.5\n"));
             return runMap(d, d / "thr.yaml");
         },
         kInput, "occupied_thresh"},
        {"YamlThresholdNegative",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "thrneg.yaml", yaml("m.pgm", "free_thresh: -0.1\n"));
             return runMap(d, d / "thrneg.yaml");
         },
         kInput, "free_thresh"},
        {"YamlThresholdsCrossed",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "crossed.yaml", yaml("m.pgm", "occupied_thresh: 0.2\nfree_thresh: 0.6\n"));
             return runMap(d, d / "crossed.yaml");
         },
         kInput, "crossed.yaml"},
        {"YamlWrongTypes",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "types.yaml", yaml("m.pgm", "", "[0.05, 0.05]"));
             return runMap(d, d / "types.yaml");
         },
         kInput, "resolution"},
        {"YamlOriginWrongType",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "origin.yaml", "image: m.pgm\nresolution: 0.05\norigin: here\n");
             return runMap(d, d / "origin.yaml");
         },
         kInput, "origin"},
        {"YamlOriginTwoElements",
         [](const TempDir &d) {
             // nav2's map_server refuses it too: a yaw left out is not silently 0.
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "origin2.yaml", "image: m.pgm\nresolution: 0.05\norigin: [1.0, 2.0]\n");
             return runMap(d, d / "origin2.yaml");
         },
         kInput, "origin2.yaml: key 'origin' must have 3 elements [x, y, yaw]"},
        {"YamlOriginFourElements",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "origin4.yaml", "image: m.pgm\nresolution: 0.05\norigin: [1.0, 2.0, 0.0, 0.0]\n");
             return runMap(d, d / "origin4.yaml");
         },
         kInput, "origin4.yaml: key 'origin' must have 3 elements [x, y, yaw], got 4"},
        {"YamlOriginYawNotFinite",
         [](const TempDir &d) {
             // The yaw is applied to every world coordinate, so it must be a finite number like x and y.
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "yawnan.yaml", "image: m.pgm\nresolution: 0.05\norigin: [1.0, 2.0, .nan]\n");
             return runMap(d, d / "yawnan.yaml");
         },
         kInput, "yawnan.yaml: key 'origin[2]'"},
        {"YamlOriginYawNotANumber",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             writeAll(d / "yawtext.yaml", "image: m.pgm\nresolution: 0.05\norigin: [1.0, 2.0, north]\n");
             return runMap(d, d / "yawtext.yaml");
         },
         kInput, "yawtext.yaml: key 'origin[2]': expected a number"},
        {"YamlSyntaxError",
         [](const TempDir &d) {
             writeAll(d / "syntax.yaml", "image: [m.pgm\nresolution: 0.05\n");
             return runMap(d, d / "syntax.yaml");
         },
         kInput, "syntax.yaml"},
        {"ConfigUnknownKey",
         [office](const TempDir &d) {
             writeAll(d / "cfg.yaml", "voronoi:\n  clearence_m: 0.2\n");
             return std::vector<std::string>{"run", office, "-o", d / "out", "--config", d / "cfg.yaml"};
         },
         kUsage, "clearence_m"},
        {"ConfigOutOfRange",
         [office](const TempDir &d) {
             writeAll(d / "cfg.yaml", "rooms:\n  neck_ratio: 1.5\n");
             return std::vector<std::string>{"run", office, "-o", d / "out", "--config", d / "cfg.yaml"};
         },
         kUsage, "neck_ratio"},
        {"ConfigWrongType",
         [office](const TempDir &d) {
             writeAll(d / "cfg.yaml", "voronoi:\n  dead_end_rounds: many\n");
             return std::vector<std::string>{"run", office, "-o", d / "out", "--config", d / "cfg.yaml"};
         },
         kUsage, "dead_end_rounds"},
        {"ConfigMissing",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--config", d / "nocfg.yaml"};
         },
         kUsage, "nocfg.yaml"},
        {"SetUnknownKey",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "rooms.door_wdth_m=1"};
         },
         kUsage, "rooms.door_wdth_m"},
        {"SetOutOfRange",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "voronoi.clearance_m=-1"};
         },
         kUsage, "voronoi.clearance_m"},
        {"SetWrongType",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "areas.split_corridors=maybe"};
         },
         kUsage, "areas.split_corridors"},
        {"SetWithoutEquals",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--set", "voronoi.clearance_m"};
         },
         kUsage, "voronoi.clearance_m"},
        {"NegativeResolutionFlag",
         [](const TempDir &d) {
             writeAll(d / "m.pgm", pgm(206, 86, twoRooms));
             return std::vector<std::string>{"run", d / "m.pgm", "-o", d / "out", "--resolution", "-0.1"};
         },
         kUsage, "--resolution"},
        {"NegativeDoorWidthFlag",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--door-width", "-1"};
         },
         kUsage, "--door-width"},
        {"NanCorridorWidthFlag",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--corridor-width", "nan"};
         },
         kUsage, "--corridor-width"},
        {"UnknownOption",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--frobnicate"};
         },
         kUsage, "--frobnicate"},
        {"UnexpectedArgumentsInTheOrderTyped",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--frobnicate", "1.6"};
         },
         kUsage, "not expected: --frobnicate 1.6"},
        {"PlanWidthFlagChecked",
         [office](const TempDir &d) {
             return std::vector<std::string>{"plan",    office, "--from", "400,250", "--to",         "401,250",
                                             "--units", "px",   "-o",     d / "out", "--door-width", "-1.6"};
         },
         kUsage, "--door-width"},
        {"SweepGroundTruthMissing",
         [office](const TempDir &d) {
             fs::create_directories(d / "gt");
             return std::vector<std::string>{"sweep", office,   "--param",      "voronoi.clearance_m=0.15",
                                             "--gt",  d / "gt", "--gt-pattern", "{name}_gt_segmentation.png",
                                             "-o",    d / "out"};
         },
         kInput, "office_gt_segmentation.png"},
        {"SweepFlagFixesASweptKey",
         [office](const TempDir &d) {
             return std::vector<std::string>{
                 "sweep", office, "--param", "rooms.corridor_width_m=2,3", "--corridor-width", "2.5", "-o", d / "out"};
         },
         kUsage, "--corridor-width"},
        {"OutputFolderNotWritable",
         [office](const TempDir &d) {
             // As root, permissions do not stop writes; /proc refuses new folders for everyone.
             std::string out = "/proc/areagraph-test-out";
             if (::geteuid() != 0) {
                 fs::create_directories(d / "ro");
                 fs::permissions(d / "ro", fs::perms::owner_read | fs::perms::owner_exec);
                 out = d / "ro/areagraph-test-out";
             }
             return std::vector<std::string>{"run", office, "-o", out};
         },
         kOutput, "areagraph-test-out"},
        {"OutputPathIsAFile",
         [office](const TempDir &d) {
             writeAll(d / "afile", "x");
             return std::vector<std::string>{"run", office, "-o", d / "afile"};
         },
         kOutput, "afile"},
        {"OutputParentIsAFile",
         [office](const TempDir &d) {
             // The staging folder goes beside the output folder: a file in the path is refused before any work.
             writeAll(d / "afile", "x");
             return std::vector<std::string>{"run", office, "-o", d / "afile/deeper/out"};
         },
         kOutput, "afile is not a directory"},
        {"GroundTruthMissing",
         [office](const TempDir &d) {
             return std::vector<std::string>{"run", office, "-o", d / "out", "--gt", d / "nogt.png"};
         },
         kInput, "nogt.png"},
        {"GroundTruthWrongSize",
         [office](const TempDir &d) {
             std::vector<uint16_t> px(10 * 10, 255);
             writeAll(d / "small_gt.png", ag::encodeLabelPng(px, 10, 10));
             return std::vector<std::string>{"run", office, "-o", d / "out", "--gt", d / "small_gt.png"};
         },
         kInput, "small_gt.png"},
        {"EvalLabelsMissing",
         [](const TempDir &d) {
             return std::vector<std::string>{"eval", mapPath("office_gt.png"), d / "nolabels.png"};
         },
         kInput, "nolabels.png"},
        {"EvalSizeMismatch",
         [](const TempDir &d) {
             std::vector<uint16_t> px(10 * 10, 1);
             writeAll(d / "small.png", ag::encodeLabelPng(px, 10, 10));
             return std::vector<std::string>{"eval", mapPath("office_gt.png"), d / "small.png"};
         },
         kInput, "small.png"},
        {"EvalLabelsNotAnImage",
         [](const TempDir &d) {
             writeAll(d / "labels.png", "{\"not\": \"a png\"}\n");
             return std::vector<std::string>{"eval", mapPath("office_gt.png"), d / "labels.png"};
         },
         kInput, "labels.png"},
        {"EvalMissingArgument", [](const TempDir &) { return std::vector<std::string>{"eval"}; }, kUsage, "GT"},
        {"EvalCapMapMissing",
         [](const TempDir &d) {
             return std::vector<std::string>{"eval", genset("floor_a_gt.png"), floorLabels(d), "--cap",
                                             d / "nocap.pgm"};
         },
         kInput, "nocap.pgm"},
        {"EvalCapMapWrongSize",
         [](const TempDir &d) {
             return std::vector<std::string>{"eval", genset("floor_a_gt.png"), floorLabels(d), "--cap",
                                             mapPath("office.pgm")};
         },
         kInput, "office.pgm"},
        {"EvalGtKindsMissing",
         [](const TempDir &d) { return evalKinds(d, d / "nokinds.json", genset("../kinds_areagraph.json")); }, kInput,
         "nokinds.json"},
        {"EvalGtKindsNotJson",
         [](const TempDir &d) {
             writeAll(d / "kinds.json", "{\"format\": \"areagraph-floorgen\", \"rooms\": [\n");
             return evalKinds(d, d / "kinds.json", genset("../kinds_areagraph.json"));
         },
         kInput, "kinds.json"},
        {"EvalGtKindsWrongFormat",
         [](const TempDir &d) {
             writeAll(d / "other.json", "{\"format\": \"something-else\", \"version\": 1, \"rooms\": []}\n");
             return evalKinds(d, d / "other.json", genset("../kinds_areagraph.json"));
         },
         kInput, "other.json"},
        {"EvalGtKindsUnknownKind",
         [](const TempDir &d) {
             writeAll(d / "kitchen.json", "{\"format\": \"areagraph-floorgen\", \"version\": 1, \"rooms\": "
                                          "[{\"id\": 0, \"kind\": \"kitchen\", \"point_px\": [27, 30]}]}\n");
             return evalKinds(d, d / "kitchen.json", genset("../kinds_areagraph.json"));
         },
         kInput, "kitchen.json"},
        {"EvalGtKindsPointOutsideTheImage",
         [](const TempDir &d) {
             writeAll(d / "far.json", "{\"format\": \"areagraph-floorgen\", \"version\": 1, \"rooms\": "
                                      "[{\"id\": 0, \"kind\": \"corridor\", \"point_px\": [2700, 30]}]}\n");
             return evalKinds(d, d / "far.json", genset("../kinds_areagraph.json"));
         },
         kInput, "far.json"},
        {"EvalAreasMissing",
         [](const TempDir &d) { return evalKinds(d, genset("floor_a_gt.json"), d / "noareas.json"); }, kInput,
         "noareas.json"},
        {"EvalAreasMalformed",
         [](const TempDir &d) {
             writeAll(d / "areas.json", "{\"areas\": {\"id\": 0}}\n");
             return evalKinds(d, genset("floor_a_gt.json"), d / "areas.json");
         },
         kInput, "areas.json"},
        {"EvalAreasNotTheLabelsRun",
         [](const TempDir &d) {
             // labels.png holds label 1 (area 0) everywhere, the document has only area 5.
             writeAll(d / "stranger.json", "{\"areas\": [{\"id\": 5, \"kind\": \"room\"}]}\n");
             std::vector<std::string> args = evalKinds(d, genset("floor_a_gt.json"), d / "stranger.json");
             writeAll(d / "ones.png", ag::encodeLabelPng(std::vector<uint16_t>(160 * 100, 1), 160, 100));
             args[2] = d / "ones.png";
             return args;
         },
         kInput, "stranger.json"},
        {"EvalGtKindsWithoutAreas",
         [](const TempDir &d) {
             return std::vector<std::string>{"eval", genset("floor_a_gt.png"), floorLabels(d), "--gt-kinds",
                                             genset("floor_a_gt.json")};
         },
         kUsage, "--areas"},
        {"EvalUnknownGtFormat",
         [](const TempDir &d) {
             return std::vector<std::string>{"eval", genset("floor_a_gt.png"), floorLabels(d), "--gt-format", "sepia"};
         },
         kUsage, "--gt-format"},
        {"EvalColourGtNotAnImage",
         [](const TempDir &d) {
             writeAll(d / "gt.png", "GIF89a but not really\n");
             return std::vector<std::string>{"eval", d / "gt.png", floorLabels(d), "--gt-format", "colour"};
         },
         kInput, "gt.png"},
    };
}

class BadInput : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadInput, ExitsWithItsCodeAndOneLineNamingTheCulprit) {
    const BadCase &c = GetParam();
    TempDir dir;
    const std::vector<std::string> args = c.setup(dir);
    const CliResult r = runCli(args);
    EXPECT_EQ(r.code, c.code) << describe(r);
    const std::vector<std::string> lines = r.errLines();
    ASSERT_EQ(lines.size(), 1U) << "expected exactly one stderr line\n" << describe(r);
    EXPECT_EQ(lines[0].rfind("error: ", 0), 0U) << lines[0];
    EXPECT_NE(lines[0].find(c.mustName), std::string::npos) << "stderr does not name '" << c.mustName << "'\n"
                                                            << describe(r);
    // A failed run leaves no outputs behind: for `run`, not even its folder or a staging folder beside it.
    EXPECT_FALSE(fs::exists(dir / "out/areagraph.json")) << describe(r);
    EXPECT_FALSE(fs::exists(dir / "out/labels.png")) << describe(r);
    if (args.front() == "run") {
        EXPECT_FALSE(fs::exists(dir / "out")) << describe(r);
        for (const auto &e : fs::directory_iterator(dir.path())) {
            EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Catalogue, BadInput, ::testing::ValuesIn(catalogue()),
                         [](const ::testing::TestParamInfo<BadCase> &tp) { return tp.param.name; });

TEST(BadInputCatalogue, HasAtLeastTwentyFiveCases) {
    EXPECT_GE(catalogue().size(), 25U);
}

// --- plan queries (issue 4); skipped while `areagraph plan` does not exist yet.

bool planAvailable() {
    const CliResult r = runCli({"plan", "--help"});
    return r.code == 0 && r.out.find("--from") != std::string::npos;
}

TEST(BadInputPlan, StartOutsideTheMap) {
    if (!planAvailable()) {
        GTEST_SKIP() << "areagraph plan is not implemented yet";
    }
    TempDir dir;
    const CliResult r =
        runCli({"plan", mapPath("office.yaml"), "--from", "-1000,-1000", "--to", "10,8", "-o", dir / "plan"});
    EXPECT_EQ(r.code, kBadQuery) << describe(r);
    ASSERT_EQ(r.errLines().size(), 1U) << describe(r);
    EXPECT_NE(r.err.find("-1000"), std::string::npos) << describe(r);
}

TEST(BadInputPlan, GoalInAnObstacle) {
    if (!planAvailable()) {
        GTEST_SKIP() << "areagraph plan is not implemented yet";
    }
    TempDir dir;
    // Pixel (0, 0) of the office map is unknown/outside the building, i.e. an obstacle for planning.
    const CliResult r =
        runCli({"plan", mapPath("office.yaml"), "--from", "400,250", "--to", "0,0", "--units", "px", "-o", dir / "p"});
    EXPECT_EQ(r.code, kBadQuery) << describe(r);
    ASSERT_EQ(r.errLines().size(), 1U) << describe(r);
    EXPECT_NE(r.err.find("goal"), std::string::npos) << describe(r);
}

// --- valid but degenerate maps succeed with a sensible result.

struct DegenerateCase {
    std::string name;
    int width;
    int height;
    std::function<uint8_t(int, int)> cell;
    int minAreas;
    int maxAreas;
};

class Degenerate : public ::testing::TestWithParam<DegenerateCase> {};

TEST_P(Degenerate, SucceedsWithASensibleResult) {
    const DegenerateCase &c = GetParam();
    TempDir dir;
    writeAll(dir / "map.pgm", pgm(c.width, c.height, c.cell));
    const CliResult r = runCli({"run", dir / "map.pgm", "-o", dir / "out"});
    ASSERT_EQ(r.code, kOk) << describe(r);
    const json doc = ag::test::readJson(dir / "out/areagraph.json");
    ASSERT_TRUE(doc.contains("areas")) << describe(r);
    const int n = static_cast<int>(doc["areas"].size());
    EXPECT_GE(n, c.minAreas) << describe(r);
    EXPECT_LE(n, c.maxAreas) << describe(r);
    for (const json &p : doc["passages"]) {
        EXPECT_LT(p["areas"][0].get<int>(), n);
        EXPECT_LT(p["areas"][1].get<int>(), n);
    }
    int w = 0;
    int h = 0;
    const std::vector<uint16_t> labels = ag::loadLabelImage(dir / "out/labels.png", w, h);
    EXPECT_EQ(w, c.width);
    EXPECT_EQ(h, c.height);
    for (uint16_t v : labels) {
        ASSERT_LE(v, n);
    }
}

uint8_t box(int c, int r, int x0, int y0, int x1, int y1) {
    if (c < x0 || r < y0 || c >= x1 || r >= y1) {
        return 205; // unknown outside
    }
    return (c < x0 + 3 || r < y0 + 3 || c >= x1 - 3 || r >= y1 - 3) ? 0 : 254;
}

INSTANTIATE_TEST_SUITE_P(
    Maps, Degenerate,
    ::testing::Values(
        DegenerateCase{"AllFree", 120, 80, [](int, int) -> uint8_t { return 254; }, 0, 1},
        DegenerateCase{"AllOccupied", 120, 80, [](int, int) -> uint8_t { return 0; }, 0, 0},
        DegenerateCase{"AllUnknown", 120, 80, [](int, int) -> uint8_t { return 205; }, 0, 0},
        DegenerateCase{"OneByOne", 1, 1, [](int, int) -> uint8_t { return 254; }, 0, 1},
        DegenerateCase{"SingleRoom", 120, 80, [](int c, int r) { return box(c, r, 5, 5, 115, 75); }, 1, 1},
        DegenerateCase{"NoRoomsThinCorridor", 300, 40,
                       [](int c, int r) -> uint8_t { return (r >= 17 && r < 23 && c > 2 && c < 297) ? 254 : 0; }, 0, 3},
        DegenerateCase{"DisconnectedBuildings", 260, 90,
                       [](int c, int r) { return c < 130 ? box(c, r, 5, 5, 120, 85) : box(c, r, 140, 5, 255, 85); }, 2,
                       2},
        DegenerateCase{"TwoRoomsAndADoor", 206, 86, twoRooms, 2, 3}),
    [](const ::testing::TestParamInfo<DegenerateCase> &tp) { return tp.param.name; });

// --- atomic outputs

std::vector<std::string> leftovers(const fs::path &dir) {
    std::vector<std::string> out;
    for (const auto &e : fs::directory_iterator(dir)) {
        const std::string n = e.path().filename().string();
        if (n.find(".tmp") != std::string::npos) {
            out.push_back(n);
        }
    }
    return out;
}

/// Every file under `dir` (relative path -> bytes).
std::map<std::string, std::string> snapshot(const fs::path &dir) {
    std::map<std::string, std::string> files;
    for (const auto &e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) {
            files[fs::relative(e.path(), dir).string()] = readAll(e.path());
        }
    }
    return files;
}

/// Exactly one stderr line starting with "error: ".
int errorLines(const CliResult &r) {
    int n = 0;
    for (const std::string &l : r.errLines()) {
        n += l.rfind("error: ", 0) == 0 ? 1 : 0;
    }
    return n;
}

TEST(AtomicOutput, RerunReplacesTheFolderKeepsOtherFilesAndLeavesNoTemporaries) {
    TempDir dir;
    const std::string out = dir / "out";
    ASSERT_EQ(runCli({"run", mapPath("office.yaml"), "-o", out, "--export", "none"}).code, kOk);
    writeAll(out + "/notes.txt", "mine");
    // An output name taken by a folder in the old results does not stop the new run: it writes a new folder.
    fs::remove(out + "/labels.png");
    fs::create_directories(out + "/labels.png/keep");
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", out, "--set", "voronoi.clearance_m=0.25"});
    ASSERT_EQ(r.code, kOk) << describe(r);
    EXPECT_EQ(readAll(out + "/notes.txt"), "mine") << "a file the run did not write was lost";
    EXPECT_TRUE(fs::is_regular_file(out + "/labels.png"));
    EXPECT_TRUE(fs::exists(out + "/areagraph.geojson")) << "the new run's exports are in the folder";
    EXPECT_EQ(readJson(out + "/areagraph.json")["params"]["voronoi.clearance_m"], 0.25);
    EXPECT_TRUE(leftovers(out).empty()) << "temporary file left: " << leftovers(out).front();
    EXPECT_TRUE(leftovers(dir.path()).empty()) << "temporary folder left: " << leftovers(dir.path()).front();
    EXPECT_NE(r.err.find("wrote " + out + "/"), std::string::npos) << describe(r);
}

TEST(AtomicOutput, RunIntoTheWorkingFolderWritesEachFileInPlace) {
    TempDir dir;
    fs::create_directories(dir / "here");
    writeAll(dir / "here/notes.txt", "mine");
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", ".", "--export", "none"}, dir / "here");
    ASSERT_EQ(r.code, kOk) << describe(r);
    EXPECT_TRUE(fs::exists(dir / "here/areagraph.json"));
    EXPECT_TRUE(fs::exists(dir / "here/layers"));
    EXPECT_EQ(readAll(dir / "here/notes.txt"), "mine");
    EXPECT_TRUE(leftovers(dir / "here").empty()) << "temporary left: " << leftovers(dir / "here").front();
}

/// A tmpfs of `size` mounted on a fresh folder for the test (CI runs as root); unmounted at the end.
class SmallTmpfs {
  public:
    explicit SmallTmpfs(const fs::path &at, const std::string &size) : at_(at) {
        fs::create_directories(at_);
        const std::string cmd =
            "mount -t tmpfs -o size=" + size + " areagraph-test " + ag::test::shellQuote(at_.string()) + " 2>/dev/null";
        mounted_ = std::system(cmd.c_str()) == 0;
    }
    ~SmallTmpfs() {
        if (mounted_) {
            const std::string cmd = "umount " + ag::test::shellQuote(at_.string());
            [[maybe_unused]] const int rc = std::system(cmd.c_str());
        }
    }
    SmallTmpfs(const SmallTmpfs &) = delete;
    SmallTmpfs &operator=(const SmallTmpfs &) = delete;
    [[nodiscard]] bool mounted() const { return mounted_; }
    /// Fills the file system up to `leaveBytes` free.
    void fill(size_t leaveBytes) const {
        struct statvfs v {};
        ASSERT_EQ(::statvfs(at_.c_str(), &v), 0);
        const size_t avail = static_cast<size_t>(v.f_bavail) * v.f_frsize;
        ASSERT_GT(avail, leaveBytes);
        writeAll(at_ / "filler", std::string(avail - leaveBytes, 'x'));
    }

  private:
    fs::path at_;
    bool mounted_ = false;
};

TEST(AtomicOutput, FullDiskLeavesNoNewFolderAndTheOldOneAsItWas) {
    TempDir dir;
    const fs::path mnt = dir.path() / "mnt";
    SmallTmpfs tmpfs(mnt, "64m");
    if (!tmpfs.mounted()) {
        if (std::getenv("CI") != nullptr) {
            FAIL() << "mount -t tmpfs failed, but CI is set (CI runs as root)";
        }
        GTEST_SKIP() << "mount -t tmpfs is not permitted here (needs root); the full-disk test is skipped";
    }
    const std::string out = (mnt / "out").string();
    ASSERT_EQ(runCli({"run", mapPath("office.yaml"), "-o", out}).code, kOk);
    const auto before = snapshot(out);
    ASSERT_TRUE(before.count("areagraph.json") == 1 && before.count("report.html") == 1);
    tmpfs.fill(48 * 1024);

    // An old folder stays exactly as it was; nothing is left beside it.
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", out, "--set", "voronoi.clearance_m=0.25"});
    EXPECT_EQ(r.code, kOutput) << describe(r);
    EXPECT_EQ(errorLines(r), 1) << describe(r);
    EXPECT_NE(r.err.find("error: "), std::string::npos);
    EXPECT_NE(r.err.find(out + "/"), std::string::npos) << "the error names the output folder\n" << describe(r);
    EXPECT_EQ(r.err.find(".tmp."), std::string::npos) << "the error names the staging folder\n" << describe(r);
    EXPECT_TRUE(snapshot(out) == before) << "a failed run changed the old results";
    EXPECT_TRUE(leftovers(mnt).empty()) << "temporary folder left: " << leftovers(mnt).front();

    // A new folder, and the parents made for it, are not created at all.
    const CliResult r2 = runCli({"run", mapPath("office.yaml"), "-o", (mnt / "new/deep/out").string()});
    EXPECT_EQ(r2.code, kOutput) << describe(r2);
    EXPECT_EQ(errorLines(r2), 1) << describe(r2);
    EXPECT_FALSE(fs::exists(mnt / "new")) << "a failed run left a new folder";
    EXPECT_TRUE(leftovers(mnt).empty()) << "temporary folder left: " << leftovers(mnt).front();

    // Into the mount point itself (it cannot be renamed: each entry is staged inside it).
    const CliResult r3 = runCli({"run", mapPath("office.yaml"), "-o", mnt.string()});
    EXPECT_EQ(r3.code, kOutput) << describe(r3);
    EXPECT_EQ(errorLines(r3), 1) << describe(r3);
    EXPECT_FALSE(fs::exists(mnt / "areagraph.json"));
    EXPECT_TRUE(leftovers(mnt).empty()) << "temporary folder left: " << leftovers(mnt).front();

    // With room again the same run replaces the old folder.
    fs::remove(mnt / "filler");
    const CliResult r4 = runCli({"run", mapPath("office.yaml"), "-o", out, "--set", "voronoi.clearance_m=0.25"});
    ASSERT_EQ(r4.code, kOk) << describe(r4);
    EXPECT_EQ(readJson(out + "/areagraph.json")["params"]["voronoi.clearance_m"], 0.25);
    EXPECT_TRUE(leftovers(mnt).empty()) << "temporary folder left: " << leftovers(mnt).front();
}

// --- determinism

TEST(Determinism, TwoRunsGiveByteIdenticalJsonAndLabels) {
    TempDir dir;
    for (const char *map : {"office.yaml", "cluttered.yaml"}) {
        SCOPED_TRACE(map);
        const std::string a = dir / (std::string("a_") + map);
        const std::string b = dir / (std::string("b_") + map);
        ASSERT_EQ(runCli({"run", mapPath(map), "-o", a}).code, kOk);
        ASSERT_EQ(runCli({"run", mapPath(map), "-o", b}).code, kOk);
        json ja = ag::test::readJson(a + "/areagraph.json");
        json jb = ag::test::readJson(b + "/areagraph.json");
        ASSERT_TRUE(ja.contains("timings"));
        ja.erase("timings");
        jb.erase("timings");
        EXPECT_EQ(ja.dump(), jb.dump()) << "areagraph.json differs between runs (timings aside)";
        EXPECT_EQ(readAll(a + "/labels.png"), readAll(b + "/labels.png")) << "labels.png differs between runs";
        // The file itself: everything before the "timings" object and after it is identical too.
        const std::string fa = readAll(a + "/areagraph.json");
        const std::string fb = readAll(b + "/areagraph.json");
        EXPECT_EQ(fa.substr(0, fa.find("\"timings\"")), fb.substr(0, fb.find("\"timings\"")));
    }
}

} // namespace

namespace {

TEST(Determinism, SweepJobsAreIdenticalWhateverTheJobCount) {
    const CliResult help = runCli({"sweep", "--help"});
    if (help.code != 0 || help.out.find("--param") == std::string::npos) {
        GTEST_SKIP() << "areagraph sweep is not implemented yet";
    }
    TempDir dir;
    const std::vector<std::string> common = {"sweep",   mapPath("cluttered.yaml"),
                                             "--param", "voronoi.clearance_m=0.15,0.2",
                                             "--param", "areas.min_area_m2=0.5,1"};
    std::vector<std::string> a = common;
    a.insert(a.end(), {"-j", "1", "-o", dir / "j1"});
    std::vector<std::string> b = common;
    b.insert(b.end(), {"-j", "2", "-o", dir / "j2"});
    const CliResult ra = runCli(a);
    ASSERT_EQ(ra.code, kOk) << describe(ra);
    const CliResult rb = runCli(b);
    ASSERT_EQ(rb.code, kOk) << describe(rb);
    int jobs = 0;
    for (const auto &e : fs::directory_iterator(dir / "j1")) {
        const fs::path ja = e.path() / "areagraph.json";
        if (!fs::exists(ja)) {
            continue;
        }
        ++jobs;
        const fs::path jb = fs::path(dir / "j2") / e.path().filename() / "areagraph.json";
        ASSERT_TRUE(fs::exists(jb)) << jb;
        json da = ag::test::readJson(ja.string());
        json db = ag::test::readJson(jb.string());
        da.erase("timings");
        db.erase("timings");
        EXPECT_EQ(da.dump(), db.dump()) << e.path().filename() << ": areagraph.json differs between -j 1 and -j 2";
        EXPECT_EQ(readAll(e.path() / "labels.png"), readAll(fs::path(dir / "j2") / e.path().filename() / "labels.png"))
            << e.path().filename() << ": labels.png differs between -j 1 and -j 2";
    }
    EXPECT_EQ(jobs, 4);
}

} // namespace
