#pragma once
/// @file planning.hpp
/// Step 6 as one stage: the planning grid and the Passage Graph(s) built from a pipeline result, with the
/// parameters they were built with. Every command builds it at most once and every output (plan, bench-plan,
/// figures, the passage_graph.* exports) reads that one value.
#include "ag/params.hpp"
#include "ag/passage_graph.hpp"
#include "ag/pipeline.hpp"
#include "ag/plan.hpp"

#include <vector>

namespace ag {

/// The planning stage's result. A plain value: copyable, no references into the pipeline result.
struct Planning {
    PlanParams params;     ///< the parameters the grid and graphs were built with; queries must pass the same
    PlanGrid grid;         ///< on the denoised grid the Area Graph was built from (robot radius applied)
    PassageGraph astar;    ///< built when asked for (hasAStar)
    PassageGraph voronoi;  ///< built when asked for (hasVoronoi)
    bool hasAStar = false; ///< astar was built
    bool hasVoronoi = false;
    double gridMs = 0.0; ///< wall time of the planning grid [ms]; the graphs carry their own buildMs

    /// The Passage Graph a planner needs: null for kGrid.
    /// @throws InternalError if that graph was not built.
    [[nodiscard]] const PassageGraph *graph(PlannerKind kind) const;
};

/// The Passage Graphs a command needs (each is built only if asked for).
struct PlanningNeeds {
    bool astar = false;
    bool voronoi = true;
};

/// The `voronoi` Passage Graph's straight-edge clearance for these parameters [px] (< 0: edges not shortened),
/// the value buildPassageGraph gets from buildPlanning.
double straightClearancePx(const PlanParams &params, double resolutionM);

/// Builds the planning grid and the Passage Graphs in `needs`. Timed into ctx.timings as "plan_grid",
/// "passage_graph_voronoi" and "passage_graph_astar"; each graph gets a log line (counts, time, pairs not joined
/// inside their area), and a build expected to take long (a large map) logs before it starts.
/// @param[in] r      the pipeline result (its clean grid, Area Graph and Topology Graph)
/// @param[in] params planning parameters (robot radius, clearance, shortening)
/// @param[in] needs  which Passage Graphs to build
Planning buildPlanning(const PipelineResult &r, const PlanParams &params, BuildContext &ctx,
                       const PlanningNeeds &needs = {});

/// planPath on a planning stage's result.
/// @throws InternalError if `params` differ from the ones the stage was built with, or the planner's graph was not
///         built; QueryError for a bad start or goal (see planPath).
PlanResult planPath(PlannerKind kind, const Planning &planning, Point2 startPx, Point2 goalPx, const PlanParams &params,
                    PlanWorkspace &ws);

} // namespace ag
