// plan.json and bench_plan.json / .csv (issue 14): the documents of `plan` and `bench-plan`, with a format name
// and version like areagraph.json.
#include "ag/plan_json.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace ag {

namespace {

using json = nlohmann::json;

double round6(double v) {
    return std::round(v * 1e6) / 1e6;
}

std::string fmt(double v, int decimals) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
    return buf;
}

} // namespace

json planResultJson(const PlanResult &r, const MapMeta &meta, bool metres) {
    json j;
    j["name"] = plannerName(r.planner);
    j["found"] = r.found;
    j["length_m"] = r.found ? json(round6(r.lengthM)) : json(nullptr);
    j["time_ms"] = round6(r.timeMs);
    j["areas"] = r.areas;
    json path = json::array();
    for (const Point2 &p : r.path) {
        const Point2 q = metres ? meta.toWorld(p) : Point2{p.x - 0.5, p.y - 0.5};
        path.push_back({round6(q.x), round6(q.y)});
    }
    j["path"] = path;
    j["fallback"] = r.fallback;
    if (!r.note.empty()) {
        j["note"] = r.note;
    }
    return j;
}

json planJson(const std::vector<PlanResult> &results, const MapMeta &meta, bool metres) {
    json doc;
    doc["format"] = "plan";
    doc["version"] = kPlanJsonVersion;
    doc["planners"] = json::array();
    for (const PlanResult &r : results) {
        doc["planners"].push_back(planResultJson(r, meta, metres));
    }
    return doc;
}

json benchSummaryJson(const PlanBenchSummary &s) {
    json j;
    j["queries"] = s.queries;
    j["found"] = s.found;
    j["same_found_as_grid"] = s.sameFoundAsGrid;
    j["fallbacks"] = s.fallbacks;
    j["median_length_m"] = s.medianLengthM;
    j["median_time_ms"] = s.medianTimeMs;
    j["mean_time_ms"] = s.meanTimeMs;
    j["max_time_ms"] = s.maxTimeMs;
    j["median_areas_crossed"] = s.medianAreasCrossed;
    j["length_ratio_vs_grid_median"] = s.lengthRatioMedian;
    j["length_ratio_vs_grid_worst"] = s.lengthRatioWorst;
    j["speedup_vs_grid_median"] = s.speedupMedian;
    return j;
}

json benchPlanJson(const PlanBench &bench, const Planning &planning, const PlanParams &params, int pairs,
                   unsigned seed) {
    const MapMeta &meta = planning.grid.meta;
    json rows = json::array();
    for (size_t i = 0; i < bench.pairs.size(); ++i) {
        const PlanBenchPair &r = bench.pairs[i];
        const Point2 sw = meta.toWorld(r.start);
        const Point2 gw = meta.toWorld(r.goal);
        json jr;
        jr["pair"] = i;
        jr["start_m"] = {round6(sw.x), round6(sw.y)};
        jr["goal_m"] = {round6(gw.x), round6(gw.y)};
        jr["straight_m"] = round6(r.straightM);
        for (size_t k = 0; k < kBenchPlanners.size(); ++k) {
            const PlanResult &p = r.r[k];
            jr[plannerName(kBenchPlanners[k])] = {{"found", p.found},
                                                  {"length_m", p.found ? json(round6(p.lengthM)) : nullptr},
                                                  {"time_ms", round6(p.timeMs)},
                                                  {"areas_crossed", p.areas.size()},
                                                  {"fallback", p.fallback}};
        }
        rows.push_back(jr);
    }
    json doc;
    doc["format"] = "bench_plan";
    doc["version"] = kBenchPlanJsonVersion;
    doc["map"] = {
        {"name", meta.name}, {"width", meta.width}, {"height", meta.height}, {"resolution", meta.resolutionM}};
    doc["seed"] = seed;
    doc["pairs"] = pairs;
    doc["robot_radius_m"] = params.robotRadiusM;
    doc["shorten"] = params.shorten;
    doc["min_clearance_m"] = params.minClearanceM;
    doc["build_ms"] = {
        {"planning_grid", planning.gridMs}, {"astar", planning.astar.buildMs}, {"voronoi", planning.voronoi.buildMs}};
    doc["long_query_min_grid_length_m"] = bench.longCutM;
    for (size_t k = 0; k < kBenchPlanners.size(); ++k) {
        doc["summary"][plannerName(kBenchPlanners[k])] = benchSummaryJson(bench.all[k]);
        doc["summary_long"][plannerName(kBenchPlanners[k])] = benchSummaryJson(bench.longest[k]);
    }
    doc["rows"] = rows;
    return doc;
}

std::string benchPlanCsv(const PlanBench &bench, const MapMeta &meta) {
    std::ostringstream csv;
    csv << "pair,start_x_m,start_y_m,goal_x_m,goal_y_m,straight_m";
    for (const PlannerKind k : kBenchPlanners) {
        const std::string n = plannerName(k);
        csv << ',' << n << "_found," << n << "_length_m," << n << "_time_ms," << n << "_areas," << n << "_fallback";
    }
    csv << '\n';
    for (size_t i = 0; i < bench.pairs.size(); ++i) {
        const PlanBenchPair &r = bench.pairs[i];
        const Point2 sw = meta.toWorld(r.start);
        const Point2 gw = meta.toWorld(r.goal);
        csv << i << ',' << fmt(sw.x, 3) << ',' << fmt(sw.y, 3) << ',' << fmt(gw.x, 3) << ',' << fmt(gw.y, 3) << ','
            << fmt(r.straightM, 3);
        for (const PlanResult &p : r.r) {
            csv << ',' << (p.found ? 1 : 0) << ',' << (p.found ? fmt(p.lengthM, 4) : "") << ',' << fmt(p.timeMs, 4)
                << ',' << p.areas.size() << ',' << (p.fallback ? 1 : 0);
        }
        csv << '\n';
    }
    return csv.str();
}

} // namespace ag
