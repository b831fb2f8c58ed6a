// Sweeps, galleries and reports (issue 5): parsing and job planning, HTML/CSV generated from hand-written
// results.json / areagraph.json fixtures, the process runner with a fake job binary (failures, crashes, resume),
// and real `areagraph sweep` / `gallery` runs on maps/office.yaml.
#include "ag/errors.hpp"
#include "ag/report/gallery.hpp"
#include "ag/report/report.hpp"
#include "ag/report/sweep.hpp"
// GCC 12 reports a false -Wrestrict inside std::string's operator+ as inlined into runCli (GCC bug 105329).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wrestrict"
#endif
#include "e2e/cli_runner.hpp"

#include <algorithm>
#include <filesystem>
#include <gtest/gtest.h>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using ag::report::SweepParam;
using ag::test::describe;
using ag::test::readAll;
using ag::test::readJson;
using ag::test::runCli;
using ag::test::TempDir;
using nlohmann::json;

std::vector<std::string> csvLines(const std::string &csv) {
    std::vector<std::string> lines;
    std::istringstream is(csv);
    for (std::string l; std::getline(is, l);) {
        lines.push_back(l);
    }
    return lines;
}

size_t count(const std::string &hay, const std::string &needle) {
    size_t n = 0;
    for (size_t p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + needle.size())) {
        ++n;
    }
    return n;
}

int countStatus(const json &results, const std::string &status) {
    int n = 0;
    for (const json &r : results["jobs"]) {
        n += r.value("status", "") == status ? 1 : 0;
    }
    return n;
}

// ---------------------------------------------------------------------------------------------------------------
// Parameter specs, shards, job planning

TEST(SweepParam, ParsesValueLists) {
    const SweepParam p = ag::report::parseSweepParam("voronoi.clearance_m=0.1, 0.15,0.2");
    EXPECT_EQ(p.key, "voronoi.clearance_m");
    EXPECT_EQ(p.values, (std::vector<std::string>{"0.1", "0.15", "0.2"}));
}

TEST(SweepParam, ExpandsRangesIncludingStop) {
    EXPECT_EQ(ag::report::parseSweepParam("rooms.alpha_radius_m=0.1:0.5:0.1").values,
              (std::vector<std::string>{"0.1", "0.2", "0.3", "0.4", "0.5"}));
    EXPECT_EQ(ag::report::parseSweepParam("voronoi.dead_end_rounds=1:7:3").values,
              (std::vector<std::string>{"1", "4", "7"}));
    EXPECT_EQ(ag::report::parseSweepParam("x=1:2:0.25").values,
              (std::vector<std::string>{"1.00", "1.25", "1.50", "1.75", "2.00"}));
    EXPECT_EQ(ag::report::parseSweepParam("x=3:1:-1").values, (std::vector<std::string>{"3", "2", "1"}));
}

TEST(SweepParam, RejectsBadSyntaxNamingTheSpec) {
    for (const std::string bad : {"voronoi.clearance_m", "=1,2", "k=", "k=1,,2", "k=1:2", "k=1:2:0", "k=2:1:1",
                                  "k=a:2:1", "k=1,1", "k=0:1e9:1"}) {
        try {
            ag::report::parseSweepParam(bad);
            ADD_FAILURE() << "accepted " << bad;
        } catch (const ag::UsageError &e) {
            EXPECT_NE(std::string(e.what()).find("--param"), std::string::npos) << e.what();
        }
    }
}

TEST(SweepParam, ChecksKeysAndValuesAgainstTheParameterTable) {
    EXPECT_NO_THROW(ag::report::checkSweepParams({{"voronoi.clearance_m", {"0.1", "0.2"}}}));
    try {
        ag::report::checkSweepParams({{"voronoi.no_such_key", {"1"}}});
        ADD_FAILURE() << "unknown key accepted";
    } catch (const ag::UsageError &e) {
        EXPECT_NE(std::string(e.what()).find("voronoi.no_such_key"), std::string::npos) << e.what();
    }
    EXPECT_THROW(ag::report::checkSweepParams({{"voronoi.clearance_m", {"0.1", "-3"}}}), ag::UsageError);
    EXPECT_THROW(ag::report::checkSweepParams({{"voronoi.dead_end_rounds", {"1.5"}}}), ag::UsageError);
    EXPECT_THROW(ag::report::checkSweepParams({{"voronoi.clearance_m", {"0.1"}}, {"voronoi.clearance_m", {"0.2"}}}),
                 ag::UsageError);
}

TEST(SweepShard, ParsesKOfN) {
    EXPECT_EQ(ag::report::parseShard("2/8"), (ag::report::Shard{2, 8}));
    for (const std::string bad : {"0/2", "3/2", "1", "a/b", "1/0", "-1/2", "1/2/3"}) {
        EXPECT_THROW(ag::report::parseShard(bad), ag::UsageError) << bad;
    }
}

TEST(SweepPlan, CartesianProductInStableOrderWithStableFolderNames) {
    const std::vector<SweepParam> params = {{"voronoi.clearance_m", {"0.1", "0.2"}},
                                            {"rooms.alpha_radius_m", {"0.4", "0.5", "0.6"}}};
    const auto jobs = ag::report::planJobs({"a/office.yaml", "b/lab.png", "c/office.pgm"}, params, "");
    ASSERT_EQ(jobs.size(), 18u);
    EXPECT_EQ(jobs[0].id, "office__voronoi.clearance_m=0.1__rooms.alpha_radius_m=0.4");
    EXPECT_EQ(jobs[1].id, "office__voronoi.clearance_m=0.1__rooms.alpha_radius_m=0.5");
    EXPECT_EQ(jobs[3].id, "office__voronoi.clearance_m=0.2__rooms.alpha_radius_m=0.4");
    EXPECT_EQ(jobs[6].mapName, "lab");
    EXPECT_EQ(jobs[12].mapName, "office-2"); // same stem, later argument
    std::set<std::string> ids;
    for (size_t i = 0; i < jobs.size(); ++i) {
        EXPECT_EQ(jobs[i].index, static_cast<int>(i));
        ids.insert(jobs[i].id);
    }
    EXPECT_EQ(ids.size(), jobs.size());
    EXPECT_EQ(ag::report::planJobs({"a/office.yaml", "b/lab.png", "c/office.pgm"}, params, ""), jobs);
}

TEST(SweepPlan, ShardsPartitionTheJobs) {
    const auto jobs = ag::report::planJobs(
        {"m.png"},
        {{"voronoi.clearance_m", {"0.1", "0.2", "0.3", "0.4", "0.5"}}, {"voronoi.dead_end_rounds", {"1", "2"}}}, "");
    std::multiset<int> seen;
    for (int k = 1; k <= 3; ++k) {
        for (const auto &j : ag::report::shardJobs(jobs, {k, 3})) {
            seen.insert(j.index);
        }
    }
    EXPECT_EQ(seen.size(), jobs.size());
    EXPECT_EQ(std::set<int>(seen.begin(), seen.end()).size(), jobs.size());
}

TEST(SweepPlan, FindsGroundTruthByMapName) {
    const auto jobs =
        ag::report::planJobs({AG_SOURCE_DIR "/maps/office.yaml", "x/nothere.png"}, {}, AG_SOURCE_DIR "/maps");
    ASSERT_EQ(jobs.size(), 2u);
    EXPECT_EQ(fs::path(jobs[0].gtPath).filename(), "office_gt.png");
    EXPECT_EQ(jobs[1].gtPath, "");
}

TEST(SweepPlan, GroundTruthPatternNamesTheFile) {
    TempDir t;
    ag::test::writeAll(t / "office_gt_segmentation.png", "x");
    const auto jobs =
        ag::report::planJobs({"maps/office.yaml", "x/lab.png"}, {}, t.path().string(), "{name}_gt_segmentation.png");
    ASSERT_EQ(jobs.size(), 2u);
    EXPECT_EQ(jobs[0].gtPath, t / "office_gt_segmentation.png");
    EXPECT_EQ(jobs[1].gtPath, "");
    EXPECT_EQ(ag::report::gtFileFor("gt", "{name}/{name}.png", "a/b/lab.yaml"), "gt/lab/lab.png");
    for (const std::string bad : {"gt.png", "/abs/{name}.png", "../{name}.png"}) {
        EXPECT_THROW(ag::report::checkGtPattern(bad), ag::UsageError) << bad;
    }
    EXPECT_NO_THROW(ag::report::checkGtPattern("{name}_gt.png"));
}

TEST(SweepPlan, MapHashCoversTheImageAYamlNames) {
    TempDir t;
    ag::test::writeAll(t / "m.yaml", "image: m.pgm\nresolution: 0.05\n");
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n\x01");
    const std::string h1 = ag::report::mapHash(t / "m.yaml");
    EXPECT_EQ(h1.size(), 16u);
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n\x02");
    EXPECT_NE(ag::report::mapHash(t / "m.yaml"), h1);
    EXPECT_EQ(ag::report::mapHash(t / "none.yaml"), "");
}

TEST(SweepLastLine, TakesTheLastNonEmptyLine) {
    EXPECT_EQ(ag::report::lastLine("a\nerror: boom\n\n  \n"), "error: boom");
    EXPECT_EQ(ag::report::lastLine("progress 10%\rprogress 50%\rerror: x\n"), "error: x");
    EXPECT_EQ(ag::report::lastLine(""), "");
}

// ---------------------------------------------------------------------------------------------------------------
// Gallery and results table from a hand-written results.json

json fixtureResults() {
    auto row = [](int index, const std::string &c, const std::string &a, double recall, double precision) {
        const std::string id = "office__voronoi.clearance_m=" + c + "__rooms.alpha_radius_m=" + a;
        return json{{"id", id},
                    {"index", index},
                    {"map", "office"},
                    {"dir", id},
                    {"params", {{"voronoi.clearance_m", c}, {"rooms.alpha_radius_m", a}}},
                    {"status", "ok"},
                    {"exit_code", 0},
                    {"error", ""},
                    {"elapsed_s", 1.25},
                    {"alpha", {{"radius_m", std::stod(a)}, {"source", "explicit"}}},
                    {"counts", {{"areas", 10 + index}, {"passages", 9}}},
                    {"timings", {{"voronoi", 12.5}, {"rooms", 3.0}, {"total", 20.0}}},
                    {"scores", {{"recall_per_room", recall}, {"precision_per_room", precision}}},
                    {"files", {{"figure", "figure.png"}, {"thumb", "thumb.png"}, {"report", "report.html"}}}};
    };
    json jobs = json::array({row(0, "0.1", "0.4", 0.90, 0.80), row(1, "0.1", "0.5", 0.97, 0.95),
                             row(2, "0.2", "0.4", 0.99, 0.70), row(3, "0.2", "0.5", 0.50, 0.50)});
    jobs[3]["status"] = "failed";
    jobs[3]["exit_code"] = 7;
    jobs[3]["error"] = "error: map_io: office.yaml: map has 0.6 MP, more than map.max_megapixels = 0.1, a \"limit\"";
    jobs[3].erase("scores");
    jobs[3]["files"] = {{"log", "stderr.log"}};
    return {{"format", "areagraph-sweep"},
            {"version", 1},
            {"params", json::array({{{"key", "voronoi.clearance_m"}, {"values", {"0.1", "0.2"}}},
                                    {{"key", "rooms.alpha_radius_m"}, {"values", {"0.4", "0.5"}}}})},
            {"maps", {"office"}},
            {"shards", {"1/1"}},
            {"jobs", jobs}};
}

TEST(Gallery, BestJobUsesF1AndIgnoresFailedJobs) {
    const json r = fixtureResults();
    EXPECT_EQ(ag::report::bestJob(r, "office", "f1_per_room"), 1);
    EXPECT_EQ(ag::report::bestJob(r, "office", "recall_per_room"), 2);
    EXPECT_EQ(ag::report::bestJob(r, "office", "areas"), 2);         // job 3 has more areas but failed
    EXPECT_EQ(ag::report::bestJob(r, "office", "time_total_ms"), 0); // lower is better, ties -> first
    EXPECT_EQ(ag::report::bestJob(r, "lab", "f1_per_room"), -1);
    EXPECT_NEAR(ag::report::metricValue(r["jobs"][1], "f1_per_room"), 2 * 0.97 * 0.95 / 1.92, 1e-12);
    EXPECT_TRUE(std::isnan(ag::report::metricValue(r["jobs"][3], "f1_per_room")));
}

TEST(Gallery, HtmlHasOneGridCellPerJobTheBestMarkedAndFailuresListed) {
    const std::string html = ag::report::galleryHtml(fixtureResults());
    EXPECT_EQ(count(html, "<td class=\"cell "), 4u);
    EXPECT_EQ(count(html, "class=\"cell ok best\""), 1u);
    EXPECT_NE(html.find("class=\"cell ok best\" data-job=\"1\""), std::string::npos);
    EXPECT_NE(html.find("class=\"cell failed\" data-job=\"3\""), std::string::npos);
    // Rows are the first parameter, columns the second.
    EXPECT_NE(html.find("<th class=\"rowh\">clearance_m = 0.1</th>"), std::string::npos);
    EXPECT_NE(html.find("<th class=\"colh\">alpha_radius_m = 0.5</th>"), std::string::npos);
    // Thumbnails open the full figure; captions link the report; the failure text is escaped.
    const std::string d1 = "office__voronoi.clearance_m%3D0.1__rooms.alpha_radius_m%3D0.5";
    EXPECT_NE(html.find("<a href=\"" + d1 + "/figure.png\""), std::string::npos);
    EXPECT_NE(html.find("<img src=\"" + d1 + "/thumb.png\""), std::string::npos);
    EXPECT_NE(html.find(d1 + "/report.html"), std::string::npos);
    EXPECT_NE(html.find("Failed jobs (1)"), std::string::npos);
    EXPECT_NE(html.find("max_megapixels = 0.1, a &quot;limit&quot;"), std::string::npos);
    EXPECT_EQ(html.find("http://"), std::string::npos); // no network
    EXPECT_EQ(html.find("https://"), std::string::npos);
    EXPECT_NE(html.find("<option value=\"f1_per_room\" selected>"), std::string::npos);
}

TEST(Gallery, RoomF1IsAMetricAndCsvColumnsAfterTheOlderScores) {
    json r = fixtureResults();
    const std::string before = csvLines(ag::report::resultsCsv(r))[0];
    const double f1s[3] = {0.5, 0.6, 0.7};
    for (int i = 0; i < 3; ++i) {
        r["jobs"][i]["scores"]["room_f1"] = f1s[i];
        r["jobs"][i]["scores"]["matched_rooms"] = 5 + i;
    }
    const auto lines = csvLines(ag::report::resultsCsv(r));
    ASSERT_EQ(lines.size(), 5u);
    // The older columns keep their order; room_f1 and matched_rooms follow f1_per_room.
    const size_t f1 = before.find(",f1_per_room,");
    ASSERT_NE(f1, std::string::npos) << before;
    const std::string expected = before.substr(0, f1) + ",f1_per_room,room_f1,matched_rooms," +
                                 before.substr(f1 + std::string(",f1_per_room,").size());
    EXPECT_EQ(lines[0], expected);
    EXPECT_NE(lines[3].find(",0.7,7,"), std::string::npos) << lines[3];
    EXPECT_NEAR(ag::report::metricValue(r["jobs"][1], "room_f1"), 0.6, 1e-12);
    EXPECT_EQ(ag::report::bestJob(r, "office", "room_f1"), 2);
    const std::string html = ag::report::galleryHtml(r);
    EXPECT_NE(html.find("<option value=\"room_f1\""), std::string::npos);
    EXPECT_NE(html.find("<th>F1 matched</th>"), std::string::npos);
    EXPECT_NE(html.find("matched F1 0.700"), std::string::npos);
}

TEST(Gallery, MoreThanTwoParametersPutCombinationsOfTheRestIntoColumns) {
    json r = fixtureResults();
    r["params"].push_back({{"key", "areas.min_area_m2"}, {"values", {"1"}}});
    for (json &j : r["jobs"]) {
        j["params"]["areas.min_area_m2"] = "1";
    }
    const std::string html = ag::report::galleryHtml(r);
    EXPECT_EQ(count(html, "<th class=\"colh\">"), 2u);
    EXPECT_NE(html.find("<th class=\"colh\">alpha_radius_m = 0.4<br>min_area_m2 = 1</th>"), std::string::npos);
    EXPECT_EQ(count(html, "<th class=\"rowh\">"), 2u);
}

TEST(Gallery, CsvHasOneQuotedRowPerJob) {
    const std::string csv = ag::report::resultsCsv(fixtureResults());
    const auto lines = csvLines(csv);
    ASSERT_EQ(lines.size(), 5u);
    EXPECT_EQ(
        lines[0].rfind("id,index,map,map_hash,voronoi.clearance_m,rooms.alpha_radius_m,status,exit_code,error,", 0), 0u)
        << lines[0];
    EXPECT_NE(lines[0].find("time_voronoi_ms"), std::string::npos);
    EXPECT_NE(lines[0].find("recall_per_room"), std::string::npos);
    EXPECT_NE(lines[4].find(",failed,7,\"error: map_io: office.yaml: map has 0.6 MP, more than "
                            "map.max_megapixels = 0.1, a \"\"limit\"\"\","),
              std::string::npos)
        << lines[4];
    // Every row has as many fields as the header (no quoted commas in this fixture's other fields).
    const auto fields = [](const std::string &l) {
        size_t n = 1;
        bool q = false;
        for (char c : l) {
            q = c == '"' ? !q : q;
            n += (!q && c == ',') ? 1 : 0;
        }
        return n;
    };
    for (const std::string &l : lines) {
        EXPECT_EQ(fields(l), fields(lines[0])) << l;
    }
}

// ---------------------------------------------------------------------------------------------------------------
// report.html from a hand-written areagraph.json

json fixtureAreagraph() {
    return json::parse(R"({
      "format": "areagraph", "version": 1,
      "map": {"name": "two_rooms", "source": "maps/two_rooms.yaml", "width": 200, "height": 100,
              "resolution": 0.05, "origin": [-1.0, 2.0, 0.0]},
      "areas": [{"id": 0, "kind": "room", "area_m2": 20.5, "cells": 8200, "neighbours": [1], "passages": [0]},
                {"id": 1, "kind": "corridor", "area_m2": 4.25, "cells": 1700, "neighbours": [0], "passages": [0]}],
      "passages": [{"id": 0, "areas": [0, 1], "width_m": 0.9, "center_world": [3.5, 4.0]}],
      "params": {"voronoi.clearance_m": 0.15, "rooms.alpha_radius_m": 0.6, "areas.min_area_m2": 0.5,
                 "alpha": {"radius_px": 12.0, "radius_m": 0.6, "alpha_px2": 144.0, "source": "explicit",
                           "reason": "rooms.alpha_radius_m = 0.6 m given", "neck_clearances_px": [9.0, 10.0]}},
      "counts": {"voronoi_raw_vertices": 5000, "voronoi_raw_edges": 7400, "voronoi_kept_vertices": 300,
                 "voronoi_kept_edges": 310, "topology_vertices": 8, "topology_edges": 9, "areas": 2,
                 "passages": 1, "free_cells": 9900},
      "timings": {"load_map": 1.0, "voronoi": 30.0, "rooms": 10.0, "preprocess": 2.0, "total": 43.0},
      "scores": {"recall_per_room": 0.975, "precision_per_room": 0.9312, "recall_pixel": 0.99,
                 "precision_pixel": 0.98, "gt_rooms": 2, "segments": 2},
      "plans": {"planners": [{"name": "voronoi", "found": true, "length_m": 7.25, "time_ms": 0.2,
                              "areas": [0, 1], "path": [[0, 0], [1, 1]]}]}
    })");
}

TEST(Report, ShowsEverySectionFromTheDocument) {
    ag::report::FigureFiles figs;
    figs.figurePng = "figure.png";
    figs.figureSvg = "figure.svg";
    figs.layers = {"map", "voronoi", "areas", "passages"};
    const std::string html = ag::report::runReportHtml(fixtureAreagraph(), figs);
    EXPECT_NE(html.find("Area Graph report: two_rooms"), std::string::npos);
    EXPECT_NE(html.find("200 × 100 cells"), std::string::npos);
    EXPECT_NE(html.find("rooms.alpha_radius_m = 0.6 m given"), std::string::npos); // how alpha was chosen
    EXPECT_NE(html.find("<td class=\"n\">5000</td><td class=\"n\">300</td><td class=\"n\">8</td>"),
              std::string::npos);                      // Voronoi vertices before / after pruning / Topology Graph
    EXPECT_NE(html.find("0.9750"), std::string::npos); // scores
    EXPECT_NE(html.find("<th>length_m</th>"), std::string::npos); // plans table
    EXPECT_EQ(count(html, "<tr><td class=\"n\">"), 3u);           // 2 areas + 1 passage rows
    EXPECT_NE(html.find(">20.50</td>"), std::string::npos);
    EXPECT_NE(html.find("<img id=\"L-voronoi\" src=\"layers/voronoi.png\""), std::string::npos);
    EXPECT_NE(html.find("<input type=\"checkbox\" value=\"areas\" checked>"), std::string::npos);
    EXPECT_NE(html.find("<input type=\"checkbox\" value=\"voronoi\">"), std::string::npos); // off at first
    EXPECT_NE(html.find("<tr class=\"changed\"><td><code>rooms.alpha_radius_m</code>"), std::string::npos);
    EXPECT_EQ(html.find("<tr class=\"changed\"><td><code>voronoi.clearance_m</code>"), std::string::npos);
    // Stage timings in pipeline order, not alphabetical.
    EXPECT_LT(html.find("<td>load_map</td>"), html.find("<td>preprocess</td>"));
    EXPECT_LT(html.find("<td>preprocess</td>"), html.find("<td>voronoi</td>"));
    EXPECT_LT(html.find("<td>voronoi</td>"), html.find("<td>rooms</td>"));
    EXPECT_EQ(html.find("http"), std::string::npos);
}

TEST(Report, ShowsRoomF1WhenTheScoresHaveIt) {
    json doc = fixtureAreagraph();
    doc["scores"]["room_f1"] = 0.6667;
    doc["scores"]["matched_rooms"] = 1;
    const std::string html = ag::report::runReportHtml(doc, {});
    EXPECT_NE(html.find("<th>room F1</th><td class=\"n\" colspan=\"2\" id=\"room-f1\">0.6667</td>"), std::string::npos);
    EXPECT_NE(html.find("1 matched one to one"), std::string::npos);
    // Documents written before room F1 existed have no such row.
    EXPECT_EQ(ag::report::runReportHtml(fixtureAreagraph(), {}).find("room-f1"), std::string::npos);
}

TEST(Report, SurvivesAPartialDocument) {
    const std::string html = ag::report::runReportHtml(json::object(), {});
    EXPECT_NE(html.find("No areas."), std::string::npos);
    EXPECT_NE(html.find("No figures were written"), std::string::npos);
    EXPECT_EQ(html.find("id=\"scores\""), std::string::npos);
}

TEST(Report, ScanFiguresOrdersLayersLikeTheFigure) {
    TempDir t;
    fs::create_directories(t.path() / "layers");
    for (const char *l : {"scalebar", "map", "areas", "zzz-extra"}) {
        ag::test::writeAll(t.path() / "layers" / (std::string(l) + ".png"), "x");
    }
    ag::test::writeAll(t.path() / "figure.png", "x");
    const auto f = ag::report::scanFigures(t.path().string());
    EXPECT_EQ(f.layers, (std::vector<std::string>{"map", "areas", "scalebar", "zzz-extra"}));
    EXPECT_EQ(f.figurePng, "figure.png");
    EXPECT_EQ(f.figureSvg, "");
}

TEST(Report, WriteRunReportNamesAMissingDocument) {
    TempDir t;
    try {
        ag::report::writeRunReport(t.path().string());
        ADD_FAILURE() << "no error";
    } catch (const ag::InputError &e) {
        EXPECT_NE(std::string(e.what()).find("areagraph.json"), std::string::npos) << e.what();
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The process runner with a fake `areagraph` (a shell script): failures, crashes, resume, shards, merge.

std::string writeFakeRunner(const TempDir &t) {
    const std::string path = t / "fake_areagraph.sh";
    ag::test::writeAll(path, R"SH(#!/bin/sh
# Fake `areagraph run MAP -o DIR --set voronoi.dead_end_rounds=V`: V=7 fails cleanly, V=9 crashes.
out=""; v=""
while [ $# -gt 0 ]; do
  case "$1" in
    -o) out="$2"; shift ;;
    --set) [ -z "$v" ] && v="${2#*=}"; shift ;;  # the first --set is the one the test varies
  esac
  shift
done
echo "fake: starting $v" >&2
if [ "$v" = "7" ]; then echo "error: fake: rounds 7 is impossible" >&2; exit 3; fi
if [ "$v" = "9" ]; then kill -SEGV $$; fi
echo "{\"counts\":{\"areas\":$v,\"passages\":1},\"timings\":{\"voronoi\":1.5,\"total\":2.5},\"params\":{\"alpha\":{\"radius_m\":0.5,\"source\":\"auto\"}},\"scores\":{\"recall_per_room\":0.$v,\"precision_per_room\":0.9}}" > "$out/areagraph.json"
date +%s%N > "$out/ran.txt"
)SH");
    fs::permissions(path, fs::perms::owner_all);
    return path;
}

ag::report::SweepOptions fakeOptions(const std::string &exe, const std::string &out) {
    ag::report::SweepOptions o;
    o.exe = exe;
    o.outDir = out;
    o.jobs = 3;
    return o;
}

TEST(SweepRunner, FailingAndCrashingJobsAreListedWithoutLosingOthers) {
    TempDir t;
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n");
    const auto exe = writeFakeRunner(t);
    std::vector<std::string> lines;
    auto opt = fakeOptions(exe, t / "sw");
    opt.out = [&](const std::string &s) { lines.push_back(s); };
    const auto sum =
        ag::report::runSweep({t / "m.pgm"}, {{"voronoi.dead_end_rounds", {"1", "7", "3", "9", "5"}}}, "", opt);
    EXPECT_EQ(sum.total, 5);
    EXPECT_EQ(sum.ran, 5);
    EXPECT_EQ(sum.ok, 3);
    EXPECT_EQ(sum.failed, 2);
    EXPECT_EQ(sum.firstFailedExit, 3);
    const json r = readJson(t / "sw/results.json");
    ASSERT_EQ(r["jobs"].size(), 5u);
    EXPECT_EQ(r["jobs"][0]["status"], "ok");
    EXPECT_EQ(r["jobs"][0]["counts"]["areas"], 1);
    EXPECT_EQ(r["jobs"][1]["status"], "failed");
    EXPECT_EQ(r["jobs"][1]["exit_code"], 3);
    EXPECT_EQ(r["jobs"][1]["error"], "error: fake: rounds 7 is impossible");
    EXPECT_EQ(r["jobs"][3]["status"], "failed");
    EXPECT_EQ(r["jobs"][3]["exit_code"], 128 + 11);
    EXPECT_NE(r["jobs"][3]["error"].get<std::string>().find("signal 11"), std::string::npos) << r["jobs"][3];
    EXPECT_EQ(r["jobs"][4]["status"], "ok");
    const auto csv = csvLines(readAll(t / "sw/results.csv"));
    EXPECT_EQ(csv.size(), 6u);
    const std::string html = readAll(t / "sw/index.html");
    EXPECT_NE(html.find("rounds 7 is impossible"), std::string::npos);
    EXPECT_EQ(lines.size(), 6u); // the start line and one line per finished job
}

TEST(SweepRunner, ResumeSkipsFinishedJobsAndRerunsFailedOnes) {
    TempDir t;
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n");
    const auto exe = writeFakeRunner(t);
    const std::vector<SweepParam> params = {{"voronoi.dead_end_rounds", {"1", "2", "7"}}};
    auto opt = fakeOptions(exe, t / "sw");
    ag::report::runSweep({t / "m.pgm"}, params, "", opt);
    const std::string d1 = t / "sw/m__voronoi.dead_end_rounds=1";
    const std::string before = readAll(d1 + "/ran.txt");
    ASSERT_FALSE(before.empty());
    // Simulate an interrupted sweep: job 2 never finished (no marker).
    fs::remove(t / "sw/m__voronoi.dead_end_rounds=2/job.json");
    opt.resume = true;
    const auto sum = ag::report::runSweep({t / "m.pgm"}, params, "", opt);
    EXPECT_EQ(sum.skipped, 1);
    EXPECT_EQ(sum.ran, 2); // the unfinished job and the failed one
    EXPECT_EQ(sum.ok, 2);
    EXPECT_EQ(readAll(d1 + "/ran.txt"), before); // not re-run
    const json r = readJson(t / "sw/results.json");
    EXPECT_EQ(countStatus(r, "ok"), 2);
    EXPECT_EQ(countStatus(r, "failed"), 1);
}

TEST(SweepRunner, ShardsMergeIntoOneGallery) {
    TempDir t;
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n");
    const auto exe = writeFakeRunner(t);
    const std::vector<SweepParam> params = {{"voronoi.dead_end_rounds", {"1", "2", "3"}},
                                            {"voronoi.clearance_m", {"0.1", "0.2"}}};
    for (int k = 1; k <= 2; ++k) {
        auto opt = fakeOptions(exe, t / ("sw/shard" + std::to_string(k)));
        opt.shard = {k, 2};
        EXPECT_EQ(ag::report::runSweep({t / "m.pgm"}, params, "", opt).total, 3);
    }
    const json merged = ag::report::mergeSweeps({t / "sw/shard1", t / "sw/shard2"}, t / "sw");
    ASSERT_EQ(merged["jobs"].size(), 6u);
    for (size_t i = 0; i < 6; ++i) {
        EXPECT_EQ(merged["jobs"][i]["index"], static_cast<int>(i));
        EXPECT_EQ(merged["jobs"][i]["status"], "ok");
        const std::string dir = merged["jobs"][i]["dir"];
        EXPECT_TRUE(fs::exists(t.path() / "sw" / dir / "areagraph.json")) << dir;
    }
    EXPECT_EQ(merged["shards"].size(), 2u);
    ag::report::writeSweepOutputs(merged, t / "sw");
    const std::string html = readAll(t / "sw/index.html");
    EXPECT_EQ(count(html, "class=\"cell ok"), 6u);
    EXPECT_NE(html.find("href=\"shard1/m__voronoi.dead_end_rounds%3D1__voronoi.clearance_m%3D0.1/"), std::string::npos);
    EXPECT_THROW(ag::report::mergeSweeps({t / "nothing"}, t / "sw"), ag::InputError);
}

TEST(SweepRunner, ShardsSharingOneFolderAreRecoveredFromJobMarkers) {
    TempDir t;
    ag::test::writeAll(t / "m.pgm", "P5 1 1 255\n");
    const auto exe = writeFakeRunner(t);
    const std::vector<SweepParam> params = {{"voronoi.dead_end_rounds", {"1", "2", "3", "4"}}};
    for (int k = 1; k <= 2; ++k) {
        auto opt = fakeOptions(exe, t / "sw"); // the same folder: shard 2's results.json replaces shard 1's
        opt.shard = {k, 2};
        ag::report::runSweep({t / "m.pgm"}, params, "", opt);
    }
    EXPECT_EQ(readJson(t / "sw/results.json")["jobs"].size(), 2u);
    const json merged = ag::report::mergeSweeps({t / "sw"}, t / "sw");
    ASSERT_EQ(merged["jobs"].size(), 4u);
    EXPECT_EQ(countStatus(merged, "ok"), 4);
    EXPECT_EQ(merged["jobs"][0]["id"], "m__voronoi.dead_end_rounds=1");
}

// ---------------------------------------------------------------------------------------------------------------
// The real command line on maps/office.yaml

class SweepCli : public ::testing::Test {
  protected:
    void SetUp() override {
        if (!fs::exists(AG_CLI)) {
            GTEST_SKIP() << "areagraph binary not built: " << AG_CLI;
        }
    }
    std::string office = ag::test::mapPath("office.yaml");
    std::string maps = std::string(AG_SOURCE_DIR) + "/maps";
};

TEST_F(SweepCli, RunsTheProductWritesResultsAndResumes) {
    TempDir t;
    const auto r = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1,0.15", "--param",
                           "areas.min_area_m2=0.5:1.0:0.5", "-j", "2", "--gt", maps, "-o", t / "sw"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 4u);
    EXPECT_EQ(countStatus(res, "ok"), 4) << res.dump(1);
    for (const json &j : res["jobs"]) {
        EXPECT_TRUE(j["scores"].contains("recall_per_room")) << j.dump();
        EXPECT_GT(j["counts"]["areas"].get<int>(), 0);
        EXPECT_TRUE(j["timings"].contains("total"));
        const fs::path dir = t.path() / "sw" / j["dir"].get<std::string>();
        EXPECT_TRUE(fs::exists(dir / "areagraph.json"));
        EXPECT_TRUE(fs::exists(dir / "report.html"));
        EXPECT_TRUE(fs::exists(dir / "thumb.png"));
        EXPECT_TRUE(fs::exists(dir / "job.json"));
        // The job really ran with its values.
        const json doc = readJson((dir / "areagraph.json").string());
        EXPECT_EQ(ag::test::readAll(dir / "job.json").empty(), false);
        EXPECT_NEAR(doc["params"]["voronoi.clearance_m"].get<double>(),
                    std::stod(j["params"]["voronoi.clearance_m"].get<std::string>()), 1e-9);
        EXPECT_NEAR(doc["params"]["areas.min_area_m2"].get<double>(),
                    std::stod(j["params"]["areas.min_area_m2"].get<std::string>()), 1e-9);
    }
    const auto csv = csvLines(readAll(t / "sw/results.csv"));
    EXPECT_EQ(csv.size(), 5u);
    const std::string html = readAll(t / "sw/index.html");
    EXPECT_EQ(count(html, "class=\"cell ok"), 4u);
    EXPECT_EQ(count(html, "class=\"cell ok best\""), 1u);

    const auto again = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1,0.15", "--param",
                               "areas.min_area_m2=0.5:1.0:0.5", "-j", "2", "--gt", maps, "-o", t / "sw", "--resume"});
    ASSERT_EQ(again.code, 0) << describe(again);
    EXPECT_NE(again.err.find("4 of 4 jobs already done"), std::string::npos) << again.err;
    EXPECT_NE(again.err.find("0 jobs to run"), std::string::npos) << again.err;
    EXPECT_EQ(readJson(t / "sw/results.json")["jobs"].size(), 4u);
}

TEST_F(SweepCli, AFailingJobIsListedAndTheOthersFinish) {
    TempDir t;
    // 0.001 MP passes the parameter table (> 0) but no map fits: the job itself fails.
    const auto r = runCli({"sweep", office, "--param", "map.max_megapixels=0.001,150", "-j", "2", "-o", t / "sw"});
    EXPECT_NE(r.code, 0) << describe(r);
    EXPECT_NE(r.err.find("1 of 2 jobs failed"), std::string::npos) << r.err;
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 2u);
    EXPECT_EQ(res["jobs"][0]["status"], "failed");
    EXPECT_FALSE(res["jobs"][0]["error"].get<std::string>().empty());
    EXPECT_NE(res["jobs"][0]["exit_code"], 0);
    EXPECT_EQ(res["jobs"][1]["status"], "ok");
    const std::string html = readAll(t / "sw/index.html");
    EXPECT_NE(html.find("Failed jobs (1)"), std::string::npos);
    EXPECT_NE(html.find(res["jobs"][0]["id"].get<std::string>()), std::string::npos);
}

TEST_F(SweepCli, ShardsAndGalleryMerge) {
    TempDir t;
    for (const char *k : {"1/2", "2/2"}) {
        const auto r = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1,0.15,0.2", "-j", "2", "--shard", k,
                               "-o", t / (std::string("sw/s") + k[0])});
        ASSERT_EQ(r.code, 0) << describe(r);
    }
    EXPECT_EQ(readJson(t / "sw/s1/results.json")["jobs"].size(), 2u);
    EXPECT_EQ(readJson(t / "sw/s2/results.json")["jobs"].size(), 1u);
    const auto g = runCli({"gallery", t / "sw/s1", t / "sw/s2"});
    ASSERT_EQ(g.code, 0) << describe(g);
    const json merged = readJson(t / "sw/results.json"); // common parent of the shard folders
    ASSERT_EQ(merged["jobs"].size(), 3u);
    EXPECT_EQ(countStatus(merged, "ok"), 3);
    EXPECT_EQ(csvLines(readAll(t / "sw/results.csv")).size(), 4u);
    EXPECT_EQ(count(readAll(t / "sw/index.html"), "class=\"cell ok"), 3u);
}

TEST_F(SweepCli, MapsMayFollowParamOptions) {
    TempDir t;
    const auto r = runCli({"sweep", "--param", "voronoi.clearance_m=0.15", office, "--param", "areas.min_area_m2=0.5",
                           maps + "/cluttered.yaml", "-o", t / "sw"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 2u);
    EXPECT_EQ(res["jobs"][0]["map"], "office");
    EXPECT_EQ(res["jobs"][1]["map"], "cluttered");
    EXPECT_EQ(res["jobs"][1]["params"]["areas.min_area_m2"], "0.5");
}

TEST_F(SweepCli, BadParamsAreUsageErrorsNamingThem) {
    TempDir t;
    const auto bad = runCli({"sweep", office, "--param", "voronoi.clearance_m", "-o", t / "sw"});
    EXPECT_EQ(bad.code, 2) << describe(bad);
    EXPECT_NE(bad.err.find("voronoi.clearance_m"), std::string::npos) << bad.err;
    const auto unknown = runCli({"sweep", office, "--param", "voronoi.bogus=1,2", "-o", t / "sw"});
    EXPECT_EQ(unknown.code, 2) << describe(unknown);
    EXPECT_NE(unknown.err.find("voronoi.bogus"), std::string::npos) << unknown.err;
    const auto range = runCli({"sweep", office, "--param", "voronoi.clearance_m=-1,0.2", "-o", t / "sw"});
    EXPECT_EQ(range.code, 2) << describe(range);
    const auto shard = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1", "--shard", "3/2"});
    EXPECT_EQ(shard.code, 2) << describe(shard);
    const auto missing = runCli({"sweep", t / "nope.yaml", "--param", "voronoi.clearance_m=0.1", "-o", t / "sw"});
    EXPECT_EQ(missing.code, 3) << describe(missing);
    EXPECT_NE(missing.err.find("nope.yaml"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(t / "sw/results.json")); // nothing started
    const auto gal = runCli({"gallery", t / "nothing"});
    EXPECT_EQ(gal.code, 3) << describe(gal);
}

TEST_F(SweepCli, TakesTheMapAndParameterFlagsOfRun) {
    // --resolution for a bare image and the width flags reach every job: the jobs' maps are at 0.1 m/cell and their
    // alpha comes from the widths.
    TempDir t;
    const auto r = runCli({"sweep", maps + "/office.pgm", "--param", "voronoi.clearance_m=0.15,0.2", "--resolution",
                           "0.1", "--door-width", "1.6", "--corridor-width", "2.4", "-j", "2", "-o", t / "sw"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 2u);
    for (const json &j : res["jobs"]) {
        EXPECT_EQ(j["status"], "ok") << j.dump();
        EXPECT_EQ(j["alpha"]["source"], "widths") << j.dump();
        const json doc = readJson(t / ("sw/" + j["id"].get<std::string>() + "/areagraph.json"));
        EXPECT_DOUBLE_EQ(doc["map"]["resolution"].get<double>(), 0.1);
        EXPECT_DOUBLE_EQ(doc["params"]["rooms.door_width_m"].get<double>(), 1.6);
        EXPECT_DOUBLE_EQ(doc["params"]["rooms.corridor_width_m"].get<double>(), 2.4);
    }
}

TEST_F(SweepCli, AFlagFixingASweptKeyIsRefusedSayingWhy) {
    TempDir t;
    const auto door =
        runCli({"sweep", office, "--param", "rooms.door_width_m=1,1.5", "--door-width", "1.2", "-o", t / "sw"});
    EXPECT_EQ(door.code, 2) << describe(door);
    EXPECT_NE(door.err.find("--door-width"), std::string::npos) << door.err;
    EXPECT_NE(door.err.find("rooms.door_width_m"), std::string::npos) << door.err;
    const auto set = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1,0.2", "--set",
                             "voronoi.clearance_m=0.3", "-o", t / "sw"});
    EXPECT_EQ(set.code, 2) << describe(set);
    EXPECT_NE(set.err.find("voronoi.clearance_m"), std::string::npos) << set.err;
    const auto cfg =
        runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1", "--config", t / "none.yaml", "-o", t / "sw"});
    EXPECT_EQ(cfg.code, 2) << describe(cfg);
    EXPECT_NE(cfg.err.find("none.yaml"), std::string::npos) << cfg.err;
    EXPECT_FALSE(fs::exists(t / "sw/results.json")); // nothing started
}

TEST_F(SweepCli, GroundTruthPatternAndTheFileLookedFor) {
    TempDir t;
    fs::create_directories(t / "gt");
    fs::copy_file(maps + "/office_gt.png", t / "gt/office_gt_segmentation.png");
    // The default pattern finds nothing there: refused before any job, naming the file it looked for.
    const auto missing =
        runCli({"sweep", office, "--param", "voronoi.clearance_m=0.15", "--gt", t / "gt", "-o", t / "sw"});
    EXPECT_EQ(missing.code, 3) << describe(missing);
    EXPECT_NE(missing.err.find(t / "gt/office_gt.png"), std::string::npos) << missing.err;
    EXPECT_FALSE(fs::exists(t / "sw/results.json"));
    const auto r = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.15", "--gt", t / "gt", "--gt-pattern",
                           "{name}_gt_segmentation.png", "-o", t / "sw"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 1u);
    EXPECT_TRUE(res["jobs"][0]["scores"].contains("recall_per_room")) << res.dump(1);
    const auto noName = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.15", "--gt", t / "gt",
                                "--gt-pattern", "gt.png", "-o", t / "sw2"});
    EXPECT_EQ(noName.code, 2) << describe(noName);
    EXPECT_NE(noName.err.find("{name}"), std::string::npos) << noName.err;
    const auto noDir = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.15", "--gt-pattern",
                               "{name}_gt_segmentation.png", "-o", t / "sw3"});
    EXPECT_EQ(noDir.code, 2) << describe(noDir);
    EXPECT_NE(noDir.err.find("--gt"), std::string::npos) << noDir.err;
}

TEST_F(SweepCli, RunWritesAReportThatRebuildsFromFiles) {
    TempDir t;
    const auto r = runCli({"run", office, "-o", t / "run", "--gt", maps + "/office_gt.png"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const std::string html = readAll(t / "run/report.html");
    ASSERT_FALSE(html.empty());
    EXPECT_NE(html.find("Area Graph report: office"), std::string::npos);
    EXPECT_NE(html.find("id=\"scores\""), std::string::npos);
    EXPECT_NE(html.find("id=\"area-table\""), std::string::npos);
    fs::remove(t / "run/report.html");
    const auto rb = runCli({"report", t / "run"});
    ASSERT_EQ(rb.code, 0) << describe(rb);
    EXPECT_EQ(readAll(t / "run/report.html"), html);
}

TEST_F(SweepCli, KeepLeavesWhatTheGalleryNeedsAndJobJsonRemakesTheRest) {
    TempDir t;
    const auto r =
        runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1,0.2", "-j", "2", "--gt", maps, "-o", t / "sw"});
    ASSERT_EQ(r.code, 0) << describe(r);
    const json res = readJson(t / "sw/results.json");
    ASSERT_EQ(res["jobs"].size(), 2u);
    const fs::path job = t.path() / "sw" / res["jobs"][0]["dir"].get<std::string>();
    std::set<std::string> files;
    uintmax_t kept = 0;
    for (const auto &e : fs::recursive_directory_iterator(job)) {
        files.insert(fs::relative(e.path(), job).string());
        kept += e.is_regular_file() ? e.file_size() : 0;
    }
    // What --keep keeps, the sweep's job.json, and the comparing gallery's picture (cmp.png, cmp.ref).
    EXPECT_EQ(files, (std::set<std::string>{"thumb.png", "areagraph.json", "labels.png", "stdout.log", "stderr.log",
                                            "report.html", "job.json", "cmp.png", "cmp.ref"}));
    // The gallery and the rebuilt report link only files that are there.
    for (const auto &[page, base] :
         {std::pair<fs::path, fs::path>{t.path() / "sw/index.html", t.path() / "sw"}, {job / "report.html", job}}) {
        const std::string html = readAll(page);
        for (const std::string attr : {"src=\"", "href=\""}) {
            for (size_t p = html.find(attr); p != std::string::npos; p = html.find(attr, p + 1)) {
                const size_t b = p + attr.size();
                std::string link = html.substr(b, html.find('"', b) - b);
                if (link.empty() || link[0] == '#' || link.find("://") != std::string::npos ||
                    link.rfind("data:", 0) == 0) {
                    continue;
                }
                for (size_t q = link.find("%3D"); q != std::string::npos; q = link.find("%3D")) {
                    link.replace(q, 3, "=");
                }
                EXPECT_TRUE(fs::exists(base / link)) << page << " links " << link;
            }
        }
    }
    // job.json records the command that remakes every output, from any folder.
    const json marker = readJson((job / "job.json").string());
    const std::string command = marker.value("command", "");
    ASSERT_NE(command.find(" run "), std::string::npos) << marker;
    EXPECT_EQ(command.find("--export none"), std::string::npos) << command;
    ASSERT_EQ(std::system(("cd / && " + command + " >/dev/null 2>&1").c_str()), 0) << command;
    for (const char *f : {"figure.png", "figure.svg", "figure.pdf", "overview.png", "areagraph.geojson", "layers"}) {
        EXPECT_TRUE(fs::exists(job / f)) << f;
    }
    EXPECT_EQ(readJson((job / "areagraph.json").string())["counts"], res["jobs"][0]["counts"]);

    // --keep all keeps everything run writes; a narrower list keeps less.
    const auto all = runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1", "--keep", "all", "-o", t / "all"});
    ASSERT_EQ(all.code, 0) << describe(all);
    const fs::path allJob = t.path() / "all" / readJson(t / "all/results.json")["jobs"][0]["dir"].get<std::string>();
    uintmax_t full = 0;
    for (const auto &e : fs::recursive_directory_iterator(allJob)) {
        full += e.is_regular_file() ? e.file_size() : 0;
    }
    EXPECT_TRUE(fs::exists(allJob / "figure.svg"));
    EXPECT_TRUE(fs::exists(allJob / "layers"));
    EXPECT_LT(kept * 2, full) << kept << " bytes kept by default, " << full << " with --keep all";
    std::cout << "one office job: " << kept << " bytes with the default --keep, " << full << " with --keep all\n";
    const auto few =
        runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1", "--keep", "thumb,log", "-o", t / "few"});
    ASSERT_EQ(few.code, 0) << describe(few);
    const json fr = readJson(t / "few/results.json");
    EXPECT_EQ(fr["jobs"][0]["status"], "ok") << fr; // its row was read before areagraph.json went
    EXPECT_TRUE(fr["jobs"][0].contains("counts"));
    const fs::path fewJob = t.path() / "few" / fr["jobs"][0]["dir"].get<std::string>();
    EXPECT_FALSE(fs::exists(fewJob / "areagraph.json"));
    EXPECT_TRUE(fs::exists(fewJob / "thumb.png"));
    const auto bad =
        runCli({"sweep", office, "--param", "voronoi.clearance_m=0.1", "--keep", "thumbs", "-o", t / "bad"});
    EXPECT_EQ(bad.code, 2) << describe(bad);
    EXPECT_NE(bad.err.find("--keep 'thumbs': unknown item 'thumbs'"), std::string::npos) << bad.err;
}

} // namespace
