// End-to-end tests of the `areagraph` binary on the reference maps in maps/ (issue 2 command-line contract).
#include "ag/map_io.hpp"
#include "e2e/cli_runner.hpp"

#include <algorithm>
#include <cmath>
#include <gtest/gtest.h>
#include <set>
#include <string>

namespace {

using ag::test::CliResult;
using ag::test::describe;
using ag::test::mapPath;
using ag::test::readJson;
using ag::test::runCli;
using ag::test::TempDir;
using nlohmann::json;

/// Checks the areagraph.json contract and its consistency with labels.png; `doc` receives the document.
void checkOutputs(const std::string &dir, int expectWidth, int expectHeight, json &doc) {
    doc = readJson(dir + "/areagraph.json");
    for (const char *key : {"map", "areas", "passages", "topology", "params", "timings", "counts"}) {
        EXPECT_TRUE(doc.contains(key)) << "areagraph.json has no '" << key << "'";
    }
    if (!doc.contains("map") || !doc.contains("areas") || !doc.contains("passages")) {
        return;
    }
    const json &map = doc["map"];
    EXPECT_EQ(map["width"].get<int>(), expectWidth);
    EXPECT_EQ(map["height"].get<int>(), expectHeight);
    const double res = map["resolution"].get<double>();
    const double ox = map["origin"][0].get<double>();
    const double oy = map["origin"][1].get<double>();

    // Areas: ids are indices, neighbours symmetric, world = pixel mapped by the ROS convention (types.hpp).
    const json &areas = doc["areas"];
    const int nAreas = static_cast<int>(areas.size());
    for (int i = 0; i < nAreas; ++i) {
        const json &a = areas[i];
        EXPECT_EQ(a["id"].get<int>(), i);
        EXPECT_TRUE(a["kind"] == "room" || a["kind"] == "corridor") << a["kind"];
        EXPECT_GT(a["area_m2"].get<double>(), 0.0);
        ASSERT_FALSE(a["polygons_px"].empty()) << "area " << i << " has no polygon";
        ASSERT_EQ(a["polygons_px"].size(), a["polygons_world"].size());
        const json &outerPx = a["polygons_px"][0]["outer"];
        const json &outerW = a["polygons_world"][0]["outer"];
        ASSERT_EQ(outerPx.size(), outerW.size());
        ASSERT_GE(outerPx.size(), 3U);
        for (size_t k = 0; k < outerPx.size(); ++k) {
            const double x = outerPx[k][0].get<double>();
            const double y = outerPx[k][1].get<double>();
            EXPECT_NEAR(outerW[k][0].get<double>(), ox + x * res, 1e-5);
            EXPECT_NEAR(outerW[k][1].get<double>(), oy + (expectHeight - y) * res, 1e-5);
            EXPECT_GE(x, -1e-6);
            EXPECT_LE(x, expectWidth + 1e-6);
        }
        for (const json &nb : a["neighbours"]) {
            const int j = nb.get<int>();
            ASSERT_GE(j, 0);
            ASSERT_LT(j, nAreas);
            const json &back = areas[j]["neighbours"];
            EXPECT_NE(std::find(back.begin(), back.end(), json(i)), back.end()) << "neighbours not symmetric";
        }
    }
    for (const json &p : doc["passages"]) {
        const int a = p["areas"][0].get<int>();
        const int b = p["areas"][1].get<int>();
        EXPECT_GE(a, 0);
        EXPECT_LT(a, nAreas);
        EXPECT_GE(b, 0);
        EXPECT_LT(b, nAreas);
        EXPECT_NE(a, b);
        EXPECT_GT(p["width_m"].get<double>(), 0.0);
        EXPECT_EQ(p["line_px"].size(), 2U);
        EXPECT_EQ(p["line_world"].size(), 2U);
    }
    // Topology Graph: edges reference vertices, clearance in m = px * resolution.
    const json &topo = doc["topology"];
    const int nVert = static_cast<int>(topo["vertices"].size());
    for (const json &v : topo["vertices"]) {
        EXPECT_NEAR(v["clearance_m"].get<double>(), v["clearance_px"].get<double>() * res, 1e-4);
    }
    for (const json &e : topo["edges"]) {
        EXPECT_GE(e["a"].get<int>(), 0);
        EXPECT_LT(e["a"].get<int>(), nVert);
        EXPECT_GE(e["b"].get<int>(), 0);
        EXPECT_LT(e["b"].get<int>(), nVert);
        EXPECT_GE(e["polyline_px"].size(), 2U);
    }
    // Effective parameters: every dotted key plus the alpha actually used.
    const json &params = doc["params"];
    EXPECT_TRUE(params.contains("voronoi.clearance_m"));
    EXPECT_TRUE(params.contains("rooms.door_width_m"));
    EXPECT_TRUE(params.contains("alpha"));
    if (params.contains("alpha")) {
        EXPECT_GT(params["alpha"]["radius_px"].get<double>(), 0.0);
        EXPECT_NEAR(params["alpha"]["alpha_px2"].get<double>(), std::pow(params["alpha"]["radius_px"].get<double>(), 2),
                    1e-2);
        EXPECT_FALSE(params["alpha"]["reason"].get<std::string>().empty());
    }
    EXPECT_GT(doc["timings"]["total"].get<double>(), 0.0);
    EXPECT_EQ(doc["counts"]["areas"].get<int>(), nAreas);

    // labels.png: 16-bit grey, the map's size, values 0..nAreas, every area present.
    const std::string png = ag::test::readAll(dir + "/labels.png");
    ag::test::PngHeader h;
    EXPECT_TRUE(ag::test::readPngHeader(png, h)) << "labels.png is not a PNG";
    EXPECT_EQ(h.bitDepth, 16);
    EXPECT_EQ(h.colourType, 0);
    int w = 0;
    int hh = 0;
    const std::vector<uint16_t> labels = ag::loadLabelImage(dir + "/labels.png", w, hh);
    EXPECT_EQ(w, expectWidth);
    EXPECT_EQ(hh, expectHeight);
    std::set<int> seen;
    for (uint16_t v : labels) {
        EXPECT_LE(v, nAreas) << "label out of range";
        if (v > nAreas) {
            break;
        }
        seen.insert(v);
    }
    for (int i = 0; i < nAreas; ++i) {
        EXPECT_TRUE(seen.count(i + 1) == 1) << "area " << i << " labels no cell";
    }
}

TEST(CliRun, OfficeWritesTheContractOutputs) {
    TempDir tmp;
    const std::string out = tmp / "office";
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", out});
    ASSERT_EQ(r.code, 0) << describe(r);
    json doc;
    checkOutputs(out, 800, 500, doc);
    ASSERT_FALSE(HasFatalFailure());
    EXPECT_EQ(doc["map"]["name"], "office");
    EXPECT_DOUBLE_EQ(doc["map"]["resolution"].get<double>(), 0.05);
    EXPECT_DOUBLE_EQ(doc["map"]["origin"][0].get<double>(), -5.0);
    EXPECT_DOUBLE_EQ(doc["map"]["origin"][1].get<double>(), -3.0);
    EXPECT_GE(doc["areas"].size(), 5U) << "office has nine rooms and a corridor";
    EXPECT_GE(doc["passages"].size(), 4U);
    EXPECT_FALSE(doc.contains("scores"));
    // overview.png: the map with areas and passages, a real PNG.
    ag::test::PngHeader ov;
    ASSERT_TRUE(ag::test::readPngHeader(ag::test::readAll(out + "/overview.png"), ov)) << "no overview.png";
    EXPECT_GE(ov.width, 400U);
    EXPECT_GE(ov.height, 250U);
    // The log explains the alpha choice and gives counts and timings.
    EXPECT_NE(r.err.find("alpha"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("passages"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("timings"), std::string::npos) << r.err;
    EXPECT_EQ(doc["params"]["alpha"]["source"], "auto");
}

TEST(CliRun, ClutteredWithGroundTruthPutsScoresIntoJson) {
    TempDir tmp;
    const std::string out = tmp / "cluttered";
    const CliResult r = runCli({"run", mapPath("cluttered.yaml"), "-o", out, "--gt", mapPath("cluttered_gt.png")});
    ASSERT_EQ(r.code, 0) << describe(r);
    json doc;
    checkOutputs(out, 600, 450, doc);
    ASSERT_FALSE(HasFatalFailure());
    ASSERT_TRUE(doc.contains("scores"));
    for (const char *k : {"recall_per_room", "precision_per_room", "recall_pixel", "precision_pixel"}) {
        const double v = doc["scores"][k].get<double>();
        EXPECT_GE(v, 0.0) << k;
        EXPECT_LE(v, 1.0) << k;
    }
    EXPECT_GT(doc["scores"]["gt_rooms"].get<int>(), 0);
    EXPECT_NE(r.out.find("recall_per_room"), std::string::npos) << describe(r);
    EXPECT_GE(doc["scores"]["room_f1"].get<double>(), 0.0);
    EXPECT_LE(doc["scores"]["room_f1"].get<double>(), 1.0);
    EXPECT_GE(doc["scores"]["matched_rooms"].get<int>(), 0);
    EXPECT_NE(r.out.find("room_f1 "), std::string::npos) << describe(r);
}

TEST(CliRun, NoMapUsesTheEmbeddedOfficeMapAndDefaultOutDir) {
    TempDir tmp;
    const CliResult r = runCli({"run"}, tmp.path().string());
    ASSERT_EQ(r.code, 0) << describe(r);
    json doc;
    checkOutputs(tmp / "out/office", 800, 500, doc);
    ASSERT_FALSE(HasFatalFailure());
    EXPECT_EQ(doc["map"]["name"], "office");
    EXPECT_TRUE(std::filesystem::exists(tmp / "out/office/labels.png"));
}

TEST(CliRun, WidthFlagsSetRoomParametersAndAlphaSource) {
    TempDir tmp;
    const std::string out = tmp / "w";
    const CliResult r =
        runCli({"run", mapPath("office.yaml"), "-o", out, "--door-width", "1.0", "--corridor-width", "1.9"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(out + "/areagraph.json");
    EXPECT_DOUBLE_EQ(doc["params"]["rooms.door_width_m"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(doc["params"]["rooms.corridor_width_m"].get<double>(), 1.9);
    EXPECT_EQ(doc["params"]["alpha"]["source"], "widths");
}

TEST(CliRun, ConfigThenSetAppliedInOrder) {
    TempDir tmp;
    ag::test::writeAll(tmp / "c.yaml", "voronoi:\n  clearance_m: 0.25\nareas:\n  min_area_m2: 0.75\n");
    const std::string out = tmp / "o";
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", out, "--config", tmp / "c.yaml", "--set",
                                "voronoi.clearance_m=0.2", "--set", "voronoi.clearance_m=0.18"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(out + "/areagraph.json");
    EXPECT_DOUBLE_EQ(doc["params"]["voronoi.clearance_m"].get<double>(), 0.18);
    EXPECT_DOUBLE_EQ(doc["params"]["areas.min_area_m2"].get<double>(), 0.75);
}

TEST(CliRun, BareImageTakesResolutionFlag) {
    TempDir tmp;
    const std::string out = tmp / "bare";
    const CliResult r = runCli({"run", mapPath("office.pgm"), "-o", out, "--resolution", "0.1"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(out + "/areagraph.json");
    EXPECT_DOUBLE_EQ(doc["map"]["resolution"].get<double>(), 0.1);
    EXPECT_DOUBLE_EQ(doc["map"]["origin"][0].get<double>(), 0.0);
}

TEST(CliRun, SetUnknownKeyExitsTwoNamingTheKey) {
    TempDir tmp;
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", tmp / "x", "--set", "voronoi.no_such_key=1"});
    EXPECT_EQ(r.code, 2) << describe(r);
    EXPECT_NE(r.err.find("voronoi.no_such_key"), std::string::npos) << describe(r);
    EXPECT_FALSE(std::filesystem::exists(tmp / "x/areagraph.json"));
}

TEST(CliEval, PrintsScoresOfARunsLabels) {
    TempDir tmp;
    const std::string out = tmp / "office";
    ASSERT_EQ(runCli({"run", mapPath("office.yaml"), "-o", out}).code, 0);
    const CliResult r = runCli({"eval", mapPath("office_gt.png"), out + "/labels.png"});
    ASSERT_EQ(r.code, 0) << describe(r);
    for (const char *k :
         {"recall_per_room ", "precision_per_room ", "recall_pixel ", "precision_pixel ", "gt_rooms ", "segments "}) {
        const size_t at = r.out.find(k);
        ASSERT_NE(at, std::string::npos) << k << " missing in\n" << r.out;
        const double v = std::stod(r.out.substr(at + std::string(k).size()));
        EXPECT_GE(v, 0.0) << k;
        if (std::string(k).rfind("recall", 0) == 0 || std::string(k).rfind("precision", 0) == 0) {
            EXPECT_LE(v, 1.0) << k;
        }
    }
    const CliResult j = runCli({"eval", mapPath("office_gt.png"), out + "/labels.png", "--json"});
    ASSERT_EQ(j.code, 0) << describe(j);
    const json s = json::parse(j.out, nullptr, false);
    ASSERT_FALSE(s.is_discarded()) << j.out;
    EXPECT_GT(s["gt_rooms"].get<int>(), 5);
    EXPECT_GT(s["segments"].get<int>(), 0);
    // Room F1 comes after every line printed before it, in JSON as keys of the same object.
    const size_t segmentsAt = r.out.find("\nsegments ");
    const size_t f1At = r.out.find("\nroom_f1 ");
    const size_t matchedAt = r.out.find("\nmatched_rooms ");
    ASSERT_NE(f1At, std::string::npos) << r.out;
    ASSERT_NE(matchedAt, std::string::npos) << r.out;
    EXPECT_LT(segmentsAt, f1At);
    EXPECT_LT(f1At, matchedAt);
    const int matched = s["matched_rooms"].get<int>();
    EXPECT_GT(matched, 0);
    EXPECT_NEAR(s["room_f1"].get<double>(), 2.0 * matched / (s["gt_rooms"].get<int>() + s["segments"].get<int>()),
                1e-12);
}

TEST(CliEval, RecallCapOfAFurnishedMap) {
    // maps/cluttered has furniture inside its rooms: cells that are room space in the ground truth but not free.
    TempDir tmp;
    const std::string out = tmp / "cl";
    ASSERT_EQ(runCli({"run", mapPath("cluttered.yaml"), "-o", out, "--export", "none"}).code, 0);
    const CliResult r =
        runCli({"eval", mapPath("cluttered_gt.png"), out + "/labels.png", "--cap", mapPath("cluttered.pgm"), "--json"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json s = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(s.is_discarded()) << r.out;
    const double cap = s["recall_cap_pixel"].get<double>();
    EXPECT_GT(cap, 0.5);
    EXPECT_LT(cap, 1.0);
    EXPECT_GT(s["recall_cap_per_room"].get<double>(), 0.5);
    EXPECT_LE(s["recall_cap_per_room"].get<double>(), 1.0);
    // No labelling of free cells beats the cap.
    EXPECT_LE(s["recall_pixel"].get<double>(), cap + 1e-12);
    EXPECT_NEAR(s["recall_pixel_of_cap"].get<double>(), s["recall_pixel"].get<double>() / cap, 1e-12);
    EXPECT_TRUE(s.contains("room_f1"));
    // Text: after the normal scores. The map YAML loads the same free cells as the bare image.
    const CliResult t =
        runCli({"eval", mapPath("cluttered_gt.png"), out + "/labels.png", "--cap", mapPath("cluttered.yaml")});
    ASSERT_EQ(t.code, 0) << describe(t);
    const size_t at = t.out.find("\nrecall_cap_pixel ");
    ASSERT_NE(at, std::string::npos) << t.out;
    EXPECT_LT(t.out.find("\nmatched_rooms "), at);
    EXPECT_NE(t.out.find("\nrecall_cap_per_room "), std::string::npos) << t.out;
    EXPECT_NE(t.out.find("\nrecall_pixel_of_cap "), std::string::npos) << t.out;
    EXPECT_NEAR(std::stod(t.out.substr(at + 18)), cap, 1e-4);
}

TEST(CliEval, KindScoreOnAGeneratedFloor) {
    const std::string dir = AG_SOURCE_DIR "/tests/data/good/genset/";
    TempDir tmp;
    const std::string out = tmp / "floor";
    const CliResult run = runCli({"run", dir + "floor_a.yaml", "-o", out, "--export", "none"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const CliResult r = runCli({"eval", dir + "floor_a_gt.png", out + "/labels.png", "--gt-kinds",
                                dir + "floor_a_gt.json", "--areas", out + "/areagraph.json", "--json"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json s = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(s.is_discarded()) << r.out;
    EXPECT_EQ(s["gt_rooms"].get<int>(), 4);
    EXPECT_EQ(s["gt_corridors"].get<int>(), 1);
    const int right = s["corridors_right"].get<int>();
    EXPECT_GE(right, 0);
    EXPECT_LE(right, 1);
    EXPECT_DOUBLE_EQ(s["corridor_kind_accuracy"].get<double>(), right);
    EXPECT_GE(s["rooms_as_corridor"].get<int>(), 0);
    EXPECT_LE(s["rooms_as_corridor"].get<int>(), 3);
    // Against what the run says: the corridor's best segment is the area under its point (one area covers it).
    const json doc = readJson(out + "/areagraph.json");
    int w = 0;
    int h = 0;
    const std::vector<uint16_t> labels = ag::loadLabelImage(out + "/labels.png", w, h);
    const uint16_t under = labels[static_cast<size_t>(80 * w + 80)];
    ASSERT_GT(under, 0);
    const bool corridor = doc["areas"][under - 1]["kind"] == "corridor";
    EXPECT_EQ(right, corridor ? 1 : 0) << r.out;

    const CliResult t = runCli({"eval", dir + "floor_a_gt.png", out + "/labels.png", "--gt-kinds",
                                dir + "floor_a_gt.json", "--areas", out + "/areagraph.json"});
    ASSERT_EQ(t.code, 0) << describe(t);
    for (const char *k :
         {"\ngt_corridors ", "\ncorridors_right ", "\ncorridor_kind_accuracy ", "\nrooms_as_corridor "}) {
        EXPECT_NE(t.out.find(k), std::string::npos) << k << " missing in\n" << t.out;
    }
    EXPECT_LT(t.out.find("\nmatched_rooms "), t.out.find("\ngt_corridors "));
}

TEST(CliEval, ColourGroundTruth) {
    // Two rooms of 20 x 10 in two flat colours on white with a black wall between (a binary PPM): a room each
    // with --gt-format colour; in the grey reading neither colour is above 250, so only the white margin is.
    const int w = 45;
    const int h = 12;
    std::string ppm = "P6\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n";
    std::vector<uint16_t> labels(static_cast<size_t>(w * h), 0);
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            const bool inside = r >= 1 && r <= 10 && c >= 1 && c <= 43;
            std::string px = "\xff\xff\xff";
            if (inside && c <= 20) {
                px = "\xc8\x78\x78";
                labels[static_cast<size_t>(r * w + c)] = 1;
            } else if (inside && c == 21) {
                px = std::string(3, '\0');
            } else if (inside && c <= 42) {
                px = "\x5a\xa0\xe6";
                labels[static_cast<size_t>(r * w + c)] = 2;
            }
            ppm += px;
        }
    }
    TempDir tmp;
    ag::test::writeAll(tmp / "gt.ppm", ppm);
    ag::test::writeAll(tmp / "labels.png", ag::encodeLabelPng(labels, w, h));
    const CliResult r = runCli({"eval", tmp / "gt.ppm", tmp / "labels.png", "--gt-format", "colour", "--json"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json s = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(s.is_discarded()) << r.out;
    EXPECT_EQ(s["gt_rooms"].get<int>(), 2);
    EXPECT_EQ(s["matched_rooms"].get<int>(), 2);
    EXPECT_DOUBLE_EQ(s["room_f1"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(s["recall_pixel"].get<double>(), 1.0);
    const CliResult g = runCli({"eval", tmp / "gt.ppm", tmp / "labels.png", "--json"});
    ASSERT_EQ(g.code, 0) << describe(g);
    const json grey = json::parse(g.out);
    EXPECT_EQ(grey["gt_rooms"].get<int>(), 1); // only the white margin (114 px)
    EXPECT_EQ(grey["matched_rooms"].get<int>(), 0);
    EXPECT_DOUBLE_EQ(grey["recall_pixel"].get<double>(), 0.0);
}

TEST(CliEval, PerfectSegmentationScoresOne) {
    // The ground truth's own rooms as labels: every score must be 1.
    int w = 0;
    int h = 0;
    const std::vector<uint8_t> gt = ag::loadGreyImage(mapPath("office_gt.png"), w, h);
    std::vector<uint16_t> labels(gt.size(), 0);
    // 8-connected flood fill of white regions (a label per room, as the scoring does).
    uint16_t next = 0;
    std::vector<size_t> stack;
    for (size_t s = 0; s < gt.size(); ++s) {
        if (gt[s] < 250 || labels[s] != 0) {
            continue;
        }
        ++next;
        labels[s] = next;
        stack.push_back(s);
        while (!stack.empty()) {
            const size_t i = stack.back();
            stack.pop_back();
            const int c = static_cast<int>(i % static_cast<size_t>(w));
            const int r = static_cast<int>(i / static_cast<size_t>(w));
            const int dc[8] = {1, -1, 0, 0, 1, 1, -1, -1};
            const int dr[8] = {0, 0, 1, -1, 1, -1, 1, -1};
            for (int k = 0; k < 8; ++k) {
                const int nc = c + dc[k];
                const int nr = r + dr[k];
                if (nc < 0 || nr < 0 || nc >= w || nr >= h) {
                    continue;
                }
                const size_t j = static_cast<size_t>(nr) * static_cast<size_t>(w) + static_cast<size_t>(nc);
                if (gt[j] >= 250 && labels[j] == 0) {
                    labels[j] = next;
                    stack.push_back(j);
                }
            }
        }
    }
    TempDir tmp;
    ag::test::writeAll(tmp / "perfect.png", ag::encodeLabelPng(labels, w, h));
    const CliResult r = runCli({"eval", mapPath("office_gt.png"), tmp / "perfect.png", "--json"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json s = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(s.is_discarded()) << r.out;
    EXPECT_NEAR(s["recall_per_room"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(s["precision_per_room"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(s["recall_pixel"].get<double>(), 1.0, 1e-9);
    EXPECT_NEAR(s["precision_pixel"].get<double>(), 1.0, 1e-9);
}

} // namespace
