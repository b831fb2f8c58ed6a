#pragma once
/// @file plan_bench.hpp
/// The planner benchmark behind `areagraph bench-plan` (Table I of the paper): random start/goal pairs in the
/// largest free component, every planner on each, and the per-planner statistics. The command line only prints
/// and writes what this returns (plan_json.hpp: bench_plan.json and bench_plan.csv).
#include "ag/planning.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace ag {

/// The planners a benchmark runs, in the order of PlanBenchPair::r: grid A* first (the reference), then astar,
/// then voronoi.
inline constexpr std::array<PlannerKind, 3> kBenchPlanners = {PlannerKind::kGrid, PlannerKind::kAStar,
                                                              PlannerKind::kVoronoi};

/// One random pair and what each planner made of it.
struct PlanBenchPair {
    Point2 start;                ///< [px] (a cell centre)
    Point2 goal;                 ///< [px]
    double straightM = 0.0;      ///< straight-line distance [m]
    std::array<PlanResult, 3> r; ///< per planner, in kBenchPlanners order
};

/// One planner's statistics over a set of pairs. NaN where there is nothing to take a median or maximum of.
struct PlanBenchSummary {
    int queries = 0;
    int found = 0;
    int sameFoundAsGrid = 0; ///< pairs where found agrees with grid A*'s
    int fallbacks = 0;
    double medianLengthM = 0.0;      ///< over found paths [m]
    double medianTimeMs = 0.0;       ///< over all queries [ms]
    double meanTimeMs = 0.0;         ///< [ms], 0 without queries
    double maxTimeMs = 0.0;          ///< [ms], 0 without queries
    double medianAreasCrossed = 0.0; ///< over found paths
    double lengthRatioMedian = 0.0;  ///< length / grid A*'s length, over pairs both found
    double lengthRatioWorst = 0.0;   ///< the largest such ratio
    double speedupMedian = 0.0;      ///< grid A*'s time / this planner's, over found paths
};

/// A whole benchmark run: its pairs in drawing order and the summaries over all of them and over the long ones.
struct PlanBench {
    std::vector<PlanBenchPair> pairs;
    double longCutM = 0.0;               ///< long pairs: grid A* found a path at least this long (the top quarter) [m]
    std::array<PlanBenchSummary, 3> all; ///< per planner, in kBenchPlanners order
    std::array<PlanBenchSummary, 3> longest; ///< the same over the long pairs
};

/// Draws `pairs` start/goal cells uniformly (with replacement) from the largest connected free component of the
/// planning grid with std::mt19937_64(seed), plans each with every planner of kBenchPlanners and summarises.
/// @param[in] planning a planning stage with both Passage Graphs built
/// @param[in] params   the parameters `planning` was built with
/// @throws InputError if the grid has no free cell; InternalError if a Passage Graph was not built.
PlanBench benchPlanners(const Planning &planning, const PlanParams &params, int pairs, unsigned seed);

/// The statistics of one planner (index k into kBenchPlanners) over some of a benchmark's pairs.
PlanBenchSummary summarisePairs(const std::vector<const PlanBenchPair *> &pairs, int k);

} // namespace ag
