#pragma once
/// @file plan_json.hpp
/// The documents written by `areagraph plan` (plan.json) and `areagraph bench-plan` (bench_plan.json,
/// bench_plan.csv), versioned like areagraph.json (result_json.hpp). Keys are sorted by nlohmann::json; numbers
/// are rounded to 1e-6.
///
/// plan.json (format "plan", version 1):
///   format, version, planners[{name, found, length_m (null if not found), time_ms, areas[area ids],
///   path[[x, y], ...] (metres in the map's world frame, or column,row with px units), fallback, note (if any)}].
///
/// bench_plan.json (format "bench_plan", version 1):
///   format, version, map{name, width, height, resolution}, seed, pairs, robot_radius_m, shorten,
///   min_clearance_m, build_ms{planning_grid, astar, voronoi}, long_query_min_grid_length_m,
///   summary{<planner>: statistics}, summary_long{<planner>: statistics},
///   rows[{pair, start_m, goal_m, straight_m, <planner>{found, length_m, time_ms, areas_crossed, fallback}}];
///   statistics: queries, found, same_found_as_grid, fallbacks, median_length_m, median_time_ms, mean_time_ms,
///   max_time_ms, median_areas_crossed, length_ratio_vs_grid_median, length_ratio_vs_grid_worst,
///   speedup_vs_grid_median (null where there is nothing to take it over).
#include "ag/plan.hpp"
#include "ag/plan_bench.hpp"
#include "ag/planning.hpp"

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ag {

/// The version written in plan.json's "version" (raised when a key changes meaning or goes away).
inline constexpr int kPlanJsonVersion = 1;
/// The version written in bench_plan.json's "version".
inline constexpr int kBenchPlanJsonVersion = 1;

/// One planner's entry of plan.json's "planners".
/// @param[in] metres path points in the world frame [m]; else column,row [px] (cell centres integer)
nlohmann::json planResultJson(const PlanResult &r, const MapMeta &meta, bool metres);

/// The whole plan.json document for these results (in the order given).
nlohmann::json planJson(const std::vector<PlanResult> &results, const MapMeta &meta, bool metres);

/// A benchmark summary as bench_plan.json's statistics object.
nlohmann::json benchSummaryJson(const PlanBenchSummary &s);

/// The whole bench_plan.json document.
/// @param[in] planning the planning stage the benchmark ran on (map, build times)
/// @param[in] params   its parameters
nlohmann::json benchPlanJson(const PlanBench &bench, const Planning &planning, const PlanParams &params, int pairs,
                             unsigned seed);

/// bench_plan.csv: a header line, then one line per pair (start, goal and straight distance in metres, then per
/// planner found, length_m, time_ms, areas, fallback).
std::string benchPlanCsv(const PlanBench &bench, const MapMeta &meta);

} // namespace ag
