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

/// The number before " ms" after `key` in the log's timing line (NAN when absent).
double loggedShare(const std::string &log, const std::string &key) {
    const size_t line = log.find("timings:");
    const size_t at = line == std::string::npos ? line : log.find(" " + key + " ", line);
    return at == std::string::npos ? NAN : std::stod(log.substr(at + key.size() + 2));
}

// Issue 14: every part of the command's wall time is in its timings, start-up before main included, and the
// planning stage that runs while the figures are written shows as a negative overlap, so the entries still add up
// to the total (and the log's shares to the log's total).
TEST(CliRun, TimingsAddUpWithStartupAndOverlap) {
    TempDir tmp;
    const std::string out = tmp / "office";
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", out});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json t = readJson(out + "/areagraph.json")["timings"];
    // `fonts`: the figures' fonts, loaded on a thread of their own beside the map's loading and the pipeline.
    for (const char *key : {"startup", "load_map", "fonts", "plan_grid", "passage_graph_voronoi", "figures", "export",
                            "overlap", "write", "total"}) {
        EXPECT_TRUE(t.contains(key)) << "timings has no '" << key << "': " << t.dump();
    }
    ASSERT_FALSE(HasFailure());
    EXPECT_GT(t["startup"].get<double>(), 0.0) << "the time before main (loading the libraries) is measured";
    EXPECT_LE(t["overlap"].get<double>(), 0.0);
    double sum = 0.0;
    for (const auto &[k, v] : t.items()) {
        sum += k == "total" ? 0.0 : v.get<double>();
    }
    EXPECT_NEAR(sum, t["total"].get<double>(), 0.05) << t.dump();
    // The log line: startup + pipeline + planning + outputs + in parallel = total (each rounded to 0.1 ms).
    const double shares = loggedShare(r.err, "startup") + loggedShare(r.err, "pipeline") +
                          loggedShare(r.err, "planning") + loggedShare(r.err, "outputs") +
                          loggedShare(r.err, "parallel");
    EXPECT_NEAR(shares, loggedShare(r.err, "total"), 0.3) << r.err;
    EXPECT_LE(loggedShare(r.err, "parallel"), 0.0) << r.err;
    // Without the graph exports the planning stage is not built (the other outputs still overlap).
    const std::string none = tmp / "none";
    const CliResult n = runCli({"run", mapPath("office.yaml"), "-o", none, "--export", "geojson"});
    ASSERT_EQ(n.code, 0) << describe(n);
    const json tn = readJson(none + "/areagraph.json")["timings"];
    EXPECT_LE(tn["overlap"].get<double>(), 0.0) << tn.dump();
    EXPECT_FALSE(tn.contains("passage_graph_voronoi")) << tn.dump();
    EXPECT_TRUE(tn.contains("startup")) << tn.dump();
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

// --- map conventions and flags shared by every command (issue 16)

namespace {

const std::string kGood = std::string(AG_SOURCE_DIR) + "/tests/data/good/";

/// World position of pixel `px` on a map with origin (ox, oy, yaw), rotated by hand (ROS map_server: the image
/// turns about its lower-left corner).
std::pair<double, double> rotated(double x, double y, double ox, double oy, double yaw, double res, int height) {
    const double u = x * res;
    const double v = (height - y) * res;
    return {ox + u * std::cos(yaw) - v * std::sin(yaw), oy + u * std::sin(yaw) + v * std::cos(yaw)};
}

std::string xyText(double x, double y) {
    char buf[80];
    std::snprintf(buf, sizeof buf, "%.6f,%.6f", x, y);
    return buf;
}

/// The "N areas, M passages" of a log line "map NAME: ... cells, N areas, M passages".
std::string areasAndPassages(const std::string &log) {
    const auto p = log.find(" passages");
    const auto c = log.rfind("cells, ", p);
    return p == std::string::npos || c == std::string::npos ? "" : log.substr(c + 7, p + 9 - c - 7);
}

} // namespace

TEST(CliRun, OriginYawRotatesEveryWorldCoordinate) {
    // two_rooms_yaw.yaml: two_rooms.pgm (40 x 20 px, 0.1 m) with origin [2.0, -1.0, 0.785].
    TempDir tmp;
    const std::string out = tmp / "yaw";
    const CliResult r = runCli({"run", kGood + "two_rooms_yaw.yaml", "-o", out, "--export", "geojson"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json doc = readJson(out + "/areagraph.json");
    EXPECT_DOUBLE_EQ(doc["map"]["origin"][2].get<double>(), 0.785);
    auto expectRotated = [](const json &px, const json &w) {
        const auto [x, y] = rotated(px[0].get<double>(), px[1].get<double>(), 2.0, -1.0, 0.785, 0.1, 20);
        EXPECT_NEAR(w[0].get<double>(), x, 2e-6) << px;
        EXPECT_NEAR(w[1].get<double>(), y, 2e-6) << px;
    };
    ASSERT_FALSE(doc["areas"].empty());
    size_t points = 0;
    for (const json &a : doc["areas"]) {
        expectRotated(a["label_point_px"], a["label_point_world"]);
        for (size_t k = 0; k < a["polygons_px"].size(); ++k) {
            const json &pp = a["polygons_px"][k]["outer"];
            const json &pw = a["polygons_world"][k]["outer"];
            ASSERT_EQ(pp.size(), pw.size());
            for (size_t i = 0; i < pp.size(); ++i, ++points) {
                expectRotated(pp[i], pw[i]);
            }
        }
    }
    EXPECT_GT(points, 8u);
    for (const json &p : doc["passages"]) {
        expectRotated(p["center_px"], p["center_world"]);
        expectRotated(p["line_px"][0], p["line_world"][0]);
    }
    for (const json &v : doc["topology"]["vertices"]) {
        expectRotated(v["p_px"], v["p_world"]);
    }
    // GeoJSON carries the same rotated points: every passage's LineString is its line_world.
    const json gj = readJson(out + "/areagraph.geojson");
    size_t lines = 0;
    for (const json &f : gj["features"]) {
        if (f["geometry"].is_object() && f["geometry"]["type"] == "LineString") {
            const int id = f["properties"]["id"].get<int>();
            const json &lw = doc["passages"][static_cast<size_t>(id)]["line_world"];
            EXPECT_NEAR(f["geometry"]["coordinates"][0][0].get<double>(), lw[0][0].get<double>(), 2e-6);
            EXPECT_NEAR(f["geometry"]["coordinates"][0][1].get<double>(), lw[0][1].get<double>(), 2e-6);
            ++lines;
        }
    }
    EXPECT_EQ(lines, doc["passages"].size());
}

TEST(CliPlan, UnitsMetresOnAYawedMapTakeAndGiveRotatedCoordinates) {
    // Two free cells far apart (every cell around them free), given in metres rotated by hand.
    const ag::OccupancyGrid g = ag::loadMap(kGood + "two_rooms_yaw.yaml", ag::MapParams{});
    int a = -1;
    int b = -1;
    for (int r = 2; r < g.meta.height - 2; ++r) {
        for (int c = 2; c < g.meta.width - 2; ++c) {
            bool open = true;
            for (int dr = -2; dr <= 2 && open; ++dr) {
                for (int dc = -2; dc <= 2 && open; ++dc) {
                    open = g.isFree(c + dc, r + dr);
                }
            }
            if (open && (a < 0 || c < a % g.meta.width)) {
                a = r * g.meta.width + c;
            }
            if (open && (b < 0 || c > b % g.meta.width)) {
                b = r * g.meta.width + c;
            }
        }
    }
    ASSERT_GE(a, 0);
    const int w = g.meta.width;
    const auto [sx, sy] = rotated(a % w + 0.5, a / w + 0.5, 2.0, -1.0, 0.785, 0.1, 20);
    const auto [gx, gy] = rotated(b % w + 0.5, b / w + 0.5, 2.0, -1.0, 0.785, 0.1, 20);
    TempDir tmp;
    const CliResult m = runCli({"plan", kGood + "two_rooms_yaw.yaml", "--from", xyText(sx, sy), "--to", xyText(gx, gy),
                                "--planner", "grid", "--json", "-o", tmp / "m"});
    ASSERT_EQ(m.code, 0) << describe(m);
    const json pm = json::parse(m.out)["planners"][0];
    ASSERT_TRUE(pm["found"].get<bool>()) << pm;
    EXPECT_NEAR(pm["path"].front()[0].get<double>(), sx, 1e-5);
    EXPECT_NEAR(pm["path"].front()[1].get<double>(), sy, 1e-5);
    EXPECT_NEAR(pm["path"].back()[0].get<double>(), gx, 1e-5);
    EXPECT_NEAR(pm["path"].back()[1].get<double>(), gy, 1e-5);
    // The same query in pixels: the same path, each point rotated by hand.
    const CliResult p =
        runCli({"plan", kGood + "two_rooms_yaw.yaml", "--units", "px", "--from",
                std::to_string(a % w) + "," + std::to_string(a / w), "--to",
                std::to_string(b % w) + "," + std::to_string(b / w), "--planner", "grid", "--json", "-o", tmp / "p"});
    ASSERT_EQ(p.code, 0) << describe(p);
    const json pp = json::parse(p.out)["planners"][0];
    ASSERT_EQ(pp["path"].size(), pm["path"].size());
    EXPECT_NEAR(pp["length_m"].get<double>(), pm["length_m"].get<double>(), 1e-5);
    for (size_t i = 0; i < pp["path"].size(); ++i) {
        const auto [x, y] = rotated(pp["path"][i][0].get<double>() + 0.5, pp["path"][i][1].get<double>() + 0.5, 2.0,
                                    -1.0, 0.785, 0.1, 20);
        EXPECT_NEAR(pm["path"][i][0].get<double>(), x, 2e-5) << i;
        EXPECT_NEAR(pm["path"][i][1].get<double>(), y, 2e-5) << i;
    }
}

TEST(CliPlan, TakesTheMapAndParameterFlagsOfRun) {
    // plan --door-width segments the map as run does with the same flag: the same areas and passages, which differ
    // from those without the flag on this map.
    TempDir tmp;
    const std::string map = mapPath("cluttered.yaml");
    const CliResult run = runCli({"run", map, "-o", tmp / "run", "--door-width", "1.2", "--export", "none", "--format",
                                  "png", "--layers", "areas"});
    ASSERT_EQ(run.code, 0) << describe(run);
    const json doc = readJson(tmp / "run/areagraph.json");
    EXPECT_EQ(doc["params"]["alpha"]["source"], "widths");
    const std::string counts =
        std::to_string(doc["areas"].size()) + " areas, " + std::to_string(doc["passages"].size()) + " passages";
    // A query between two neighbouring free cells (pixels), far from any wall.
    const ag::OccupancyGrid g = ag::loadMap(map, ag::MapParams{});
    std::string from;
    std::string to;
    for (int r = 3; r < g.meta.height - 3 && from.empty(); ++r) {
        for (int c = 3; c < g.meta.width - 3 && from.empty(); ++c) {
            bool open = true;
            for (int dr = -3; dr <= 3 && open; ++dr) {
                for (int dc = -3; dc <= 3 && open; ++dc) {
                    open = g.isFree(c + dc, r + dr);
                }
            }
            if (open) {
                from = std::to_string(c) + "," + std::to_string(r);
                to = std::to_string(c + 1) + "," + std::to_string(r);
            }
        }
    }
    ASSERT_FALSE(from.empty());
    const CliResult plan = runCli({"plan", map, "--from", from, "--to", to, "--units", "px", "--planner", "grid",
                                   "--door-width", "1.2", "-o", tmp / "plan"});
    ASSERT_EQ(plan.code, 0) << describe(plan);
    EXPECT_EQ(areasAndPassages(plan.err), counts) << plan.err;
    const CliResult plain =
        runCli({"plan", map, "--from", from, "--to", to, "--units", "px", "--planner", "grid", "-o", tmp / "plain"});
    ASSERT_EQ(plain.code, 0) << describe(plain);
    EXPECT_NE(areasAndPassages(plain.err), counts) << "the flag changes nothing on this map; pick another width";
    // bench-plan and a bad value: the same flags, the same checks.
    const CliResult bad = runCli({"bench-plan", map, "--corridor-width", "-2", "-o", tmp / "bench"});
    EXPECT_EQ(bad.code, 2) << describe(bad);
    EXPECT_NE(bad.err.find("--corridor-width"), std::string::npos) << describe(bad);
}

TEST(CliRun, UnexpectedArgumentsAreListedInTheOrderTyped) {
    TempDir tmp;
    const CliResult r = runCli({"run", mapPath("office.yaml"), "-o", tmp / "x", "--frobnicate", "1.6", "extra"});
    EXPECT_EQ(r.code, 2) << describe(r);
    ASSERT_EQ(r.errLines().size(), 1u) << describe(r);
    EXPECT_NE(r.err.find("not expected: --frobnicate 1.6 extra"), std::string::npos) << describe(r);
}

TEST(CliRun, GenericMapNamesGetTheirFolderNameInTheDefaultOutput) {
    // Five of twelve public ROS maps are called map.yaml: each lands in out/<its folder>_map/.
    TempDir tmp;
    for (const char *place : {"lab", "depot"}) {
        std::filesystem::create_directories(tmp / place);
        ag::test::writeAll(tmp / (std::string(place) + "/map.yaml"),
                           "image: " + kGood + "two_rooms.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n");
        const CliResult r = runCli({"run", std::string(place) + "/map.yaml", "--export", "none"}, tmp.path());
        ASSERT_EQ(r.code, 0) << describe(r);
        const json doc = readJson(tmp / ("out/" + std::string(place) + "_map/areagraph.json"));
        EXPECT_EQ(doc["map"]["source"], std::string(place) + "/map.yaml");
        EXPECT_EQ(doc["map"]["name"], "map");
    }
    EXPECT_FALSE(std::filesystem::exists(tmp / "out/map"));
}

TEST(CliRun, DefaultOutputFolderOfAnotherMapIsRefused) {
    TempDir tmp;
    for (const char *place : {"a", "b"}) {
        std::filesystem::create_directories(tmp / place);
        ag::test::writeAll(tmp / (std::string(place) + "/rooms.yaml"),
                           "image: " + kGood + "two_rooms.pgm\nresolution: 0.1\norigin: [0.0, 0.0, 0.0]\n");
    }
    const CliResult first = runCli({"run", "a/rooms.yaml", "--export", "none"}, tmp.path());
    ASSERT_EQ(first.code, 0) << describe(first);
    const std::string before = ag::test::readAll(tmp / "out/rooms/areagraph.json");
    // b/rooms.yaml would land in out/rooms/ too: refused, nothing touched.
    const CliResult second = runCli({"run", "b/rooms.yaml", "--export", "none"}, tmp.path());
    EXPECT_EQ(second.code, 4) << describe(second);
    ASSERT_EQ(second.errLines().size(), 1u) << describe(second);
    EXPECT_EQ(second.err.rfind("error: ", 0), 0u) << second.err;
    EXPECT_NE(second.err.find("a/rooms.yaml"), std::string::npos) << second.err;
    EXPECT_NE(second.err.find("-o"), std::string::npos) << second.err;
    EXPECT_EQ(ag::test::readAll(tmp / "out/rooms/areagraph.json"), before);
    // plan writes into the same default folder: refused the same way.
    const CliResult plan =
        runCli({"plan", "b/rooms.yaml", "--from", "5,5", "--to", "6,5", "--units", "px"}, tmp.path());
    EXPECT_EQ(plan.code, 4) << describe(plan);
    // The same map again, the same map by another path, or an explicit -o: written.
    EXPECT_EQ(runCli({"run", "a/rooms.yaml", "--export", "none"}, tmp.path()).code, 0);
    EXPECT_EQ(runCli({"run", tmp / "a/rooms.yaml", "--export", "none"}, tmp.path()).code, 0);
    const CliResult chosen = runCli({"run", "b/rooms.yaml", "-o", "out/rooms", "--export", "none"}, tmp.path());
    EXPECT_EQ(chosen.code, 0) << describe(chosen);
    EXPECT_EQ(readJson(tmp / "out/rooms/areagraph.json")["map"]["source"], "b/rooms.yaml");
}
