// Step 6 as one stage (issue 14): the planning grid and the Passage Graphs, built once per command from the
// pipeline result, and queries checked against the parameters they were built with.
#include "ag/planning.hpp"

#include "ag/errors.hpp"

#include <chrono>
#include <cstdio>
#include <string>

namespace ag {

namespace {

std::string fmt1(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f", v);
    return buf;
}

std::string fmt3(double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.3f", v);
    return buf;
}

} // namespace

const PassageGraph *Planning::graph(PlannerKind kind) const {
    if (kind == PlannerKind::kGrid) {
        return nullptr;
    }
    const bool built = kind == PlannerKind::kAStar ? hasAStar : hasVoronoi;
    if (!built) {
        throw InternalError(std::string("plan: the ") + plannerName(kind) +
                            " Passage Graph was not built by this command's planning stage");
    }
    return kind == PlannerKind::kAStar ? &astar : &voronoi;
}

double straightClearancePx(const PlanParams &params, double resolutionM) {
    return params.shorten ? params.minClearanceM / resolutionM : -1.0;
}

Planning buildPlanning(const PipelineResult &r, const PlanParams &params, BuildContext &ctx,
                       const PlanningNeeds &needs) {
    Planning out;
    out.params = params;
    const AreaGraph &ag = r.areaGraph;
    const auto t0 = std::chrono::steady_clock::now();
    {
        ScopedTimer t(ctx, "plan_grid");
        // Planning runs on the denoised grid the Area Graph was built from (specks removed, unknown = obstacle).
        out.grid = buildPlanGrid(r.clean.grid, ag.labels, static_cast<int32_t>(ag.areas.size()), params.robotRadiusM);
    }
    out.gridMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    ctx.info("planning grid: " + fmt1(out.gridMs) + " ms (clearance transform, robot radius " +
             fmt3(params.robotRadiusM) + " m, " + std::to_string(out.grid.components) + " free components)");
    auto build = [&](PlannerKind k, PassageGraph &g) {
        const std::string what = std::string("passage graph ") + plannerName(k);
        auto progress = [&ctx, &what](const std::string &msg) { ctx.info(what + ": " + msg); };
        {
            ScopedTimer t(ctx, std::string("passage_graph_") + plannerName(k));
            g = buildPassageGraph(k, out.grid, ag, r.voronoi.graph,
                                  straightClearancePx(params, out.grid.meta.resolutionM), progress, params);
        }
        ctx.info(what + ": " + std::to_string(g.nodes.size()) + " vertices, " + std::to_string(g.edges.size()) +
                 " edges, built in " + fmt1(g.buildMs) + " ms" +
                 (g.missingPairs > 0
                      ? " (" + std::to_string(g.missingPairs) + " passage pairs not joined inside their area)"
                      : "") +
                 (g.refinedEdges > 0 ? ", " + std::to_string(g.refinedEdges) + " edges replaced by grid paths" : ""));
    };
    if (needs.astar) {
        build(PlannerKind::kAStar, out.astar);
        out.hasAStar = true;
    }
    if (needs.voronoi) {
        build(PlannerKind::kVoronoi, out.voronoi);
        out.hasVoronoi = true;
    }
    return out;
}

PlanResult planPath(PlannerKind kind, const Planning &planning, Point2 startPx, Point2 goalPx, const PlanParams &params,
                    PlanWorkspace &ws) {
    if (!(params == planning.params)) {
        // Name every plan.* key whose value differs, with both values.
        Params query;
        query.plan = params;
        Params built;
        built.plan = planning.params;
        const auto q = paramValues(query);
        const auto b = paramValues(built);
        std::string diff;
        for (size_t i = 0; i < q.size() && i < b.size(); ++i) {
            if (q[i].second != b[i].second) {
                diff +=
                    (diff.empty() ? "" : ", ") + q[i].first + " " + q[i].second + " (built with " + b[i].second + ")";
            }
        }
        throw InternalError("plan: the query's planning parameters differ from the ones its grid and Passage Graph "
                            "were built with: " +
                            diff);
    }
    return planPath(kind, planning.grid, planning.graph(kind), startPx, goalPx, params, ws);
}

} // namespace ag
